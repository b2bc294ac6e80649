"""The branch names in the generated Python: `_branch_values(q)`, whose signs name each solution.

For the named roles (see ikgen/branches.py) the code computes joint axes from the symbolic FK frames
(CSE'd) and the geometric criterion with small vector helpers; for the other two-root steps it reads
the root back from the solution: k = sign(a sin(theta) - b cos(theta)) for a cos + b sin = e, or
sign(2 a q + b) for a q^2 + b q + e = 0, with a and b evaluated at the solution's own target.
"""

from __future__ import annotations

import dataclasses

import sympy as sp

from ..branches import NAMES
from ..plan import BranchNames, Plan, Role
from ..task import entry_name
from .jacobian import frames, joint_angle_assignments
from .printing import PyPrinter, Temps, cse_assign
from .tree import S, TreeBuilder


# The criteria as small vector operations, printed in Python and in C:
#   ("closest", dst, a, b)  dst = the point of axis a nearest axis b
#   ("copy", dst, src)      dst = src ("o<j>" a point of axis j, "tool" the tool origin)
#   ("foot", dst, p, j)     dst = the point of axis j nearest p
#   ("sub", dst, a, b)      dst = a - b
#   ("cross", dst, a, b)    dst = a x b
#   ("value", a, b, norm)   append a . b / (sqrt(prod of n . n over the vectors in norm) + tiny)
#   ("neg_value", ...)      the same, negated
def _point_ops(role: Role) -> tuple[list[tuple], set[int], bool]:
    kind = role.point[0] if role.point else ""
    if kind == "meet":
        a, b = role.point[1][0], role.point[1][1]
        return [("closest", "W", a, b)], {a, b}, False
    if kind == "axis":
        j = role.point[1]
        return [("copy", "W", f"o{j}")], {j}, False
    return [("copy", "W", "tool")], set(), True


def _role_ops(role: Role) -> tuple[list[tuple], set[int], bool]:
    """Operations appending the role's criterion, normalised to about [-1, 1]."""
    if role.kind == "wrist":
        a, m, b = role.axes
        return [("cross", "t", f"z{a}", f"z{b}"), ("value", "t", f"z{m}", ())], {a, m, b}, False
    ops, axes, tool = _point_ops(role)
    if role.kind == "shoulder":  # W in front of axis 1 along z1 x z2 (the arm plane's outward direction)
        s1, s2 = role.axes
        ops += [("sub", "r", "W", f"o{s1}"), ("cross", "t", f"z{s1}", f"z{s2}"), ("value", "r", "t", ("r",))]
        return ops, axes | {s1, s2}, tool
    s, e = role.axes
    ops += [("foot", "S", "W", s), ("foot", "E", "W", e), ("sub", "a", "E", "S"), ("sub", "b", "W", "E"),
            ("cross", "c", "a", "b")]
    if role.kind == "elbow" and role.rule == "horizontal":  # the seed's elbow up: clockwise about the base z
        ops.append(("neg_value", "c", "UP", ("c",)))
    else:  # up: the elbow above the line from the shoulder to the arm point
        ops += [("sub", "r", "W", "S"), ("cross", "h", "UP", "r"), ("value", "c", "h", ("c", "h"))]
    return ops, axes | {s, e}, tool


def _py_op(op: tuple) -> str:
    kind = op[0]
    if kind == "closest":
        _, dst, a, b = op
        return f"_{dst} = _closest(_o{a}, _z{a}, _o{b}, _z{b})"
    if kind == "copy":
        return f"_{op[1]} = _{op[2]}"
    if kind == "foot":
        _, dst, p, j = op
        return f"_{dst} = _foot(_{p}, _o{j}, _z{j})"
    if kind in ("sub", "cross"):
        _, dst, a, b = op
        return f"_{dst} = _{kind}(_{a}, _{b})"
    _, a, b, norm = op
    den = " * ".join(f"_dot(_{v}, _{v})" for v in norm)
    value = f"_dot(_{a}, _{b})" + (f" / (_sqrt({den}) + 1e-300)" if norm else "")
    return f"_v.append({'-' if kind == 'neg_value' else ''}{value})"


def _c_op(op: tuple, P: str) -> str:
    kind = op[0]
    if kind == "closest":
        _, dst, a, b = op
        return f"{P}_ik_closest_(_o{a}, _z{a}, _o{b}, _z{b}, _{dst});"
    if kind == "copy":
        return f"{P}_ik_copy3_(_{op[2]}, _{op[1]});"
    if kind == "foot":
        _, dst, p, j = op
        return f"{P}_ik_foot_(_{p}, _o{j}, _z{j}, _{dst});"
    if kind in ("sub", "cross"):
        _, dst, a, b = op
        return f"{P}_ik_{kind}3_(_{a}, _{b}, _{dst});"
    _, a, b, norm = op
    den = " * ".join(f"{P}_ik_dot3_(_{v}, _{v})" for v in norm)
    value = f"{P}_ik_dot3_(_{a}, _{b})" + (f" / (sqrt({den}) + 1e-300)" if norm else "")
    return f"_v[_n++] = {'-' if kind == 'neg_value' else ''}{value};"


def _signed_exprs(plan: Plan, builder: TreeBuilder, names: BranchNames) -> list[sp.Expr]:
    """k of each signed step, in the joint quantities at the solution (its own target)."""
    robot = plan.robot
    steps = {st.joints[0]: st for st in plan.steps if st.branches == 2 and not st.is_compound}
    # the solver's target at the solution: T_dh = A1..An (pose, rotation) or A1..An tool (vector tasks)
    model = dataclasses.replace(robot, base=None, tool=None if plan.task.matrix else robot.tool)
    pose = frames(model).pose
    target = {entry_name(r + 1, c + 1): pose[r][c] for r in range(3) for c in range(4)}
    out = []
    for j in names.signed:
        st = steps[j]
        subs = {S(k): v for k, v in target.items()}
        a, b = (builder.fold(st.input(k)).xreplace(subs) for k in ("a", "b"))
        if st.method == "quadratic":
            out.append(2 * a * S(f"q{j}") + b)
        else:
            out.append(a * S(f"s{j}") - b * S(f"c{j}"))
    return out


def _symbolic(plan: Plan) -> tuple[list[tuple], list[tuple[str, sp.Expr]], list[int], bool, TreeBuilder]:
    """The operations of the named roles, and the expressions they read (axes, origins, tool point,
    and the read-back roots of the signed steps), before CSE."""
    names, robot = plan.branches, plan.robot
    builder = TreeBuilder(plan)
    ops, axes, tool = [], set(), False
    for role in names.roles:
        body, used, uses_tool = _role_ops(role)
        ops += body
        axes |= used
        tool |= uses_tool
    fr = frames(robot)
    items = []
    for j in sorted(axes):
        items += [(f"_z{j}_{k}", fr.axes[j - 1][k]) for k in range(3)]
        items += [(f"_o{j}_{k}", fr.origins[j - 1][k]) for k in range(3)]
    if tool:
        items += [(f"_tool_{k}", fr.pose[k][3]) for k in range(3)]
    items += [(f"_k{j}", e) for j, e in zip(names.signed, _signed_exprs(plan, builder, names))]
    items = [(n, builder.fold(e)) for n, e in items]
    return ops, items, sorted(axes), tool, builder


def _table(names: BranchNames) -> tuple:
    """BRANCHES: (name, joint, letter when positive, letter when negative) of the roles, then signed steps."""
    return tuple((r.kind, r.joint, *r.letters) for r in names.roles) + tuple((f"q{j}", j, "", "") for j in names.signed)


def python_branches(plan: Plan, printer: PyPrinter) -> dict:
    """Template variables of templates/python/branches.py.j2."""
    names = plan.branches
    ops, items, axes, tool, builder = _symbolic(plan)
    code = cse_assign([n for n, _ in items], [e for _, e in items], Temps("_b")) if items else []
    lines = [f"{n} = {printer.doprint(e)}" for n, e in joint_angle_assignments(plan.robot)]
    lines += [f"{n} = {printer.doprint(e)}" for n, e in builder.runtime_constants]
    lines += [f"{n} = {printer.doprint(e)}" for n, e in code]
    for j in axes:
        lines += [f"_z{j} = (_z{j}_0, _z{j}_1, _z{j}_2)", f"_o{j} = (_o{j}_0, _o{j}_1, _o{j}_2)"]
    if tool:
        lines.append("_tool = (_tool_0, _tool_1, _tool_2)")
    lines.append("_v = []")
    lines += [_py_op(op) for op in ops]
    lines += [f"_v.append(_k{j})" for j in names.signed]
    doc = [f"{r.kind} (q{r.joint}): {NAMES[r.kind][0][1]} ({NAMES[r.kind][0][0]}) / "
           f"{NAMES[r.kind][1][1]} ({NAMES[r.kind][1][0]})" for r in names.roles]
    return dict(branch_roles=bool(names.roles), branch_doc=["; ".join(doc)] if doc else [""],
                branch_table=repr(_table(names)), branch_lines=lines)


def _live(assigned: list[tuple[str, sp.Expr]], needed: set[str]) -> list[tuple[str, sp.Expr]]:
    """The assignments that the names in `needed` depend on, in their order (C warns on unused ones)."""
    keep = []
    for name, expr in reversed(assigned):
        if name in needed:
            keep.append((name, expr))
            needed |= {str(x) for x in sp.sympify(expr).free_symbols}
    return keep[::-1]


def _vectors(op: tuple) -> list[str]:
    """The vector names an operation reads."""
    kind = op[0]
    if kind == "closest":
        return [f"o{op[2]}", f"z{op[2]}", f"o{op[3]}", f"z{op[3]}"]
    if kind == "copy":
        return [op[2]]
    if kind == "foot":
        return [op[2], f"o{op[3]}", f"z{op[3]}"]
    if kind in ("sub", "cross"):
        return [op[2], op[3]]
    return [op[1], op[2], *op[3]]


def c_branches(plan: Plan, printer, P: str, reads_params) -> dict:
    """Template variables of templates/c/branches.c.j2: the body of <name>_ik_branch_values and the
    BRANCHES table as one string ("shoulder,1,r,l;elbow,3,u,d;q4,4,,")."""
    from .printing import c_name

    names = plan.branches
    ops, items, axes, tool, builder = _symbolic(plan)
    code = cse_assign([n for n, _ in items], [e for _, e in items], Temps("_b")) if items else []
    read = {v for op in ops for v in _vectors(op)}
    arrays = [(f"{c}{j}", [f"_{c}{j}_{k}" for k in range(3)]) for j in axes for c in ("z", "o") if f"{c}{j}" in read]
    if tool:
        arrays.append(("tool", [f"_tool_{k}" for k in range(3)]))
    needed = {n for _, comps in arrays for n in comps} | {f"_k{j}" for j in names.signed}
    assigned = _live(list(joint_angle_assignments(plan.robot)) + list(builder.runtime_constants) + list(code), needed)
    reads = set()
    for _, e in assigned:
        reads |= {str(x) for x in sp.sympify(e).free_symbols}
    lines = reads_params(reads)
    lines += [f"const double q{j.index} = _q[{i}];" for i, j in enumerate(plan.robot.joints) if f"q{j.index}" in reads]
    if not any(f"q{j.index}" in reads for j in plan.robot.joints):
        lines.append("(void)_q;")
    lines += [f"const double {c_name(n)} = {printer.doprint(e)};" for n, e in assigned]
    lines += [f"const double _{v}[3] = {{{', '.join(c_name(c) for c in comps)}}};" for v, comps in arrays]
    temps = sorted({op[1] for op in ops if op[0] in ("closest", "copy", "foot", "sub", "cross")})
    if temps:
        lines.append("double " + ", ".join(f"_{t}[3]" for t in temps) + ";")
    lines.append("int _n = 0;")
    lines += [_c_op(op, P) for op in ops]
    lines += [f"_v[_n++] = {c_name(f'_k{j}')};" for j in names.signed]
    if not ops and not names.signed:
        lines.append("(void)_v;")
    lines.append("return _n;")
    table = ";".join(",".join(str(x) for x in row) for row in _table(names))
    helpers = {op[0] for op in ops} | ({"dot"} if ops else set())
    helpers |= {"sub", "dot"} if helpers & {"foot", "closest"} else set()
    return dict(branch_c_lines=lines, branch_c_table=table, branch_count=len(_table(names)),
                branch_up="UP" in read, branch_helpers=sorted(helpers))


def _js_op(op: tuple) -> str:
    kind = op[0]
    if kind == "closest":
        _, dst, a, b = op
        return f"_{dst} = _closest(_o{a}, _z{a}, _o{b}, _z{b});"
    if kind == "copy":
        return f"_{op[1]} = _{op[2]};"
    if kind == "foot":
        _, dst, p, j = op
        return f"_{dst} = _foot(_{p}, _o{j}, _z{j});"
    if kind in ("sub", "cross"):
        _, dst, a, b = op
        return f"_{dst} = _{kind}(_{a}, _{b});"
    _, a, b, norm = op
    den = " * ".join(f"_dot(_{v}, _{v})" for v in norm)
    value = f"_dot(_{a}, _{b})" + (f" / (Math.sqrt({den}) + 1e-300)" if norm else "")
    return f"_v.push({'-' if kind == 'neg_value' else ''}{value});"


def js_branches(plan: Plan, printer) -> dict:
    """Template variables of the branch names in templates/js/solver.js.j2 (the same operations as
    `python_branches`, printed as JavaScript)."""
    names = plan.branches
    ops, items, axes, tool, builder = _symbolic(plan)
    code = cse_assign([n for n, _ in items], [e for _, e in items], Temps("_b")) if items else []
    lines = [f"const {n} = {printer.doprint(e)};" for n, e in joint_angle_assignments(plan.robot)]
    lines += [f"const {n} = {printer.doprint(e)};" for n, e in builder.runtime_constants]
    lines += [f"const {n} = {printer.doprint(e)};" for n, e in code]
    for j in axes:
        lines += [f"const _z{j} = [_z{j}_0, _z{j}_1, _z{j}_2];", f"const _o{j} = [_o{j}_0, _o{j}_1, _o{j}_2];"]
    if tool:
        lines.append("const _tool = [_tool_0, _tool_1, _tool_2];")
    lines.append("const _v = [];")
    temps = sorted({op[1] for op in ops if op[0] in ("closest", "copy", "foot", "sub", "cross")})
    if temps:
        lines.append("let " + ", ".join(f"_{t}" for t in temps) + ";")
    lines += [_js_op(op) for op in ops]
    lines += [f"_v.push(_k{j});" for j in names.signed]
    table = "[" + ", ".join("[" + ", ".join(f'"{x}"' if isinstance(x, str) else str(x) for x in row) + "]"
                            for row in _table(names)) + "]"
    doc = [f"{r.kind} (q{r.joint}): {NAMES[r.kind][0][1]} ({NAMES[r.kind][0][0]}) / "
           f"{NAMES[r.kind][1][1]} ({NAMES[r.kind][1][0]})" for r in names.roles]
    return dict(branch_roles=bool(names.roles), branch_doc=["; ".join(doc)] if doc else [""],
                js_branch_table=table, js_branch_lines=lines)
