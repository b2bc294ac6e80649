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
reported. A prismatic joint takes part like a revolute one, with the monomials (1, q, q^2) of its
value in place of (1, cos, sin) of an angle (a translation along the axis moves the 14 quantities by
at most q^2); the eliminated joint and the univariate one must be revolute.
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
N_SCREEN_POSES = 8  # per arrangement when several choices of free joints are tried
N_FINALISTS = 3
N_FINAL_POSES = 200
N_ROUND_POSES = 40
POOR_LOG_ERROR = -6.0  # log10 [rad]: a candidate this far off before polishing is a near miss
FRAGILE_LOG_ERROR = -2.0  # log10 [rad]: a configuration recovered only from this far off was recovered by luck
CHOICE_SEED = 17


# ------------------------------------------------------------------------------------ the loop
def _rotz(c, s, zero, one):
    return [[c, -s, zero], [s, c, zero], [zero, zero, one]]


def arrangements(joints: tuple[int, ...] = (1, 2, 3, 4, 5, 6)) -> tuple[Arrangement, ...]:
    """Every arrangement of the loop of these six joints: the closing joint from the ends inwards,
    each read both ways."""
    return tuple(Arrangement(joints[k], r, tuple(joints)) for k in (5, 0, 4, 1, 3, 2) for r in (False, True))


ARRANGEMENTS = arrangements()


def free_joints(robot, arr: Arrangement) -> tuple[int, ...]:
    """The joints outside the arrangement's loop: the free joints, held at given values."""
    return tuple(j.index for j in robot.joints if j.index not in arr.joints)


def _screw_matrix(c, s, d, one, zero):
    """Rz(theta) Tz(d) and its inverse as 4x4 lists, from cos/sin of theta."""
    M = [[c, -s, zero, zero], [s, c, zero, zero], [zero, zero, one, d], [zero, zero, zero, one]]
    Minv = [[c, s, zero, zero], [-s, c, zero, zero], [zero, zero, one, -d], [zero, zero, zero, one]]
    return M, Minv


def _loop(robot, fk_values: dict | None, alg: Algebra | None, free: tuple[int, ...] = ()):
    """The loop as [screw, (G, G^-1, runtime)] * 6 in order, G a 4x4 (ring or numeric).

    A screw (j, sign, d, revolute, (ct, st)) stands for Rz(sign theta_j) Tz(d) (revolute joint j) or
    Rz(sign theta_0) Tz(d + sign q_j) (prismatic joint j, fixed angle theta_0 with cos/sin ct, st).
    `runtime` flags a link that holds the pose or a free joint. Each free joint's screw, at its value
    (the generators c<j>, s<j> or q<j> in the ring; fk_values["free"][j], its joint value [rad] / [m],
    numerically), joins the link before it: G_prev Z_j G_j is one link of the loop.
    Numeric when `alg` is None: then `fk_values` gives the pose "T", per-joint (a, alpha, d) "rows"
    and the theta "offsets".
    """
    n = robot.n
    if alg is not None:
        R = alg.R
        Xs, screws, held = [], [], {}
        for (j, (ca, sa), ct_st, lengths) in alg.link_entries:
            Xs.append(link_matrix("standard", R.one, R.zero, alg._val(ca), alg._val(sa), alg._val(lengths["a"]), R.zero))
            cs = (alg._val(ct_st[0]), alg._val(ct_st[1])) if not j.revolute else None
            d = alg._val(lengths["d"])
            screws.append((j.index, 1, d, j.revolute, cs))
            if j.index in free:
                c, s = (alg.gen[f"c{j.index}"], alg.gen[f"s{j.index}"]) if j.revolute else cs
                held[j.index] = _screw_matrix(c, s, d if j.revolute else d + alg.gen[f"q{j.index}"], R.one, R.zero)
        T = alg.T
        Tinv = inverse4(T)
        Xinv = [inverse4(X) for X in Xs]
        mm = lambda A, B: [[alg.nf(x) for x in row] for row in matmul4(A, B)]  # noqa: E731
    else:
        Xs = [np.array(link_matrix("standard", 1.0, 0.0, math.cos(al), math.sin(al), a, 0.0)) for a, al, _ in fk_values["rows"]]
        screws = [(j.index, 1, d, j.revolute, (math.cos(th), math.sin(th)))
                  for j, (_, _, d), th in zip(robot.joints, fk_values["rows"], fk_values["offsets"])]
        held = {}
        for j in free:
            x = fk_values["free"][j]
            sc = screws[j - 1]
            M = _screw_at(sc, x + fk_values["offsets"][j - 1] if sc[3] else x)
            held[j] = (M, np.linalg.inv(M))
        T = fk_values["T"]
        Tinv = np.linalg.inv(T)
        Xinv = [np.linalg.inv(X) for X in Xs]
        mm = lambda A, B: A @ B  # noqa: E731
    if robot.convention == "standard":
        G = [(Xs[k], Xinv[k], False) for k in range(n - 1)] + [(mm(Xs[n - 1], Tinv), mm(T, Xinv[n - 1]), True)]
    else:
        G = [(Xs[k + 1], Xinv[k + 1], False) for k in range(n - 1)] + [(mm(Tinv, Xs[0]), mm(Xinv[0], T), True)]
    items = [(screws[k], G[k]) for k in range(n)]
    start = next(k for k in range(n) if items[k][0][0] not in free)
    out = []
    for t in range(n):
        screw, (Gk, Gkinv, runtime) = items[(start + t) % n]
        if screw[0] in free:
            Z, Zinv = held[screw[0]]
            prev, (Gp, Gpinv, rp) = out[-1]
            out[-1] = (prev, (mm(mm(Gp, Z), Gk), mm(mm(Gkinv, Zinv), Gpinv), True))
        else:
            out.append((screw, (Gk, Gkinv, runtime)))
    if len(out) != 6:
        raise DerivationError(f"{robot.name}: internal error: the elimination loop needs six joints that are not free")
    return out


def _arranged(loop, arr: Arrangement):
    """The loop rotated to start at the eliminated joint, read backwards if asked (same item form as `_loop`)."""
    if arr.reverse:
        # (Z_1 G_1 ... Z_6 G_6)^-1 = G_6^-1 Z_6^-1 G_5^-1 ... Z_1^-1: rotated, Z_6^-1 G_5^-1 ... Z_1^-1 G_6^-1;
        # a screw's inverse is the screw with the opposite sign and offset (Rz and Tz commute)
        items = []
        for k in range(6, 0, -1):
            (j, sign, d, rev, cs), _ = loop[k - 1]
            G, Ginv, has_pose = loop[(k - 2) % 6][1]
            items.append(((j, -sign, -d, rev, cs), (Ginv, G, has_pose)))
    else:
        items = list(loop)
    start = [i for i, (screw, _) in enumerate(items) if screw[0] == arr.eliminated][0]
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

    def screw(self, screw, inverse=False):
        """(R, t, tau, tt) of a screw of the loop, or of its inverse."""
        j, sign, d, revolute, cs = screw
        if inverse:
            sign, d = -sign, -d
        R, gen = self.R, self.alg.gen
        if revolute:
            c, s = gen[f"c{j}"], sign * gen[f"s{j}"]
        else:
            (c, s), d = (cs[0], sign * cs[1]), d + sign * gen[f"q{j}"]
        v = [R.zero, R.zero, d]
        return _rotz(c, s, R.zero, R.one), v, v, self.alg.nf(d * d)


class _TooFew(Exception):
    """More pose-dependent quantities than the ring has generators for (a free joint's link and the pose's
    on one side of the loop can need more than MAX_POSE_QUANTITIES)."""


class _Sides:
    """Builds the 14 quantities of both sides. Right after the link that holds the pose, each
    pose-dependent coefficient becomes a named quantity (a generator `_pq<k>`), so that the
    coefficient matrices are linear in a few pose quantities instead of expanded polynomials."""

    def __init__(self, robot, quantities: int = MAX_POSE_QUANTITIES):
        self.quantities = quantities  # generators _pq<k> the ring holds (build raises _TooFew past them)
        self.alg = Algebra(robot, extra=tuple(f"{POSE_QUANTITY}{k}" for k in range(quantities)))
        self.ring = _Ring(self.alg)
        self.runtime_gens = [self.alg.index[n] for n in POSE_NAMES]  # and the free joints' (see build)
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
                    mono *= _monomial(alg, j, (col // 3 ** k) % 3)
                if any(any(monom[i] for i in self.runtime_gens) for monom in coef.itermonoms()):
                    if len(self.definitions) >= self.quantities:
                        raise _TooFew()
                    name = f"{POSE_QUANTITY}{len(self.definitions)}"
                    self.definitions.append((name, coef))
                    coef = alg.gen[name]
                new += coef * mono
            out.append(new)
        return (out[0:3], out[3:6], out[6], out[7], out[8:11], out[11:14])

    def build(self, arr: Arrangement):
        alg, ring, R = self.alg, self.ring, self.alg.R
        free = free_joints(alg.robot, arr)
        for j in free:
            self.runtime_gens += [alg.index[n] for n in (f"c{j}", f"s{j}", f"q{j}") if n in alg.index]
        seq = _arranged(_loop(alg.robot, None, alg, free), arr)
        (_, _, de, _, _), (Ge, Geinv, pose_e) = seq[0]
        lhs = _line_state([R.zero, R.zero, de], [R.zero, R.zero, R.one], R.zero)  # a point of axis e, its direction
        done: list[int] = []
        for screw, (G, Ginv, has_pose) in reversed(seq[3:]):  # Z_u G_u Z_a G_a Z_b G_b: innermost first
            lhs = self.link(lhs, G, Ginv, has_pose, done)
            lhs = self.apply(lhs, ring.screw(screw))
            done = [screw[0]] + done
        rhs = _line_state([R.zero] * 3, [R.zero, R.zero, R.one], R.zero)
        rhs = self.link(rhs, Geinv, Ge, pose_e, [])
        done = []
        for screw, (G, Ginv, has_pose) in seq[1:3]:  # (G_e Z_p1 G_p1 Z_p2 G_p2)^-1 = G_p2^-1 Z_p2^-1 ... G_e^-1
            rhs = self.apply(rhs, ring.screw(screw, inverse=True))
            done = done + [screw[0]]
            rhs = self.link(rhs, Ginv, G, has_pose, done)
        return _flat(lhs), _flat(rhs)


def _monomial(alg: Algebra, j: int, m: int):
    """The m-th of (1, cos, sin) of revolute joint j, or of (1, q, q^2) of prismatic joint j."""
    if f"c{j}" in alg.gen:
        return (alg.R.one, alg.gen[f"c{j}"], alg.gen[f"s{j}"])[m]
    return alg.gen[f"q{j}"] ** m


def split_monomials(alg: Algebra, poly, joints):
    """{mixed-radix column: coefficient poly}: poly = sum_col coef * prod_j monomial_j[m_j], with the
    monomials (1, cos, sin) of a revolute joint and (1, q, q^2) of a prismatic one."""
    idx = [((alg.index[f"c{j}"], alg.index[f"s{j}"]) if f"c{j}" in alg.index else (alg.index[f"q{j}"], None))
           for j in joints]
    parts: dict[int, dict] = {}
    for monom, coeff in poly.items():
        col = 0
        m = list(monom)
        for ci, si in idx:
            if si is None:
                e = monom[ci]
                m[ci] = 0
            else:
                ec, es = monom[ci], monom[si]
                e = 1 if ec else (2 if es else 0)
                m[ci] = m[si] = 0
                if ec + es > 1:
                    e = 3
            if e > 2:
                raise DerivationError(f"{alg.robot.name}: internal error: the 14 equations are not linear in "
                                      f"cos/sin (quadratic in the value) of each joint")
            col = 3 * col + e
        parts.setdefault(col, {})[tuple(m)] = coeff
    return {col: alg.R.from_dict(v) for col, v in parts.items()}


def coefficient_matrices(robot, arr: Arrangement):
    """(lhs 14 x 27, rhs 14 x 9, pose quantities) as SymPy expressions for one arrangement.

    The entries are linear in the pose quantities ((name, expression in the pose) pairs, in order).
    """
    quantities = MAX_POSE_QUANTITIES
    while True:
        sides = _Sides(robot, quantities)
        try:
            lhs, rhs = sides.build(arr)
            break
        except _TooFew:
            quantities *= 2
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


_Q_GRID = np.array([-1.0, 0.0, 1.0])  # prismatic values sampled [m]
_V3_INV = np.linalg.inv(np.stack([np.ones(3), _Q_GRID, _Q_GRID ** 2], axis=1))  # samples -> (1, q, q^2)


def _screw_np(theta, d):
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s, 0.0, 0.0], [s, c, 0.0, 0.0], [0.0, 0.0, 1.0, d], [0.0, 0.0, 0.0, 1.0]])


def _screw_at(screw, x: float) -> np.ndarray:
    """The screw at joint value x (DH angle [rad] or prismatic value [m])."""
    _, sign, d, revolute, (ct, st) = screw
    if revolute:
        return _screw_np(sign * x, d)
    return _screw_np(sign * math.atan2(st, ct), d + sign * x)


def _screws_at(screw, x: np.ndarray) -> np.ndarray:
    """_screw_at for every value of x (k): (k, 4, 4)."""
    _, sign, d, revolute, (ct, st) = screw
    x = np.asarray(x, dtype=float)
    theta = sign * x if revolute else np.full(x.shape, sign * math.atan2(st, ct))
    M = np.zeros(x.shape + (4, 4))
    M[:, 0, 0] = M[:, 1, 1] = np.cos(theta)
    M[:, 1, 0] = np.sin(theta)
    M[:, 0, 1] = -M[:, 1, 0]
    M[:, 2, 2] = M[:, 3, 3] = 1.0
    M[:, 2, 3] = d if revolute else d + sign * x
    return M


def _grid(screw):
    """(3, 4, 4) screws at the sample values, and the inverse of their monomial matrix."""
    values, basis = (_GRID, _B3_INV) if screw[3] else (_Q_GRID, _V3_INV)
    return np.stack([_screw_at(screw, x) for x in values]), basis


def _quantities(M, point, direction):
    """(..., 14): the line quantities of M (..., 4, 4) applied to a point and a direction."""
    p = M[..., :3, :3] @ point + M[..., :3, 3]
    l = M[..., :3, :3] @ direction
    pp = np.einsum("...i,...i->...", p, p)[..., None]
    pl = np.einsum("...i,...i->...", p, l)[..., None]
    return np.concatenate([p, l, pp, pl, np.cross(p, l), pp * l - 2 * pl * p], axis=-1)


def _numeric_loop(robot, rows, offsets, T, arr: Arrangement, free: dict | None):
    values = {"rows": rows, "offsets": offsets, "T": T, "free": free or {}}
    return _arranged(_loop(robot, values, None, free_joints(robot, arr)), arr)


def numeric_system(robot, rows, offsets, T, arr: Arrangement, free: dict | None = None, seq: list | None = None):
    """P (14 x 27) and Q (14 x 9) at one DH pose, from raw 4x4 products (independent of `_move`):
    each side is sampled at a 3 x 3 (x 3) grid of joint values and fitted exactly in its monomials.

    Args:
        rows: (a, alpha, d) per joint; offsets: theta per joint; T: the 4x4 target DH pose.
        free: {joint: value [rad] / [m]} of the joints outside the arrangement's loop (free joints).
        seq: the pose's loop (`_numeric_loop`), when it is at hand.
    """
    if seq is None:
        seq = _numeric_loop(robot, rows, offsets, T, arr, free)
    (_, _, de, _, _), (Ge, Geinv, _) = seq[0]
    point, direction = np.array([0.0, 0.0, de]), np.array([0.0, 0.0, 1.0])
    (Su, Bu), (Sa, Ba), (Sb, Bb) = (_grid(sc) for sc, _ in seq[3:])
    Mu, Ma, Mb = (S @ G for S, (_, (G, _, _)) in zip((Su, Sa, Sb), seq[3:]))
    M = Mu[:, None, None] @ Ma[None, :, None] @ Mb[None, None, :]  # (3, 3, 3, 4, 4)
    Y = _quantities(M, point, direction)
    P = np.einsum("ai,bj,ck,ijkq->qabc", Bu, Ba, Bb, Y).reshape(N_EQUATIONS, 27)
    (S1, B1), (S2, B2) = (_grid(sc) for sc, _ in seq[1:3])
    L = Ge @ (S1 @ seq[1][1][0])[:, None] @ (S2 @ seq[2][1][0])[None, :]  # (3, 3, 4, 4)
    Z = _quantities(np.linalg.inv(L), np.zeros(3), direction)
    Q = np.einsum("ai,bj,ijq->qab", B1, B2, Z).reshape(N_EQUATIONS, 9)
    return P, Q


def eliminated_angles(seq: list, values: np.ndarray) -> np.ndarray:
    """theta_e [rad] from the pose's loop seq (`_numeric_loop`) once the five other joint values are known (each row
    of values (k, n): DH angles [rad] of revolute joints, values [m] of prismatic ones, indexed by joint):
    Z_e = (G_e Z ... G)^-1, for every row: (k)."""
    (_, sign_e, _, _, _), (G0, _, _) = seq[0]
    M = np.broadcast_to(G0, (len(values), 4, 4))
    for screw, (G, _, _) in seq[1:]:
        M = M @ _screws_at(screw, values[:, screw[0] - 1]) @ G
    Mi = np.linalg.inv(M)
    return sign_e * np.arctan2(Mi[:, 1, 0], Mi[:, 0, 0])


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
    round_missed: int = 0  # round-angle configurations missed (finalists only)
    round_samples: int = 0  # round-angle configurations tried (finalists only)
    eig: bool = False  # the roots as eigenvalues of M's linearization, not from its determinant's polynomial

    @property
    def mean_log_error(self) -> float:
        return float(np.mean(self.log_errors)) if self.log_errors else 0.0

    @property
    def verdict(self) -> str:
        if not self.rank_ok:
            return "the pair's 14 x 8 coefficient matrix is rank deficient"
        if self.recalled < self.samples:
            return f"recovered {self.recalled}/{self.samples} sampled configurations"
        rounds = (f"; {self.round_samples - self.round_missed}/{self.round_samples} round-angle ones"
                  if self.round_samples else "")
        return (f"recovered {self.samples}/{self.samples}; error before polishing 10^{self.mean_log_error:.1f} rad "
                f"(geometric mean), at most {10 ** max(self.log_errors):.0e} rad{rounds}")

    @property
    def fragile(self) -> bool:
        """Configurations were recovered by luck: the determinant's measured degree is above a 6R's (its
        coefficients are rounding noise), or some configuration's best candidate was more than 1e-2 rad off
        before polishing (the null vectors there are not determined: a nearly degenerate M, as of an arm whose
        wrist is 0.2 mm from spherical), and the polish happened to converge to it."""
        return (not self.eig and self.degree > DEFAULT_DEGREE) or max(self.log_errors, default=-17.0) > FRAGILE_LOG_ERROR

    @property
    def key(self) -> tuple:
        poor = sum(e > POOR_LOG_ERROR for e in self.log_errors) / max(len(self.log_errors), 1)
        # the determinant's roots are the cheaper (an eigenproblem of 24 x 24 per pose): eigenvalues only
        # where they recover more, or where the determinant's recovered configurations by luck
        return (not self.rank_ok, -self.recalled / max(self.samples, 1), self.fragile, self.eig, poor,
                self.round_missed, self.mean_log_error)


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


def solve_numeric(robot, rows, offsets, T, arr: Arrangement, degree: int = DEFAULT_DEGREE, polish: bool = True,
                  free: dict | None = None, eig: bool = False, system: tuple | None = None):
    """All solutions of one pose through the kernel (used to choose and to test arrangements).

    Args:
        free: {joint: value [rad] / [m]} of the free joints (those outside the arrangement's loop).
        system: (P, Q, loop) of this pose (`numeric_system`, `_numeric_loop`), when they are at hand.

    Returns:
        (solutions (k, n), raw candidates before polishing (k0, n)): joint values [rad] / [m].
    """
    n = robot.n
    if system is None:
        seq = _numeric_loop(robot, rows, offsets, T, arr, free)
        P, Q = numeric_system(robot, rows, offsets, T, arr, free, seq)
    else:
        P, Q, seq = system
    joints = (arr.univariate,) + arr.others + arr.pair
    revolute = [j.revolute for j in robot.joints]
    roots = K._rr_solve(P, Q, degree, 2 * degree + 1, tuple(not revolute[j - 1] for j in joints[1:]), eig)
    held = np.zeros(n)  # the free joints' DH angles / values
    for j, x in (free or {}).items():
        held[j - 1] = x + offsets[j - 1] if revolute[j - 1] else x
    values = np.tile(held, (len(roots), 1))
    for k, j in enumerate(joints):
        values[:, j - 1] = [math.atan2(r[2 * k + 1], r[2 * k]) if revolute[j - 1] else r[2 * k] for r in roots]
    if len(roots):
        values[:, arr.eliminated - 1] = eliminated_angles(seq, values)
    raw = np.where(revolute, values - np.asarray(offsets, dtype=float), values).reshape(-1, n)
    if not polish or len(raw) == 0:
        return raw, raw
    kin_rows = _kin_rows(rows)
    moving = [j.index in arr.joints for j in robot.joints]
    q, Tp = K._rr_polish(raw, T[:3], offsets, kin_rows, revolute, robot.convention == "standard", moving=moving)
    ok = []
    for sol, Tc in zip(q, Tp):
        if np.abs(Tc[:3] - T[:3]).max() <= 1e-9 * max(1.0, np.abs(T[:3, 3]).max()):
            if not ok or not (_angle_errs(ok, sol, revolute) < 1e-7).any():
                ok.append(sol)
    return np.array(ok).reshape(-1, n), raw


def _kin_rows(rows):
    return [(a, math.cos(al), math.sin(al), d) for a, al, d in rows]


def _fk(robot, rows, offsets, q):
    A = K._rr_links(np.asarray(q, dtype=float)[None], offsets, _kin_rows(rows), [j.revolute for j in robot.joints],
                    robot.convention == "standard")[0]
    T = np.eye(4)
    for i in range(len(rows)):
        T = T @ A[i]
    return T


def _angle_errs(rows, b, revolute) -> np.ndarray:
    """Largest joint difference [rad] / [m] of every row of rows (k, n) from b (n), revolute ones modulo 2 pi: (k)."""
    d = np.asarray(rows, dtype=float).reshape(-1, len(b)) - np.asarray(b, dtype=float)
    rev = np.asarray(revolute, dtype=bool)
    d[:, rev] = np.remainder(d[:, rev] + np.pi, 2 * np.pi) - np.pi
    return np.abs(d).max(axis=1, initial=0.0)


def _sample_poses(robot, rows, offsets, n, rng):
    revolute = [j.revolute for j in robot.joints]
    scale = max([abs(x) for r in rows for x in (r[0], r[2])] + [1e-3])
    qs = [np.array([rng.uniform(-np.pi, np.pi) if r else rng.uniform(-scale, scale) for r in revolute]) for _ in range(n)]
    return qs, [_fk(robot, rows, offsets, q) for q in qs]


def _held(robot, arr: Arrangement, q) -> dict:
    """{free joint: its value in q} for the joints outside the arrangement's loop."""
    return {j: float(q[j - 1]) for j in free_joints(robot, arr)}


def _run_trial(trial: _Trial, robot, rows, offsets, qs, poses, give_up: bool) -> None:
    """Solve the sampled poses with the trial's arrangement (its free joints at their sampled values)
    and record what happened."""
    arr = trial.arrangement
    revolute = [j.revolute for j in robot.joints]
    for q, T in zip(qs, poses):
        free = _held(robot, arr, q)
        seq = _numeric_loop(robot, rows, offsets, T, arr, free)
        P, Q = numeric_system(robot, rows, offsets, T, arr, free, seq)
        sv = np.linalg.svd(Q[:, 1:], compute_uv=False)
        if not sv[-1] > 1e-9 * sv[0]:
            trial.rank_ok = False
            return
        if trial.samples < 3:
            trial.degree = max(trial.degree, _effective_degree(P, Q)[0])
        sols, raw = solve_numeric(robot, rows, offsets, T, arr, max(trial.degree, 1), free=free, eig=trial.eig,
                                  system=(P, Q, seq))
        trial.samples += 1
        trial.max_count = max(trial.max_count, len(sols))
        if (_angle_errs(sols, q, revolute) < 1e-6).any():
            trial.recalled += 1
        errs = _angle_errs(raw, q, revolute)
        pre = float(errs.min()) if len(errs) else math.pi
        trial.log_errors.append(math.log10(max(pre, 1e-17)))
        if give_up and trial.samples == 8 and trial.recalled < 7:
            return  # degenerate for this arm: not worth more samples


def _label(arr: Arrangement, free: tuple[int, ...], eig: bool = False) -> str:
    held = "".join(f"q{j} free, " for j in free)
    return f"{held}e={arr.eliminated}{' reversed' if arr.reverse else ''}{', roots as eigenvalues' if eig else ''}"


def choose(robot, rows, offsets, n: int = N_TRIAL_POSES, seed: int = CHOICE_SEED, progress=None,
           choices: tuple[tuple[int, ...], ...] = ((),)):
    """Try every arrangement (the eliminated and the univariate joint revolute) on n sampled
    configurations, then the best few that recovered all of them on N_FINAL_POSES more (a nearly
    degenerate arm can fail one arrangement in a small region, such as a near-spherical wrist near its
    singularity when its joint is the univariate one); returns the trials, best first.

    The roots come from the determinant's polynomial first. Where no arrangement recovers every configuration
    that way, or those that do are fragile (`_Trial.fragile`), every arrangement is tried again with the roots as eigenvalues of M's linearization (`eig`, slower per pose):
    an arm whose determinant has clusters of roots at every pose (Schunk LWA 4P) loses configurations by
    the polynomial and none by the eigenvalues.

    Args:
        choices: the sets of free joints to try (a redundant arm): each leaves a loop of six joints,
            and its arrangements are tried with the free joints at the sampled configurations' values.
    """
    rng = np.random.default_rng(seed)
    revolute = [j.revolute for j in robot.joints]
    qs, poses = _sample_poses(robot, rows, offsets, n, rng)
    qs2, poses2 = _sample_poses(robot, rows, offsets, N_FINAL_POSES, rng)
    # round-angle configurations (often singular) break ties between equally reliable arrangements
    qs3 = [np.array([rng.integers(-1, 3) * np.pi / 2 if r else q[k] for k, r in enumerate(revolute)])
           for q in qs2[:N_ROUND_POSES]]
    poses3 = [_fk(robot, rows, offsets, q) for q in qs3]
    trials, finalists = [], []
    # the determinant's roots first; where no arrangement recovers every configuration by them (a
    # determinant with clusters of roots at every pose), the eigenvalues of M's linearization
    for eig in (False, True):
        tried = []
        for free in choices:
            for arr in arrangements(tuple(j.index for j in robot.joints if j.index not in free)):
                if not (revolute[arr.eliminated - 1] and revolute[arr.univariate - 1]):
                    continue
                trial = _Trial(arr, eig=eig)
                _run_trial(trial, robot, rows, offsets, qs, poses, give_up=True)
                tried.append(trial)
                if progress:
                    progress(f"  arrangement {_label(arr, free, eig)} (univariate q{arr.univariate}): {trial.verdict}")
        trials += tried
        best = [t for t in sorted(tried, key=lambda t: t.key) if t.rank_ok and t.recalled == t.samples][:N_FINALISTS]
        if len(best) > 1 or eig:
            for trial in best:
                _run_trial(trial, robot, rows, offsets, qs2, poses2, give_up=False)
                probe = _Trial(trial.arrangement, degree=trial.degree, eig=eig)
                _run_trial(probe, robot, rows, offsets, qs3, poses3, give_up=False)
                trial.round_missed = probe.samples - probe.recalled
                trial.round_samples = probe.samples
                if progress:
                    progress(f"  finalist {_label(trial.arrangement, free_joints(robot, trial.arrangement), eig)}: "
                             f"{trial.verdict}")
        finalists += best
        if any(t.recalled == t.samples and not t.fragile for t in finalists):
            break
    # the finalists, measured on more configurations, come first (the others' statistics are from fewer)
    return sorted(finalists, key=lambda t: t.key) + sorted([t for t in trials if all(t is not f for f in finalists)], key=lambda t: t.key)


def numeric_rows(robot, values: dict) -> tuple[list, np.ndarray]:
    """(a, alpha, d) per joint and the theta offsets, as floats, for parameter values `values`."""
    subs = {sp.Symbol(k, real=True): v for k, v in values.items()}
    rows, offsets = [], []
    for j in robot.joints:
        a, al, d, th = (float(sp.N(e.subs(subs), 17)) for e in (j.a, j.alpha, j.d, j.theta))
        rows.append((a, al, d))
        offsets.append(th)
    return rows, np.array(offsets)


def numeric_values(alg: Algebra) -> dict:
    """Parameter values of the numeric side: the robot's, and generic ones for runtime parameters."""
    values = {p.name: float(p.value) for p in alg.robot.parameters if p.value is not None}
    values.update(alg.generic_values)
    return values


def choose_free(alg: Algebra, choices: tuple[tuple[int, ...], ...], progress=None) -> list:
    """The arrangements of every choice of free joints (each leaving a general 6R), tried on
    N_SCREEN_POSES sampled configurations and the best few on more: the trials, best first (the best
    one's loop names the free joints to take)."""
    rows, offsets = numeric_rows(alg.robot, numeric_values(alg))
    return choose(alg.robot, rows, offsets, n=N_SCREEN_POSES, progress=progress, choices=choices)


def derive_elimination(alg: Algebra, progress=None, free: tuple[int, ...] = (), trials: list | None = None) -> Elimination:
    """Choose the arrangement numerically, then derive its coefficient matrices symbolically.

    Args:
        free: the free joints of a redundant arm (their values are runtime inputs, in fixed links).
        trials: the arrangements already tried (by `choose_free`), best first; else they are tried here.

    Raises:
        DerivationError: fewer than two revolute joints in the loop, or no arrangement recovers the
            sampled configurations.
    """
    robot = alg.robot
    progress = progress or (lambda msg: None)
    loop = tuple(j.index for j in robot.joints if j.index not in free)
    if len(loop) != 6 or sum(robot.joints[j - 1].revolute for j in loop) < 2:
        raise DerivationError(f"{robot.name}: the general elimination path needs six joints that are not free, at "
                              f"least two of them revolute (the one whose axis closes the loop and the one of the "
                              f"determinant)")
    values = numeric_values(alg)
    rows, offsets = numeric_rows(robot, values)
    if trials is None:
        trials = choose(robot, rows, offsets, progress=progress, choices=(tuple(free),))
    trials = [t for t in trials if t.arrangement.joints == loop]
    best = trials[0]
    if not best.rank_ok or best.recalled < best.samples:
        raise DerivationError(
            f"{robot.name}: no closed-form solution found, and the general 6R elimination is degenerate for this arm: "
            f"no arrangement of the Raghavan-Roth equations recovered every sampled configuration "
            f"(best: {best.arrangement.describe()}: {best.verdict})")
    arr = best.arrangement
    # (with the roots as eigenvalues, a degree measured above a 6R's is the determinant's noise: at most 16 roots)
    degree = max(1, min(best.degree, DEFAULT_DEGREE) if best.eig else best.degree)
    roots = "; its roots as eigenvalues of M's linearization" if best.eig else ""
    progress(f"elimination: {arr.describe()}; determinant of degree {2 * degree} in tan(q{arr.univariate}/2){roots}")
    lhs, rhs, quantities = coefficient_matrices(robot, arr)
    _check_against_numeric(alg, arr, lhs, rhs, quantities, values, rows, offsets)
    order = {}
    for t in trials:  # (an arrangement tried both ways: the better verdict, trials being best first)
        order.setdefault(t.arrangement, t)
    tried = tuple((a, ("roots as eigenvalues: " if order[a].eig else "") + order[a].verdict)
                  for a in arrangements(loop) if a in order)
    return Elimination(arr, lhs, rhs, quantities, degree, 2 * degree + 1, tried, eig=best.eig)


def _check_against_numeric(alg, arr, lhs, rhs, quantities, values, rows, offsets) -> None:
    """The symbolic coefficients equal the numeric ones at a sampled pose (an internal consistency check)."""
    robot = alg.robot
    rng = np.random.default_rng(3)
    q = rng.uniform(-np.pi, np.pi, robot.n)
    T = _fk(robot, rows, offsets, q)
    free = _held(robot, arr, q)
    subs = {sp.Symbol(n, real=True): float(T[i // 4, i % 4]) for i, n in enumerate(POSE_NAMES)}
    subs.update({sp.Symbol(k, real=True): v for k, v in values.items()})
    for j, x in free.items():
        if robot.joints[j - 1].revolute:
            subs[sp.Symbol(f"c{j}", real=True)] = math.cos(x + offsets[j - 1])
            subs[sp.Symbol(f"s{j}", real=True)] = math.sin(x + offsets[j - 1])
        else:
            subs[sp.Symbol(f"q{j}", real=True)] = x
    psubs = {sp.Symbol(k, real=True): v for k, v in values.items()}
    for name, expr in alg.constants.items():
        subs[sp.Symbol(name, real=True)] = float(sp.N(expr.xreplace(psubs), 17))
    for name, expr in quantities:
        subs[sp.Symbol(name, real=True)] = float(expr.xreplace(subs))
    P, Q = numeric_system(robot, rows, offsets, T, arr, free)
    # the fit works with p.p and w, of size length^2 and length^3: rounding scales with them (an entry that is
    # identically 0 comes out of the numeric system at ~1e-11 for a URDF of CAD values, Galaxea A1)
    length = max([1.0] + [abs(x) for r in rows for x in (r[0], r[2])] + [float(np.abs(T[:3, 3]).max())])
    for sym, num in ((lhs, P), (rhs, Q)):
        got = np.array([[float(e.xreplace(subs)) for e in row] for row in sym])
        if not np.allclose(got, num, rtol=1e-9, atol=1e-9 * length ** 3 * max(1.0, np.abs(num).max())):
            raise DerivationError(f"{robot.name}: internal error: the symbolic elimination matrices disagree with the numeric ones")
