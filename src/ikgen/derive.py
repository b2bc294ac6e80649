"""The derivation engine: from a robot to a solution plan, with general pattern solvers only.

1. Build the equation pool: every entry of every form
   A_k^-1 ... A_1^-1 T A_n^-1 ... A_{m+1}^-1 = A_{k+1} ... A_m.
2. Search: repeatedly pick an unknown that some equations isolate, solve it with a named pattern,
   and mark it known. New single-unknown equations come from sums of squares of position entries
   (a joint's rotation drops out) and from sums of angles (equations that depend on parallel-axis
   joints only through a signed sum of their angles). The search looks ahead over the choices and
   keeps the plan with the fewest branches, then the fewest degenerate divisions, then the
   smallest expressions.
3. Every division by a quantity that can vanish gets a singular case: the variable is free there,
   it is held at a documented value and the rest of the arm is derived again under that choice.
"""

from __future__ import annotations

import itertools
import math
import time
from dataclasses import dataclass, field

import numpy as np
import sympy as sp
from sympy.polys.rings import PolyElement

from . import patterns
from .algebra import N_COMPOUND_SLOTS, POSE_NAMES, Algebra
from .elimination import derive_elimination
from .errors import DerivationError
from .plan import Equation, Plan, Singular, Step
from .robot import Robot
from .structure import analyse

BEAM = 4
MAX_SINGULAR_DEPTH = 3
SINGULAR_REL = 1e-13  # singular when measure < SINGULAR_REL * typical measure (|s5| < ~3e-7)


@dataclass
class Eq:
    """One equation poly == 0 of the pool, with where it came from."""

    poly: PolyElement
    form: tuple[int, int]
    entries: tuple[tuple[int, int], ...]
    kind: str
    order: int
    tokens: frozenset
    lhs: PolyElement | None = None
    rhs: PolyElement | None = None


@dataclass(frozen=True)
class Compound:
    slot: int
    members: tuple[int, ...]
    signs: tuple[int, ...]

    @property
    def token(self) -> str:
        return f"x{self.slot}"

    @property
    def eliminated(self) -> int:
        return self.members[-1]


@dataclass
class Result:
    steps: list  # of ("cand", Candidate) | ("auto", Compound)
    cost: tuple


@dataclass
class _Ctx:
    forbidden: tuple = ()
    depth: int = 0
    memo: dict = field(default_factory=dict)

    @property
    def key(self) -> tuple:
        return tuple(sorted(str(f.as_expr()) for f in self.forbidden))


class Deriver:
    def __init__(self, robot: Robot, time_limit: float = 120.0, progress=None):
        self.robot = robot
        self.deadline = time.monotonic() + time_limit
        self.time_limit = time_limit
        self.progress = progress or (lambda msg: None)
        self.t0 = time.monotonic()
        self.progress(f"building the DH product and the equation pool for {robot.name} ({robot.n} joints)")
        self.alg = Algebra(robot)
        self.base_pool = self._build_pool()
        self.progress(f"equation pool: {len(self.base_pool)} non-trivial equations from {robot.n * (robot.n + 1) // 2} forms")
        self.pool_cache: dict = {(): self.base_pool}
        self.sos_cache: dict = {}
        self.compound_slots: dict = {}
        self.revolute = {j.index: j.revolute for j in robot.joints}
        self.structure = analyse(robot, self.alg.generic_values)
        if self.structure.wrist:
            self.progress("spherical wrist: " + self.structure.describe())
        self.steps_tried = 0
        self.extended = False  # the quartic patterns, tried only when the search without them fails
        self.squared_pairs: dict = {}  # (joint i, ...) -> (i, E1, E2): the equations a quartic squared, for i
        self._factor_cache: dict = {}
        self.cand_cache: dict = {}

    # ---------------------------------------------------------------------------- pool
    def _build_pool(self) -> list[Eq]:
        alg = self.alg
        pool, seen = [], set()
        order = 0
        self.fk_matrix = None
        self.form_matrices = {}
        for (k, m), L, R in alg.forms():
            self.form_matrices[(k, m)] = (L, R)
            if (k, m) == (0, self.robot.n):
                self.fk_matrix = R
            for i in range(3):
                for j in range(4):
                    E = L[i][j] - R[i][j]
                    order += 1
                    if not E:
                        continue
                    key = tuple(sorted(E.items()))
                    neg = tuple(sorted((-E).items()))
                    if key in seen or neg in seen:
                        continue
                    seen.add(key)
                    toks = alg.tokens(E)
                    if not toks:
                        continue
                    pool.append(Eq(E, (k, m), ((i + 1, j + 1),), "entry", order, toks, L[i][j], R[i][j]))
        return pool

    def _pool(self, compounds: tuple[Compound, ...]) -> list[Eq]:
        if compounds in self.pool_cache:
            return self.pool_cache[compounds]
        prev = self._pool(compounds[:-1])
        comp = compounds[-1]
        alg = self.alg
        m = comp.eliminated
        cexpr, sexpr = self._eliminated_cs(comp)
        cm, sm = alg.gen[f"c{m}"], alg.gen[f"s{m}"]
        out = []
        for eq in prev:
            if m not in eq.tokens:
                out.append(eq)
                continue
            poly = alg.nf(eq.poly.compose([(cm, cexpr), (sm, sexpr)]))
            if not poly:
                continue
            out.append(Eq(poly, eq.form, eq.entries, eq.kind, eq.order, alg.tokens(poly), eq.lhs, eq.rhs))
        self.pool_cache[compounds] = out
        return out

    def _eliminated_cs(self, comp: Compound):
        """cos/sin of the eliminated member: theta_m = sign_m (phi - sum_{k != m} sign_k theta_k)."""
        alg = self.alg
        cpsi, spsi = alg.R.one, alg.R.zero
        for j, sg in zip(comp.members[:-1], comp.signs[:-1]):
            cj, sj = alg.gen[f"c{j}"], sg * alg.gen[f"s{j}"]
            cpsi, spsi = cpsi * cj - spsi * sj, spsi * cj + cpsi * sj
        cphi, sphi = alg.gen[f"_cx{comp.slot}"], alg.gen[f"_sx{comp.slot}"]
        c = alg.nf(cphi * cpsi + sphi * spsi)
        s = alg.nf(comp.signs[-1] * (sphi * cpsi - cphi * spsi))
        return c, s

    # ---------------------------------------------------------------------------- candidates
    def _sos(self, compounds, known_tokens, pool) -> list[Eq]:
        """Sums of squares of position entries of one form, split into known and unknown parts."""
        alg = self.alg
        by_form: dict = {}
        for eq in pool:
            if eq.kind == "entry" and eq.entries[0][1] == 4:
                by_form.setdefault(eq.form, {})[eq.entries[0][0]] = eq
        out = []
        groups = [(1, 2), (1, 3), (2, 3), (1, 2, 3)]
        for form, rows in by_form.items():
            for group in groups:
                if not all(r in rows for r in group):
                    continue
                eqs = [rows[r] for r in group]
                toks = frozenset().union(*(e.tokens for e in eqs))
                unknown = toks - known_tokens
                if len(unknown) < 2:
                    continue
                key = (compounds, form, group, unknown, self.extended)
                if key not in self.sos_cache:
                    self.sos_cache[key] = self._sos_one(eqs, unknown, form, group)
                if self.sos_cache[key] is not None:
                    out.append(self.sos_cache[key])
        return out

    def _sos_one(self, eqs, unknown, form, group):
        alg = self.alg
        unk_idx = [i for i, t in alg.token_of_gen.items() if t in unknown]
        parts = []
        for eq in eqs:
            e0, e1 = {}, {}
            for monom, coeff in eq.poly.items():
                (e1 if any(monom[i] for i in unk_idx) else e0)[monom] = coeff
            parts.append((alg.R.from_dict(e0), alg.R.from_dict(e1)))
        # numeric pre-check: which unknowns does the sum of squares still depend on?
        base = sum(alg.evaluate(p1)[0] ** 2 for _, p1 in parts)
        scale = sum(alg.evaluate(p1)[1] ** 2 for _, p1 in parts) + 1e-300
        remaining = 0
        for t in unknown:
            V = alg.moved({t: 0.7})
            moved = sum(alg.evaluate(p1, V)[0] ** 2 for _, p1 in parts)
            if np.any(np.abs(moved - base) > 1e-9 * scale):
                remaining += 1
        if remaining != 1 and not (self.extended and remaining == 2):
            return None  # an equation in a single unknown (or two, for the quartic patterns) is of use
        known_sq = alg.R.zero
        unknown_sq = alg.R.zero
        for p0, p1 in parts:
            known_sq += p0 * p0
            unknown_sq += p1 * p1
        rhs = alg.nf(unknown_sq)
        lhs = alg.nf(known_sq)
        poly = rhs - lhs
        if not poly:
            return None
        toks = alg.tokens(poly)
        if len(toks & unknown) >= len(unknown):
            return None  # nothing eliminated
        entries = tuple((r, 4) for r in group)
        return Eq(poly, form, entries, "sum_of_squares", 10_000 + eqs[0].order, toks, lhs, rhs)

    def _pair_squares(self, eqs, known_tokens, compounds) -> list[Eq]:
        """Equations in one unknown from pairs of equations in two (i, j) of one form whose coefficient
        vectors in (c_i, s_i) are orthogonal with lengths in a constant ratio: squared and added with
        the weights that make c_i^2 + s_i^2 = 1 appear, they lose joint i (Pieper's elimination)."""
        key = ("pairsq", compounds, known_tokens)
        if key in self.cand_cache:
            return self.cand_cache[key]
        alg = self.alg
        groups: dict = {}
        for eq in eqs:
            U = eq.tokens - known_tokens
            if len(U) == 2 and all(isinstance(t, int) and self.revolute[t] for t in U):
                groups.setdefault((eq.form, frozenset(U)), []).append(eq)
        out = []
        for (form, U), members in sorted(groups.items(), key=lambda kv: (kv[0][0], sorted(kv[0][1]))):
            for i in sorted(U):
                ci, si = alg.index[f"c{i}"], alg.index[f"s{i}"]
                lin = []
                for eq in members:
                    parts = patterns._linear_part(alg, eq, ci, si, self.cand_cache)
                    if parts is not None:
                        lin.append((eq, parts))
                for (eq1, p1), (eq2, p2) in itertools.combinations(lin, 2):
                    sq = patterns.orthogonal_pair(alg, p1, p2)
                    if sq is None:
                        continue
                    lhs, rhs = sq
                    poly = alg.nf(lhs - rhs)
                    toks = alg.tokens(poly)
                    if not poly or i in toks:
                        continue
                    out.append(Eq(poly, form, eq1.entries + eq2.entries, "pair_squares",
                                  20_000 + min(eq1.order, eq2.order), toks, lhs, rhs))
                    self.squared_pairs.setdefault((i, eq1.form, eq1.entries, eq2.entries), (i, eq1, eq2))
        self.cand_cache[key] = out
        return out

    def _compound_candidates(self, pool, known_tokens, compounds):
        alg = self.alg
        out = []
        used_members = {m for c in compounds for m in c.members}
        for eq in pool:
            U = eq.tokens - known_tokens
            if len(U) < 2 or not all(isinstance(t, int) and self.revolute[t] for t in U):
                continue
            if U & used_members:
                continue
            members = tuple(sorted(U))
            signs = self._sum_signs(eq, members)
            if signs is not None:
                key = (members, tuple(signs))
                if key not in self.compound_slots:
                    if len(self.compound_slots) >= N_COMPOUND_SLOTS:
                        continue
                    slot = len(self.compound_slots)
                    self.compound_slots[key] = slot
                    alg.set_compound_samples(slot, members, tuple(signs))
                slot = self.compound_slots[key]
                subs = []
                for j in members[1:]:
                    subs += [(alg.gen[f"c{j}"], alg.R.one), (alg.gen[f"s{j}"], alg.R.zero)]
                j0 = members[0]
                subs += [(alg.gen[f"c{j0}"], alg.gen[f"_cx{slot}"]), (alg.gen[f"s{j0}"], alg.gen[f"_sx{slot}"])]
                poly = alg.nf(eq.poly.compose(subs))
                new = Eq(poly, eq.form, eq.entries, eq.kind, eq.order, alg.tokens(poly), eq.lhs, eq.rhs)
                out.append((Compound(slot, members, tuple(signs)), new))
        groups: dict = {}
        for comp, eq in out:
            groups.setdefault(comp, []).append(eq)
        cands = []
        for comp, eqs in groups.items():
            ci, si = alg.index[f"_cx{comp.slot}"], alg.index[f"_sx{comp.slot}"]
            cands += patterns.revolute_candidates(alg, comp.token, eqs, ci, si, compound=comp)
        return cands

    def _sum_signs(self, eq: Eq, members: tuple[int, ...]):
        """Signs sigma (sigma_1 = 1) such that eq depends on members only through sum(sigma_k theta_k)."""
        key = ("signs", id(eq), members)
        if key in self.cand_cache:
            return self.cand_cache[key]
        alg = self.alg
        base, scale = alg.evaluate(eq.poly)
        signs = [1]
        for j in members[1:]:
            for sg in (1, -1):
                # turning theta_first by +d and theta_j by -sg*d keeps the signed sum
                vals, _ = alg.evaluate(eq.poly, alg.moved({members[0]: 0.6, j: -sg * 0.6}))
                if np.all(np.abs(vals - base) <= 1e-9 * scale + 1e-300):
                    signs.append(sg)
                    break
            else:
                self.cand_cache[key] = None
                return None
        # confirm symbolically: the angular gradients are equal up to the signs
        grads = []
        for j in members:
            cj, sj = alg.gen[f"c{j}"], alg.gen[f"s{j}"]
            grads.append(alg.nf(-sj * eq.poly.diff(cj) + cj * eq.poly.diff(sj)))
        ok = all(g == sg * grads[0] for g, sg in zip(grads, signs))
        self.cand_cache[key] = tuple(signs) if ok else None
        return self.cand_cache[key]

    def candidates(self, known_tokens, compounds, ctx: _Ctx):
        if time.monotonic() > self.deadline:
            raise DerivationError(f"derivation of {self.robot.name} ran past its time limit of {self.time_limit:g} s")
        alg = self.alg
        pool = self._pool(compounds)
        eliminated = {c.eliminated for c in compounds}
        unknown = [j.index for j in self.robot.joints if j.index not in known_tokens and j.index not in eliminated]
        single: dict = {}
        for eq in pool:
            U = eq.tokens - known_tokens
            if len(U) == 1:
                single.setdefault(next(iter(U)), []).append(eq)
        sos = self._sos(compounds, known_tokens, pool)
        for eq in sos:
            U = eq.tokens - known_tokens
            if len(U) == 1:
                single.setdefault(next(iter(U)), []).append(eq)
        cands = []
        for t in unknown:
            eqs = single.get(t, [])
            if not eqs:
                continue
            if self.revolute[t]:
                cands += patterns.revolute_candidates(alg, t, eqs, alg.index[f"c{t}"], alg.index[f"s{t}"], cache=self.cand_cache)
            else:
                cands += patterns.prismatic_candidates(alg, t, eqs, alg.index[f"q{t}"])
        cands += self._compound_candidates(pool, known_tokens, compounds)
        for i, eq1, eq2 in (self.squared_pairs.values() if self.extended else ()):
            # once a quartic gave the other joint, the two equations it squared give joint i in one branch
            if i in unknown and (eq1.tokens | eq2.tokens) - known_tokens == {i}:
                ci, si = alg.index[f"c{i}"], alg.index[f"s{i}"]
                l1, l2 = (patterns._linear_part(alg, e, ci, si, self.cand_cache) for e in (eq1, eq2))
                if l1 is not None and l2 is not None:
                    cand = patterns.pair_candidate(alg, i, (eq1, *l1), (eq2, *l2))
                    if cand is not None:
                        cands.append(cand)
        if self.extended and not cands:
            # the search is stuck here: a quartic from a pair of equations in two unknowns, or from one
            # equation of degree 2 in one unknown
            quartic: dict = {}
            for eq in self._pair_squares(pool + sos, known_tokens, compounds):
                quartic.setdefault(next(iter(eq.tokens - known_tokens)), []).append(eq)
            for t in unknown:
                if self.revolute[t]:
                    eqs = single.get(t, []) + quartic.get(t, [])
                    cands += patterns.quartic_candidates(alg, t, eqs, alg.index[f"c{t}"], alg.index[f"s{t}"])
        return cands

    def _shares_factor(self, measure, forbidden) -> bool:
        """Does `measure` vanish wherever a forbidden measure does (shares an irreducible factor)?"""
        for f in forbidden:
            key = tuple(sorted(f.items()))
            if key not in self._factor_cache:
                self._factor_cache[key] = [g for g, _ in f.factor_list()[1] if self.alg.tokens(g)]
            for g in self._factor_cache[key]:
                if not (measure % g):
                    return True
        return False

    # ---------------------------------------------------------------------------- search
    def _apply(self, cand, known_tokens, compounds):
        """State after solving `cand`: known tokens, compounds, and sums of angles it completes."""
        known = set(known_tokens)
        comps = compounds
        if cand.compound is not None:
            comps = compounds + (cand.compound,)
            known.add(cand.compound.token)
        else:
            known.add(cand.token)
        return self._apply_known(known, comps)

    def _out_of_order(self, cand, known_tokens) -> int:
        """1 when a spherical-wrist joint is solved before every arm joint is known (not decoupled)."""
        wrist = self.structure.wrist
        if not wrist:
            return 0
        joints = cand.compound.members if cand.compound is not None else (cand.token,)
        return int(any(j in wrist for j in joints) and not all(a in known_tokens for a in self.structure.arm))

    def search(self, known_tokens: frozenset, compounds: tuple, ctx: _Ctx) -> Result | None:
        joints = {j.index for j in self.robot.joints}
        if joints <= known_tokens:
            return Result([], (1, 0, 0, 0))
        key = (known_tokens, compounds, ctx.key)
        if key in ctx.memo:
            return ctx.memo[key]
        ctx.memo[key] = None  # guards against cycles
        cands = self.candidates(known_tokens, compounds, ctx)
        best_per_token: dict = {}
        for c in sorted(cands, key=lambda c: (c.score, str(c.token))):
            tok = c.compound if c.compound is not None else c.token
            best_per_token.setdefault((tok, c.branches), c)
        ranked = sorted(best_per_token.values(), key=lambda c: (c.score, str(c.token)))
        if ctx.forbidden:
            # in a singular case, skip divisors that vanish with the measure that made it singular
            allowed = []
            for c in sorted(cands, key=lambda c: (c.score, str(c.token))):
                if len(allowed) >= BEAM:
                    break
                tok = (c.compound if c.compound is not None else c.token, c.branches)
                if any((x.compound if x.compound is not None else x.token, x.branches) == tok for x in allowed):
                    continue
                if c.measure_constant or not self._shares_factor(c.measure, ctx.forbidden):
                    allowed.append(c)
            ranked = allowed
        ranked = ranked[:BEAM]
        best = None
        for cand in ranked:
            self.steps_tried += 1
            known2, comps2, autos = self._apply(cand, known_tokens, compounds)
            sub = self.search(known2, comps2, ctx)
            if sub is None:
                continue
            b, ov, nc, cx = sub.cost
            cost = (b * cand.branches, ov + self._out_of_order(cand, known_tokens),
                    nc + (0 if cand.measure_constant else 1), cx + cand.complexity)
            if best is None or cost < best.cost:
                best = Result([("cand", cand)] + [("auto", a) for a in autos] + sub.steps, cost)
        ctx.memo[key] = best
        return best

    # ---------------------------------------------------------------------------- plan
    def derive(self) -> Plan:
        ctx = _Ctx()
        result = self.search(frozenset(), (), ctx)
        if result is None and not self.structure.redundant:
            # lower-degree polynomials before the general path: the quartic patterns
            self.progress("no plan from the closed-form patterns: trying the quartic patterns (Pieper's elimination)")
            self.extended = True
            ctx = _Ctx()
            result = self.search(frozenset(), (), ctx)
            if result is None:
                self.extended = False
        if result is None:
            if self.robot.n == 6 and not self.structure.redundant:
                if sum(j.revolute for j in self.robot.joints) >= 2:
                    return self._elimination_plan()
                raise DerivationError(self._unsolvable_message(ctx) + " The general elimination path needs at "
                                      "least two revolute joints.")
            raise DerivationError(self._unsolvable_message(ctx))
        self.progress(f"main branch found: {len(result.steps)} steps, up to {result.cost[0]} solutions "
                      f"({self.steps_tried} choices tried, {time.monotonic() - self.t0:.1f} s)")
        steps = self._to_steps(result.steps, frozenset(), (), ctx)
        plan = Plan(
            robot=self.robot,
            steps=tuple(steps),
            max_solutions=_count_max(list(steps)),
            needs_check=True,
            check_tol=1e-6,
            length_scale=self.alg.length_scale,
            fk=tuple(tuple(self.alg.to_expr(self.fk_matrix[i][j]) for j in range(4)) for i in range(3)),
            constants=tuple(sorted(self.alg.constants.items())),
            offsets=tuple(j.theta if j.revolute else j.d for j in self.robot.joints),
            derivation_seconds=time.monotonic() - self.t0,
            sample_parameters=tuple(sorted(self.alg.generic_values.items())),
            wrist=self.structure.describe(),
        )
        return plan

    def _elimination_plan(self) -> Plan:
        """The general 6R path: the Raghavan-Roth elimination gives three joints and the pair it
        eliminated linearly; the joint whose axis closed the loop follows from the pattern search."""
        self.progress("no closed form: deriving the general 6R elimination (Raghavan-Roth)")
        elim = derive_elimination(self.alg, self.progress)
        arr = elim.arrangement
        bound = (arr.univariate,) + arr.others + arr.pair
        ctx = _Ctx()
        rest = self.search(frozenset(bound), (), ctx)
        if rest is None:
            raise DerivationError(f"{self.robot.name}: internal error: q{arr.eliminated} does not follow from the "
                                  f"other five joints")
        step = Step(f"q{arr.univariate}", bound, "elimination", (), branches=elim.max_solutions,
                    elimination=elim, note=elim.report())
        steps = [step] + self._to_steps(rest.steps, frozenset(bound), (), ctx)
        self.progress(f"general path: {elim.report()} ({time.monotonic() - self.t0:.1f} s)")
        return Plan(
            robot=self.robot,
            steps=tuple(steps),
            max_solutions=min(_count_max(steps), elim.max_solutions),
            needs_check=True,
            check_tol=1e-6,
            length_scale=self.alg.length_scale,
            fk=tuple(tuple(self.alg.to_expr(self.fk_matrix[i][j]) for j in range(4)) for i in range(3)),
            constants=tuple(sorted(self.alg.constants.items())),
            offsets=tuple(j.theta if j.revolute else j.d for j in self.robot.joints),
            derivation_seconds=time.monotonic() - self.t0,
            sample_parameters=tuple(sorted(self.alg.generic_values.items())),
            wrist=self.structure.describe(),
        )

    def _unsolvable_message(self, ctx) -> str:
        solved = set()
        for (known, _, _), res in ctx.memo.items():
            solved |= {t for t in known if isinstance(t, int)}
        remaining = sorted({j.index for j in self.robot.joints} - solved) or [j.index for j in self.robot.joints]
        names = ", ".join(f"q{j}" for j in remaining)
        if self.structure.redundant:
            pairs = "; ".join(f"q{a} and q{b}" for a, b in self.structure.redundant)
            kind = "always move the tool the same way (coaxial revolute or parallel prismatic joints)"
            return (f"{self.robot.name}: no finite set of solutions: joints {pairs} {kind}, so only a combination "
                    f"of them is determined by the pose (a redundant arm); joints {names} remain unsolved.")
        wrist = ""
        if self.structure.wrist:
            wrist = (f" The wrist ({', '.join(f'q{j}' for j in self.structure.wrist)}) is spherical, but the wrist-centre "
                     f"equations of {', '.join(f'q{j}' for j in self.structure.arm)} need a higher-degree polynomial.")
        return (f"{self.robot.name}: no closed-form solution found; joints {names} remain unsolved: no equation of the "
                f"pool (entries of the {len(self.form_matrices)} forms A_k^-1..A_1^-1 T A_n^-1..A_(m+1)^-1 = A_(k+1)..A_m, "
                f"their sums of squares, or sums of parallel-axis angles) isolates one of them."
                + (" The general elimination path (Raghavan-Roth) is for arms with six joints." if self.robot.n != 6 else "")
                + wrist)

    def _to_steps(self, raw, known, compounds, ctx: _Ctx) -> list[Step]:
        """Convert search results into plan steps, deriving singular cases along the way."""
        out: list[Step] = []
        for idx, (kind, obj) in enumerate(raw):
            if kind == "auto":
                out.append(self._auto_step(obj))
                continue
            cand = obj
            singular = None
            if not cand.measure_constant and ctx.depth < MAX_SINGULAR_DEPTH:
                singular = self._singular_case(cand, known, compounds, ctx)
            out.append(self._cand_step(cand, singular))
            known, compounds, _ = self._apply(cand, known, compounds)
        return out

    def _singular_case(self, cand, known, compounds, ctx: _Ctx) -> Singular | None:
        """The variable of `cand` is free where its measure vanishes: hold it and derive the rest again.

        A joint is held at q = 0 (mid-limits when 0 is outside them); a sum of angles at 0.
        """
        sub_ctx = _Ctx(forbidden=ctx.forbidden + (cand.measure,), depth=ctx.depth + 1, memo=ctx.memo)
        if cand.compound is not None:
            comp = cand.compound
            j, q_free = comp.members[0], 0.0
            known2, compounds2, autos = self._apply(cand, known, compounds)
            free_step = Step("phi" + "".join(map(str, comp.members)), comp.members, "fixed",
                             (("c", sp.Integer(1)), ("s", sp.Integer(0))), signs=comp.signs,
                             note=f"phi{''.join(map(str, comp.members))} = 0 (free)")
        else:
            j = cand.token
            joint = self.robot.joints[j - 1]
            q_free = 0.0
            if joint.limits is not None and not joint.limits[0] <= 0.0 <= joint.limits[1]:
                q_free = 0.5 * (joint.limits[0] + joint.limits[1])
            compounds2 = compounds
            known2, _, autos = self._apply_known(frozenset(known | {j}), compounds)
            free_step = self._free_step(j, q_free)
        res = self.search(known2, compounds2, sub_ctx)
        if res is None:
            self.progress(f"  {free_step.var}: no derivation for its singular case; that case returns no solution")
            return None
        rest = [free_step] + [self._auto_step(a) for a in autos] + self._to_steps(res.steps, known2, compounds2, sub_ctx)
        family = _family(free_step, rest)
        tol = self._tol(cand.measure, SINGULAR_REL)
        inconsistent = None
        if cand.method in ("acos_bsin", "cos", "sin"):
            inconsistent = self.alg.to_expr(dict(cand.inputs)["e"])
        measure = self._expr(cand.measure)
        return Singular(measure, tol, j, q_free, family, tuple(rest), inconsistent, free_step.var,
                        self._free_values(cand, q_free))

    def _free_values(self, cand, q_free: float) -> tuple[float, ...]:
        """Values to try for a free variable: the documented one first, then a spread over its range."""
        if cand.compound is None and not self.revolute[cand.token]:
            joint = self.robot.joints[cand.token - 1]
            lo, hi = joint.limits if joint.limits is not None else (-self.alg.length_scale, self.alg.length_scale)
            return tuple(dict.fromkeys([q_free, lo + 0.25 * (hi - lo), lo + 0.75 * (hi - lo), lo, hi]))
        values = [q_free + k * math.pi / 4 for k in (0, 2, -2, 4, 1, -1, 3, -3)]
        if cand.compound is None:
            joint = self.robot.joints[cand.token - 1]
            if joint.limits is not None:
                lo, hi = joint.limits
                wrapped = []
                for v in values + [lo + 0.25 * (hi - lo), lo + 0.75 * (hi - lo)]:
                    for shift in (0.0, 2 * math.pi, -2 * math.pi):
                        if lo <= v + shift <= hi:
                            wrapped.append(v + shift)
                            break
                values = wrapped or [q_free]
        values = [math.remainder(v, 2 * math.pi) if abs(v) > math.pi else v for v in values]
        return tuple(dict.fromkeys(round(v, 12) for v in values))

    def _apply_known(self, known, compounds):
        """Mark eliminated members of sums of angles known once their other members are."""
        autos = []
        known = set(known)
        changed = True
        while changed:
            changed = False
            for comp in compounds:
                m = comp.eliminated
                if m not in known and all(x in known for x in comp.members[:-1]):
                    known.add(m)
                    autos.append(comp)
                    changed = True
        return frozenset(known), compounds, autos

    def _tol(self, poly, rel) -> float:
        vals, _ = self.alg.evaluate(poly)
        typical = float(np.median(np.abs(vals))) or 1.0
        return float(10.0 ** math.floor(math.log10(rel * typical)))

    def _rename(self) -> dict[str, str]:
        out = {}
        for (members, signs), slot in self.compound_slots.items():
            name = "".join(str(m) for m in members)
            out[f"_cx{slot}"] = f"c{name}"
            out[f"_sx{slot}"] = f"s{name}"
        return out

    def _expr(self, poly) -> sp.Expr:
        return self.alg.to_expr(poly, self._rename())

    def _equation(self, eq: Eq) -> Equation:
        lhs = self._expr(eq.lhs) if eq.lhs is not None else sp.Integer(0)
        rhs = self._expr(eq.rhs) if eq.rhs is not None else sp.Integer(0)
        return Equation(eq.form, eq.entries, eq.kind, lhs, rhs)

    def _cand_step(self, cand, singular) -> Step:
        inputs = tuple((k, self._expr(v)) for k, v in cand.inputs)
        if cand.compound is not None:
            comp = cand.compound
            var, joints, signs = "phi" + "".join(map(str, comp.members)), comp.members, comp.signs
        else:
            var, joints, signs = f"q{cand.token}", (cand.token,), ()
        measure = self._expr(cand.measure) if cand.measure is not None and not cand.measure_constant else None
        if cand.measure is not None and cand.measure_constant and cand.method == "pair":
            measure = self._expr(cand.measure)  # a constant: its sign orients the atan2
        tol = self._tol(cand.measure, SINGULAR_REL) if cand.measure is not None else 0.0
        guard = self._expr(cand.guard) if cand.guard is not None else None
        if cand.method == "quadratic":
            measure = None
        sign = 0
        if cand.measure is not None:
            vals, _ = self.alg.evaluate(cand.measure)
            sign = 1 if np.all(vals > 0) else (-1 if np.all(vals < 0) else 0)
        return Step(var, joints, cand.method, inputs, tuple(self._equation(e) for e in cand.eqs), signs,
                    cand.branches, guard, measure, tol, singular, measure_sign=sign)

    def _auto_step(self, comp: Compound) -> Step:
        c, s = self._eliminated_cs(comp)
        m = comp.eliminated
        # theta_m = sign_m (phi - sum_k sign_k theta_k): each known member enters with the opposite sign
        others = " ".join(f"{'-' if sg > 0 else '+'} theta{j}" for j, sg in zip(comp.members[:-1], comp.signs[:-1]))
        note = f"theta{m} = {'' if comp.signs[-1] > 0 else '-'}(phi{''.join(map(str, comp.members))} {others})"
        return Step(f"q{m}", (m,), "sum_of_angles", (("c", self._expr(c)), ("s", self._expr(s))),
                    signs=comp.signs, note=note)

    def _free_step(self, j: int, q_free: float) -> Step:
        joint = self.robot.joints[j - 1]
        qv = sp.Float(q_free) if q_free else sp.Integer(0)
        if joint.revolute:
            theta = joint.theta + qv
            return Step(f"q{j}", (j,), "fixed", (("c", sp.cos(theta)), ("s", sp.sin(theta))), note=f"q{j} = {q_free:g} (free)")
        return Step(f"q{j}", (j,), "fixed_prismatic", (("value", qv),), note=f"q{j} = {q_free:g} (free)")


def _count_max(steps) -> int:
    """Most solutions the steps can produce: the regular path, or a singular case replacing it."""
    if not steps:
        return 1
    st = steps[0]
    regular = st.branches * _count_max(steps[1:])
    return regular if st.singular is None else max(regular, _count_max(list(st.singular.rest)))


def _family(free: Step, rest: list[Step]) -> tuple[int, ...]:
    """Joints whose steps depend (transitively) on the free choice."""
    depends = set(free.joints) if not free.is_compound else set()
    names = {free.cos_name, free.sin_name} | {f"q{j}" for j in free.joints if not free.is_compound}
    for st in rest[1:]:
        syms = set()
        for _, e in st.inputs:
            syms |= {str(s) for s in e.free_symbols}
        if syms & names:
            depends |= set(st.joints)
            for j in st.joints:
                names |= {f"c{j}", f"s{j}", f"q{j}"}
            if st.is_compound:
                names |= {st.cos_name, st.sin_name}
    return tuple(sorted(depends))


def derive(robot: Robot, time_limit: float = 120.0, progress=None) -> Plan:
    """Derive the closed-form IK solution plan of `robot`.

    Raises:
        DerivationError: when no closed form is found or the time limit runs out.
    """
    return Deriver(robot, time_limit, progress).derive()
