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

import dataclasses
import itertools
import math
import time
from dataclasses import dataclass, field

import numpy as np
import sympy as sp
from sympy.polys.rings import PolyElement

from . import patterns
from .algebra import N_COMPOUND_SLOTS, POSE_NAMES, Algebra
from . import elimination
from .elimination import derive_elimination
from .errors import DerivationError, DerivationTimeout, RobotFileError
from .kinematics import inverse4, matmul4
from .plan import Equation, Plan, Singular, Step
from .robot import MAX_JOINTS, Robot, name_lengths
from .structure import analyse
from .task import VECTOR_TASKS, analyse_task, entry_name, task_rank

BEAM = 4
MAX_GENERAL_CHOICES = 36  # choices of free joints the general path tries (a 7R: 7; 8 joints with 2 free: 28)
FINAL_SEARCH_SECONDS = 60.0  # least time the search for the joint that closes the general path's loop gets (a short one)
MAX_SINGULAR_DEPTH = 3
SOS_MAX_TERMS = 1_000_000  # sums of squares are skipped beyond this many products of terms (a long chain
# without structure: random 7R twists give tens of millions, where the squares take minutes and gigabytes; the
# largest in the test arms, a random 6R, is 1.7e5)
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
    combo: tuple | None = None  # vector tasks: (d, mu) for the point minus mu times direction column d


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
        robot = name_lengths(robot)  # numeric lengths become the textbook's a_i, d_i (with their values)
        self.robot = robot
        self.deadline = time.monotonic() + time_limit
        self.time_limit = time_limit
        self.progress = progress or (lambda msg: None)
        self.t0 = time.monotonic()
        self.progress(f"building the DH product and the equation pool for {robot.name} ({robot.n} joints)")
        self.revolute = {j.index: j.revolute for j in robot.joints}
        self.alg = Algebra(robot, vector_task=robot.task in VECTOR_TASKS)
        self.task = analyse_task(robot, self.alg.generic_values, redundant=True)  # derive() checks redundancy
        if self.task.kind != "pose":
            self.progress(f"task {self.task.kind}: {self.task.dims} dimensions, the target entries "
                          + ", ".join(entry_name(r, c) for r, c in self.task.entries))
        self.base_pool = self._build_pool()
        self.progress(f"equation pool: {len(self.base_pool)} non-trivial equations from {robot.n * (robot.n + 1) // 2} forms")
        self.pool_cache: dict = {(): self.base_pool}
        self.sos_cache: dict = {}
        self.compound_slots: dict = {}
        self.structure = analyse(robot, self.alg.generic_values)
        if self.structure.wrist:
            self.progress("spherical wrist: " + self.structure.describe())
        self.steps_tried = 0
        self.extended = False  # the quartic patterns, tried only when the search without them fails
        self.squared_pairs: dict = {}  # (joint i, ...) -> (i, E1, E2): the equations a quartic squared, for i
        self._factor_cache: dict = {}
        self.cand_cache: dict = {}
        self.general_free = False  # the general 6R path with free joints (when no choice has a closed form)

    # ---------------------------------------------------------------------------- pool
    def _build_pool(self) -> list[Eq]:
        alg = self.alg
        pool, seen = [], set()
        order = 0
        self.fk_matrix = None
        self.form_matrices = {}
        unknown = [alg.index[name] for name in POSE_NAMES if name not in self.task.given]

        def add(E, form, entry, lhs, rhs, combo=None, kind="entry"):
            if not E:
                return
            key = tuple(sorted(E.items()))
            neg = tuple(sorted((-E).items()))
            if key in seen or neg in seen:
                return
            if unknown and any(m[i] for m in E.itermonoms() for i in unknown):
                return  # reads a part of the target that the task does not give
            seen.add(key)
            toks = alg.tokens(E)
            if toks:
                pool.append(Eq(E, form, (entry,), kind, order, toks, lhs, rhs, combo))

        for (k, m), L, R in alg.forms():
            self.form_matrices[(k, m)] = (L, R)
            if (k, m) == (0, self.robot.n):
                self.fk_matrix = R
            if not self.task.matrix:
                continue
            for i in range(3):
                for j in range(4):
                    order += 1
                    add(L[i][j] - R[i][j], (k, m), (i + 1, j + 1), L[i][j], R[i][j])
        if self.task.kind == "pose":
            for (k, m), L, R, mu, first in self._inverse_forms():
                for i in range(3):
                    order += 1
                    add(alg.nf(L[i] - R[i]), (k, m), (i + 1, 4), L[i], R[i], (3, mu), kind="inverse")
        if self.task.matrix:
            return pool
        forms = list(alg.vector_forms(self.task.columns))
        combos = self._combinations(forms)
        for (k, m), L, R in forms:
            for c in self.task.columns:
                for i in range(3):
                    order += 1
                    add(L[c][i] - R[c][i], (k, m), (i + 1, c), L[c][i], R[c][i])
            for d, mu, first in combos:
                if k >= first:
                    continue  # the point combination only helps while the joints it cancels are on the right
                for i in range(3):
                    order += 1
                    lhs, rhs = L[4][i] - mu * L[d][i], R[4][i] - mu * R[d][i]
                    add(alg.nf(lhs - rhs), (k, m), (i + 1, 4), lhs, rhs, (d, mu))
        return pool

    def _inverse_forms(self):
        """Points fixed to the base on the first joints' axes (a spherical shoulder: the axes of joints 1..j
        meet): with s such a point, given in frame k on its z axis, every form (k, m) gives
        (A_{k+1}..A_m)^-1 s = A_{m+1}..A_n T^-1 (A_1..A_k s), whose right side no longer holds joints 1..k.

        Yields ((k, m), left, right, mu, first): the 4-vectors R^-1 s and L^-1 s (L the form's left side),
        mu for s = e4 - mu e3, and the last joint the point cancels.
        """
        alg = self.alg
        n = self.robot.n
        links = alg.links
        prefix = [None] * (n + 1)  # A_1..A_k
        for k in range(1, n + 1):
            prefix[k] = links[0] if k == 1 else matmul4(prefix[k - 1], links[k - 1])
        points = []
        for k in range(1, n):
            P = [prefix[k][i][3] for i in range(3)]
            D = [prefix[k][i][2] for i in range(3)]
            gens = [alg.index["c1"], alg.index["s1"]] if self.revolute[1] else [alg.index["q1"]]
            mu = _cancelling_factor(alg, P, D, gens, zero=True)
            if mu is None:
                continue
            point = tuple(alg.nf(p - mu * d) for p, d in zip(P, D))  # the point in the base frame
            if point not in [pt for _, _, pt in points]:
                points.append((k, mu, point))
        if not points:
            return
        Tinv = inverse4(alg.T)
        suffix = {n: None}  # A_{m+1}..A_n
        for m in range(n - 1, -1, -1):
            suffix[m] = links[m] if suffix[m + 1] is None else matmul4(links[m], suffix[m + 1])

        def apply(M, v):
            return [M[i][0] * v[0] + M[i][1] * v[1] + M[i][2] * v[2] + M[i][3] * v[3] for i in range(4)]

        for k, mu, _ in points:
            s_k = [alg.R.zero, alg.R.zero, -mu, alg.R.one]
            base_point = apply(prefix[k], s_k)  # free of joint 1 (and of whatever else cancels)
            for m in range(k + 1, n + 1):
                left = apply(Tinv, base_point)
                if suffix[m] is not None:
                    left = apply(suffix[m], left)
                right = s_k
                for j in range(k + 1, m + 1):  # A_m^-1 .. A_{k+1}^-1 s_k: apply A_{k+1}^-1 first
                    right = apply(inverse4(links[j - 1]), right)
                yield (k, m), [alg.nf(x) for x in left], [alg.nf(x) for x in right], mu, k

    def _combinations(self, forms) -> list[tuple[int, PolyElement, int]]:
        """Points p - mu u of the target (p: the tool origin, u: a target direction) whose image in the
        arm no longer moves with the last joints: (direction column, mu, first joint cancelled).

        A_m..A_n tool (e4 - mu e_d) is free of joint m when the point tool (e4 - mu e_d) lies on joint
        m's axis, seen from frame m (e.g. the wrist centre on the tool z axis); mu follows exactly from
        the coefficients of cos/sin of joint m.
        """
        alg = self.alg
        n = self.robot.n
        right = {k: R for (k, _), _, R in forms}
        out = []
        if 4 not in self.task.columns:
            return out
        for d in self.task.columns:
            if d == 4:
                continue
            seen = []
            for m in range(n, 0, -1):
                gens = [alg.index[f"c{m}"], alg.index[f"s{m}"]] if self.revolute[m] else [alg.index[f"q{m}"]]
                mu = _cancelling_factor(alg, right[m - 1][4][:3], right[m - 1][d][:3], gens)
                if mu is not None and mu not in seen:
                    seen.append(mu)
                    out.append((d, mu, m))
        return out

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
            out.append(Eq(poly, eq.form, eq.entries, eq.kind, eq.order, alg.tokens(poly), eq.lhs, eq.rhs, eq.combo))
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
                combo = None if eq.combo is None else (eq.combo[0], str(eq.combo[1].as_expr()))
                by_form.setdefault((eq.form, combo), {})[eq.entries[0][0]] = eq
        out = []
        groups = [(1, 2), (1, 3), (2, 3), (1, 2, 3)]
        for form, rows in by_form.items():
            for group in groups:
                if not all(r in rows for r in group):
                    continue
                self._check_time()  # (one group's squares of a long chain can take seconds)
                eqs = [rows[r] for r in group]
                toks = frozenset().union(*(e.tokens for e in eqs))
                unknown = toks - known_tokens
                if len(unknown) < 2:
                    continue
                key = (compounds, form, group, unknown, self.extended)
                if key not in self.sos_cache:
                    # the sides' own squares need the equations as derived (no sum of angles substituted)
                    self.sos_cache[key] = self._sos_one(eqs, unknown, form, group, whole=not compounds)
                if self.sos_cache[key] is not None:
                    out.append(self.sos_cache[key])
        return out

    def _sos_sides(self, eqs, unknown, form, group):
        """|L|^2 = |R|^2 over the rows of a form, each side's square reduced on its own: the rotations on
        both sides drop out (e.g. the distance from a spherical shoulder to a wrist point, where the
        target side still turns with joint 1)."""
        alg = self.alg
        if any(e.lhs is None or e.rhs is None for e in eqs):
            return None
        key = ("sides", form, group)  # the squares do not depend on what is known (every choice of free joints)
        if key not in self.sos_cache and max(sum(len(e.lhs.terms()) ** 2 for e in eqs),
                                             sum(len(e.rhs.terms()) ** 2 for e in eqs)) > SOS_MAX_TERMS:
            self.sos_cache[key] = (None, None, None, frozenset())
        if key not in self.sos_cache:
            lhs = alg.nf(sum((e.lhs * e.lhs for e in eqs), alg.R.zero))
            rhs = alg.nf(sum((e.rhs * e.rhs for e in eqs), alg.R.zero))
            poly = rhs - lhs
            self.sos_cache[key] = (lhs, rhs, poly, alg.tokens(poly) if poly else frozenset())
        lhs, rhs, poly, toks = self.sos_cache[key]
        if not poly:
            return None
        if len(toks & unknown) != 1:
            return None
        entries = tuple((r, 4) for r in group)
        return Eq(poly, eqs[0].form, entries, "sum_of_squares", 20_000 + eqs[0].order, toks, lhs, rhs, eqs[0].combo)

    def _sos_one(self, eqs, unknown, form, group, whole=False):
        alg = self.alg
        if sum(len(eq.poly.terms()) ** 2 for eq in eqs) > SOS_MAX_TERMS:
            return None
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
            # an equation in a single unknown (or two, for the quartic patterns) is of use; else the
            # two sides squared on their own may still be
            return self._sos_sides(eqs, unknown, form, group) if whole else None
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
        return Eq(poly, eqs[0].form, entries, "sum_of_squares", 10_000 + eqs[0].order, toks, lhs, rhs, eqs[0].combo)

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
                new = Eq(poly, eq.form, eq.entries, eq.kind, eq.order, alg.tokens(poly), eq.lhs, eq.rhs, eq.combo)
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

    def _check_time(self) -> None:
        if time.monotonic() > self.deadline:
            raise DerivationTimeout(f"derivation of {self.robot.name} ran past its time limit of {self.time_limit:g} s")

    def candidates(self, known_tokens, compounds, ctx: _Ctx):
        self._check_time()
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
        free = frozenset(self.robot.free)  # free joints are known from the start: runtime inputs
        if (self.task.kind == "pose" and not self.robot.free and self.robot.n >= 6 and self.structure.rank < 6
                and not self.structure.redundant):
            raise DerivationError(
                f"{self.robot.name}: degenerate for a pose task: at every configuration its joints move the tool in "
                f"only {self.structure.rank} independent ways (the Jacobian has rank {self.structure.rank} < 6), so "
                f"the reachable poses form a {self.structure.rank}-dimensional set and each has a self-motion"
                + (f" (parallel axes: {', '.join('q' + '/q'.join(map(str, g)) for g in self.structure.parallel)})"
                   if self.structure.parallel else "") + ".")
        if not self.robot.free and self.general_applies() and not self.structure.special:
            # no two consecutive axes meet or are parallel (a random 6R): no pattern decouples any joint, and the
            # closed-form search would spend minutes proving it
            self.progress("no two consecutive axes meet or are parallel: no closed form, the general 6R path")
            return self._elimination_plan()
        try:
            result = self.search(free, (), ctx)
            if result is None and not self.structure.redundant:
                # lower-degree polynomials before the general path: the quartic patterns
                self.progress("no plan from the closed-form patterns: trying the quartic patterns (Pieper's "
                              "elimination)")
                self.extended = True
                ctx = _Ctx()
                result = self.search(free, (), ctx)
                if result is None:
                    self.extended = False
        except DerivationTimeout as timeout:
            # the general path does not depend on the search: on a slow or busy machine an arm it takes is not
            # refused for the time the search took (where it is degenerate, the time limit is the error)
            if not (self._general_takes() and self._loop_revolutes() >= 2):
                raise
            self.progress(f"the closed-form search ran past the time limit of {self.time_limit:g} s: the general path")
            self.extended = False
            try:
                return self._elimination_plan()
            except DerivationError:
                raise timeout from None
        if result is None:
            if self._general_takes():
                if self._loop_revolutes() >= 2:
                    return self._elimination_plan()
                raise DerivationError(self._unsolvable_message(ctx) + " The general elimination path needs at "
                                      "least two revolute joints.")
            raise DerivationError(self._unsolvable_message(ctx))
        self.progress(f"main branch found: {len(result.steps)} steps, up to {result.cost[0]} solutions "
                      f"({self.steps_tried} choices tried, {time.monotonic() - self.t0:.1f} s)")
        steps = self._free_steps() + self._to_steps(result.steps, free, (), ctx)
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
            task=self.task,
        )
        return plan

    def _general_takes(self) -> bool:
        """Whether the general path takes this arm when the closed-form search finds nothing: it applies, and any
        free joints are its own choice (general_free) or there are none."""
        return self.general_applies() and (not self.robot.free or self.general_free)

    def _loop_revolutes(self) -> int:
        """The revolute joints among those that are not free (the general path needs two)."""
        return sum(j.revolute for j in self.robot.joints if j.index not in self.robot.free)

    def general_applies(self) -> bool:
        """Whether the general 6R path can take this arm: a pose task, six joints that are not free."""
        return self.robot.n - len(self.robot.free) == 6 and not self.structure.redundant and self.task.kind == "pose"

    def _elimination_plan(self, trials: list | None = None) -> Plan:
        """The general 6R path: the Raghavan-Roth elimination gives three joints and the pair it
        eliminated linearly; the joint whose axis closed the loop follows from the pattern search.
        Free joints are runtime inputs whose screws are part of fixed links of the loop (`trials`: the
        arrangements already tried by `choose_free`).

        A URDF model that snapping changed (robot.exact set) and that has no closed form either gets the general
        path on the URDF's own numbers instead: exact without a polish (the snapped model's solutions, polished
        onto the exact chain, were lost near singular configurations), and derived once, not for both models."""
        if self.robot.exact is not None:
            self.progress("the snapped model has no closed form either: the general path on the URDF's unsnapped model")
            exact = dataclasses.replace(self.robot.exact, free=self.robot.free, swivel=self.robot.swivel,
                                        task=self.robot.task)
            return derive_general(exact, self.time_limit, self.progress)
        free = tuple(self.robot.free)
        self.progress("no closed form: deriving the general 6R elimination (Raghavan-Roth)"
                      + (f" with {', '.join(f'q{j}' for j in free)} free" if free else ""))
        elim = derive_elimination(self.alg, self.progress, free=free, trials=trials)
        # the joint that closes the loop follows from the five others: a short search, given its own time (the
        # elimination before it is a fixed amount of numeric work, whatever the machine's speed or load)
        self.deadline = time.monotonic() + max(self.time_limit, FINAL_SEARCH_SECONDS)
        arr = elim.arrangement
        bound = (arr.univariate,) + arr.others + arr.pair
        known = frozenset(bound) | frozenset(free)
        ctx = _Ctx()
        rest = self.search(known, (), ctx)
        if rest is None:
            raise DerivationError(f"{self.robot.name}: internal error: q{arr.eliminated} does not follow from the "
                                  f"other five joints")
        step = Step(f"q{arr.univariate}", bound, "elimination", (), branches=elim.max_solutions,
                    elimination=elim, note=elim.report())
        steps = self._free_steps() + [step] + self._to_steps(rest.steps, known, (), ctx)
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
            task=self.task,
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
        if self.task.kind != "pose" and not self.robot.free:
            rank, still = task_rank(self.robot, self.task, self.alg.generic_values)
            if rank < self.task.dims:
                what = "" if not still else (f"; {', '.join(f'q{j}' for j in still)} move{'s' if len(still) == 1 else ''} "
                                             f"none of the task's quantities (a revolute axis through the tool point "
                                             f"of a position task)")
                return (f"{self.robot.name}: degenerate for a {self.task.kind} task: at every configuration its joints "
                        f"move the target's {self.task.dims} quantities in only {rank} independent ways (the task "
                        f"Jacobian has rank {rank} < {self.task.dims}), so the reachable targets form a "
                        f"{rank}-dimensional set{what}.")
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
        measure = self._expr(self.alg.fewest_terms(cand.measure))
        return Singular(measure, tol, j, q_free, family, tuple(rest), inconsistent, free_step.var,
                        self._free_values(cand, q_free))

    def _free_values(self, cand, q_free: float) -> tuple[float, ...]:
        """Values to try for a free variable: the documented one first, then a spread over its range."""
        if cand.compound is None and not self.revolute[cand.token]:
            joint = self.robot.joints[cand.token - 1]
            lo, hi = joint.limits if joint.limits is not None else (-self.alg.length_scale, self.alg.length_scale)
            return tuple(dict.fromkeys([q_free, lo + 0.25 * (hi - lo), lo + 0.75 * (hi - lo), lo, hi]))
        # quarter turns, eighths, then the twelfths between them (a family whose other joints meet their
        # limits on a short arc only)
        values = [q_free + k * math.pi / 12 for k in (0, 6, -6, 12, 3, -3, 9, -9, 1, -1, 2, -2, 4, -4, 5, -5,
                                                       7, -7, 8, -8, 10, -10, 11, -11)]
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
        combo = None if eq.combo is None else (eq.combo[0], self._expr(eq.combo[1]))
        return Equation(eq.form, eq.entries, eq.kind, lhs, rhs, combo)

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

    def _free_steps(self) -> list[Step]:
        """The free joints' values, runtime inputs _fr0, _fr1, ... in the order of robot.free."""
        out = []
        for k, j in enumerate(self.robot.free):
            joint = self.robot.joints[j - 1]
            v = sp.Symbol(f"_fr{k}", real=True)
            if joint.revolute:
                out.append(Step(f"q{j}", (j,), "free", (("c", sp.cos(joint.theta + v)), ("s", sp.sin(joint.theta + v))),
                                note=f"q{j} is free: the solver's input free[{k}]"))
            else:
                out.append(Step(f"q{j}", (j,), "free_prismatic", (("value", v),),
                                note=f"q{j} is free: the solver's input free[{k}]"))
        return out

    def _free_step(self, j: int, q_free: float) -> Step:
        joint = self.robot.joints[j - 1]
        qv = sp.Float(q_free) if q_free else sp.Integer(0)
        if joint.revolute:
            theta = joint.theta + qv
            return Step(f"q{j}", (j,), "fixed", (("c", sp.cos(theta)), ("s", sp.sin(theta))), note=f"q{j} = {q_free:g} (free)")
        return Step(f"q{j}", (j,), "fixed_prismatic", (("value", qv),), note=f"q{j} = {q_free:g} (free)")


def _cancelling_factor(alg, P: list, D: list, gens: list[int], zero: bool = False) -> PolyElement | None:
    """The nonzero mu (or zero too, with `zero`), free of joints, for which P - mu D does not depend on
    the generators `gens` (componentwise), or None."""
    mu = alg.R.zero if zero and not any(_split_by(p, gens) for p in P) else None
    for p, d in zip(P, D):
        parts_p, parts_d = _split_by(p, gens), _split_by(d, gens)
        if any(k not in parts_d for k in parts_p):
            return None
        for key, dk in parts_d.items():
            q, r = parts_p.get(key, alg.R.zero).div(dk)
            if r or alg.tokens(q) or (mu is not None and q != mu):
                return None
            mu = q
    return mu if mu or (zero and mu is not None) else None


def _split_by(p: PolyElement, gens: list[int]) -> dict:
    """p = sum_k p_k g_k over the monomials g_k of the generators `gens` that appear: {exponents: p_k}
    without the constant part (exponents all 0)."""
    parts: dict = {}
    for monom, coeff in p.items():
        key = tuple(monom[i] for i in gens)
        if not any(key):
            continue
        rest = list(monom)
        for i in gens:
            rest[i] = 0
        parts.setdefault(key, {})[tuple(rest)] = coeff
    return {k: p.ring.from_dict(v) for k, v in parts.items()}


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

    An arm with more joints than its task has dimensions needs free joints (runtime inputs): those of
    robot.free, or, without them, the choice whose plan is cheapest (see `choose_free`).

    Raises:
        DerivationError: when no closed form is found or the time limit runs out.
        RobotFileError: the free joints given leave the arm redundant (or a better choice exists when
            theirs has no closed form: the message names it).
    """
    progress = progress or (lambda msg: None)
    if robot.swivel:
        from .swivel import derive_swivel

        return derive_swivel(robot, time_limit, progress)
    dims = task_dimensions(robot)
    extra = robot.n - len(robot.free) - dims
    if extra > 0 and robot.free:
        raise RobotFileError(robot.source, "free", f"{robot.name} has {robot.n} joints for a {dims}-dimensional task: "
                             f"{robot.n - dims} free joints are needed, {len(robot.free)} given")
    if extra > 0:
        return choose_free(robot, dims, time_limit, progress)
    if robot.free:
        deriver = Deriver(robot, time_limit, progress)
        try:
            return deriver.derive()
        except DerivationError as exc:
            try:
                better = choose_free(dataclasses.replace(robot, free=()), dims, time_limit, lambda msg: None,
                                     general=False)
            except (DerivationError, RobotFileError):
                if not deriver.general_applies():
                    raise exc from None
                # no choice has a closed form: the general path with the user's free joints
                deriver.general_free = True
                return deriver._elimination_plan()  # (it gives its last search its own time)
            names = ", ".join(f"q{j}" for j in better.robot.free)
            raise RobotFileError(robot.source, "free", f"holding {', '.join(f'q{j}' for j in robot.free)} free leaves "
                                 f"no closed form; free: [{', '.join(map(str, better.robot.free))}] ({names}) "
                                 f"gives one with up to {better.max_solutions} solutions") from None
    if robot.n > MAX_JOINTS:
        raise DerivationError(f"{robot.source}: {robot.name} has {robot.n} joints; more than {MAX_JOINTS} "
                              f"needs free joints")
    return Deriver(robot, time_limit, progress).derive()


def derive_general(robot: Robot, time_limit: float = 120.0, progress=None) -> Plan:
    """The general 6R path for this robot (with its free joints, if any) without the closed-form search: for a
    URDF's unsnapped model once the snapped one was found to have no closed form either."""
    deriver = Deriver(robot, time_limit, progress)
    deriver.general_free = bool(robot.free)
    return deriver._elimination_plan()


def task_dimensions(robot: Robot) -> int:
    """The dimension of the robot's task (6 for a pose, 2 for a planar arm's position, ...)."""
    from .task import analyse_task

    return analyse_task(dataclasses.replace(robot, free=()), Algebra(robot).generic_values, redundant=True).dims


def _plan_cost(plan: Plan) -> tuple:
    """Fewest solutions, then fewest divisions by quantities that can vanish, then the shortest plan."""
    singular = sum(1 for st in plan.steps if st.singular is not None)
    size = sum(len(str(e)) for st in plan.steps for _, e in st.inputs)
    return (plan.max_solutions, singular, size)


def choose_free(robot: Robot, dims: int, time_limit: float, progress, general: bool = True) -> Plan:
    """The free joints of a redundant arm: every set of n - dims joints is tried, the cheapest plan wins
    (fewest solutions per free value, fewest singular cases, the shortest formulas). When none leaves a
    closed form and the task is a pose, the general 6R path takes the choice whose arrangement of the
    elimination is best conditioned (unless `general` is False)."""
    k = robot.n - dims
    t_start = time.monotonic()
    deadline = t_start + time_limit
    tried, plans = [], []
    # one equation pool for every choice: only the joints known from the start differ
    deriver = Deriver(dataclasses.replace(robot, free=()), time_limit, lambda msg: None)
    for free in itertools.combinations(range(1, robot.n + 1), k):
        left = deadline - time.monotonic()
        if left <= 0:
            break
        deriver.robot = dataclasses.replace(name_lengths(robot), free=free)
        deriver.t0 = time.monotonic()
        deriver.deadline = deriver.t0 + min(left, max(20.0, time_limit / 4))
        try:
            plan = deriver.derive()
        except DerivationError:
            tried.append((free, None))
            continue
        tried.append((free, plan))
        plans.append(plan)
    total = math.comb(robot.n, k)
    if not plans and general and dims == 6:
        # every choice is tried on the general path (a numeric trial of its arrangements), also those whose
        # closed-form search the time limit cut short: a long chain without structure has no closed form anyway
        if len(tried) < total:
            progress(f"the closed-form search ran out of time after {len(tried)} of the {total} choices of {k} free "
                     f"joint{'s' if k > 1 else ''}")
        choices = tuple(itertools.combinations(range(1, robot.n + 1), k))
        if len(choices) > MAX_GENERAL_CHOICES:  # (each is a numeric trial of 12 arrangements: ~0.15 s)
            raise DerivationError(f"{robot.source}: {robot.name} has {robot.n} joints for a 6-dimensional task: none of "
                                  f"the {len(tried)} of {total} choices of {k} free joints searched leaves a closed form, "
                                  f"and the general path tries at most {MAX_GENERAL_CHOICES} choices: name the free "
                                  f"joints (free: [...])")
        return _choose_free_general(robot, deriver, choices, t_start, progress, searched=len(tried))
    if not plans and len(tried) < total:
        raise DerivationError(f"{robot.source}: derivation of {robot.name} ran past its time limit of {time_limit:g} s "
                              f"after {len(tried)} of the {total} choices of {k} free joint{'s' if k > 1 else ''}")
    if not plans:
        raise DerivationError(f"{robot.source}: {robot.name} has {robot.n} joints for a {dims}-dimensional task, and no "
                              f"choice of {k} free joint{'s' if k > 1 else ''} leaves a closed form (--numeric writes "
                              f"a Newton-Raphson solver)")
    best = min(plans, key=_plan_cost)
    choice = ", ".join(f"q{j}" for j in best.robot.free)
    verb = "leaves" if len(plans) == 1 else "leave"
    note = (f"The arm has {robot.n} joints for a {dims}-dimensional task: {k} joint{'s are' if k > 1 else ' is'} "
            f"free. Of the {len(tried)} choices, {len(plans)} {verb} a closed form; {choice} gives the fewest "
            f"solutions per free value ({best.max_solutions}), then the fewest singular cases "
            f"({_plan_cost(best)[1]}) and the shortest formulas")
    progress(f"free joints chosen: {choice} ({note})")
    return dataclasses.replace(best, free_note=note)


def _choose_free_general(robot: Robot, deriver: Deriver, choices: tuple, t_start: float, progress,
                         searched: int | None = None) -> Plan:
    """No choice of free joints leaves a closed form: each leaves a general 6R. The arrangements of
    the elimination of every choice are tried on sampled configurations (the free joints at their
    sampled values), and the choice of the best one (every configuration recovered, the smallest
    error before polishing) is derived on the general path."""
    k = len(choices[0])
    loops = []
    for c in choices:
        deriver.robot = dataclasses.replace(name_lengths(robot), free=c)
        if deriver.general_applies() and sum(j.revolute for j in robot.joints if j.index not in c) >= 2:
            loops.append(c)
    progress(f"no choice of {k} free joint{'s' if k > 1 else ''} leaves a closed form: trying the general 6R path "
             f"(Raghavan-Roth elimination) for each of the {len(loops)} choices")
    trials = elimination.choose_free(deriver.alg, tuple(loops), progress)
    good = [t for t in trials if t.rank_ok and t.recalled == t.samples]
    if not good:
        raise DerivationError(f"{robot.source}: {robot.name} has {robot.n} joints for a 6-dimensional task, no choice of "
                              f"{k} free joint{'s' if k > 1 else ''} leaves a closed form, and the general elimination "
                              f"path is degenerate for every choice (--numeric writes a Newton-Raphson solver)")
    best = good[0]
    free = elimination.free_joints(robot, best.arrangement)
    n_ok = len({elimination.free_joints(robot, t.arrangement) for t in good})
    deriver.robot = dataclasses.replace(name_lengths(robot), free=free)
    deriver.general_free = True
    deriver.progress = progress
    deriver.t0 = t_start
    plan = deriver._elimination_plan(trials)  # (it gives its last search its own time)
    choice = ", ".join(f"q{j}" for j in free)
    searched = len(choices) if searched is None else searched
    none = (f"None of the {len(choices)} choices leaves a closed form" if searched == len(choices) else
            f"None of the {searched} of {len(choices)} choices the closed-form search reached within the time limit "
            f"leaves a closed form")
    note = (f"The arm has {robot.n} joints for a 6-dimensional task: {k} joint{'s are' if k > 1 else ' is'} free. "
            f"{none}; each leaves a general 6R, solved by the general "
            f"path (Raghavan-Roth elimination) with the free joint{'s' if k > 1 else ''} as input. Of the "
            f"{len(trials)} arrangements of the elimination tried ({n_ok} choice{'s' if n_ok != 1 else ''} with one "
            f"that recovers every sampled configuration), that of {choice} is the best conditioned: "
            f"{best.arrangement.describe()}; {best.verdict}")
    progress(f"free joints chosen: {choice} ({note})")
    return dataclasses.replace(plan, free_note=note)
