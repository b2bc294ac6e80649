"""JavaScript backend: a standalone ES2020 module, <name>_ik.js, with no dependencies.

It prints the same code tree as the Python module (`tree.TreeBuilder`, hoisted by
`python_backend.hoist`), with `JSPrinter`, so the JavaScript evaluates the same operations in the same
order: the same solutions in the same order, to the last bits of the math library's sin/cos/atan2.
Every symbolic-to-string step happens here; templates/js/solver.js.j2 only loops over prepared lines.

The file loads with node's `require()` (module.exports) and as a browser `<script>` (it then sets
`globalThis.<name>_ik`). It allocates small arrays only and reads no globals but `Math`, `Number`,
`BigInt` and `Array`.
"""

from __future__ import annotations

import numpy as np
import sympy as sp

from .. import __version__
from ..errors import IkgenError
from ..plan import Plan
from .branch_code import js_branches
from .mirror import mirror_loops
from .numeric_backend import js_context as numeric_context
from .printing import JSPrinter, Temps, js_float
from .python_backend import (FREE_SAMPLES, _count_assignments, dh_rows, fallback_reach_text, family_summary, free_ranges,
                             hoist, rr_values, urdf_doc)
from .render import render
from .task_code import js_as_pose, js_constants, js_target
from .tree import CLIP_ON, S, TreeBuilder, clip_slack, emit_bound, has_kind

# Names a runtime parameter cannot take in the generated JavaScript: reserved words, the globals the
# module reads, and the option names of solve()/solveNumeric() (parameters are passed among them).
JS_RESERVED = frozenset("""
    break case catch class const continue debugger default delete do else export extends finally for
    function if import in instanceof new return super switch this throw try typeof var void while with
    yield let static enum await implements package protected interface private public null true false
    undefined NaN Infinity arguments eval Math Number Array Object BigInt Error TypeError RangeError
    String Boolean JSON Symbol globalThis module exports require window self
    config qSeed tol maxIter restarts seed limits check q0 params free samples
""".split())


class JSBackendError(IkgenError):
    """The plan cannot be printed as JavaScript (a code-tree node it does not know, a clashing name)."""


def _jsname(text: str) -> str:
    """A string literal for JavaScript (JSON's escaping is valid JS)."""
    import json

    return json.dumps(text, ensure_ascii=True)


class _JSTree:
    """Prints a (hoisted) code tree as JavaScript statements; records every name it assigns."""

    def __init__(self, printer: JSPrinter, revolute: list[bool], has_limits: bool, free_args: str):
        self.p = printer
        self.revolute = revolute
        self.has_limits = has_limits
        self.free_args = free_args
        self.lines: list[str] = []
        self.names: list[str] = []
        self._seen: set[str] = set()
        self.loops = 0
        self.starts: list[str] = []  # the enclosing free loops' start counts (innermost last)
        self.leaf_q: dict[int, object] = {}  # revolute joint -> its output angle in c<j>, s<j>

    def add(self, indent: int, text: str) -> None:
        self.lines.append("    " * indent + text)

    def write(self, name: str) -> str:
        if name not in self._seen:
            self._seen.add(name)
            self.names.append(name)
        return name

    def expr(self, e) -> str:
        try:
            return self.p.doprint(e)
        except ValueError as exc:  # a reserved word or a function JavaScript lacks
            raise JSBackendError(f"JavaScript backend: {exc}") from None

    def assign(self, pairs, indent: int) -> None:
        names = set()
        for name, value in pairs:
            self.add(indent, f"{self.write(name)} = {self.expr(value)};")
            names.add(name)
        # each joint angle once per branch, right where its cos/sin are known (as the Python module does)
        for j, q in self.leaf_q.items():
            if f"c{j}" in names and f"s{j}" in names:
                self.add(indent, f"{self.write(f'_qa{j}')} = {self.expr(q)};")

    def leaf_angles(self, bound: set[str], indent: int) -> None:
        """Each joint angle whose cos and sin a loop binds, once per iteration (as the Python module does)."""
        for j, q in self.leaf_q.items():
            if f"c{j}" in bound and f"s{j}" in bound:
                self.add(indent, f"{self.write(f'_qa{j}')} = {self.expr(q)};")

    def tree(self, nodes: list, indent: int) -> None:
        for node in nodes:
            kind = node[0]
            if kind == "assign":
                self.assign(node[1], indent)
            elif kind == "guard":
                _, cond, body = node
                self.add(indent, f"if ({self.expr(cond)}) {{")
                self.tree(body, indent + 1)
                self.add(indent, "}")
            elif kind == "select":
                _, cond, then, orelse = node
                self.add(indent, f"if ({self.expr(cond)}) {{")
                self.assign(then, indent + 1)
                if orelse:
                    self.add(indent, "} else {")
                    self.assign(orelse, indent + 1)
                self.add(indent, "}")
            elif kind == "singular":
                _, cond, case, regular = node
                self.add(indent, f"if ({self.expr(cond)}) {{")
                self.tree(case, indent + 1)
                self.add(indent, "} else {")
                self.tree(regular, indent + 1)
                self.add(indent, "}")
            elif kind == "near":  # the candidates get Newton steps after the tree (_refine)
                self.add(indent, "_near = true;" if node[1] is None else f"if ({self.expr(node[1])}) _near = true;")
                if node[2] is not None:
                    self.tree([node[2]], indent)
            elif kind == "loop2":
                _, var, merge, body = node
                self.add(indent, f"for ({self.write(var)} of ({self.expr(merge)} ? _ONE_ROOT : _TWO_ROOTS)) {{")
                self.tree(body, indent + 1)
                self.add(indent, "}")
            elif kind == "loop2m":  # the second root from the first's values (mirror.py)
                _, var, merge, body, body2 = node
                self.add(indent, f"{self.write(var)} = 1.0;")
                self.tree(body, indent)
                self.add(indent, f"if (!({self.expr(merge)})) {{")
                self.add(indent + 1, f"{self.write(var)} = -1.0;")
                self.tree(body2, indent + 1)
                self.add(indent, "}")
            elif kind == "free_all":  # every held value: the polish keeps what converges
                _, var, values, body = node
                self.add(indent, f"for ({self.write(var)} of [{', '.join(js_float(v) for v in values)}]) {{")
                self.tree(body, indent + 1)
                self.add(indent, "}")
            elif kind == "free_loop":
                _, var, values, body = node
                self.loops += 1
                count = self.write(f"_lc{self.loops}")
                self.add(indent, f"{count} = _out.length;")
                self.add(indent, f"for ({self.write(var)} of [{', '.join(js_float(v) for v in values)}]) {{")
                self.starts.append(count)
                self.tree(body, indent + 1)
                self.starts.pop()
                bound = emit_bound(body) * (len(self.revolute) + 1)
                self.add(indent + 1, f"if (_out.length - {count} >= {bound}) break;  // every branch found")
                self.add(indent, "}")
            elif kind == "roots":  # the general 6R path: the kernel of templates/js/elim.js.j2
                _, outs, P, Q, degree, samples, prismatic, eig, body = node
                for name, M in (("_rrP", P), ("_rrQ", Q)):
                    self.add(indent, f"{self.write(name)} = [")
                    for row in M:
                        self.add(indent + 2, ", ".join(self.expr(e) for e in row) + ",")
                    self.add(indent, "];")
                flags = "" if not any(prismatic) and not eig else ", [" + ", ".join("true" if p else "false" for p in prismatic) + "]"
                flags += ", true" if eig else ""
                names = ", ".join(self.write(n) for n in outs)
                self.add(indent, f"for ([{names}] of _rr_solve(_rrP, _rrQ, {degree}, {samples}{flags})) {{")
                self.leaf_angles(set(outs), indent + 1)
                self.tree(body, indent + 1)
                self.add(indent, "}")
            elif kind == "trig_roots":  # the quartic pattern
                _, cname, sname, coefs, body = node
                args = ", ".join(self.expr(c) for c in coefs)
                self.add(indent, f"for ([{self.write(cname)}, {self.write(sname)}] of _trig_roots2({args})) {{")
                self.leaf_angles({cname, sname}, indent + 1)
                self.tree(body, indent + 1)
                self.add(indent, "}")
            elif kind == "emit_polish":  # a candidate of the general path: _rr_finish polishes and certifies it
                _, qs, mask = node
                values = ", ".join(f"_qa{j}" if j in self.leaf_q else self.expr(q) for j, q in enumerate(qs, start=1))
                self.add(indent, f"_out.push({values}, {int(mask)});")
            elif kind == "emit":
                _, qs, mask = node
                values = ", ".join(f"_qa{j}" if j in self.leaf_q else self.expr(q) for j, q in enumerate(qs, start=1))
                self.add(indent, f"{self.write('_sol')} = [{values}];")
                at_cut = " || ".join(f"_sol[{j}] === -_PI" for j, rev in enumerate(self.revolute) if rev)
                if at_cut:  # atan2 rounds to -pi near the cut; the contract is (-pi, pi]
                    self.add(indent, f"if ({at_cut}) _sol = _wrap(_sol);")
                cond = f"_finite(_sol) && (!check || _residual(_sol, _tgt{self.free_args}) <= _CHECK_TOL)"
                if self.has_limits:
                    cond += " && (!limits || (_sol = _clip(_sol)) !== null)"
                if self.starts:  # in a free loop: not another member of a family it already gave
                    cond += f" && _novel(_out, {self.starts[-1]}, _sol, {int(mask)})"
                self.add(indent, f"if ({cond}) _push(_out, _sol, {int(mask)});")
            else:
                raise JSBackendError(f"JavaScript backend: the code-tree node {kind!r} is not supported yet; "
                                     f"generate this arm for python and c only (--lang python,c)")


def _declarations(names: list[str], width: int = 100) -> list[str]:
    """`let a, b, ...;` lines no wider than `width`."""
    out, cur = [], ""
    for name in names:
        if cur and len(cur) + len(name) + 2 > width:
            out.append(cur + ";")
            cur = ""
        cur = f"let {name}" if not cur else f"{cur}, {name}"
    if cur:
        out.append(cur + ";")
    return out


def _matrix(M) -> str:
    return "[" + ", ".join("[" + ", ".join(js_float(v) for v in row) + "]" for row in M) + "]"


def _inv(M):
    return np.linalg.inv(np.array(M, dtype=float)).round(15).tolist()


def _check_names(plan: Plan) -> None:
    robot = plan.robot
    for p in robot.free_parameters:
        if p.name in JS_RESERVED:
            raise JSBackendError(f"{robot.source}: parameters.{p.name}: the name clashes with a reserved word or "
                                 f"an option of the generated JavaScript; rename the parameter")


def js_body(plan: Plan, printer: JSPrinter, builder: TreeBuilder, free_args: str) -> tuple[list[str], list[str]]:
    """The statements of `_solve_raw` after the target is read, and the names they assign.

    The tree is hoisted exactly as for the Python module, so both evaluate the same expressions.
    """
    robot = plan.robot
    tree = builder.build() if not plan.numeric else []
    counts: dict[str, int] = {}
    _count_assignments(tree, counts)
    once = {n for n in builder.hoistable if counts.get(n) == 1}
    tree, top = hoist(tree, set(), once, Temps("_h"))
    tree = ([("assign", top)] if top else []) + tree
    lines = _JSTree(printer, [j.revolute for j in robot.joints], any(j.limits is not None for j in robot.joints),
                    free_args)
    leaf = builder.leaf(0)
    lines.leaf_q = {j.index: q for j, q in zip(robot.joints, leaf[1]) if j.revolute}
    lines.tree(mirror_loops(tree, lines.leaf_q), 1)
    if plan.numeric:  # no closed form: the multi-start Newton solver fills _out
        lines.lines = [f"    for (const _s of _numeric_solutions(_tgt, limits{free_args})) {{",
                       f"        if (!check || _residual(_s, _tgt{free_args}) <= _CHECK_TOL) _push(_out, _s, 0);",
                       "    }"]
        lines.names = []
    return lines.lines, lines.names


def unsupported(plan: Plan) -> str:
    """Why the JavaScript backend cannot print this plan ("" when it can)."""
    return ""


def _all_steps(steps):
    for st in steps:
        yield st
        if st.singular is not None:
            yield from _all_steps(st.singular.rest)


def free_context(plan: Plan) -> dict:
    """Template variables of the free joints of a redundant arm (as the Python module's, in JavaScript)."""
    free = plan.robot.free
    n_free = plan.robot.n_free
    ranges, periodic = free_ranges(plan)
    names = ["swivel"] if plan.robot.swivel else [f"q{j}" for j in free]
    return dict(n_free=n_free, free_joints="[" + ", ".join(str(j) for j in free) + "]",
                free_names="[" + ", ".join(f'"{n}"' for n in names) + "]", swivel=plan.robot.swivel,
                free_value_lines=["return FREE_JOINTS.map((j) => q[j - 1]);"],
                free_ranges="[" + ", ".join(f"[{js_float(lo)}, {js_float(hi)}]" for lo, hi in ranges) + "]",
                free_periodic="[" + ", ".join("true" if p else "false" for p in periodic) + "]",
                free_samples=FREE_SAMPLES.get(n_free, 6),
                free_unpack=", ".join(f"_fr{k} = _free[{k}]" for k in range(n_free)))


def arm_angle_lines(plan: Plan, builder: TreeBuilder, pr, free_sig: str) -> list[str]:
    """The body of _free_values(q) of a swivel plan: psi(q) from the DH product of q (Plan.arm_angle)."""
    from ..swivel import H_NAMES, VERTICAL

    e = {k: pr(builder.fold(x)) for k, x in plan.arm_angle}
    lines = [f"const [[r11, r12, r13, px], [r21, r22, r23, py], [r31, r32, r33, pz]] = _dh_product(q{free_sig});"]
    for joint, off in zip(plan.robot.joints[:3], plan.offsets):
        j = joint.index
        th = pr(builder.fold(S(f"q{j}") + off))
        lines += [f"const q{j} = q[{j - 1}];", f"const c{j} = Math.cos({th}), s{j} = Math.sin({th});"]
    lines += [f"let {', '.join(H_NAMES)};", f"if ({e['h2']} > {js_float(VERTICAL)} * ({e['L2']})) {{",
              f"    [{', '.join(H_NAMES)}] = [{e['hx']}, {e['hy']}, {e['hz']}];", "} else {",
              f"    [{', '.join(H_NAMES)}] = [{e['gx']}, {e['gy']}, {e['gz']}];", "}",
              f"return [Math.atan2({e['num']}, {e['den']})];"]
    return lines


def emit_js(plan: Plan) -> str:
    """Source text of <name>_ik.js.

    Raises:
        JSBackendError: for a plan the backend does not print yet (see `unsupported`).
    """
    robot = plan.robot
    why = unsupported(plan)
    if why:
        raise JSBackendError(f"{robot.name}: {why}; generate it with --lang python,c")
    _check_names(plan)
    printer = JSPrinter()
    builder = TreeBuilder(plan)
    free = [p.name for p in robot.free_parameters]
    free_sig = "".join(f", {p}" for p in free)
    body, names = js_body(plan, printer, builder, free_sig)

    def pr(e) -> str:
        try:
            return printer.doprint(e)
        except ValueError as exc:
            raise JSBackendError(f"JavaScript backend: {exc}") from None

    fk_lines = [f"const {n} = {pr(v)};" for n, v in builder.fk_assignments()]
    runtime_consts = [f"const {n} = {pr(e)};" for n, e in builder.runtime_constants]
    joint_cs = []
    for joint, off in zip(robot.joints, plan.offsets):
        j = joint.index
        if joint.revolute:
            th = builder.fold(S(f"q{j}") + off)
            joint_cs.append(f"const c{j} = Math.cos({pr(th)});")
            joint_cs.append(f"const s{j} = Math.sin({pr(th)});")
    q_unpack = "const " + ", ".join(f"q{j.index} = q[{i}]" for i, j in enumerate(robot.joints)) + ";"
    limits = [j.limits for j in robot.joints]
    has_base, has_tool = robot.base is not None, robot.tool is not None
    context = dict(
        version=__version__,
        source=robot.source,
        name=robot.name,
        convention=robot.convention,
        n=robot.n,
        max_solutions=plan.max_solutions,
        needs_check="true" if plan.needs_check else "false",
        check_tol=js_float(plan.check_tol),
        length_scale=js_float(plan.length_scale),
        revolute="[" + ", ".join("true" if j.revolute else "false" for j in robot.joints) + "]",
        limits="[" + ", ".join("null" if l is None else f"[{js_float(l[0])}, {js_float(l[1])}]" for l in limits) + "]",
        has_limits=any(l is not None for l in limits),
        dh_rows=dh_rows(robot),
        free_params=free,
        free_sig=free_sig,
        param_lines=[f"const {p} = _param(_o, {_jsname(p)});" for p in free],
        param_values=[(_jsname(p.name), js_float(p.value)) for p in robot.parameters if p.value is not None],
        runtime_params="[" + ", ".join(_jsname(p) for p in free) + "]",
        runtime_consts=runtime_consts,
        body=body,
        declarations=_declarations(names),
        near=not plan.numeric and has_kind(builder.build(), "near"),
        fk_lines=fk_lines,
        joint_cs=joint_cs,
        q_unpack=q_unpack,
        base=_matrix(robot.base) if has_base else None,
        base_inv=_matrix(_inv(robot.base)) if has_base else None,
        tool=_matrix(robot.tool) if has_tool else None,
        tool_inv=_matrix(_inv(robot.tool)) if has_tool else None,
        families=family_summary(plan),
        task_generic=plan.task.kind != "pose",
        task_tool=not plan.task.matrix and has_tool,
        task_constants=js_constants(plan),
        target_lines=js_target(plan, free_sig),
        as_pose_lines=js_as_pose(plan, free_sig),
        exact=robot.exact is not None and not plan.numeric,
        clip_slack=repr(clip_slack(plan)),
        clip_on=repr(CLIP_ON),
        finish_cap="_o.free == null ? null : MAX_SOLUTIONS" if robot.n_free else "MAX_SOLUTIONS",  # as Python's
        guard_rel=repr(builder.guard_rel),
        joint_names="[" + ", ".join(_jsname(v) for v in robot.joint_names) + "]",
        base_link=_jsname(robot.base_link),
        tip_link=_jsname(robot.tip_link),
        urdf_doc=urdf_doc(robot),
        export_name=f"{robot.name}_ik",
        task=plan.task.kind,
    )
    context.update(free_context(plan))
    if robot.swivel:
        context["free_value_lines"] = arm_angle_lines(plan, builder, pr, free_sig)
    context.update(numeric_context(plan, printer))
    context.update(js_branches(plan, printer))
    context.update(_kernel_context(plan, builder, printer))
    return render("js/solver.js.j2", context)


def _kernel_context(plan: Plan, builder: TreeBuilder, printer: JSPrinter) -> dict:
    """Template variables of the numeric kernels (templates/js/elim.js.j2): which ones the plan needs, and
    the general path's link table for its polish."""
    trig_roots = any(st.method == "quartic" for st in _all_steps(plan.steps))
    out = dict(polish=builder.polish, reach=fallback_reach_text(plan) if builder.polish else None, trig_roots=trig_roots,
               rr_offsets="", rr_rows="", rr_revolute="", rr_moving="",
               rr_standard="true" if plan.robot.convention == "standard" else "false")
    if builder.polish:
        rows, offsets = rr_values(plan, builder, printer)
        out.update(rr_rows="[" + ", ".join("[" + ", ".join(r) + "]" for r in rows) + "]",
                   rr_offsets="[" + ", ".join(offsets) + "]",
                   rr_revolute="[" + ", ".join("true" if j.revolute else "false" for j in plan.robot.joints) + "]",
                   rr_moving="[" + ", ".join("false" if j.index in plan.robot.free else "true" for j in plan.robot.joints) + "]")
    return out
