"""Language-neutral code tree built from a plan.

Nodes (tuples) are printed by each backend:
    ("assign", [(name, expr), ...])     CSE'd group of assignments
    ("guard", cond, body)                run body only where cond holds (else the branch ends)
    ("select", cond, then, orelse)       conditional assignment: then / orelse are [(name, expr), ...]
                                         lists (an empty orelse keeps the previous values)
    ("singular", cond, case, regular)    a step's singular case: `case` where cond holds, else `regular`
    ("loop2", var, merge_cond, body)     run body with var = +1, then var = -1 unless merge_cond
    ("loop2m", var, merge_cond, body, body2)
                                         a loop2 unrolled by `mirror.mirror_loops` (just before printing):
                                         body with var = +1, then body2 (the second root from the first's
                                         values) with var = -1 unless merge_cond
    ("free_all", var, values, body)      for var in values: run body, every value (a URDF arm's band: see
                                         TreeBuilder.singular)
    ("free_loop", var, values, body)     for var in values: run body (a free joint held at var); a
                                         candidate equal, outside its free family, to one the loop
                                         already gave is dropped (another member of a family found),
                                         and the loop stops once it has given emit_bound(body)
                                         candidates: every branch found, each at the first value
                                         where it is a solution (within the limits)
    ("emit", [q exprs], mask)            one solution: joint values and its free-family bitmask;
                                         backends apply the runtime FK check and the joint limits
    ("roots", outs, P, Q, degree, samples, prismatic, eig, body)
                                         the general 6R path: the kernel solves the eliminated system
                                         of the 14 x 27 matrix P and the 14 x 9 matrix Q (entries: names
                                         or numbers) and runs body once per real root, with outs (the
                                         cos/sin names of the univariate joint, the two others and the
                                         pair, in that order; q<j> and an unused name for a prismatic
                                         joint) bound; prismatic flags the others and the pair; eig:
                                         the roots as eigenvalues of M's linearization, not from
                                         the determinant's polynomial
    ("trig_roots", c, s, (k0, kc, ks, kcc, kcs), body)
                                         run body for every real root theta of
                                         k0 + kc cos + ks sin + kcc cos^2 + kcs cos sin = 0 (names or
                                         numbers), with c, s = cos, sin of theta bound (the quartic pattern)
    ("near", cond, merge)                the pose lies near a double root or a singular configuration where
                                         cond holds (None: always): every candidate of the pose then gets
                                         Newton steps on the FK after the tree (kept where they reproduce
                                         the pose more closely); a batch kernel hands the pose to the scalar
                                         solver (see TreeBuilder.near). merge: None, or a two-root step's
                                         double-root select, which runs next and whose condition implies
                                         cond (so a printer may test it only where cond holds)
    ("emit_polish", [q exprs], mask)     a candidate of the general path: backends polish it by Newton
                                         steps on the FK, certify it by its residual, drop duplicates,
                                         then apply the joint limits
`sub_blocks(node)` lists the nested blocks of a node. Names beginning with "_" are temporaries;
c<j>/s<j>/q<j> hold joint quantities.
"""

from __future__ import annotations

import math
import weakref

import sympy as sp

from ..derive import SINGULAR_REL
from ..plan import Plan, Step
from ..symbolic import as_expr
from .printing import Temps, cse_assign


GUARD_REL = 1e-10  # a pose this far (relatively) outside a reach boundary still gets the boundary solution
# (Plan.guard_rel raises it for a URDF arm's snapped model, whose solutions are then polished on the exact chain)
CLIP_SLACK = 1e-9  # [rad, m]: a raw candidate's joint limits hold to this before it is kept (see clip_slack) ...
CLIP_ON = 1e-9  # ... and a value at most this far past a limit is put on it: a configuration on a limit at a singular
# pose (the Unitree Z1's q2 = 0 on its lower limit with the wrist singular) comes back up to ~1e-12 past it
BAND_HELD = 4  # held values of a singular case in a URDF arm's band: each candidate costs a polish
FREE_SHIFT = 1.1e-7  # [rad] (times the length scale [m] for a prismatic one): see TreeBuilder._elimination
NEAR_REL = 1e-6  # a two-root step whose discriminant is below this times its scale is near a double root: rounding
# eps there moves the roots by ~eps / sqrt(NEAR_REL) rad, and by ~sqrt(eps) ~ 1e-8 at the double root itself
NEAR_SINGULAR = 1e4  # a step with a singular case is near it within this many times the case's tolerance
GREL = sp.Symbol("_grel")  # the reach guards' slack at run time: TreeBuilder.guard_rel, or a relaxed retry's


# The tree and the FK assignments are the same for every backend, and SymPy's CSE makes them take seconds for a
# large plan (the general path's matrices, a quartic's coefficients): computed once per plan object and shared
# by the backends of one run (read-only). Keyed by id(), dropped with the plan.
_SHARED: dict[tuple, tuple] = {}


def _shared(plan: Plan, what: tuple, compute):
    key = (id(plan),) + what
    hit = _SHARED.get(key)
    if hit is not None and hit[0]() is plan:
        return hit[1]
    value = compute()
    _SHARED[key] = (weakref.ref(plan), value)
    weakref.finalize(plan, _SHARED.pop, key, None)
    return value


def sub_blocks(node: tuple) -> list[list]:
    """The nested code blocks of a node (select bodies are assignment lists, not blocks)."""
    kind = node[0]
    if kind == "guard":
        return [node[2]]
    if kind == "singular":
        return [node[2], node[3]]
    if kind in ("loop2", "free_loop", "free_all", "roots", "trig_roots"):
        return [node[-1]]
    if kind == "loop2m":
        return [node[3], node[4]]
    return []


def has_kind(nodes: list, kind: str) -> bool:
    """Whether a node of this kind is among the nodes or nested in them."""
    return any(node[0] == kind or any(has_kind(b, kind) for b in sub_blocks(node)) for node in nodes)


def emit_bound(nodes: list) -> int:
    """Most candidates one run of the nodes can emit (a free loop: as many as its body)."""
    total = 0
    for node in nodes:
        kind = node[0]
        if kind == "singular":
            total += max(emit_bound(node[2]), emit_bound(node[3]))
        elif kind == "guard":
            total += emit_bound(node[2])
        elif kind == "loop2":
            total += 2 * emit_bound(node[3])
        elif kind == "loop2m":
            total += emit_bound(node[3]) + emit_bound(node[4])
        elif kind == "roots":
            total += 2 * node[4] * emit_bound(node[-1])  # up to 2 * degree real roots
        elif kind == "trig_roots":
            total += 4 * emit_bound(node[-1])
        elif kind == "free_loop":
            total += emit_bound(node[3])
        elif kind == "free_all":
            total += len(node[2]) * emit_bound(node[3])
        elif kind in ("emit", "emit_polish"):
            total += 1
    return total


def _levels(pairs: list[tuple[str, sp.Expr]]) -> list[list[tuple[str, sp.Expr]]]:
    """Assignments in groups, none using a name assigned in its own group (so each group can be CSE'd)."""
    level: dict[str, int] = {}
    groups: list[list] = []
    for name, expr in pairs:
        k = 1 + max((level[str(x)] for x in expr.free_symbols if str(x) in level), default=-1)
        level[name] = k
        while len(groups) <= k:
            groups.append([])
        groups[k].append((name, expr))
    return groups


def S(name: str) -> sp.Symbol:
    return sp.Symbol(name, real=True)


class TreeBuilder:
    """Walks the plan and produces the code tree, with values of known parameters folded in."""

    def __init__(self, plan: Plan):
        self.plan = plan
        self.guard_rel = max(GUARD_REL, plan.guard_rel)
        # singular cases of a snapped model reach this many times their tolerance (see steps)
        self.band = min(plan.guard_rel, 1e-2) / SINGULAR_REL if plan.guard_rel > 0 else 0.0
        self.temps = Temps("_t")
        self.uid = 0
        self.hoistable: set[str] = set()
        self.bound: list[tuple[sp.Symbol, ...]] = []  # the joint quantities of the enclosing steps, outer first
        robot = plan.robot
        subs = {p.symbol: p.value for p in robot.parameters if p.value is not None}
        consts = {}
        for name, expr in plan.constants:
            val = expr.xreplace(subs)
            consts[S(name)] = val if not val.free_symbols else S(name)
        self.runtime_constants = [(name, expr.xreplace(subs)) for name, expr in plan.constants
                                  if expr.xreplace(subs).free_symbols]
        self.subs = {**subs, **{k: v for k, v in consts.items() if v != k}}
        self.polish = any(st.method == "elimination" for st in plan.steps)
        # the general path and a URDF arm's snapped model polish every candidate anyway
        self.near = not self.polish and plan.robot.exact is None

    def fold(self, expr: sp.Expr) -> sp.Expr:
        return as_expr(expr).xreplace(self.subs)

    def assign(self, pairs: list[tuple[str, sp.Expr]], factor: bool = True) -> tuple:
        """CSE'd assignments of plan inputs (polynomials: safe to compute anywhere); factor: see cse_assign."""
        names = [n for n, _ in pairs]
        exprs = [self.fold(e) for _, e in pairs]
        # the innermost step's quantities taken out of sums first: their coefficients are lifted out of its loop
        prefer = tuple(sym for group in reversed(self.bound) for sym in group)
        out = cse_assign(names, exprs, self.temps, prefer, factor)
        self.hoistable.update(n for n, _ in out if n.startswith("_"))
        return ("assign", out)

    def build(self) -> list:
        """The code tree of the plan (the same list for every builder of this plan object: read it only)."""
        def compute():
            tree = self.steps(list(self.plan.steps), 0)
            return tree, frozenset(self.hoistable)

        tree, hoistable = _shared(self.plan, ("tree",), compute)
        self.hoistable |= hoistable
        return tree

    def steps(self, steps: list[Step], mask: int) -> list:
        if not steps:
            return [self.leaf(mask)]
        step = steps[0]
        rest = steps[1:]
        self.uid += 1
        i = self.uid
        method = step.method
        self.bound.append(tuple(S(f"{k}{j}") for j in step.joints for k in "csq")
                          + ((S(step.cos_name), S(step.sin_name)) if step.is_compound else ()))
        body = getattr(self, f"_{method}")(step, i, lambda: self.steps(rest, mask))
        self.bound.pop()
        if step.singular is None:
            return body
        sing = step.singular
        sub_mask = mask | sum(1 << (j - 1) for j in sing.family)
        free = sing.rest[0]
        v = S(f"_v{i}")
        if free.method == "fixed_prismatic":
            held = [(f"q{free.joints[0]}", v)]
        else:
            off = 0 if free.is_compound else self.plan.offsets[free.joints[0] - 1]
            held = [(free.cos_name, sp.cos(self.fold(off) + v)), (free.sin_name, sp.sin(self.fold(off) + v))]
        inner = [("assign", held)] + self.steps(list(sing.rest[1:]), sub_mask)
        if self.near:  # a held value is exact only at the singular configuration itself
            inner = [("near", None, None)] + inner
        values = sing.free_values or (sing.free_value,)
        sing_body = [("free_loop", f"_v{i}", tuple(float(x) for x in values), inner)]
        measure = self.fold(step.singular.measure)
        if self.band or sp.count_ops(measure) > 2:
            measure, pre = S(f"_m{i}"), [self.assign([(f"_m{i}", step.singular.measure)])]
        else:
            pre = []  # a short measure is tested where it is computed (s5*s5 < tol)
        if step.measure_sign:
            cond = step.measure_sign * measure < sing.tol  # the measure never changes sign
        else:
            cond = sp.Abs(measure) < sing.tol
        tol = sing.tol * self.band if self.band else sing.tol  # how far the case reaches
        if sing.inconsistent is not None and self.fold(sing.inconsistent).is_number:
            if self.fold(sing.inconsistent) != 0:
                sing_body = []  # a nonzero constant: the degenerate case has no solution
        elif sing.inconsistent is not None:
            e = S(f"_x{i}")
            sing_body = [self.assign([(f"_x{i}", sing.inconsistent)]),
                         ("guard", e * e <= 100 * tol, sing_body)]
        if self.band:
            # a URDF arm's snapped model: the exact chain's singular poses are near-singular here, so in a
            # band around the singularity both the case and the regular path run (the polish on the exact
            # chain keeps what converges). The case holds its free joint at each of its first tried values: the
            # exact chain's solution lies somewhere along the snapped model's family, and Newton reaches it
            # only from a held value near it, not along the whole family
            if sing_body and sing_body[-1][0] == "free_loop":  # (the first BAND_HELD values: 0, +-pi/2, pi)
                _, var, values, inner = sing_body[-1]
                sing_body = sing_body[:-1] + [("free_all", var, values[:BAND_HELD], inner)]
            near = step.measure_sign * measure < tol if step.measure_sign else sp.Abs(measure) < tol
            far = step.measure_sign * measure >= sing.tol if step.measure_sign else sp.Abs(measure) >= sing.tol
            return pre + [("guard", near, sing_body), ("guard", far, body)]
        if self.near:  # the regular path close to the case: ill-conditioned (an atan2 of two small numbers)
            near = (step.measure_sign * measure if step.measure_sign else sp.Abs(measure)) < NEAR_SINGULAR * sing.tol
            body = [("near", near, None)] + body
        return pre + [("singular", cond, sing_body, body)]

    # ------------------------------------------------------------------ methods
    def _out_names(self, step: Step) -> tuple[str, str]:
        return step.cos_name, step.sin_name

    def _merge(self, i, disc, tiny):
        """_q<i>, the square root of a two-root step's discriminant: 0 (one double root) within `tiny` of 0, or
        below it (inside the reach guard's slack). A plan polished onto a URDF's exact chain takes sqrt(|disc|)
        below -tiny instead: near a reach boundary the exact pose may lie inside where the snapped one lies just
        outside, and the two seeds then polish onto both branches where the double root polished onto one."""
        if self.plan.guard_rel > 0:
            return ("select", sp.Abs(disc) <= tiny, [(f"_q{i}", sp.Integer(0))], [(f"_q{i}", sp.sqrt(sp.Abs(disc)))])
        return ("select", disc <= tiny, [(f"_q{i}", sp.Integer(0))], [(f"_q{i}", sp.sqrt(disc))])

    def _near(self, cond, merge) -> list:
        """[("near", cond, merge)] when this plan's candidates are not all polished anyway, else [merge] (the
        two-root step's double-root select, whose condition implies cond)."""
        return [("near", cond, merge)] if self.near else [merge]

    def _pair(self, step, i, children):
        a1, b1, e1, a2, b2, e2 = (step.input(k) for k in ("a1", "b1", "e1", "a2", "b2", "e2"))
        C, Sn = e1 * b2 - e2 * b1, a1 * e2 - a2 * e1
        D = self.fold(step.measure) if step.measure is not None else self.fold(a1 * b2 - a2 * b1)
        cname, sname = self._out_names(step)
        Cs, Ss, n = S(f"_C{i}"), S(f"_S{i}"), S(f"_n{i}")
        kids = children()
        last = len(kids) == 1 and kids[0][0] == "emit"
        out, factor = [], None
        if D.is_number or step.measure_sign:
            if (D < 0) if D.is_number else step.measure_sign < 0:
                C, Sn = -C, -Sn
            factor = None
            if not last:
                terms = [sp.Add.make_args(sp.expand(self.fold(x))) for x in (C, Sn)]
                factor = self._common_factor(terms)
            if factor is not None:  # divided as folded and expanded, the form the factor was found in
                C, Sn = (sp.Add(*(t / factor for t in ts)) for ts in terms)
            out.append(self.assign([(f"_C{i}", C), (f"_S{i}", Sn)]))
        else:
            out.append(self.assign([(f"_C{i}", C), (f"_S{i}", Sn), (f"_D{i}", D)]))
            out.append(("select", S(f"_D{i}") < 0, [(f"_C{i}", -S(f"_C{i}")), (f"_S{i}", -S(f"_S{i}"))], []))
        if last:
            # the last joint: its cos/sin only enter its own atan2, which needs them unnormalised (no sqrt
            # and no divisions)
            out.append(("assign", [(f"_n{i}", Cs * Cs + Ss * Ss)]))
            out.append(("guard", n > 0, [("assign", [(cname, Cs), (sname, Ss)])] + kids))
            return out
        if factor is None:
            out.append(("assign", [(f"_n{i}", sp.sqrt(Cs * Cs + Ss * Ss))]))
            inner = [("assign", [(cname, Cs / n), (sname, Ss / n)])] + kids
            out.append(("guard", n > 0, inner))
            return out
        # C and S share a factor f of an enclosing step (a wrist's s5): (C, S) = f (C', S'), and the unit vector
        # is sign(f) (C', S') / |(C', S')|, whose norm does not depend on f (it is lifted out of f's loop)
        out.append(self.assign([(f"_n{i}", sp.sqrt(Cs * Cs + Ss * Ss))]))
        inner = [("select", factor < 0, [(cname, -Cs / n), (sname, -Ss / n)], [(cname, Cs / n), (sname, Ss / n)])]
        # f = 0 has no solution here (C = S = 0); where f divides the singular measure, the regular path never
        # sees f = 0
        nonzero = step.singular is not None and self._divides(factor, step.singular.measure)
        out.append(("guard", n > 0 if nonzero else n * sp.Abs(factor) > 0, inner + kids))
        return out

    def _divides(self, sym: sp.Symbol, expr: sp.Expr) -> bool:
        return _divides_terms(sym, sp.Add.make_args(sp.expand(self.fold(expr))))

    def _common_factor(self, terms: list[tuple]) -> sp.Symbol | None:
        """A joint quantity of an enclosing step that divides every term of each of the sums (their terms), or
        None."""
        for group in reversed(self.bound[:-1]):
            for sym in group:
                if all(_divides_terms(sym, ts) for ts in terms):
                    return sym
        return None

    def _acos_bsin(self, step, i, children):
        a, b, e = step.input("a"), step.input("b"), step.input("e")
        cname, sname = self._out_names(step)
        A, B, E = S(f"_a{i}"), S(f"_b{i}"), S(f"_e{i}")
        pairs = [(f"_e{i}", e)]
        Av = A if not self.fold(a).is_number else self.fold(a)
        Bv = B if not self.fold(b).is_number else self.fold(b)
        if Av is A:
            pairs.append((f"_a{i}", a))
        if Bv is B:
            pairs.append((f"_b{i}", b))
        r2 = self.fold(step.measure) if step.measure is not None else self.fold(a * a + b * b)
        if not r2.is_number:
            r2 = sp.expand(Av * Av + Bv * Bv)
        pairs.append((f"_r{i}", r2))
        R2, disc, sq, k = S(f"_r{i}"), S(f"_d{i}"), S(f"_q{i}"), S(f"_k{i}")
        out = [self.assign(pairs)]
        # over a constant radius: a coefficient each (a/r2), not a division
        inv = 1 / r2 if r2.is_number else 1 / R2
        cexpr = (Av * E - k * Bv * sq) * inv
        sexpr = (Bv * E + k * Av * sq) * inv
        loop = ("loop2", f"_k{i}", sp.Eq(sq, 0), [("assign", [(cname, cexpr), (sname, sexpr)])] + children())
        # a double root up to rounding: take it exactly
        merge = self._merge(i, disc, 1e-14 * R2)
        regular = [("assign", [(f"_d{i}", R2 - E * E)]),
                   # relative to a^2 + b^2 at run time, so runtime lengths of any size work
                   ("guard", disc >= -GREL * R2, self._near(disc < NEAR_REL * R2, merge) + [loop])]
        if step.singular is None and step.measure is not None and not self.fold(step.measure).is_number:
            return out + [("guard", R2 > step.tol, regular)]
        return out + regular

    _cos = _acos_bsin
    _sin = _acos_bsin

    def _linear(self, step, i, children):
        num, den = step.input("num"), step.input("den")
        qname = f"q{step.joints[0]}"
        # _pn/_pd: not _v<i>, which is the free-loop variable of this step's singular case
        out = [self.assign([(f"_pn{i}", num), (f"_pd{i}", den)])]
        body = [("assign", [(qname, S(f"_pn{i}") / S(f"_pd{i}"))])] + children()
        if not self.fold(den).is_number and step.singular is None:
            return out + [("guard", sp.Abs(S(f"_pd{i}")) > step.tol, body)]
        return out + body

    def _quadratic(self, step, i, children):
        a, b, e = step.input("a"), step.input("b"), step.input("e")
        qname = f"q{step.joints[0]}"
        A, B, E = S(f"_a{i}"), S(f"_b{i}"), S(f"_e{i}")
        disc, sq, k = S(f"_d{i}"), S(f"_q{i}"), S(f"_k{i}")
        out = [self.assign([(f"_a{i}", a), (f"_b{i}", b), (f"_e{i}", e)]), ("assign", [(f"_d{i}", B * B - 4 * A * E)])]
        loop = ("loop2", f"_k{i}", sp.Eq(sq, 0), [("assign", [(qname, (-B + k * sq) / (2 * A))])] + children())
        # the discriminant's scale: b^2 and 4|a e|, and for a length 4 a^2 L^2, since e (a length squared) is a
        # difference of such terms and is ~0 at the reach boundary itself (a Stanford arm's q3 = 0), where
        # b^2 + 4|a e| alone would leave no slack for the rounding of e
        floor = sp.Integer(0)
        if not self.plan.robot.joints[step.joints[0] - 1].revolute:
            floor = 4 * A * A * sp.Float(float(self.plan.length_scale) ** 2, 17)
        merge = self._merge(i, disc, 1e-14 * (B * B + floor))
        scale = B * B + 4 * sp.Abs(A * E) + floor
        out.append(("guard", disc >= -GREL * scale, self._near(disc < NEAR_REL * scale, merge) + [loop]))
        return out

    def _sum_of_angles(self, step, i, children):
        cname, sname = self._out_names(step)
        return [self.assign([(cname, step.input("c")), (sname, step.input("s"))])] + children()

    _fixed = _sum_of_angles
    _free = _sum_of_angles  # cos/sin of a free joint from its runtime input _fr<k>

    def _quartic(self, step, i, children):
        cname, sname = self._out_names(step)
        names = [f"_k{k}{i}" for k in ("0", "c", "s", "cc", "cs")]  # _k<i> alone is a loop variable
        pairs = [(n, step.input(k)) for n, k in zip(names, ("k0", "kc", "ks", "kcc", "kcs"))]
        coefs = tuple(S(n) if not self.fold(e).is_number else self.fold(e) for n, (_, e) in zip(names, pairs))
        assigned = [(n, e) for (n, e), c in zip(pairs, coefs) if not c.is_number]
        pre = [self.assign(assigned)] if assigned else []
        return pre + [("trig_roots", cname, sname, coefs, children())]

    def _elimination(self, step, i, children):
        elim = step.elimination
        arr = elim.arrangement
        names, exprs = [], []
        mats = []
        for tag, rows in (("P", elim.lhs), ("Q", elim.rhs)):
            flat = []
            for r, row in enumerate(rows):
                for c, e in enumerate(row):
                    e = sp.N(self.fold(e), 17)  # cos/sin of fixed twists as numbers, not calls
                    if e.is_number:
                        flat.append(e)
                        continue
                    name = f"_{tag.lower()}e{i}_{r}_{c}"  # not _e<i>: those are pattern coefficients
                    names.append(name)
                    exprs.append(e)
                    flat.append(S(name))
            mats.append(tuple(tuple(flat[k:k + len(rows[0])]) for k in range(0, len(flat), len(rows[0]))))
        revolute = {j.index: j.revolute for j in self.plan.robot.joints}
        joints = (arr.univariate,) + arr.others + arr.pair
        outs = tuple(n for j in joints for n in ((f"c{j}", f"s{j}") if revolute[j] else (f"q{j}", f"_rrz{j}")))
        prismatic = tuple(not revolute[j] for j in joints[1:])
        # CSE groups in order: the quantities of a link (the pose, a free joint), those of a later link on the same
        # side that use them by name, then the entries
        quantities = [(name, sp.N(self.fold(e), 17)) for name, e in elim.quantities]
        shift, shifted = self._free_shift()
        if shift:
            quantities = [(name, e.xreplace(shift)) for name, e in quantities]
            exprs = [e.xreplace(shift) for e in exprs]
        return ([self.assign(shifted, False)] if shifted else []) + [
            self.assign(group, False) for group in _levels(quantities)] + [
            self.assign(list(zip(names, exprs)), False),
            ("roots", outs, mats[0], mats[1], elim.degree, elim.samples, prismatic, elim.eig, children())]

    def _free_shift(self) -> tuple[dict, list]:
        """The elimination of a redundant arm runs with each free joint FREE_SHIFT past its value: a round free
        value (0, pi/2) often makes two of the loop's axes exactly parallel or intersecting, and there the
        matrix of the elimination loses rank and some roots. The polish, which holds the free joints at their
        values, then moves each candidate back onto the exact solution. The shift is small (1.1e-7 rad) because near
        a singular configuration of the six-joint loop it moves the candidates by up to 1e4 times as much: 3.1e-7 put
        a Kinova j2n7s300 configuration's candidates 2.4e-3 away, where the polish went elsewhere.

        Returns:
            ({c<j>: _cf<j>, s<j>: _sf<j>, q<j>: _qf<j>}, the assignments of those shifted values).
        """
        shift, out = {}, []
        cd, sd = sp.Float(math.cos(FREE_SHIFT), 17), sp.Float(math.sin(FREE_SHIFT), 17)
        for joint in self.plan.robot.joints:
            j = joint.index
            if j not in self.plan.robot.free:
                continue
            if joint.revolute:
                c, s = S(f"c{j}"), S(f"s{j}")
                shift.update({c: S(f"_cf{j}"), s: S(f"_sf{j}")})
                out += [(f"_cf{j}", c * cd - s * sd), (f"_sf{j}", s * cd + c * sd)]
            else:
                q = S(f"q{j}")
                shift[q] = S(f"_qf{j}")
                out.append((f"_qf{j}", q + sp.Float(FREE_SHIFT * max(float(self.plan.length_scale), 1e-9), 17)))
        return shift, out

    def _swivel(self, step, i, children):
        """R03 of an SRS arm from its arm angle (ikgen.swivel): the reference direction h is z0 x (W - S), or
        x0 x (W - S) where SW is vertical."""
        from ..swivel import H_NAMES, R03_NAMES, VERTICAL

        h2, L2 = S(f"_swv{i}"), S(f"_swl{i}")
        pre = self.assign([(f"_swv{i}", step.input("h2")), (f"_swl{i}", step.input("L2"))])
        pick = ("select", h2 > VERTICAL * L2, [(n, self.fold(step.input(k))) for n, k in zip(H_NAMES, ("hx", "hy", "hz"))],
                [(n, self.fold(step.input(k))) for n, k in zip(H_NAMES, ("gx", "gy", "gz"))])
        return [pre, pick, self.assign([(n, step.input(n[3:])) for n in R03_NAMES])] + children()

    def _fixed_prismatic(self, step, i, children):
        return [("assign", [(f"q{step.joints[0]}", self.fold(step.input("value")))])] + children()

    _free_prismatic = _fixed_prismatic

    # ------------------------------------------------------------------ leaf
    def leaf(self, mask: int) -> tuple:
        qs = []
        for joint, off in zip(self.plan.robot.joints, self.plan.offsets):
            j = joint.index
            if joint.revolute:
                c, s = S(f"c{j}"), S(f"s{j}")
                co, so = sp.cos(self.fold(off)), sp.sin(self.fold(off))
                qs.append(sp.atan2(s * co - c * so, c * co + s * so))
            else:
                qs.append(S(f"q{j}"))
        return ("emit_polish" if self.polish else "emit", qs, mask)

    def fk_assignments(self, prefix: str = "_f") -> list[tuple[str, sp.Expr]]:
        """The DH product as CSE'd assignments f00..f23 in c<j>, s<j>, q<j> (shared like `build`)."""
        def compute():
            names, exprs = [], []
            for r in range(3):
                for c in range(4):
                    names.append(f"{prefix}{r}{c}")
                    exprs.append(self.fold(self.plan.fk[r][c]))
            return cse_assign(names, exprs, Temps("_w"))

        return list(_shared(self.plan, ("fk", prefix), compute))


def _divides_terms(sym: sp.Symbol, terms: tuple) -> bool:
    """Whether sym is a factor of every term (of an expanded sum)."""
    return all(t.as_powers_dict().get(sym, 0) >= 1 for t in terms)


def clip_slack(plan) -> float:
    """The slack [rad, m] of the joint-limit test of raw candidates.

    A plan polished on a URDF's exact chain takes its candidates from the snapped model, as far off the exact
    solution as its reach guards allow (plan.guard_rel, 100 times the snapping gap), and Newton moves them; the
    polished solution is judged against the limits to 1e-12 again. On a limit at a round angle (xArm 7: q6 <= pi)
    the candidate lies on either side of it."""
    return max(CLIP_SLACK, plan.guard_rel) if plan.robot.exact is not None and not plan.numeric else CLIP_SLACK
