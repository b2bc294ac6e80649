"""The general 6R path: Raghavan-Roth elimination, derived once at generation time.

Loop closure. In both DH conventions the arm and its target pose T form one closed loop of joint
screws Z_j = Rz(theta_j) Tz(d_j) and fixed rigid links G_j:

    Z_1 G_1 Z_2 G_2 ... Z_6 G_6 = I        (standard: G_j = Tx(a_j) Rx(alpha_j), G_6 = X_6 T^-1;
                                             modified: G_j = X_{j+1}, G_6 = T^-1 X_1)

Inverted, it is a loop of the same form read backwards, with every screw negated.

Arrangement. Rotate the loop to start at a joint e. Since Z_e fixes its own axis, the axis line of
e (a point and a direction) closes the loop without theta_e. The two joints after e (the pair, p1,
p2) go on one side and the three others (u, a, b) on the other:

    Z_u G_u Z_a G_a Z_b G_b (point, e_z) = (G_e Z_p1 G_p1 Z_p2 G_p2)^-1 (origin, e_z)

For a line (p, l), the 14 quantities p, l, p.p, p.l, p x l and (p.p) l - 2 (p.l) p are mapped
linearly by a rigid motion (`_move`), so each side of the 14 equations is linear in the
(1, cos, sin) of each of its joints: 27 monomials on the side of u, a, b and 9 on the side of the
pair. Eliminating the pair's 8 monomials linearly leaves 6 equations in u, a, b: the kernel
(`elimkernel`) turns them into a 12 x 12 matrix whose determinant is a
trigonometric polynomial of degree 8 in theta_u (16 roots).

The pose enters only through the link that holds T, which is placed at the inner end of a side or
inside the pair's side (never between the screws of u, a, b); its rotation R and its translation
enter through `_move` without products R^T R, so no orthogonality relation is needed and each
coefficient is a plain polynomial in r11..r33, px, py, pz.

Which e, which direction, and so which pair and which univariate joint: every arrangement is tried
on sampled poses with the same numeric kernel that the generated solvers run; the one that recovers
every sampled configuration with the smallest error before polishing is kept, and the choice is
reported. Prismatic joints are refused: the path is for six revolute joints.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from .algebra import POSE_NAMES, Algebra
from . import elimkernel as K
from .errors import DerivationError
from .kinematics import inverse4, link_matrix, matmul4
from .plan import Arrangement, Elimination

N_EQUATIONS = 14
DEFAULT_DEGREE = 8
N_TRIAL_POSES = 32
GOOD_ENOUGH = -12.0  # log10 [rad]: mean error before polishing that stops the search
CHOICE_SEED = 17


ARRANGEMENTS = tuple(Arrangement(e, r) for e in (6, 1, 5, 2, 4, 3) for r in (False, True))


# ------------------------------------------------------------------------------------ the loop
def _rotz(c, s, zero, one):
    return [[c, -s, zero], [s, c, zero], [zero, zero, one]]


def _loop(robot, fk_values: dict | None, alg: Algebra | None):
    """The loop as [(joint, sign, d), (G, G^-1, holds the pose)] * 6 in order, G a 4x4 (ring or numeric);
    (j, sign, d) stands for the screw Rz(sign theta_j) Tz(d).

    Numeric when `alg` is None: then `fk_values` gives the pose "T" and per-joint (a, alpha, d).
    """
    if alg is not None:
        R = alg.R
        Xs, ds = [], []
        for (j, (ca, sa), _, lengths) in alg.link_entries:
            Xs.append(link_matrix("standard", R.one, R.zero, alg._val(ca), alg._val(sa), alg._val(lengths["a"]), R.zero))
            ds.append(alg._val(lengths["d"]))
        T = alg.T
        Tinv = inverse4(T)
        Xinv = [inverse4(X) for X in Xs]
        mm = matmul4
    else:
        Xs = [np.array(link_matrix("standard", 1.0, 0.0, math.cos(al), math.sin(al), a, 0.0)) for a, al, _ in fk_values["rows"]]
        ds = [d for _, _, d in fk_values["rows"]]
        T = fk_values["T"]
        Tinv = np.linalg.inv(T)
        Xinv = [np.linalg.inv(X) for X in Xs]
        mm = lambda A, B: A @ B  # noqa: E731
    if robot.convention == "standard":
        G = [(Xs[k], Xinv[k], False) for k in range(5)] + [(mm(Xs[5], Tinv), mm(T, Xinv[5]), True)]
    else:
        G = [(Xs[k + 1], Xinv[k + 1], False) for k in range(5)] + [(mm(Tinv, Xs[0]), mm(Xinv[0], T), True)]
    return [((j + 1, 1, ds[j]), G[j]) for j in range(6)]


def _arranged(loop, arr: Arrangement):
    """The loop rotated to start at the eliminated joint, read backwards if asked (same item form as `_loop`)."""
    if arr.reverse:
        # (Z_1 G_1 ... Z_6 G_6)^-1 = G_6^-1 Z_6^-1 G_5^-1 ... Z_1^-1: rotated, Z_6^-1 G_5^-1 ... Z_1^-1 G_6^-1
        items = []
        for k in range(6, 0, -1):
            (j, sign, d), _ = loop[k - 1]
            G, Ginv, has_pose = loop[(k - 2) % 6][1]
            items.append(((j, -sign, -d), (Ginv, G, has_pose)))
    else:
        items = list(loop)
    start = [i for i, ((j, _, _), _) in enumerate(items) if j == arr.eliminated][0]
    return [items[(start + t) % 6] for t in range(6)]


# ------------------------------------------------------------------------------------ line quantities
def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _move(state, R, t, tau, tt):
    """The 14 quantities of a line after the rigid motion x -> R x + t (tau = R^T t, tt = t.t).

    p' = R p + t, l' = R l, p'.p' = p.p + 2 tau.p + tt, p'.l' = p.l + tau.l,
    p' x l' = R (p x l + tau x l), and with w = (p.p) l - 2 (p.l) p:
    w' = R (w - 2 tau x (p x l) + tt l - 2 (p.l) tau - 2 (tau.l) tau).
    """
    p, l, pp, pl, m, w = state
    rot = lambda v: [R[i][0] * v[0] + R[i][1] * v[1] + R[i][2] * v[2] for i in range(3)]  # noqa: E731
    tl = _dot(tau, l)
    txm = _cross(tau, m)
    txl = _cross(tau, l)
    return (
        [x + y for x, y in zip(rot(p), t)],
        rot(l),
        pp + 2 * _dot(tau, p) + tt,
        pl + tl,
        rot([x + y for x, y in zip(m, txl)]),
        rot([w[i] - 2 * txm[i] + tt * l[i] - 2 * pl * tau[i] - 2 * tl * tau[i] for i in range(3)]),
    )


def _flat(state):
    p, l, pp, pl, m, w = state
    return list(p) + list(l) + [pp, pl] + list(m) + list(w)


def _line_state(point, direction, zero):
    p, l = list(point), list(direction)
    pp, pl = _dot(p, p), _dot(p, l)
    return (p, l, pp, pl, _cross(p, l), [pp * l[i] - 2 * pl * p[i] for i in range(3)])


# ------------------------------------------------------------------------------------ symbolic side
POSE_QUANTITY = "_pq"  # names of the pose-dependent quantities of the side that holds the pose
MAX_POSE_QUANTITIES = N_EQUATIONS * 9


class _Ring:
    """Rigid-motion data (R, t, tau, tt) of ring matrices, keeping pose products low in degree."""

    def __init__(self, alg: Algebra):
        self.alg = alg
        self.R = alg.R

    def rigid(self, M, Minv):
        nf = self.alg.nf
        R = [[M[i][k] for k in range(3)] for i in range(3)]
        t = [M[i][3] for i in range(3)]
        tau = [-Minv[i][3] for i in range(3)]  # R^T t = -(translation of M^-1)
        tt1, tt2 = nf(_dot(t, t)), nf(_dot(tau, tau))
        return R, t, tau, (tt1 if len(tt1) <= len(tt2) else tt2)

    def screw(self, joint, sign, d):
        R = self.R
        c, s = self.alg.gen[f"c{joint}"], sign * self.alg.gen[f"s{joint}"]
        v = [R.zero, R.zero, d]
        return _rotz(c, s, R.zero, R.one), v, v, self.alg.nf(d * d)


class _Sides:
    """Builds the 14 quantities of both sides. Right after the link that holds the pose, each
    pose-dependent coefficient becomes a named quantity (a generator `_pq<k>`), so that the
    coefficient matrices are linear in a few pose quantities instead of expanded polynomials."""

    def __init__(self, robot):
        self.alg = Algebra(robot, extra=tuple(f"{POSE_QUANTITY}{k}" for k in range(MAX_POSE_QUANTITIES)))
        self.ring = _Ring(self.alg)
        self.pose_gens = [self.alg.index[n] for n in POSE_NAMES]
        self.definitions: list[tuple[str, object]] = []

    def apply(self, state, motion):
        nf = self.alg.nf
        return tuple([nf(x) for x in v] if isinstance(v, list) else nf(v) for v in _move(state, *motion))

    def link(self, state, G, Ginv, has_pose, joints):
        state = self.apply(state, self.ring.rigid(G, Ginv))
        return self.opaque(state, joints) if has_pose else state

    def opaque(self, state, joints):
        alg = self.alg
        flat = _flat(state)
        out = []
        for poly in flat:
            new = alg.R.zero
            for col, coef in split_monomials(alg, poly, joints).items():
                mono = alg.R.one
                for k, j in enumerate(reversed(joints)):
                    m = (col // 3 ** k) % 3
                    mono *= (alg.R.one, alg.gen[f"c{j}"], alg.gen[f"s{j}"])[m]
                if any(any(e for e in (monom[i] for i in self.pose_gens)) for monom in coef.itermonoms()):
                    name = f"{POSE_QUANTITY}{len(self.definitions)}"
                    self.definitions.append((name, coef))
                    coef = alg.gen[name]
                new += coef * mono
            out.append(new)
        return (out[0:3], out[3:6], out[6], out[7], out[8:11], out[11:14])

    def build(self, arr: Arrangement):
        alg, ring, R = self.alg, self.ring, self.alg.R
        seq = _arranged(_loop(alg.robot, None, alg), arr)
        (_, _, de), (Ge, Geinv, pose_e) = seq[0]
        lhs = _line_state([R.zero, R.zero, de], [R.zero, R.zero, R.one], R.zero)  # a point of axis e, its direction
        done: list[int] = []
        for (j, sign, d), (G, Ginv, has_pose) in reversed(seq[3:]):  # Z_u G_u Z_a G_a Z_b G_b: innermost first
            lhs = self.link(lhs, G, Ginv, has_pose, done)
            lhs = self.apply(lhs, ring.screw(j, sign, d))
            done = [j] + done
        rhs = _line_state([R.zero] * 3, [R.zero, R.zero, R.one], R.zero)
        rhs = self.link(rhs, Geinv, Ge, pose_e, [])
        done = []
        for (j, sign, d), (G, Ginv, has_pose) in seq[1:3]:  # (G_e Z_p1 G_p1 Z_p2 G_p2)^-1 = G_p2^-1 Z_p2^-1 ... G_e^-1
            rhs = self.apply(rhs, ring.screw(j, -sign, -d))
            done = done + [j]
            rhs = self.link(rhs, Ginv, G, has_pose, done)
        return _flat(lhs), _flat(rhs)


def split_monomials(alg: Algebra, poly, joints):
    """{mixed-radix column: coefficient poly}: poly = sum_col coef * prod_j (1, c_j, s_j)[m_j]."""
    idx = [(alg.index[f"c{j}"], alg.index[f"s{j}"]) for j in joints]
    parts: dict[int, dict] = {}
    for monom, coeff in poly.items():
        col = 0
        m = list(monom)
        for ci, si in idx:
            ec, es = monom[ci], monom[si]
            if ec + es > 1:
                raise DerivationError(f"{alg.robot.name}: internal error: the 14 equations are not linear in "
                                      f"cos/sin of each joint")
            col = 3 * col + (1 if ec else (2 if es else 0))
            m[ci] = m[si] = 0
        parts.setdefault(col, {})[tuple(m)] = coeff
    return {col: alg.R.from_dict(v) for col, v in parts.items()}


def coefficient_matrices(robot, arr: Arrangement):
    """(lhs 14 x 27, rhs 14 x 9, pose quantities) as SymPy expressions for one arrangement.

    The entries are linear in the pose quantities ((name, expression in the pose) pairs, in order).
    """
    sides = _Sides(robot)
    lhs, rhs = sides.build(arr)
    alg = sides.alg
    u, (a, b), pair = arr.univariate, arr.others, arr.pair
    out = []
    for polys, joints, width in ((lhs, (u, a, b), 27), (rhs, pair, 9)):
        rows = []
        for poly in polys:
            row = [sp.Integer(0)] * width
            for col, coef in split_monomials(alg, poly, joints).items():
                row[col] = alg.to_expr(coef)
            rows.append(tuple(row))
        out.append(tuple(rows))
    quantities = tuple((name, alg.to_expr(poly)) for name, poly in sides.definitions)
    return out[0], out[1], quantities


# ------------------------------------------------------------------------------------ numeric side
_GRID = 2.0 * np.pi * np.arange(3) / 3.0
_B3_INV = np.linalg.inv(np.stack([np.ones(3), np.cos(_GRID), np.sin(_GRID)], axis=1))  # samples -> (1, c, s)


def _screw_np(theta, d):
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s, 0.0, 0.0], [s, c, 0.0, 0.0], [0.0, 0.0, 1.0, d], [0.0, 0.0, 0.0, 1.0]])


def _screws_np(sign, d):
    """(3, 4, 4): the screw of one joint at the three grid angles."""
    return np.stack([_screw_np(sign * t, d) for t in _GRID])


def _quantities(M, point, direction):
    """(..., 14): the line quantities of M (..., 4, 4) applied to a point and a direction."""
    p = M[..., :3, :3] @ point + M[..., :3, 3]
    l = M[..., :3, :3] @ direction
    pp = np.einsum("...i,...i->...", p, p)[..., None]
    pl = np.einsum("...i,...i->...", p, l)[..., None]
    return np.concatenate([p, l, pp, pl, np.cross(p, l), pp * l - 2 * pl * p], axis=-1)


def numeric_system(robot, rows, T, arr: Arrangement):
    """P (14 x 27) and Q (14 x 9) at one DH pose, from raw 4x4 products (independent of `_move`):
    each side is sampled at the 3 x 3 (x 3) grid of angles and fitted exactly in (1, cos, sin).

    Args:
        rows: (a, alpha, d) per joint; T: the 4x4 target DH pose.
    """
    seq = _arranged(_loop(robot, {"rows": rows, "T": T}, None), arr)
    (_, _, de), (Ge, Geinv, _) = seq[0]
    point, direction = np.array([0.0, 0.0, de]), np.array([0.0, 0.0, 1.0])
    (_, su, du), (Gu, _, _) = seq[3]
    (_, sa, da), (Ga, _, _) = seq[4]
    (_, sb, db), (Gb, _, _) = seq[5]
    Mu = _screws_np(su, du) @ Gu
    Ma = _screws_np(sa, da) @ Ga
    Mb = _screws_np(sb, db) @ Gb
    M = Mu[:, None, None] @ Ma[None, :, None] @ Mb[None, None, :]  # (3, 3, 3, 4, 4)
    Y = _quantities(M, point, direction)
    P = np.einsum("ai,bj,ck,ijkq->qabc", _B3_INV, _B3_INV, _B3_INV, Y).reshape(N_EQUATIONS, 27)
    (_, s1, d1), (G1, _, _) = seq[1]
    (_, s2, d2), (G2, _, _) = seq[2]
    L = Ge @ (_screws_np(s1, d1) @ G1)[:, None] @ (_screws_np(s2, d2) @ G2)[None, :]  # (3, 3, 4, 4)
    Z = _quantities(np.linalg.inv(L), np.zeros(3), direction)
    Q = np.einsum("ai,bj,ijq->qab", _B3_INV, _B3_INV, Z).reshape(N_EQUATIONS, 9)
    return P, Q


def eliminated_angle(robot, rows, T, arr: Arrangement, theta: np.ndarray) -> float:
    """theta_e [rad] from the loop once the five other DH angles are known (Z_e = (G_e Z ... G)^-1)."""
    seq = _arranged(_loop(robot, {"rows": rows, "T": T}, None), arr)
    (_, sign_e, _), (M, _, _) = seq[0]
    for (j, sign, d), (G, _, _) in seq[1:]:
        M = M @ _screw_np(sign * theta[j - 1], d) @ G
    Mi = np.linalg.inv(M)
    return sign_e * math.atan2(Mi[1, 0], Mi[0, 0])


# ------------------------------------------------------------------------------------ the choice
@dataclass
class _Trial:
    arrangement: Arrangement
    recalled: int = 0
    samples: int = 0
    log_errors: list = field(default_factory=list)  # log10 of the best candidate's error before polishing
    rank_ok: bool = True
    max_count: int = 0
    degree: int = 0

    @property
    def mean_log_error(self) -> float:
        return float(np.mean(self.log_errors)) if self.log_errors else 0.0

    @property
    def verdict(self) -> str:
        if not self.rank_ok:
            return "the pair's 14 x 8 coefficient matrix is rank deficient"
        if self.recalled < self.samples:
            return f"recovered {self.recalled}/{self.samples} sampled configurations"
        return (f"recovered {self.samples}/{self.samples}; error before polishing 10^{self.mean_log_error:.1f} rad "
                f"(geometric mean), at most {10 ** max(self.log_errors):.0e} rad")

    @property
    def key(self) -> tuple:
        return (not self.rank_ok, -self.recalled / max(self.samples, 1), self.mean_log_error)


def _effective_degree(P, Q, samples: int = 32) -> tuple[int, float]:
    """Largest k with a non-negligible DFT coefficient of det M(theta_u), and the relative size of det."""
    A = P.copy()
    A[:, 0] -= Q[:, 0]
    Qf, _ = np.linalg.qr(Q[:, 1:], mode="complete")
    E = (Qf[:, 8:].T @ A).reshape(6, 3, 9)
    F = np.einsum("kuc,cd->ukd", E, K._RR_H)
    th = np.arange(samples) * (2.0 * np.pi / samples)
    Ms = K._rr_sylvester(F[0] + np.cos(th)[:, None, None] * F[1] + np.sin(th)[:, None, None] * F[2])
    D = np.linalg.det(Ms)
    bound = np.prod(np.linalg.norm(Ms, axis=2), axis=1).max()  # Hadamard
    C = np.abs(np.fft.fft(D))[: samples // 2] / samples
    big = np.flatnonzero(C > 1e-9 * C.max()) if C.max() > 0 else np.array([0])
    return int(big[-1]), float(np.abs(D).max() / bound) if bound > 0 else 0.0


def solve_numeric(robot, rows, offsets, T, arr: Arrangement, degree: int = DEFAULT_DEGREE, polish: bool = True):
    """All solutions of one pose through the kernel (used to choose and to test arrangements).

    Returns:
        (solutions (k, 6) [rad], raw candidates before polishing (k0, 6)).
    """
    P, Q = numeric_system(robot, rows, T, arr)
    roots = K._rr_solve(P, Q, degree, 2 * degree + 1)
    joints = (arr.univariate,) + arr.others + arr.pair
    raw = []
    for r in roots:
        theta = np.zeros(6)
        for k, j in enumerate(joints):
            theta[j - 1] = math.atan2(r[2 * k + 1], r[2 * k])
        theta[arr.eliminated - 1] = eliminated_angle(robot, rows, T, arr, theta)
        raw.append(theta - offsets)
    raw = np.array(raw).reshape(-1, 6)
    if not polish or len(raw) == 0:
        return raw, raw
    kin_rows = [(a, math.cos(al), math.sin(al), d) for a, al, d in rows]
    q, _ = K._rr_polish(raw, T[:3], offsets, kin_rows, robot.convention == "standard")
    ok = []
    for sol in q:
        Tc = _fk(robot, kin_rows, offsets, sol)
        if np.abs(Tc[:3] - T[:3]).max() <= 1e-9 * max(1.0, np.abs(T[:3, 3]).max()):
            sol = np.remainder(sol + np.pi, 2 * np.pi) - np.pi
            if not any(np.abs(np.remainder(sol - s + np.pi, 2 * np.pi) - np.pi).max() < 1e-7 for s in ok):
                ok.append(sol)
    return np.array(ok).reshape(-1, 6), raw


def _fk(robot, kin_rows, offsets, q):
    A = K._rr_links(np.asarray(q, dtype=float)[None] + offsets, kin_rows, robot.convention == "standard")[0]
    T = np.eye(4)
    for i in range(6):
        T = T @ A[i]
    return T


def _angle_err(a, b) -> float:
    return float(np.abs(np.remainder(np.asarray(a) - np.asarray(b) + np.pi, 2 * np.pi) - np.pi).max())


def choose(robot, rows, offsets, n: int = N_TRIAL_POSES, seed: int = CHOICE_SEED, progress=None):
    """Try every arrangement on n sampled configurations; returns the trials, best first."""
    rng = np.random.default_rng(seed)
    qs = [rng.uniform(-np.pi, np.pi, 6) for _ in range(n)]
    kin_rows = [(a, math.cos(al), math.sin(al), d) for a, al, d in rows]
    poses = [_fk(robot, kin_rows, offsets, q) for q in qs]
    trials = []
    for arr in ARRANGEMENTS:
        trial = _Trial(arr)
        for q, T in zip(qs, poses):
            P, Q = numeric_system(robot, rows, T, arr)
            sv = np.linalg.svd(Q[:, 1:], compute_uv=False)
            if not sv[-1] > 1e-9 * sv[0]:
                trial.rank_ok = False
                break
            if trial.samples < 3:
                trial.degree = max(trial.degree, _effective_degree(P, Q)[0])
            sols, raw = solve_numeric(robot, rows, offsets, T, arr, max(trial.degree, 1))
            trial.samples += 1
            trial.max_count = max(trial.max_count, len(sols))
            if any(_angle_err(s, q) < 1e-6 for s in sols):
                trial.recalled += 1
            pre = min((_angle_err(r, q) for r in raw), default=math.pi)
            trial.log_errors.append(math.log10(max(pre, 1e-17)))
            if trial.samples == 8 and trial.recalled < 7:
                break  # degenerate for this arm: not worth more samples
        trials.append(trial)
        if progress:
            progress(f"  arrangement e={arr.eliminated}{' reversed' if arr.reverse else ''} (univariate q{arr.univariate}): "
                     f"{trial.verdict}")
        if trial.rank_ok and trial.recalled == n and trial.mean_log_error < GOOD_ENOUGH:
            break  # the earlier (classical) arrangements win when they are this good
    return sorted(trials, key=lambda t: t.key)


def numeric_rows(robot, values: dict) -> tuple[list, np.ndarray]:
    """(a, alpha, d) per joint and the theta offsets, as floats, for parameter values `values`."""
    subs = {sp.Symbol(k, real=True): v for k, v in values.items()}
    rows, offsets = [], []
    for j in robot.joints:
        a, al, d, th = (float(sp.N(e.subs(subs), 17)) for e in (j.a, j.alpha, j.d, j.theta))
        rows.append((a, al, d))
        offsets.append(th)
    return rows, np.array(offsets)


def derive_elimination(alg: Algebra, progress=None) -> Elimination:
    """Choose the arrangement numerically, then derive its coefficient matrices symbolically.

    Raises:
        DerivationError: a prismatic joint, or no arrangement recovers the sampled configurations.
    """
    robot = alg.robot
    progress = progress or (lambda msg: None)
    prismatic = [j.index for j in robot.joints if not j.revolute]
    if robot.n != 6 or prismatic:
        what = f"joint {prismatic[0]} is prismatic" if prismatic else f"it has {robot.n} joints"
        raise DerivationError(f"{robot.name}: the general elimination path needs six revolute joints, and {what}")
    values = {p.name: float(p.value) for p in robot.parameters if p.value is not None}
    values.update(alg.generic_values)
    rows, offsets = numeric_rows(robot, values)
    trials = choose(robot, rows, offsets, progress=progress)
    best = trials[0]
    if not best.rank_ok or best.recalled < best.samples:
        raise DerivationError(
            f"{robot.name}: no closed-form solution found, and the general 6R elimination is degenerate for this arm: "
            f"no arrangement of the Raghavan-Roth equations recovered every sampled configuration "
            f"(best: {best.arrangement.describe()}: {best.verdict})")
    arr = best.arrangement
    degree = max(1, best.degree)
    progress(f"elimination: {arr.describe()}; determinant of degree {2 * degree} in tan(q{arr.univariate}/2)")
    lhs, rhs, quantities = coefficient_matrices(robot, arr)
    _check_against_numeric(alg, arr, lhs, rhs, quantities, values, rows, offsets)
    order = {t.arrangement: t for t in trials}
    tried = tuple((a, order[a].verdict) for a in ARRANGEMENTS if a in order)
    return Elimination(arr, lhs, rhs, quantities, degree, 2 * degree + 1, tried)


def _check_against_numeric(alg, arr, lhs, rhs, quantities, values, rows, offsets) -> None:
    """The symbolic coefficients equal the numeric ones at a sampled pose (an internal consistency check)."""
    robot = alg.robot
    rng = np.random.default_rng(3)
    q = rng.uniform(-np.pi, np.pi, 6)
    kin_rows = [(a, math.cos(al), math.sin(al), d) for a, al, d in rows]
    T = _fk(robot, kin_rows, offsets, q)
    subs = {sp.Symbol(n, real=True): float(T[i // 4, i % 4]) for i, n in enumerate(POSE_NAMES)}
    subs.update({sp.Symbol(k, real=True): v for k, v in values.items()})
    psubs = {sp.Symbol(k, real=True): v for k, v in values.items()}
    for name, expr in alg.constants.items():
        subs[sp.Symbol(name, real=True)] = float(sp.N(expr.xreplace(psubs), 17))
    for name, expr in quantities:
        subs[sp.Symbol(name, real=True)] = float(expr.xreplace(subs))
    P, Q = numeric_system(robot, rows, T, arr)
    for sym, num in ((lhs, P), (rhs, Q)):
        got = np.array([[float(e.xreplace(subs)) for e in row] for row in sym])
        if not np.allclose(got, num, rtol=1e-9, atol=1e-9 * max(1.0, np.abs(num).max())):
            raise DerivationError(f"{robot.name}: internal error: the symbolic elimination matrices disagree with the numeric ones")
