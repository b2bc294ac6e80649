"""Polynomial algebra for the derivation.

Link transforms become matrices over a sparse polynomial ring with rational coefficients whose
generators are: cos/sin of every revolute joint's DH angle, prismatic joint values, the target pose
entries, the parameters, cos/sin of fixed non-right twist angles, and spare cos/sin pairs for sums of
angles. Trigonometric identities are applied by reducing s^2 -> 1 - c^2 (a canonical normal form).

Numeric questions ("is this zero on real configurations?", "is this constant?") are answered by
evaluating polynomials at sampled configurations of the arm, where the pose entries are consistent
with the joints.
"""

from __future__ import annotations

import math
import operator
import random

import numpy as np
import sympy as sp
from sympy.polys.domains import QQ
from sympy.polys.rings import PolyElement, ring

from .kinematics import inverse4, link_matrix, matmul4
from .robot import Robot
from .symbolic import as_expr
from .task import POSE_NAMES

N_COMPOUND_SLOTS = 4
N_SAMPLES = 12


def _is_right_angle_multiple(angle: sp.Expr) -> int | None:
    """k if angle == k*pi/2 exactly, else None."""
    ratio = sp.nsimplify(angle / (sp.pi / 2)) if angle.free_symbols == set() else None
    if ratio is not None and ratio.is_Integer:
        return int(ratio) % 4
    return None


def _exact_cos_sin(angle: sp.Expr) -> tuple[int, int] | None:
    k = _is_right_angle_multiple(angle)
    if k is None:
        return None
    return [(1, 0), (0, 1), (-1, 0), (0, -1)][k]


class Algebra:
    """The ring, the generators' meaning, and sampled numeric values for one robot."""

    def __init__(self, robot: Robot, seed: int = 7, vector_task: bool = False, extra: tuple[str, ...] = ()):
        """extra: further generator names (opaque intermediate quantities of a later stage)."""
        self.robot = robot
        # vector tasks (position, ...) read base^-1 T, whose columns are A_1..A_n tool e_c; pose and
        # rotation read T_dh = base^-1 T tool^-1 = A_1..A_n
        self.vector_task = vector_task
        names: list[str] = []
        self.token_of_gen: dict[int, object] = {}
        self.cs_pairs: list[tuple[str, str]] = []  # (sin name, cos name) pairs with s^2 + c^2 = 1
        for j in robot.joints:
            if j.revolute:
                names += [f"s{j.index}", f"c{j.index}"]
                self.cs_pairs.append((f"s{j.index}", f"c{j.index}"))
            else:
                names.append(f"q{j.index}")
        for k in range(N_COMPOUND_SLOTS):
            names += [f"_sx{k}", f"_cx{k}"]
            self.cs_pairs.append((f"_sx{k}", f"_cx{k}"))
        names += list(POSE_NAMES)
        names += [p.name for p in robot.parameters]
        names += list(extra)
        # fixed angles and non-polynomial constants
        self.constants: dict[str, sp.Expr] = {}
        self.link_entries = []
        param_syms = set(robot.symbols.values())
        for j in robot.joints:
            i = j.index
            ca_sa = _exact_cos_sin(j.alpha)
            if ca_sa is None:
                self.constants[f"_ca{i}"] = sp.cos(j.alpha)
                self.constants[f"_sa{i}"] = sp.sin(j.alpha)
                names += [f"_sa{i}", f"_ca{i}"]
                self.cs_pairs.append((f"_sa{i}", f"_ca{i}"))
                ca_sa = (f"_ca{i}", f"_sa{i}")
            ct_st = None
            if not j.revolute:
                ct_st = _exact_cos_sin(j.theta)
                if ct_st is None:
                    self.constants[f"_ct{i}"] = sp.cos(j.theta)
                    self.constants[f"_st{i}"] = sp.sin(j.theta)
                    names += [f"_st{i}", f"_ct{i}"]
                    self.cs_pairs.append((f"_st{i}", f"_ct{i}"))
                    ct_st = (f"_ct{i}", f"_st{i}")
            lengths = {}
            for key in ("a", "d"):
                expr = getattr(j, key)
                poly_ok = expr.is_polynomial(*param_syms) if param_syms else expr.is_Rational
                if expr.is_Rational or (poly_ok and all(c.is_Rational for c in sp.Poly(expr, *param_syms).coeffs())):
                    lengths[key] = expr
                else:
                    cname = f"_k{i}{key}"
                    self.constants[cname] = expr
                    names.append(cname)
                    lengths[key] = cname
            self.link_entries.append((j, ca_sa, ct_st, lengths))
        self.names = names
        self.symbols = [sp.Symbol(n, real=True) for n in names]
        self.R, *gens = ring(self.symbols, QQ)
        self.gen = dict(zip(names, gens))
        self.index = {n: i for i, n in enumerate(names)}
        for j in robot.joints:
            for n in ([f"s{j.index}", f"c{j.index}"] if j.revolute else [f"q{j.index}"]):
                self.token_of_gen[self.index[n]] = j.index
        for k in range(N_COMPOUND_SLOTS):
            self.token_of_gen[self.index[f"_sx{k}"]] = f"x{k}"
            self.token_of_gen[self.index[f"_cx{k}"]] = f"x{k}"
        self._pairs_idx = [(self.index[s], self.index[c]) for s, c in self.cs_pairs]
        # a compiled test "does this monomial hold some s^2?" (the hot path of nf)
        getter = operator.itemgetter(*[si for si, _ in self._pairs_idx], 0)
        self._needs_nf = lambda m: max(getter(m)) > 1 if len(self._pairs_idx) else False
        self.links = [self._link(e) for e in self.link_entries]
        self.T = [[self.gen[POSE_NAMES[4 * i + k]] for k in range(4)] for i in range(3)] + [
            [self.R.zero, self.R.zero, self.R.zero, self.R.one]
        ]
        self._make_samples(seed)

    # ----------------------------------------------------------------------------------------
    def _val(self, x) -> PolyElement:
        if isinstance(x, str):
            return self.gen[x]
        if isinstance(x, PolyElement):
            return x
        return self.R(as_expr(x)) if isinstance(x, sp.Basic) else self.R(x)

    def _link(self, entry) -> list[list[PolyElement]]:
        j, (ca, sa), ct_st, lengths = entry
        if j.revolute:
            ct, st = self.gen[f"c{j.index}"], self.gen[f"s{j.index}"]
            d = self._val(lengths["d"])
        else:
            ct, st = self._val(ct_st[0]), self._val(ct_st[1])
            d = self._val(lengths["d"]) + self.gen[f"q{j.index}"]
        return link_matrix(self.robot.convention, ct, st, self._val(ca), self._val(sa), self._val(lengths["a"]), d)

    def tokens(self, p: PolyElement) -> frozenset:
        """Joints (ints) and compound slots ('x0'...) that appear in p."""
        out = set()
        for monom in p.itermonoms():
            for i, e in enumerate(monom):
                if e and i in self.token_of_gen:
                    out.add(self.token_of_gen[i])
        return frozenset(out)

    def nf(self, p: PolyElement) -> PolyElement:
        """Normal form modulo s^2 + c^2 - 1 for every cos/sin pair (s^2 -> 1 - c^2)."""
        if not any(map(self._needs_nf, p.itermonoms())):
            return p
        return self._reduce(p, self._pairs_idx)

    def fewest_terms(self, p: PolyElement) -> PolyElement:
        """p, or its form with c^2 -> 1 - s^2 instead when that has fewer terms: a measure printed as
        0.16*s2**2 rather than 0.16 - 0.16*c2**2 is exactly 0 where s2 is, and free of cancellation near it."""
        if not any(m[ci] >= 2 for m in p.itermonoms() for _, ci in self._pairs_idx):
            return p
        dual = self._reduce(p, [(ci, si) for si, ci in self._pairs_idx])
        return dual if len(dual.terms()) < len(p.terms()) else p

    def _reduce(self, p: PolyElement, pairs) -> PolyElement:
        """p with x^2 -> 1 - y^2 for every (x, y) index pair of `pairs`."""
        R = self.R
        out = {}
        pending = list(p.items())
        while pending:
            monom, coeff = pending.pop()
            for si, ci in pairs:
                if monom[si] >= 2:
                    m1 = list(monom)
                    m1[si] -= 2
                    m2 = list(m1)
                    m2[ci] += 2
                    pending.append((tuple(m1), coeff))
                    pending.append((tuple(m2), -coeff))
                    break
            else:
                v = out.get(monom, 0) + coeff
                if v:
                    out[monom] = v
                else:
                    out.pop(monom, None)
        return R.from_dict(out) if out else R.zero

    # ----------------------------------------------------------------------------------------
    def _make_samples(self, seed: int) -> None:
        rng = random.Random(seed)
        robot = self.robot
        values = {}
        for p in robot.parameters:
            values[p.name] = float(p.value) if p.value is not None else round(rng.uniform(0.31, 1.37), 4)
        self.generic_values = {p.name: values[p.name] for p in robot.free_parameters}
        subs = {sp.Symbol(k, real=True): v for k, v in values.items()}
        const_vals = {k: float(sp.N(e.subs(subs), 30)) for k, e in self.constants.items()}
        scale = 0.0
        for j in robot.joints:
            for e in (j.a, j.d):
                scale = max(scale, abs(float(sp.N(e.subs(subs)))))
        self.length_scale = scale if scale > 0 else 1.0
        G = len(self.names)
        V = np.zeros((N_SAMPLES, G))
        self.sample_q = []
        for s in range(N_SAMPLES):
            row = {}
            qs = []
            for j in robot.joints:
                if j.revolute:
                    th = rng.uniform(-math.pi, math.pi)
                    row[f"c{j.index}"], row[f"s{j.index}"] = math.cos(th), math.sin(th)
                    qs.append(th)
                else:
                    q = rng.uniform(0.2, 1.0) * self.length_scale
                    row[f"q{j.index}"] = q
                    qs.append(q)
            for k in range(N_COMPOUND_SLOTS):
                th = rng.uniform(-math.pi, math.pi)
                row[f"_cx{k}"], row[f"_sx{k}"] = math.cos(th), math.sin(th)
            row.update(values)
            row.update(const_vals)
            self.sample_q.append(qs)
            for n, v in row.items():
                V[s, self.index[n]] = v
            T = self._fk_numeric(V[s])
            if self.vector_task and robot.tool is not None:
                T = matmul4(T, [list(map(float, r)) for r in robot.tool])
            for i in range(3):
                for k in range(4):
                    V[s, self.index[POSE_NAMES[4 * i + k]]] = T[i][k]
        self.V = V

    def _fk_numeric(self, row: np.ndarray) -> list[list[float]]:
        T = None
        for L in self.links:
            M = [[self._eval_row(e, row) for e in r] for r in L]
            T = M if T is None else matmul4(T, M)
        return T

    def _eval_row(self, p: PolyElement, row: np.ndarray) -> float:
        total = 0.0
        for monom, coeff in p.items():
            term = float(coeff)
            for i, e in enumerate(monom):
                if e:
                    term *= row[i] ** e
            total += term
        return total

    def set_compound_samples(self, slot: int, members: tuple[int, ...], signs: tuple[int, ...]) -> None:
        """Make the sampled values of a compound slot equal to the signed sum of its members."""
        for s in range(N_SAMPLES):
            th = 0.0
            for j, sg in zip(members, signs):
                c, si = self.V[s, self.index[f"c{j}"]], self.V[s, self.index[f"s{j}"]]
                th += sg * math.atan2(si, c)
            self.V[s, self.index[f"_cx{slot}"]] = math.cos(th)
            self.V[s, self.index[f"_sx{slot}"]] = math.sin(th)

    def evaluate(self, p: PolyElement, V: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Values of p at every sample, and the sum of |terms| (a scale for zero tests)."""
        V = self.V if V is None else V
        if not p:
            return np.zeros(N_SAMPLES), np.zeros(N_SAMPLES)
        monoms = np.array(list(p.keys()), dtype=float)
        coeffs = np.array([float(c) for c in p.values()])
        used = np.nonzero(monoms.any(axis=0))[0]
        terms = np.prod(V[:, None, used] ** monoms[None, :, used], axis=2) * coeffs[None, :]
        return terms.sum(axis=1), np.abs(terms).sum(axis=1)

    def moved(self, moves: dict) -> np.ndarray:
        """Sample values with tokens moved: {token: delta}; a revolute angle (or compound slot) turns by
        delta [rad], a prismatic value shifts by delta * length scale. Pose entries are not updated."""
        V = self.V.copy()
        for token, delta in moves.items():
            if isinstance(token, str):
                si, ci = self.index[f"_s{token}"], self.index[f"_c{token}"]
            elif f"c{token}" in self.index:
                si, ci = self.index[f"s{token}"], self.index[f"c{token}"]
            else:
                V[:, self.index[f"q{token}"]] += delta * self.length_scale
                continue
            c, s = V[:, ci].copy(), V[:, si].copy()
            V[:, ci] = c * math.cos(delta) - s * math.sin(delta)
            V[:, si] = s * math.cos(delta) + c * math.sin(delta)
        return V

    def is_zero(self, p: PolyElement, rel: float = 1e-9) -> bool:
        val, scale = self.evaluate(p)
        return bool(np.all(np.abs(val) <= rel * np.maximum(scale, 1e-300) + 1e-300))

    def is_constant(self, p: PolyElement, rel: float = 1e-9) -> bool:
        val, scale = self.evaluate(p)
        ref = np.max(np.abs(val))
        return bool(ref > 0 and np.ptp(val) <= rel * max(ref, np.max(scale)))

    def to_expr(self, p: PolyElement, rename: dict[str, str] | None = None) -> sp.Expr:
        expr = p.as_expr()
        if rename:
            expr = expr.xreplace({sp.Symbol(k, real=True): sp.Symbol(v, real=True) for k, v in rename.items()})
        return expr

    # ----------------------------------------------------------------------------------------
    def tool_column(self, col: int) -> list[PolyElement]:
        """Column `col` (1-based) of the tool transform as ring elements (4 entries; decimals exact)."""
        tool = self.robot.tool
        if tool is None:
            return [self.R.one if i == col - 1 else self.R.zero for i in range(4)]
        return [self.R(sp.Rational(repr(float(tool[i][col - 1])))) for i in range(4)]

    def vector_forms(self, columns: tuple[int, ...]):
        """Yield ((k, n), L, R) for k = 0..n: L[c] = A_k^-1..A_1^-1 m_c and R[c] = A_{k+1}..A_n tool e_c,
        for each target column c in `columns` (m_c = column c of base^-1 T, as pose generators)."""
        n = len(self.links)
        invs = [inverse4(L) for L in self.links]

        def apply(M, v):
            return [M[i][0] * v[0] + M[i][1] * v[1] + M[i][2] * v[2] + M[i][3] * v[3] for i in range(4)]

        targets = {c: [self.T[i][c - 1] for i in range(3)] + [self.R.one if c == 4 else self.R.zero] for c in columns}
        left = {c: [targets[c]] for c in columns}
        for k in range(1, n + 1):
            for c in columns:
                left[c].append(apply(invs[k - 1], left[c][-1]))
        right = {c: [None] * (n + 1) for c in columns}
        for c in columns:
            v = self.tool_column(c)
            right[c][n] = v
            for k in range(n - 1, -1, -1):
                v = apply(self.links[k], v)
                right[c][k] = v
        for k in range(0, n + 1):
            yield (k, n), {c: left[c][k] for c in columns}, {c: right[c][k] for c in columns}

    def forms(self):
        """Yield ((k, m), L, R): L = A_k^-1..A_1^-1 T A_n^-1..A_{m+1}^-1 and R = A_{k+1}..A_m."""
        n = len(self.links)
        # -R^T p of a link holds cos^2 + sin^2 of its joint where it has both a and d: reduced here, so a
        # form's entries name only the joints they depend on
        invs = [[[self.nf(x) for x in row] for row in inverse4(L)[:3]] + [inverse4(L)[3]] for L in self.links]
        left = [self.T]
        for k in range(1, n):
            left.append(matmul4(invs[k - 1], left[-1]))
        right_inv = {n: None}
        acc = None
        for m in range(n - 1, 0, -1):
            acc = invs[m] if acc is None else matmul4(acc, invs[m])
            right_inv[m] = acc
        for k in range(0, n):
            prod = None
            for m in range(k + 1, n + 1):
                prod = self.links[m - 1] if prod is None else matmul4(prod, self.links[m - 1])
                L = left[k] if right_inv[m] is None else matmul4(left[k], right_inv[m])
                yield (k, m), L, prod
