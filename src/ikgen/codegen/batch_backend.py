"""Vectorised (numpy) printing of the code tree: the body of the generated `solve_batch`.

The tree is printed once more as straight-line array code over m poses:
    * every quantity is an array whose last axis runs over the poses; each loop2 level adds one
      branch axis of size 2 in front (level l is axis -(l + 1)), so the two roots of every level
      broadcast against each other and a quantity only carries the axes it depends on;
    * a mask `_ok<i>` of the same layout says which branches the scalar code would reach: a guard
      (a "guard" node) ANDs its condition in, a loop2 drops its -1 branch where the merge condition
      (a double root) holds;
    * "select" nodes (conditional assignments) are printed as selections (np.where);
    * a "near" node flags the poses where its condition holds in a live branch as `fallback` (solve()
      refines their candidates by Newton steps);
    * a "singular" node flags the poses where its condition holds in a live branch as `fallback`
      (the caller solves those with the scalar solve()) and continues with the regular body; a
      singular case without solutions just drops those branches;
    * "emit" returns the joint arrays and the mask, after the (-pi, pi] wrap, the optional FK residual
      check and the joint limits, as the scalar code applies them.
Read in lexicographic order of the branch axes (level 1 major), the live branches of a pose are the
scalar solutions in the order solve() produces them (k = +1 before k = -1, depth first).
"""

from __future__ import annotations

import math

import sympy as sp

from ..plan import Plan
from ..symbolic import as_expr
from .printing import PyPrinter
from .render import render
from .tree import CLIP_ON, CLIP_SLACK, TreeBuilder, sub_blocks


class NumpyPrinter(PyPrinter):
    """PyPrinter with numpy ufuncs (np.sqrt, np.arctan2, ...) and element-wise boolean operators."""

    _np = {"sqrt": "np.sqrt", "cos": "np.cos", "sin": "np.sin", "atan2": "np.arctan2", "Abs": "np.abs",
           "acos": "np.arccos", "asin": "np.arcsin", "atan": "np.arctan"}

    def _call(self, name: str, args) -> str:
        return f"{name}({', '.join(self._print(a) for a in args)})"

    def _print_atan2(self, expr):
        return self._call("np.arctan2", expr.args)

    def _print_cos(self, expr):
        return self._call("np.cos", expr.args)

    def _print_sin(self, expr):
        return self._call("np.sin", expr.args)

    def _print_Abs(self, expr):
        return self._call("np.abs", expr.args)

    def _print_Function(self, expr):
        name = type(expr).__name__
        if name in self._np:
            return self._call(self._np[name], expr.args)
        return super()._print_Function(expr)

    def _fold(self, fn: str, args) -> str:
        text = self._print(args[0])
        for a in args[1:]:
            text = f"{fn}({text}, {self._print(a)})"
        return text

    def _print_Max(self, expr):
        return self._fold("np.maximum", expr.args)

    def _print_Min(self, expr):
        return self._fold("np.minimum", expr.args)

    def _print_Pow(self, expr, rational=False):
        base, exp = expr.args
        if exp == sp.Rational(1, 2):
            return f"np.sqrt({self._print(base)})"
        if exp == -sp.Rational(1, 2):
            return f"1.0/np.sqrt({self._print(base)})"
        return super()._print_Pow(expr, rational)

    def _print_And(self, expr):
        return "(" + " & ".join(self._print(a) for a in expr.args) + ")"

    def _print_Or(self, expr):
        return "(" + " | ".join(self._print(a) for a in expr.args) + ")"

    def _print_Not(self, expr):
        return f"np.logical_not({self._print(expr.args[0])})"


CHUNK = 2048  # poses per vectorised pass of the generated solve_batch


class Unsupported(Exception):
    """The regular path of the tree has a shape the vectorised printer does not take."""


def _has_emit(nodes: list) -> bool:
    for node in nodes:
        kind = node[0]
        if kind == "emit":
            return True
        if any(_has_emit(block) for block in sub_blocks(node)):
            return True
    return False


class _Printer:
    def __init__(self, plan: Plan, printer: NumpyPrinter, free_kw: str):
        self.p = printer
        self.plan = plan
        self.free_kw = free_kw
        self.lines: list[str] = []
        self.defined: set[str] = set()
        self.level = 0
        self.levels = 0
        self.uid = 0

    def add(self, text: str) -> None:
        self.lines.append("        " + text)

    def fresh(self, prefix: str) -> str:
        self.uid += 1
        return f"{prefix}{self.uid}"

    def expr(self, e) -> str:
        return self.p.doprint(e)

    def cond(self, c) -> str:
        """A condition as an operand of & (relationals already print in parentheses)."""
        text = self.p.doprint(c)
        if isinstance(c, (sp.core.relational.Relational, sp.And, sp.Or)):
            return text
        return f"({text})"

    # ------------------------------------------------------------ code that only assigns
    def plain(self, nodes: list, cond: str | None) -> None:
        """Assignments and conditional assignments, under the selection `cond` (None: everywhere)."""
        for node in nodes:
            kind = node[0]
            if kind == "assign":
                for name, value in node[1]:
                    text = self.expr(value)
                    if cond is not None and name in self.defined:
                        text = f"_select({cond}, {text}, np.array({name}, dtype=float))"
                    self.add(f"{name} = {text}")
                    self.defined.add(name)
            elif kind == "select":
                self.plain_select(node, cond)
            elif kind == "near":  # the scalar solve() refines these poses' candidates
                if node[1] is None:
                    raise Unsupported("near")
                live = self.ok if cond is None else f"{self.ok} & {cond}"
                self.add(f"_fb = _fb | _any_branch({self.cond(node[1])} & {live})")
                if node[2] is not None:
                    self.plain_select(node[2], cond)
            else:
                raise Unsupported(kind)

    def plain_select(self, node: tuple, outer: str | None) -> None:
        _, cond, then, orelse = node
        c = self.fresh("_if")
        self.add(f"{c} = {self.cond(cond)}")
        if outer is None and _same_names(then, orelse):
            for (name, e1), (_, e2) in zip(then, orelse):
                self.add(f"{name} = {self.select(c, e1, e2)}")
                self.defined.add(name)
            return
        if outer is not None:
            self.add(f"{c} = {outer} & {c}")
        self.plain([("assign", then)], c)
        if orelse:
            e = self.fresh("_if")
            self.add(f"{e} = np.logical_not({c})" if outer is None else f"{e} = {outer} & np.logical_not({c})")
            self.plain([("assign", orelse)], e)

    def select(self, c: str, e1, e2) -> str:
        """np.where(c, e1, e2); a computed e2 (a fresh array) is updated in place instead."""
        if not _is_fresh(e2) and _is_fresh(e1):
            return f"_select(np.logical_not({c}), {self.expr(e2)}, {self.expr(e1)})"
        if _is_fresh(e2):
            return f"_select({c}, {self.expr(e1)}, {self.expr(e2)})"
        return f"np.where({c}, {self.expr(e1)}, {self.expr(e2)})"

    # ------------------------------------------------------------ the path to the emit
    def live(self, nodes: list, ok: str) -> None:
        """Print `nodes` up to the one that leads to the emit (later nodes cannot change it)."""
        self.ok = ok  # (the mask of the nodes before the carrier: see plain)
        carriers = [i for i, node in enumerate(nodes) if _has_emit([node])]
        if len(carriers) != 1:
            raise Unsupported(f"{len(carriers)} emitting nodes in one block")
        at = carriers[0]
        self.plain(nodes[:at], None)
        node = nodes[at]
        kind = node[0]
        if kind == "emit":
            self.emit(node, ok)
        elif kind == "guard":
            _, cond, body = node
            new = self.fresh("_ok")
            self.add(f"{new} = {ok} & {self.cond(cond)}")
            self.live(body, new)
        elif kind == "singular":
            _, cond, case, regular = node
            if not _has_emit(case):  # this case adds no solution: drop those branches
                new = self.fresh("_ok")
                self.add(f"{new} = {ok} & np.logical_not({self.cond(cond)})")
                self.live(regular, new)
            else:  # the scalar solve() takes those poses
                self.add(f"_fb = _fb | _any_branch({self.cond(cond)} & {ok})")
                self.live(regular, ok)
        elif kind == "loop2":
            _, var, merge, body = node
            self.level += 1
            self.levels = max(self.levels, self.level)
            self.add(f"{var} = _BRANCH{self.level}")
            self.defined.add(var)
            new = self.fresh("_ok")
            self.add(f"{new} = {ok} & np.logical_not({self.cond(merge)} & _MINUS{self.level})")
            self.live(body, new)
            self.level -= 1
        else:
            raise Unsupported(kind)

    def emit(self, node: tuple, ok: str) -> None:
        _, qs, _ = node
        joints = self.plan.robot.joints
        names = [f"_j{j.index}" for j in joints]
        has_limits = any(j.limits is not None for j in joints)
        wrap = "True"  # like the scalar code: always wrapped to (-pi, pi]
        ranged = set()  # joints whose value is known to lie in (-pi, pi] when wrapped
        for name, q, joint in zip(names, qs, joints):
            if joint.revolute and isinstance(q, sp.atan2):
                self.add(f"{name} = _atan2_batch({self.expr(q.args[0])}, {self.expr(q.args[1])}, {wrap})")
                ranged.add(name)
            else:
                self.add(f"{name} = {self.expr(q)}")
                if joint.revolute:
                    self.add(f"if {wrap}:")
                    self.add(f"    {name} = np.where({name} <= -_PI, {name} + _TWO_PI, {name})")
        sol = "(" + ", ".join(names) + ("," if len(names) == 1 else "") + ")"
        self.add("if check:")
        self.add(f"    {ok} = {ok} & (_residual_batch({sol}, _tgt{self.free_kw}) <= _CHECK_TOL)")
        if has_limits:
            self.add("if limits:")
            for name, joint in zip(names, joints):
                if joint.limits is not None:
                    for line in _clip_lines(name, joint.revolute, joint.limits, name in ranged, ok):
                        self.add("    " + line)
        self.add(f"return {sol}, {ok}, _fb")


def _clip_lines(v: str, revolute: bool, limits, ranged: bool, ok: str) -> list[str]:
    """The joint-limit test of _clip for the (wrapped) joint array v: a revolute value outside
    [lo, hi] is tried one turn up, then one turn down. `ranged`: v is known to lie in (-pi, pi]."""
    lo, hi = float(limits[0]) - CLIP_SLACK, float(limits[1]) + CLIP_SLACK  # as _clip computes them
    fits = f"({lo!r} <= {v}) & ({v} <= {hi!r})"
    lim0, lim1 = float(limits[0]), float(limits[1])
    on = [f"{v} = np.where(({lim0 - CLIP_ON!r} <= {v}) & ({v} < {lim0!r}), {lim0!r}, "  # within CLIP_ON past: on it
          f"np.where(({lim1!r} < {v}) & ({v} <= {lim1 + CLIP_ON!r}), {lim1!r}, {v}))"]
    if not revolute:
        return [f"{ok} = {ok} & {fits}"] + on
    # one turn up lands in (pi, 3 pi], one turn down in (-3 pi, -pi]: skip what cannot fit
    up = not ranged or hi > math.pi
    down = not ranged or lo <= -math.pi
    if ranged and lo <= -math.pi and hi >= math.pi:
        return [f"{ok} = {ok} & ({v} == {v})"]  # always within, unless NaN
    if not (up or down):
        return [f"{ok} = {ok} & {fits}"] + on
    lines = [f"_in = {fits}"]
    shift, any_fit = [], ["_in"]
    if up:
        lines += [f"_vu = {v} + _TWO_PI",
                  f"_up = ({lo!r} <= _vu) & (_vu <= {hi!r}) & np.logical_not(_in)"]
        shift.append("_up * _TWO_PI")
        any_fit.append("_up")
    if down:
        lines += [f"_vd = {v} - _TWO_PI",
                  f"_down = ({lo!r} <= _vd) & (_vd <= {hi!r}) & np.logical_not({' | '.join(any_fit)})"]
        shift.append("_down * -_TWO_PI")
        any_fit.append("_down")
    lines += [f"{v} = {v} + ({' + '.join(shift)})  # exact: adds 0 or one turn",
              f"{ok} = {ok} & ({' | '.join(any_fit)})"]
    return lines + on


def _is_fresh(e) -> bool:
    """The printed expression computes a new array (not a name or a constant)."""
    e = as_expr(e)
    return not (e.is_Symbol or e.is_Number)


def _same_names(then: list, orelse: list) -> bool:
    """Both branches assign the same names from values computed before the selection."""
    names = [n for n, _ in then]
    if not names or names != [n for n, _ in orelse]:
        return False
    used = set()
    for _, e in then + orelse:
        used |= {str(x) for x in as_expr(e).free_symbols}
    return not (set(names) & used)


def batch_lines(plan: Plan, tree: list) -> list[str]:
    """Source lines of the vectorised solver: `_solve_batch_regular` and its helpers.

    Args:
        plan: the solution plan.
        tree: the code tree printed by the Python backend (after hoisting).

    Returns:
        Lines of Python (no trailing newlines) to place before `solve_batch` in the module.
    """
    robot = plan.robot
    free = [p.name for p in robot.free_parameters]
    free_kw = "".join(f", {p}={p}" for p in free)
    printer = NumpyPrinter({"fully_qualified_modules": False})
    out = _Printer(plan, printer, free_kw)
    try:
        if robot.exact is not None:  # a URDF arm's solutions are polished on its exact chain by solve()
            raise Unsupported("exact chain")
        out.live(tree, "_ok")
        body, levels, vectorised = out.lines, out.levels, True
    except Unsupported:
        body, levels, vectorised = [], 0, False
    runtime_consts = [f"{n} = {printer.doprint(e)}" for n, e in TreeBuilder(plan).runtime_constants]
    context = dict(
        chunk=CHUNK,
        branch_shapes=["(" + ", ".join(["2"] + ["1"] * level) + ")" for level in range(1, levels + 1)],
        vectorised=vectorised,
        body=body,
        runtime_consts=runtime_consts,
        guard_rel=repr(TreeBuilder(plan).guard_rel),
        free_sig="".join(f", {p}" for p in free),
        free_kw=free_kw,
        base=robot.base is not None,
        tool=robot.tool is not None,
        task_generic=plan.task.kind != "pose",
        n_free=robot.n_free,
        free_unpack=", ".join(f"_fr{k}" for k in range(robot.n_free)) + ("," if robot.n_free == 1 else ""),
        task_tool=not plan.task.matrix and robot.tool is not None,
    )
    return render("python/batch.py.j2", context).splitlines()
