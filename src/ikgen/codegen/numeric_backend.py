"""The numeric (Newton-Raphson) part of the generated solvers: what numeric.py.j2 / numeric.c.j2 print.

The tool pose and the geometric Jacobian come from `jacobian.jacobian_assignments` (symbolic FK with
CSE); the Newton iteration itself is fixed text in the templates. This module turns the robot into
the strings those templates loop over, for Python and for C.
"""

from __future__ import annotations

import math

from ..numeric import NUMERIC_MAX_SOLUTIONS
from ..plan import Plan
from ..robot import TASKS
from .jacobian import jacobian_assignments, joint_angle_assignments
from .printing import CPrinter, PyPrinter, c_name

# Defaults of the generated solve_numeric (documented in the README and the module headers).
TOL = 1e-12  # task error at convergence: rad, and position / length scale
MAX_ITER = 50  # Newton steps per start
RESTARTS = 40  # new starts after a failed one
DAMP = 1e-2  # squared singular value (smallest Cholesky pivot) below which the step is damped
MAX_STEP = 0.5  # largest change of one joint in one step [rad] or [length scale]
STALL = 12  # steps without halving the best error before a start is given up
NUMERIC_STARTS = 32  # starts of solve() in a numeric plan
PREFIX = "_n"  # names of the pose/Jacobian code: _nT<r><c>, _nJ<r>_<c>, temporaries _nw<k>

TASK_TEXT = {
    "pose": "the full pose (position of the tool point and rotation vector, 6 rows)",
    "position": "the position of the tool point (3 rows)",
    "position+direction": "the position of the tool point and the direction of its z axis (3 + 2 rows)",
    "planar": "x, y of the tool point and the angle of its x axis about the base z axis (3 rows)",
    "rotation": "the orientation of the tool (rotation vector, 3 rows)",
}
assert set(TASK_TEXT) == set(TASKS)



def _held(robot, L: float) -> list[float]:
    """The column scales of a polish that holds a redundant arm's free joints at their values (0 there)."""
    return [0.0 if j.index in robot.free else 1.0 if j.revolute else L for j in robot.joints]

def restart_ranges(plan: Plan) -> tuple[list[float], list[float]]:
    """Per joint, the range restart guesses are drawn from: the limits, else (-pi, pi) for a
    revolute joint and (-L, L) for a prismatic one (L = the plan's length scale) [rad] / [m]."""
    lo, hi = [], []
    for j in plan.robot.joints:
        if j.limits is not None:
            a, b = float(j.limits[0]), float(j.limits[1])
        elif j.revolute:
            a, b = -math.pi, math.pi
        else:
            a, b = -float(plan.length_scale), float(plan.length_scale)
        lo.append(a)
        hi.append(b)
    return lo, hi


def _tuple_text(values) -> str:
    items = [repr(float(v)) for v in values]
    return "(" + ", ".join(items) + ("," if len(items) == 1 else "") + ")"


def python_context(plan: Plan, printer: PyPrinter) -> dict:
    """Strings for templates/python/numeric.py.j2."""
    robot = plan.robot
    model = robot.exact or robot  # a URDF arm: Newton runs on its exact chain, not the snapped model
    code = jacobian_assignments(model, PREFIX)
    lines = [f"{n} = {printer.doprint(e)}" for n, e in joint_angle_assignments(model)]
    lines += [f"{n} = {printer.doprint(e)}" for n, e in code.assignments]
    pose = "(" + ", ".join("(" + ", ".join(row) + ")" for row in code.pose) + ")"
    jrows = "(" + ", ".join("(" + ", ".join(row) + ("," if len(row) == 1 else "") + ")" for row in code.jacobian) + ")"
    lo, hi = restart_ranges(plan)
    L = float(plan.length_scale)
    free = [p.name for p in robot.free_parameters]
    return dict(
        task=robot.task,
        task_text=TASK_TEXT[robot.task],
        tol=repr(TOL),
        max_iter=MAX_ITER,
        restarts=RESTARTS,
        damp=repr(DAMP),
        max_step=repr(MAX_STEP),
        stall=STALL,
        restart_lo=_tuple_text(lo),
        restart_hi=_tuple_text(hi),
        col_scale=_tuple_text(1.0 if j.revolute else L for j in robot.joints),
        held_scale=_tuple_text(_held(robot, L)),
        jac_lines=lines,
        jac_pose=pose,
        jac_rows=jrows,
        free_kwonly_fk=(", *, " + ", ".join(free)) if free else "",
        numeric_starts=NUMERIC_STARTS,
        numeric_plan=plan.numeric,
        world_lines=(["T = _mul4(_BASE.tolist(), T)"] if robot.base is not None else [])
        + (["T = _mul4(T, _TOOL.tolist())"] if robot.tool is not None and plan.task.matrix else []),
        title=title(plan),
        numeric_note=numeric_note(plan),
    )


def title(plan: Plan) -> str:
    """First words of the generated files' description."""
    return "NUMERIC (Newton-Raphson) inverse kinematics" if plan.numeric else "Closed-form inverse kinematics"


def numeric_note(plan: Plan) -> list[str]:
    """The plain warning a numeric plan's files carry under their title (empty for closed forms)."""
    if not plan.numeric:
        return []
    return ["",
            "THIS SOLVER IS NUMERIC AND MAY MISS SOLUTIONS. ikgen found no closed form for this arm. solve()",
            f"runs Newton-Raphson (solve_numeric) from {NUMERIC_STARTS} deterministic starts drawn within the joint",
            f"limits and returns the distinct solutions they converged to (at most {NUMERIC_MAX_SOLUTIONS}), each",
            f"meeting the task error {TOL:g}; a solution whose basin no start hit is missed. solve_ex reports no",
            "free families."]


def c_context(plan: Plan, printer: CPrinter) -> dict:
    """Strings for templates/c/numeric.c.j2 (the pose/Jacobian body and the restart tables)."""
    robot = plan.robot
    model = robot.exact or robot  # a URDF arm: Newton runs on its exact chain, not the snapped model
    code = jacobian_assignments(model, PREFIX)
    free = [p.name for p in robot.free_parameters]
    assigned = joint_angle_assignments(model) + list(code.assignments)
    reads: set[str] = set()
    for _, e in assigned:
        reads |= {str(s) for s in e.free_symbols}
    lines = [f"const double {p} = _params[{i}];" for i, p in enumerate(free) if p in reads]
    if free and not any(p in reads for p in free):
        lines.append("(void)_params;")
    lines += [f"const double q{j.index} = _q[{i}];" for i, j in enumerate(robot.joints) if f"q{j.index}" in reads]
    if not any(f"q{j.index}" in reads for j in robot.joints):
        lines.append("(void)_q;")
    lines += [f"const double {c_name(n)} = {printer.doprint(e)};" for n, e in assigned]
    n = robot.n
    lines += [f"_pose[{4 * r + c}] = {c_name(code.pose[r][c])};" for r in range(3) for c in range(4)]
    lines += [f"_jac[{n * r + c}] = {c_name(code.jacobian[r][c])};" for r in range(6) for c in range(n)]
    lo, hi = restart_ranges(plan)
    L = float(plan.length_scale)
    P = robot.name
    world, src = [], "_w"
    if robot.base is not None:
        world += ["double _wb[16];", f"{P}_ik_mul4_({P}_ik_base_, {src}, _wb);"]
        src = "_wb"
    if robot.tool is not None and plan.task.matrix:  # the vector tasks' target rows keep the tool frame
        world += ["double _wt[16];", f"{P}_ik_mul4_({src}, {P}_ik_tool_, _wt);"]
        src = "_wt"
    world.append(f"{P}_ik_target_({src}, tgt);")
    lim = [j.limits for j in robot.joints]
    return dict(
        numeric_plan=plan.numeric,
        world_lines=world,
        limits_lo=", ".join("0.0" if l is None else repr(float(l[0])) for l in lim),
        limits_hi=", ".join("0.0" if l is None else repr(float(l[1])) for l in lim),
        limited=", ".join("0" if l is None else "1" for l in lim),
        revolute_flags=", ".join("1" if j.revolute else "0" for j in robot.joints),
        title=title(plan),
        numeric_note=numeric_note(plan),
        task_code=TASKS.index(robot.task),
        task=robot.task,
        task_text=TASK_TEXT[robot.task],
        tol=repr(TOL),
        max_iter=MAX_ITER,
        restarts=RESTARTS,
        damp=repr(DAMP),
        max_step=repr(MAX_STEP),
        stall=STALL,
        jac_body=lines,
        restart_lo=", ".join(repr(float(v)) for v in lo),
        restart_hi=", ".join(repr(float(v)) for v in hi),
        col_scale=", ".join(repr(1.0 if j.revolute else L) for j in robot.joints),
        held_scale=", ".join(repr(v) for v in _held(robot, L)),
        numeric_starts=NUMERIC_STARTS,
    )


def _js_array(values) -> str:
    from .printing import js_float

    return "[" + ", ".join(js_float(v) for v in values) + "]"


def js_context(plan: Plan, printer) -> dict:
    """Strings for the numeric part of templates/js/solver.js.j2 (as `python_context`)."""
    robot = plan.robot
    model = robot.exact or robot  # a URDF arm: Newton runs on its exact chain, not the snapped model
    code = jacobian_assignments(model, PREFIX)
    lines = [f"const {n} = {printer.doprint(e)};" for n, e in joint_angle_assignments(model)]
    lines += [f"const {n} = {printer.doprint(e)};" for n, e in code.assignments]
    pose = "[" + ", ".join("[" + ", ".join(row) + "]" for row in code.pose) + "]"
    jrows = "[" + ", ".join("[" + ", ".join(row) + "]" for row in code.jacobian) + "]"
    lo, hi = restart_ranges(plan)
    L = float(plan.length_scale)
    return dict(
        task_text=TASK_TEXT[robot.task],
        tol=repr(TOL),
        max_iter=MAX_ITER,
        restarts=RESTARTS,
        damp=repr(DAMP),
        max_step=repr(MAX_STEP),
        stall=STALL,
        restart_lo=_js_array(lo),
        restart_hi=_js_array(hi),
        col_scale=_js_array(1.0 if j.revolute else L for j in robot.joints),
        held_scale=_js_array(_held(robot, L)),
        jac_lines=lines,
        jac_pose=pose,
        jac_rows=jrows,
        numeric_starts=NUMERIC_STARTS,
        numeric_plan=plan.numeric,
        js_world_lines=(["T = _mul4(_BASE, T);"] if robot.base is not None else [])
        + (["T = _mul4(T, _TOOL);"] if robot.tool is not None and plan.task.matrix else []),
        title=title(plan),
        numeric_note=numeric_note(plan),
    )
