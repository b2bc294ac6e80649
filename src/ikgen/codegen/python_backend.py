"""Python backend: a standalone module that depends only on math and numpy."""

from __future__ import annotations

import math

import sympy as sp
from sympy.printing.precedence import precedence

from .. import __version__, elimkernel
from ..plan import Plan
from ..symbolic import as_expr
from .batch_backend import batch_lines
from .branch_code import python_branches
from .mirror import mirror_loops
from .numeric_backend import python_context as numeric_context
from .printing import PyPrinter, Temps, cse_assign
from .render import render
from .task_code import python_as_pose, python_constants, python_target
from .tree import CLIP_ON, S, TreeBuilder, clip_slack, emit_bound, has_kind, sub_blocks


class SolverPrinter(PyPrinter):
    """PyPrinter for the scalar solver, where every value is a float: integer literals print as floats
    (2.0*x: CPython's float fast path; 2*x converts the int on every call), and a factor -1 inside an
    unevaluated product prints as a leading minus, not as the product (-1)*x*y. Both give the same bits:
    an int converts to that float exactly, and negation commutes with rounding."""

    def _print_Integer(self, expr):
        return f"{int(expr)}.0"

    def _print_Pow(self, expr, rational=False):
        base, exp = expr.args
        if exp.is_Integer and exp > 4:
            return f"{self.parenthesize(base, 100)}**{int(exp)}"  # an int exponent: x**5, not x**5.0
        return super()._print_Pow(expr, rational)

    def _print_Mul(self, expr):
        args = expr.args
        if sp.S.NegativeOne in args[1:]:
            rest = list(args)
            rest.remove(sp.S.NegativeOne)
            inner = sp.Mul(*rest, evaluate=False) if len(rest) > 1 else rest[0]
            return "-" + self.parenthesize(inner, 50, strict=True)  # 50: the precedence of a product
        return super()._print_Mul(expr)

    def _print_Add(self, expr, order=None):
        # a sum that begins with a negative term and goes on with a positive one starts with the positive
        # one: b - a*c + d is (-a*c + b) + d bit for bit, without the negation
        terms = [(term, self._print(term)) for term in self._as_ordered_terms(expr, order=order)]
        if len(terms) > 1 and terms[0][1].startswith("-") and not terms[1][1].startswith("-") \
                and not terms[0][0].is_Add and not terms[1][0].is_Add:
            terms[0], terms[1] = terms[1], terms[0]
        prec = precedence(expr)
        parts = []
        for term, text in terms:
            sign = "+"
            if text.startswith("-") and not term.is_Add:
                sign, text = "-", text[1:]
            parts += [sign, f"({text})" if precedence(term) < prec or term.is_Add else text]
        return ("" if parts[0] == "+" else "-") + " ".join(parts[1:])

    def _print_Symbol(self, expr):
        text = self.literals.get(expr.name)
        return text if text is not None else super()._print_Symbol(expr)

    literals: dict[str, str] = {}  # names of numeric constants -> the literal printed in their place


def _map_exprs(node: tuple, f) -> tuple:
    """The node with f applied to every expression it holds (its blocks mapped too)."""
    kind = node[0]
    pairs = lambda ps: [(n, f(e)) for n, e in ps]  # noqa: E731
    if kind == "assign":
        return ("assign", pairs(node[1]))
    if kind == "guard":
        return ("guard", f(node[1]), [_map_exprs(n, f) for n in node[2]])
    if kind == "select":
        return ("select", f(node[1]), pairs(node[2]), pairs(node[3]))
    if kind == "singular":
        return ("singular", f(node[1]), [_map_exprs(n, f) for n in node[2]], [_map_exprs(n, f) for n in node[3]])
    if kind in ("loop2", "free_loop", "free_all"):
        merge = f(node[2]) if kind == "loop2" else node[2]
        return (kind, node[1], merge, [_map_exprs(n, f) for n in node[3]])
    if kind == "roots":
        mat = lambda M: tuple(tuple(f(e) for e in row) for row in M)  # noqa: E731
        return node[:2] + (mat(node[2]), mat(node[3])) + node[4:8] + ([_map_exprs(n, f) for n in node[8]],)
    if kind == "trig_roots":
        return node[:3] + (tuple(f(c) for c in node[3]), [_map_exprs(n, f) for n in node[4]])
    if kind in ("emit", "emit_polish"):
        return (kind, [f(q) for q in node[1]], node[2])
    if kind == "near":
        return ("near", None if node[1] is None else f(node[1]), None if node[2] is None else _map_exprs(node[2], f))
    raise ValueError(kind)


def _drop_assignments(nodes: list, names: set[str]) -> list:
    out = []
    for node in nodes:
        if node[0] == "assign":
            keep = [(n, e) for n, e in node[1] if n not in names]
            if keep:
                out.append(("assign", keep))
            continue
        blocks = sub_blocks(node)
        if node[0] == "guard":
            node = ("guard", node[1], _drop_assignments(node[2], names))
        elif node[0] == "singular":
            node = ("singular", node[1], _drop_assignments(node[2], names), _drop_assignments(node[3], names))
        elif blocks:
            node = node[:-1] + (_drop_assignments(node[-1], names),)
        out.append(node)
    return out


def fold_constants(tree: list) -> tuple[list, dict[str, str]]:
    """Temporaries assigned a number once (a reach radius that is a constant, 1 for a unit vector's
    pair): a 1 is substituted (x/1 is x exactly), another number is printed as a literal in place of
    the name (the same operations, and CPython folds 1e-14*0.25 when it compiles). Returns the tree
    without those assignments and {name: literal} for the printer."""
    counts: dict[str, int] = {}
    _count_assignments(tree, counts)
    numbers: dict[str, sp.Expr] = {}

    def walk(nodes):
        for node in nodes:
            if node[0] == "assign":
                for name, expr in node[1]:
                    if name.startswith("_") and counts.get(name) == 1 and sp.sympify(expr).is_Number:
                        numbers[name] = sp.sympify(expr)
            for block in sub_blocks(node):
                walk(block)

    walk(tree)
    if not numbers:
        return tree, {}
    ones = {S(n): sp.Integer(1) for n, v in numbers.items() if v == 1}
    literals = {n: _float(v) if v >= 0 else f"({_float(v)})" for n, v in numbers.items() if v != 1}

    def sub(e):
        if isinstance(e, (int, float)) or not ones:
            return e
        e = sp.sympify(e)
        return e.xreplace(ones) if e.free_symbols & set(ones) else e

    return [_map_exprs(n, sub) for n in _drop_assignments(tree, set(numbers))], literals


def _float(v) -> str:
    return repr(float(v))


class _Lines:
    def __init__(self, printer: PyPrinter):
        self.p = printer
        self.lines: list[str] = []
        self.loops = 0
        self.has_limits = False
        self.leaf_q: dict[int, object] = {}  # revolute joint -> its output angle in c<j>, s<j>
        self.unread: set[str] = set()  # c<j>, s<j> read only by the joint's own angle (see unread_angles)
        self.starts: list[str] = []  # the enclosing free loops' start counts (innermost last)
        self.n = 0  # joints
        self.settle = False  # a solution outside the free loops: _settle runs after the tree

    def add(self, indent: int, text: str) -> None:
        self.lines.append("    " * indent + text)

    def expr(self, e) -> str:
        return self.p.doprint(e)

    def cond(self, c) -> str:
        return self.p.doprint(c)

    def tree(self, nodes: list, indent: int) -> None:
        for node in nodes:
            kind = node[0]
            if kind == "assign":
                names, unread = set(), {}
                for name, value in node[1]:
                    if name in self.unread:
                        unread[sp.Symbol(name, real=True)] = value
                    else:
                        self.add(indent, f"{name} = {self.expr(value)}")
                    names.add(name)
                # each joint angle once per branch, right where its cos/sin are known (cos/sin that nothing
                # else reads, as the last joint's, go straight into its atan2: a statement fewer each)
                for j, q in self.leaf_q.items():
                    if f"c{j}" in names and f"s{j}" in names:
                        self.add(indent, f"_qa{j} = {self.expr(as_expr(q).xreplace(unread))}")
            elif kind == "guard":
                _, cond, body = node
                self.add(indent, f"if {self.cond(cond)}:")
                self.tree(body, indent + 1) if body else self.add(indent + 1, "pass")
            elif kind == "select":
                _, cond, then, orelse = node
                self.add(indent, f"if {self.cond(cond)}:")
                self.tree([("assign", then)], indent + 1)
                if orelse:
                    self.add(indent, "else:")
                    self.tree([("assign", orelse)], indent + 1)
            elif kind == "singular":
                _, cond, case, regular = node
                self.add(indent, f"if {self.cond(cond)}:")
                self.tree(case, indent + 1) if case else self.add(indent + 1, "pass")
                self.add(indent, "else:")
                self.tree(regular, indent + 1)
            elif kind == "near":  # the candidates get Newton steps after the tree (_refine)
                _, cond, merge = node
                if cond is None:
                    self.add(indent, "_near = True")
                else:
                    self.add(indent, f"if {self.cond(cond)}:")
                    self.add(indent + 1, "_near = True")
                if merge is not None and cond is not None and merge[3]:
                    # the double-root test only where the pose is near (its condition implies cond): on an
                    # ordinary pose one comparison, as without the flag
                    self.tree([merge], indent + 1)
                    self.add(indent, "else:")
                    self.tree([("assign", merge[3])], indent + 1)
                elif merge is not None:
                    self.tree([merge], indent)
            elif kind == "loop2":
                _, var, merge, body = node
                self.add(indent, f"for {var} in ((1.0,) if {self.cond(merge)} else (1.0, -1.0)):")
                self.tree(body, indent + 1)
            elif kind == "loop2m":  # the second root from the first's values (mirror.py)
                _, var, merge, body, body2 = node
                self.add(indent, f"{var} = 1.0")
                self.tree(body, indent)
                self.add(indent, f"if not {self.cond(merge)}:")
                self.add(indent + 1, f"{var} = -1.0")
                self.tree(body2, indent + 1)
            elif kind == "free_all":  # every held value: the polish keeps what converges
                _, var, values, body = node
                self.add(indent, f"for {var} in ({', '.join(repr(v) for v in values)},):")
                self.tree(body, indent + 1)
            elif kind == "free_loop":
                _, var, values, body = node
                self.loops += 1
                n0 = f"_lc{self.loops}"  # not _n<i>: those are pair norms
                self.add(indent, f"{n0} = len(_out)")
                self.add(indent, f"for {var} in ({', '.join(repr(v) for v in values)},):")
                self.starts.append(n0)
                self.tree(body, indent + 1)
                self.starts.pop()
                # every branch found: stop (each at the first held value where it is a solution)
                self.add(indent + 1, f"if len(_out) - {n0} >= {emit_bound(body) * (self.n + 1)}:")
                self.add(indent + 2, "break")
            elif kind == "roots":
                _, outs, P, Q, degree, samples, prismatic, eig, body = node
                for name, M in (("_rrP", P), ("_rrQ", Q)):
                    flat = ", ".join(self.expr(e) for row in M for e in row)
                    self.add(indent, f"{name} = np.array(({flat},)).reshape({len(M)}, {len(M[0])})")
                flags = ("" if not any(prismatic) else f", {tuple(prismatic)!r}") + (", eig=True" if eig else "")
                self.add(indent, f"for {', '.join(outs)} in _rr_solve(_rrP, _rrQ, {degree}, {samples}{flags}).tolist():")
                bound = set(outs)
                for j, q in self.leaf_q.items():
                    if f"c{j}" in bound and f"s{j}" in bound:
                        self.add(indent + 1, f"_qa{j} = {self.expr(q)}")
                self.tree(body, indent + 1)
            elif kind == "trig_roots":
                _, cname, sname, coefs, body = node
                self.add(indent, f"for {cname}, {sname} in _trig_roots2({', '.join(self.expr(c) for c in coefs)}):")
                for j, q in self.leaf_q.items():
                    if cname == f"c{j}" and sname == f"s{j}":
                        self.add(indent + 1, f"_qa{j} = {self.expr(q)}")
                self.tree(body, indent + 1)
            elif kind == "emit_polish":
                _, qs, mask = node
                values = ", ".join(f"_qa{j}" if j in self.leaf_q else self.expr(q)
                                   for j, q in enumerate(qs, start=1))
                self.add(indent, f"_out += ({values}, {mask})  # polished, certified and deduplicated at the end")
            elif kind == "emit":
                _, qs, mask = node
                values = ", ".join(f"_qa{j}" if j in self.leaf_q else self.expr(q)
                                   for j, q in enumerate(qs, start=1))
                if not self.starts:
                    # flat output: the joint values, then the free-family mask; wrapped, checked and
                    # clipped after the tree (_settle), so one statement per solution
                    self.add(indent, f"_out += ({values}, {mask})")
                    self.settle = True
                    continue
                self.add(indent, f"_sol = ({values}{',' if len(qs) == 1 else ''})")
                if any(self.revolute):  # atan2 rounds to -pi near the cut; the contract is (-pi, pi]
                    self.add(indent, "if -_PI in _sol:")
                    self.add(indent + 1, "_sol = _wrap(_sol)")
                cond = f"(not check or _residual(_sol, _tgt{self.free_kw}) <= {_TOL_NAME})"
                if self.has_limits:
                    cond += " and (not limits or (_sol := _clip(_sol)) is not None)"
                if self.starts:  # in a free loop: not another member of a family it already gave
                    cond += f" and _novel(_out, {self.starts[-1]}, _sol, {mask})"
                self.add(indent, f"if {cond}:")
                self.add(indent + 1, f"_out += _sol + ({mask},)")
            else:
                raise ValueError(kind)


_TOL_NAME = "_CHECK_TOL"


def _defs(node) -> set[str]:
    """Names a node assigns at its own level (loop variables included)."""
    kind = node[0]
    if kind == "assign":
        return {n for n, _ in node[1]}
    if kind in ("loop2", "free_loop", "free_all"):
        return {node[1]}
    if kind == "roots":
        return set(node[1])
    if kind == "trig_roots":
        return {node[1], node[2]}
    return set()


def unread_angles(tree: list, leaf_q: dict) -> set[str]:
    """The c<j>, s<j> of leaf_q's joints that no expression of the tree reads but the joint's own angle
    (leaf_q[j], which the printer computes as _qa<j> where they are assigned)."""
    angles = {as_expr(q) for q in leaf_q.values()}
    reads: set[str] = set()

    def record(e):
        if isinstance(e, sp.Basic) and e not in angles:
            reads.update(str(x) for x in e.free_symbols)
        return e

    for node in tree:
        _map_exprs(node, record)
    return {n for j in leaf_q for n in (f"c{j}", f"s{j}") if n not in reads}


def _count_assignments(nodes: list, counts: dict[str, int]) -> None:
    for node in nodes:
        if node[0] == "assign":
            pairs = node[1]
        elif node[0] == "select":
            pairs = node[2] + node[3]
        elif node[0] == "near" and node[2] is not None:
            pairs = node[2][2] + node[2][3]
        else:
            pairs = []
        for name, _ in pairs:
            counts[name] = counts.get(name, 0) + 1
        for block in sub_blocks(node):
            _count_assignments(block, counts)


def _names(expr) -> set[str]:
    return {str(sym) for sym in expr.free_symbols}


def _pure(expr) -> bool:
    """Only +, -, * and positive integer powers: safe to evaluate anywhere (cannot raise)."""
    if expr.is_Atom:
        return True
    if expr.is_Pow:
        return bool(expr.exp.is_Integer and expr.exp > 0 and _pure(expr.base))
    return (expr.is_Add or expr.is_Mul) and all(_pure(a) for a in expr.args)


def _extract(expr, local: set[str], temps, hoistable: set[str]):
    """Split the parts of expr that use nothing of `local` into new temporaries (to be lifted)."""
    if expr.is_Atom or not (_names(expr) & local):
        if not expr.is_Atom and _pure(expr) and expr.count_ops() >= 3:
            t = next(temps)
            hoistable.add(str(t))
            return t, [(str(t), expr)]
        return expr, []
    if expr.is_Add or expr.is_Mul:
        inv = [a for a in expr.args if not a.is_Number and not (_names(a) & local)]
        rest = [a for a in expr.args if a not in inv]
        lifted, new_rest = [], []
        for a in rest:
            a2, up = _extract(a, local, temps, hoistable)
            new_rest.append(a2)
            lifted += up
        if inv:
            inv_expr = expr.func(*inv)
            if _pure(inv_expr) and not inv_expr.is_Atom and inv_expr.count_ops() >= 3:  # worth a line
                t = next(temps)
                hoistable.add(str(t))
                lifted.append((str(t), inv_expr))
                inv = [t]
        return expr.func(*(inv + new_rest), evaluate=False), lifted
    if expr.is_Pow and expr.exp.is_Integer and expr.exp > 0:
        base, up = _extract(expr.base, local, temps, hoistable)
        return sp.Pow(base, expr.exp, evaluate=False), up
    return expr, []


def hoist(nodes: list, outer: set[str], hoistable: set[str], temps=None, allow: bool = True) -> tuple[list, list]:
    """Move CSE temporaries of plan inputs (pure +, -, *) out of loops and guards, to the outermost
    place where everything they use is defined. Returns (nodes, assignments lifted to the caller).

    Never lifts out of the first body of an if/else (a singular case): that code must not run on the
    regular path. Only names assigned once in the whole tree are moved.
    """
    out, lifted = [], []
    defined = set(outer)
    local: set[str] = set()
    for node in nodes:
        kind = node[0]
        if kind == "assign":
            keep = []
            for name, expr in node[1]:
                deps = {str(sym) for sym in expr.free_symbols}
                if allow and name in hoistable and not (deps & local):
                    lifted.append((name, expr))
                else:
                    if allow and temps is not None and _pure(expr):
                        expr, up = _extract(expr, local, temps, hoistable)
                        lifted += up
                    keep.append((name, expr))
                    local.add(name)
                    defined.add(name)
            if keep:
                out.append(("assign", keep))
            continue
        if kind in ("loop2", "free_loop", "free_all", "roots", "trig_roots"):
            loop_vars = set(node[1]) if kind == "roots" else ({node[1], node[2]} if kind == "trig_roots" else {node[1]})
            inner_outer = defined | loop_vars
            body, up = hoist(node[-1], inner_outer, hoistable, temps, allow)
            blocked, up_here, stay = set(loop_vars), [], []
            for n, e in up:  # what uses the loop variables, directly or through another lifted name, stays
                if {str(x) for x in e.free_symbols} & blocked:
                    stay.append((n, e))
                    blocked.add(n)
                else:
                    up_here.append((n, e))
            body = ([("assign", stay)] if stay else []) + body
            node = node[:-1] + (body,)
        elif kind == "singular":
            _, cond, case, regular = node
            case, _ = hoist(case, defined, hoistable, temps, False)  # keep the singular case's code inside
            regular, up_here = hoist(regular, defined, hoistable, temps, allow)
            node = ("singular", cond, case, regular)
        elif kind == "guard":
            _, cond, body = node
            body, up_here = hoist(body, defined, hoistable, temps, allow)
            node = ("guard", cond, body)
        elif kind in ("select", "near"):
            up_here = []  # conditional values stay where they are chosen
            select = node if kind == "select" else node[2] or ("select", None, [], [])
            for name, _ in select[2] + select[3]:
                local.add(name)
                defined.add(name)
        else:
            up_here = []
        # what the child lifted is placed before it, unless it can go further up
        if up_here:
            keep = []
            for name, expr in up_here:
                deps = {str(sym) for sym in expr.free_symbols}
                if not (deps & local):
                    lifted.append((name, expr))
                else:
                    if allow and temps is not None and _pure(expr):
                        expr, up = _extract(expr, local, temps, hoistable)
                        lifted += up
                    keep.append((name, expr))
                    local.add(name)
                    defined.add(name)
            if keep:
                out.append(("assign", keep))
        for name in _defs(node):
            local.add(name)
            defined.add(name)
        out.append(node)
    return out, lifted


def _matrix_text(M) -> str:
    return "(" + ", ".join("(" + ", ".join(repr(float(v)) for v in row) + ")" for row in M) + ")"


def emit_python(plan: Plan) -> str:
    """Source text of <name>_ik.py."""
    robot = plan.robot
    printer = PyPrinter({"fully_qualified_modules": False})
    builder = TreeBuilder(plan)
    tree = builder.build() if not plan.numeric else []
    counts: dict[str, int] = {}
    _count_assignments(tree, counts)
    once = {n for n in builder.hoistable if counts.get(n) == 1}
    tree, top = hoist(tree, set(), once, Temps("_h"))
    tree = ([("assign", top)] if top else []) + tree
    solver_printer = SolverPrinter({"fully_qualified_modules": False})
    folded, solver_printer.literals = fold_constants(tree)
    body = _Lines(solver_printer)
    body.free_kw = "".join(f", {p.name}={p.name}" for p in robot.free_parameters)
    body.has_limits = any(j.limits is not None for j in robot.joints)
    body.revolute = [j.revolute for j in robot.joints]
    body.n = robot.n
    leaf = builder.leaf(0)
    body.leaf_q = {j.index: q for j, q in zip(robot.joints, leaf[1]) if j.revolute}
    body.unread = unread_angles(folded, body.leaf_q)
    body.tree(mirror_loops(folded, body.leaf_q), 1)
    if plan.numeric:  # no closed form: the multi-start Newton solver fills _out
        body.lines = [f"    for _sol in _numeric_solutions(_tgt, limits{body.free_kw}):",
                      f"        if not check or _residual(_sol, _tgt{body.free_kw}) <= {_TOL_NAME}:",
                      "            _out += _sol + (0,)"]

    # FK in the DH angle cos/sin (used by fk() and by the residual check)
    fk_assign = builder.fk_assignments()
    fk_lines = [f"{n} = {solver_printer.doprint(v)}" for n, v in fk_assign]
    free = [p.name for p in robot.free_parameters]
    runtime_consts = [f"{n} = {solver_printer.doprint(e)}" for n, e in builder.runtime_constants]

    joint_cs = []
    for joint, off in zip(robot.joints, plan.offsets):
        j = joint.index
        if joint.revolute:
            th = builder.fold(S(f"q{j}") + off)
            joint_cs.append(f"c{j} = _cos({printer.doprint(th)})")
            joint_cs.append(f"s{j} = _sin({printer.doprint(th)})")
    q_unpack = ", ".join(f"q{j.index}" for j in robot.joints) + ("," if robot.n == 1 else "")

    limits = tuple(j.limits for j in robot.joints)
    context = dict(
        version=__version__,
        source=robot.source,
        name=robot.name,
        convention=robot.convention,
        n=robot.n,
        max_solutions=plan.max_solutions,
        needs_check=plan.needs_check,
        check_tol=repr(plan.check_tol),
        length_scale=repr(plan.length_scale),
        revolute=tuple(j.revolute for j in robot.joints),
        limits=repr(tuple(None if l is None else (float(l[0]), float(l[1])) for l in limits)),
        has_limits=any(l is not None for l in limits),
        dh_rows=dh_rows(robot),
        free_params=free,
        free_sig="".join(f", {p}" for p in free),
        free_kw="".join(f", {p}={p}" for p in free),
        free_kwonly=("*, " + ", ".join(free) + ", ") if free else "*, ",
        param_values=[(p.name, repr(float(p.value))) for p in robot.parameters if p.value is not None],
        runtime_consts=runtime_consts,
        body=body.lines,
        near=has_kind(tree, "near"),
        settle_cond=" or ".join(["check"] + ["limits"] * body.has_limits + ["-_PI in _out"] * any(body.revolute))
        if body.settle else "",
        batch_lines=batch_lines(plan, tree),
        fk_lines=fk_lines,
        joint_cs=joint_cs,
        q_unpack=q_unpack,
        base_inv=_matrix_text(_inv(robot.base)) if robot.base is not None else None,
        tool_inv=_matrix_text(_inv(robot.tool)) if robot.tool is not None else None,
        base=_matrix_text(robot.base) if robot.base is not None else None,
        tool=_matrix_text(robot.tool) if robot.tool is not None else None,
        families=family_summary(plan),
        **task_context(plan),
        **free_context(plan),
        exact=robot.exact is not None and not plan.numeric,
        clip_slack=repr(clip_slack(plan)),
        clip_on=repr(CLIP_ON),
        # solve()'s rows: at most MAX_SOLUTIONS, as the C library's (not a redundant arm's sweep without free values)
        finish_cap="None if free is None else MAX_SOLUTIONS" if robot.n_free else "MAX_SOLUTIONS",
        joint_names=repr(tuple(robot.joint_names)),
        urdf_doc=urdf_doc(robot),
        base_link=repr(robot.base_link),
        tip_link=repr(robot.tip_link),
        polish=builder.polish,
        reach=fallback_reach_text(plan) if builder.polish else None,
        guard_rel=repr(builder.guard_rel),
        trig_roots=any(st.method == "quartic" for st in _all_steps(plan.steps)),
        kernel=elimkernel.source_text().splitlines() if builder.polish else [],
        rr_rows=_rr_rows(plan, builder, printer) if builder.polish else "",
        rr_offsets=_rr_offsets(plan, builder, printer) if builder.polish else "",
        rr_standard=robot.convention == "standard",
        rr_revolute=repr(tuple(j.revolute for j in robot.joints)),
        rr_moving=repr(tuple(j.index not in robot.free for j in robot.joints)),  # the free joints stay put
    )
    if robot.swivel:
        context["free_value_lines"] = arm_angle_lines(plan, builder, printer)
    context.update(numeric_context(plan, printer))
    context.update(python_branches(plan, printer))
    return render("python/solver.py.j2", context)


TASK_WORDS = {
    "pose": ("pose", "(4, 4) tool pose in the base frame [m]."),
    "rotation": ("orientation", "(3, 3) tool rotation in the base frame, or a (4, 4) pose (its rotation is used)."),
    "position": ("position", "(x, y, z) tool position in the base frame [m], or a (4, 4) pose (its position is used)."),
    "position+direction": ("position and direction", "(x, y, z, ux, uy, uz): the tool position [m] and the "
                           "direction of its z axis, or a (4, 4) pose (its position and z axis are used)."),
    "planar": ("planar target", "(x, y, phi): the tool position [m] and the angle of its x axis about the base z "
               "axis [rad], or a (4, 4) pose (x, y and the angle of its x axis are used)."),
}


FREE_SAMPLES = {1: 32, 2: 12}  # default samples per free joint of solve()'s sweep (6 beyond two)


def free_ranges(plan: Plan) -> tuple[list[tuple[float, float]], list[bool]]:
    """Where the sweep samples each free joint (its limits, else one turn, or +-L for a prismatic one),
    and whether that range is periodic (a revolute joint without limits)."""
    robot = plan.robot
    ranges, periodic = [], []
    if robot.swivel:  # the arm angle: one turn
        return [(-math.pi, math.pi)], [True]
    for j in robot.free:
        joint = robot.joints[j - 1]
        if joint.limits is not None:
            ranges.append((float(joint.limits[0]), float(joint.limits[1])))
            periodic.append(False)
        elif joint.revolute:
            ranges.append((-math.pi, math.pi))
            periodic.append(True)
        else:
            ranges.append((-float(plan.length_scale), float(plan.length_scale)))
            periodic.append(False)
    return ranges, periodic


def free_context(plan: Plan) -> dict:
    """Template variables of the free joints of a redundant arm."""
    robot = plan.robot
    n_free = robot.n_free
    ranges, periodic = free_ranges(plan)
    names = ("swivel",) if robot.swivel else tuple(f"q{j}" for j in robot.free)
    return dict(n_free=n_free, free_joints=repr(tuple(robot.free)), free_ranges=repr(tuple(ranges)),
                free_names=repr(names), swivel=robot.swivel,
                free_value_lines=["return tuple(float(q[j - 1]) for j in FREE_JOINTS)"],
                free_periodic=repr(tuple(periodic)), free_samples=FREE_SAMPLES.get(n_free, 6),
                free_unpack=", ".join(f"_fr{k}" for k in range(n_free)) + ("," if n_free == 1 else ""),
                free_positional="free=None, " if n_free else "", free_keyword="samples=None" if n_free else "free=None")


def arm_angle_lines(plan: Plan, builder: TreeBuilder, printer) -> list[str]:
    """The body of free_values(q) of a swivel plan: psi(q) from the DH product of q (Plan.arm_angle)."""
    from ..swivel import H_NAMES, VERTICAL

    robot = plan.robot
    expr = {k: printer.doprint(builder.fold(e)) for k, e in plan.arm_angle}
    free_kw = "".join(f", {p.name}={p.name}" for p in robot.free_parameters)
    lines = [f"(r11, r12, r13, px), (r21, r22, r23, py), (r31, r32, r33, pz) = _dh_product(tuple(float(v) for v in q){free_kw})",
             "_sqrt = math.sqrt"]
    for joint, off in zip(robot.joints[:3], plan.offsets):
        j = joint.index
        th = printer.doprint(builder.fold(S(f"q{j}") + off))
        lines += [f"q{j} = float(q[{j - 1}])", f"c{j} = math.cos({th})", f"s{j} = math.sin({th})"]
    lines += [f"if {expr['h2']} > {VERTICAL!r} * ({expr['L2']}):",
              f"    {', '.join(H_NAMES)} = {expr['hx']}, {expr['hy']}, {expr['hz']}",
              "else:",
              f"    {', '.join(H_NAMES)} = {expr['gx']}, {expr['gy']}, {expr['gz']}",
              f"return (math.atan2({expr['num']}, {expr['den']}),)"]
    return lines


def task_context(plan: Plan) -> dict:
    """Template variables of the task: constants, the `_target` function, the FK check's tables."""
    free = [p.name for p in plan.robot.free_parameters]
    free_sig = "".join(f", {p}" for p in free)
    free_kw = "".join(f", {p}={p}" for p in free)
    word, arg = TASK_WORDS[plan.task.kind]
    if plan.task.kind == "position" and plan.task.plane_z is not None:
        arg = arg.replace("(x, y, z)", "(x, y) or (x, y, z)")
    return dict(task_constants=python_constants(plan), target_lines=python_target(plan, free_sig, free_kw),
                as_pose_lines=python_as_pose(plan, free_sig, free_kw),
                task_generic=plan.task.kind != "pose",
                task_tool=not plan.task.matrix and plan.robot.tool is not None, task_word=word, task_arg=arg)


def _all_steps(steps):
    for st in steps:
        yield st
        if st.singular is not None:
            yield from _all_steps(st.singular.rest)


def rr_values(plan: Plan, builder: TreeBuilder, printer) -> tuple[list[list[str]], list[str]]:
    """The link table of the general path's polish, printed: (a, cos alpha, sin alpha, d) of every joint
    [m], and the theta of every joint [rad] (the offset of a revolute one, the fixed angle of a prismatic
    one); runtime parameters by name."""
    def text(v):
        v = builder.fold(v)
        return printer.doprint(sp.N(v, 17) if v.is_number else v)

    rows = [[text(v) for v in (j.a, sp.cos(j.alpha), sp.sin(j.alpha), j.d)] for j in plan.robot.joints]
    return rows, [text(j.theta) for j in plan.robot.joints]


def fallback_reach_text(plan: Plan, fmt=repr) -> tuple[str, str] | None:
    """(R^2, the origin's three coordinates, comma-separated) of fallback_reach, each number printed by fmt."""
    got = fallback_reach(plan)
    return None if got is None else (fmt(got[0] ** 2), ", ".join(fmt(v) for v in got[1]))


def fallback_reach(plan: Plan) -> tuple[float, tuple[float, float, float]] | None:
    """(R, o): no configuration puts the tool point farther than R [m] from o, the base frame's origin (R: the sum
    over joints of sqrt(a^2 + d^2), a prismatic joint's d at the end of its range farther from 0, plus the tool's
    offset, and 0.1 % more). The general path's Newton fallback gives up at once on a target beyond it. None where
    the task does not read the position, a length is a runtime parameter or a prismatic joint has no limits."""
    robot, task = plan.robot, plan.task
    if task.kind not in ("pose", "position+direction") and not (task.kind == "position" and task.plane_z is None):
        return None
    subs = {p.symbol: p.value for p in robot.parameters if p.value is not None}
    total = 0.0
    for j in robot.joints:
        a, d = (as_expr(v).xreplace(subs) for v in (j.a, j.d))
        if a.free_symbols or d.free_symbols or (not j.revolute and j.limits is None):
            return None
        d = float(d)
        if not j.revolute:
            d = max(abs(d + j.limits[0]), abs(d + j.limits[1]))
        total += math.hypot(float(a), d)
    if robot.tool is not None:
        total += math.sqrt(sum(float(robot.tool[i][3]) ** 2 for i in range(3)))
    origin = tuple(float(robot.base[i][3]) for i in range(3)) if robot.base is not None else (0.0, 0.0, 0.0)
    return 1.001 * total + 1e-12, origin


def _rr_rows(plan: Plan, builder: TreeBuilder, printer: PyPrinter) -> str:
    """(a, cos alpha, sin alpha, d) of every joint, as a printed tuple (for the Newton polish)."""
    return "(" + ", ".join("(" + ", ".join(r) + ")" for r in rr_values(plan, builder, printer)[0]) + ")"


def _rr_offsets(plan: Plan, builder: TreeBuilder, printer: PyPrinter) -> str:
    """The theta of every joint (the offset of a revolute one, the fixed angle of a prismatic one)."""
    return "(" + ", ".join(rr_values(plan, builder, printer)[1]) + ")"


def _inv(M):
    import numpy as np

    return np.linalg.inv(np.array(M, dtype=float)).round(15).tolist()


def urdf_doc(robot) -> list[str]:
    """Lines for the module docstring and header of a robot read from a URDF (none for a DH table).

    Names are printed with backslashes, quotes and control characters replaced: they come from the file.
    """
    if not robot.joint_names:
        return []

    def clean(text: str) -> str:
        return "".join(c if c.isprintable() and c not in '\\"' else "?" for c in text).replace("*/", "* /")

    names = ", ".join(f"q{i} = {clean(n)}" for i, n in enumerate(robot.joint_names, start=1))
    lines = [f"URDF chain {clean(robot.base_link)} -> {clean(robot.tip_link)}. The joint values are the URDF joint "
             f"positions (same value and sign):", f"    {names}."]
    if robot.snap is not None:
        lines.append(f"DH model: {robot.snap.summary()}.")
    return lines


def dh_rows(robot) -> list[str]:
    rows = []
    for j in robot.joints:
        lim = "" if j.limits is None else f"  limits [{j.limits[0]:.6g}, {j.limits[1]:.6g}]"
        rows.append(f"{j.index}  {j.type:<9}  a={sp.sstr(j.a)}  alpha={sp.sstr(j.alpha)}  d={sp.sstr(j.d)}  theta={sp.sstr(j.theta)}{lim}")
    return rows


def family_summary(plan: Plan) -> list[str]:
    out = []

    def walk(steps, ctx):
        for st in steps:
            if st.singular is not None:
                sg = st.singular
                fam = ", ".join(f"q{j}" for j in sg.family)
                out.append(f"{ctx}{st.var}: when {sp.sstr(sg.measure)} ~ 0, {sg.free_var} is free; it is held at {sg.free_value:g}; free family: {fam}")
                walk(sg.rest, ctx + f"[{st.var} singular] ")

    walk(plan.steps, "")
    seen = []
    for line in out:
        if line not in seen:
            seen.append(line)
    return seen
