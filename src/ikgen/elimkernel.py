"""The general 6R kernel: the numeric part of the elimination path, run per pose.

This module is both imported by ikgen (to choose an arrangement at generation time, on sampled
poses) and copied verbatim, from the marker line on, into every generated elimination solver, so
that both run the same code. It depends only on math and numpy.
"""

import math

import numpy as np

_PI = math.pi
_TWO_PI = 2.0 * math.pi

# ----- ikgen general 6R kernel (Raghavan-Roth equations, solved as in Manocha-Canny) -----------------
#
# The 14 equations  P m_uab = Q m_12  hold between the monomials m_uab of (1, cos, sin) of the
# univariate joint u and the joints a, b, and the monomials m_12 of the pair of joints 1, 2 that is
# eliminated linearly. Per pose: the left null space N of the 8 non-constant columns of Q (14 x 8)
# gives 6 equations in m_uab alone; with x = tan(theta / 2) for a and b they are 6 equations over
# x_a^i x_b^j (i, j <= 2) whose coefficients are affine in cos/sin of u; they and x_a times them
# make a 12 x 12 matrix M(theta_u) with det M(theta_u) = 0 at every solution. That determinant is a
# trigonometric polynomial of degree 8 (16 roots): sampled on the circle, transformed by an FFT, and
# solved as a polynomial in z = exp(i theta_u), whose roots on the unit circle are the real angles.
# The null vector of M at a root holds the monomials of x_a, x_b (their ratios give a, b); the
# least-squares solution of Q m_12 = P m_uab gives the pair. Every candidate is then polished by
# Gauss-Newton steps on the full FK and certified by its FK residual.
# ---------------------------------------------------------------------------------------------------
# (1, cos, sin) times (1 + x^2), in powers 1, x, x^2 of x = tan(theta / 2)
_RR_HX = np.array(((1.0, 0.0, 1.0), (1.0, 0.0, -1.0), (0.0, 2.0, 0.0)))
_RR_H = np.einsum("ai,bj->abij", _RR_HX, _RR_HX).reshape(9, 9)
_RR_I3 = np.eye(3)
_RR_CIRCLE = 1e-2  # |log |z|| of a root still taken as real (a near-double root may split off the circle)
_RR_MULTIPLE = 1e-6  # singular values of M below this (relative) span the null space at a multiple root
_RR_EXACT = 1e-14  # pose error [m, rad] at which polishing stops (rounding level)
_RR_SAME = 1e-5  # two polished solutions closer than this [rad; m] are one: at a fold (a double solution) candidates
# from both sides stop ~sqrt(tol) apart
_RR_MAX_STEP = 1.0  # most a polish step moves a joint [rad, m]: along a free family's null direction of J an undamped
# step can be 1e10 rad, whose wrap to (-pi, pi] then loses the angle
_RR_POLISH_STEPS = 20  # most Levenberg-Marquardt steps of a candidate's polish (one that converges stops at the
# rounding level; near a fold, between twin solutions milliradians apart, it can take more than 10)
_RR_CLUSTER = 2e-3  # roots closer than this [rad] are taken as one multiple root as well
_RR_SHARP = 30.0  # two roots of g closer than _RR_CLUSTER stay apart when their gap is this many times what rounding
# can move either (twin solutions milliradians apart; a double root of g split by rounding has a ratio of 1 or less,
# and the search on det M cannot place twins near a singular wrist, whose cluster of eight roots spreads 1e-2) ...
_RR_APART = 1e-5  # ... and at least this [rad] (M's null spaces at the two are then told apart)
_RR_MIRROR = 1e-4  # a candidate the polish moves farther than this [rad; lengths / scale] has its mirror polished too ...
_RR_REGULAR = 1e-5  # ... where the Jacobian's reciprocal condition there is above this (no family member: 1e-6 and below)
_RR_FOLD = 1e-5  # a candidate whose polish stops short of tol with its residual at most this sits at a fold ...
_RR_FOLD_STEP = 1e-2  # ... and is polished again from this far [rad; lengths / scale] along J's null direction, each way


def _rr_sylvester(F):
    """(..., 6, 9) equations over x_a^i x_b^j (i, j <= 2) -> (..., 12, 12): the equations and x_a times
    them, over x_a^i x_b^j with i <= 3 (column 3 i + j)."""
    lead = F.shape[:-2]
    M = np.zeros(lead + (12, 4, 3))
    Fr = F.reshape(lead + (6, 3, 3))
    M[..., :6, :3, :] = Fr
    M[..., 6:, 1:, :] = Fr
    return M.reshape(lead + (12, 12))


def _rr_monomial_points(B):
    """The vectors of monomial form x_a^i x_b^j in the span of the columns of B (12, d): the shift
    x_a (rows i -> i + 1) is a d x d eigenproblem on the span (or its inverse where x_a is large)."""
    V = B.reshape(4, 3, -1)
    S0, S1 = V[:3].reshape(9, -1), V[1:].reshape(9, -1)
    if np.linalg.cond(S0) > np.linalg.cond(S1):
        S0, S1 = S1, S0  # eigenvalues 1 / x_a: the same eigenvectors
    X = np.linalg.lstsq(S0, S1, rcond=None)[0]
    w, C = np.linalg.eig(X)
    out = []
    for k in range(len(w)):
        if abs(w[k].imag) <= 1e-6 * (1.0 + abs(w[k])):
            c = C[:, k]
            c = (c * np.exp(-1j * np.angle(c[np.argmax(np.abs(c))]))).real  # a real eigenvector
            out.append(B @ c)
    return out


def _rr_values_from(num, den, prismatic):
    """(cos, sin) of theta from tan(theta / 2) = num / den, or (q, 0) with q = num / den (prismatic)."""
    if prismatic:
        with np.errstate(divide="ignore", invalid="ignore"):
            return num / den, np.zeros_like(num)
    return _rr_angles_from(num, den)


def _rr_angles_from(num, den):
    """cos, sin of theta from tan(theta / 2) = num / den (any scale; den = 0 is theta = pi)."""
    n2 = num * num + den * den
    return (den * den - num * num) / n2, 2.0 * num * den / n2


def _rr_square_root(coeffs, samples):
    """g (coefficients k = -K/2 .. K/2) with g^2 = +-f, where f has the coefficients k = -K .. K (K even) and is
    a square (in some arrangements det M is one at every pose: every root double, two solutions at each
    theta_u); None where it is not. From the polynomial in z = exp(i theta), square-rooted from the leading
    coefficient down, then Gauss-Newton steps on g^2 = +-f at `samples` angles; a square where g^2 meets it
    there to 1e-12 (f scaled to a largest coefficient 1)."""
    K = (len(coeffs) - 1) // 2
    if len(coeffs) % 2 == 0 or K % 2 or K == 0:
        return None
    h = K // 2
    c = coeffs / np.abs(coeffs).max()
    th = np.arange(samples) * (2.0 * np.pi / samples)
    f = (np.exp(1j * np.outer(th, np.arange(-K, K + 1))) @ c).real
    sign = -1.0 if f.sum() < 0.0 else 1.0  # (the determinant's sign depends on the order of M's rows)
    f, c = sign * f, sign * c
    if (f < -1e-10).any():
        return None
    u = np.zeros(h + 1, dtype=complex)  # z^h g = sum_i u_i z^(K - i): u_0^2 = c_K, 2 u_0 u_i = c_(K-i) - ...
    u[0] = np.sqrt(c[2 * K])
    if u[0] == 0:
        return None
    for i in range(1, h + 1):
        u[i] = (c[2 * K - i] - sum(u[j] * u[i - j] for j in range(1, i))) / (2.0 * u[0])
    x = np.concatenate(([u[h].real], 2.0 * u[h - 1::-1].real, -2.0 * u[h - 1::-1].imag))  # 1, cos k, sin k
    k = np.arange(1, h + 1)
    basis = np.concatenate((np.ones((samples, 1)), np.cos(np.outer(th, k)), np.sin(np.outer(th, k))), axis=1)
    worst = 1.0
    for _ in range(4):
        v = basis @ x
        r = v * v - f
        worst = np.abs(r).max()
        if not worst <= 1e-4 or worst <= 1e-14:
            break
        J = 2.0 * v[:, None] * basis
        try:
            x = x + np.linalg.solve(J.T @ J, -(J.T @ r))
        except np.linalg.LinAlgError:
            break
    if not worst <= 1e-12:
        return None
    g = np.zeros(2 * h + 1, dtype=complex)
    g[h] = x[0]
    g[h + 1:] = 0.5 * (x[1:h + 1] - 1j * x[h + 1:])
    g[:h] = np.conj(g[h + 1:][::-1])
    return g


def _rr_det_roots(F, degree, samples):
    """The roots z = exp(i theta_u) of det M(theta_u) near the unit circle from its trigonometric polynomial
    (the determinant sampled at `samples` angles, its FFT), and g where det M = +-g^2 (then z are g's simple
    roots, each double in det M; else None)."""
    none = np.empty(0, dtype=complex)
    th = np.arange(samples) * (2.0 * np.pi / samples)
    Ms = _rr_sylvester(F[0] + np.cos(th)[:, None, None] * F[1] + np.sin(th)[:, None, None] * F[2])
    D = np.linalg.det(Ms)
    C = np.fft.fft(D) / samples  # D(theta) = sum_k C_k exp(i k theta), |k| <= degree
    coeffs = np.concatenate((C[samples - degree:], C[:degree + 1]))  # k = -degree .. degree
    scale = np.abs(coeffs).max()
    if not scale > 0 or not np.isfinite(scale):
        return none, None
    nz = np.flatnonzero(np.abs(coeffs) > 1e-13 * scale)
    coeffs = coeffs[nz[0]:nz[-1] + 1]  # a lower effective degree: no roots at 0 or infinity
    if len(coeffs) < 2:
        return none, None
    g = _rr_square_root(coeffs, samples)
    z = np.roots((coeffs if g is None else g)[::-1])  # det M = +-g^2: the simple roots of g, each double
    z = z[np.abs(np.log(np.abs(z) + 1e-300)) < _RR_CIRCLE]
    z = z[np.argsort(np.angle(z))]
    if g is not None and (len(z) == 1 or _rr_crowded(z, g)):
        g = None  # g's roots crowd or one is double (as at round-angle poses): det M's own, as where it is no square
        z = np.roots(coeffs[::-1])
        z = z[np.abs(np.log(np.abs(z) + 1e-300)) < _RR_CIRCLE]
    return z, g


def _rr_gaps(z):
    """The angle [rad] from each root z (sorted by angle) to the next, the last one's around the circle."""
    return np.abs(np.angle(np.roll(z, -1) / z))


def _rr_crowded(z, g):
    """Whether two of g's roots z (by angle) are closer than _RR_CLUSTER, unless they are twins: apart by
    _RR_APART and by _RR_SHARP times what rounding can move either (|g|'s rounding over |g'|)."""
    gaps = _rr_gaps(z)
    slope = np.abs(np.polyval(np.polyder(g[::-1]), z))
    with np.errstate(divide="ignore"):
        place = 1e3 * np.finfo(float).eps * np.abs(g).sum() / slope
    sep = np.maximum(place, np.roll(place, -1))
    return bool(((gaps <= _RR_CLUSTER) & ~((gaps > _RR_APART) & (gaps > _RR_SHARP * sep))).any())


def _rr_pencil_roots(F):
    """The roots z = exp(i theta_u) of det M(theta_u) on (or within _RR_CIRCLE of) the unit circle, as
    eigenvalues (Manocha-Canny): with x = tan((theta_u - phi) / 2), (1 + x^2) M is the matrix polynomial
    A0 + A1 x + A2 x^2, linearized as the 24 x 24 companion [[0, I], [-A2^-1 A0, -A2^-1 A1]] after the
    scaling x = gamma y (Fan, Lin and Van Dooren). phi = 0 when A2 is well conditioned, else the best of 7
    angles. No determinant is expanded: a root's accuracy does not depend on the other roots, where the
    determinant's coefficients lose those near a cluster of others. None when every angle leaves A2
    singular."""
    def M(c, s):
        return _rr_sylvester(F[0] + c * F[1] + s * F[2])

    M0 = M(0.0, 0.0)
    best, choice = -1.0, None
    for k in range(7):
        phi = 0.0 if k == 0 else (k - 1 + 0.3819660112501051) * (_PI / 6.0)
        c, s = math.cos(phi), math.sin(phi)
        A2 = M(-c, -s)  # M(phi + pi): the coefficient of x^2
        rc = 1.0 / np.linalg.cond(A2)
        if rc > best:
            best, choice = rc, (phi, M(c, s), 2.0 * (M(-s, c) - M0), A2)
        if k == 0 and rc >= 1e-3:
            break
    if not best > 64 * np.finfo(float).eps:
        return None
    phi, A0, A1, A2 = choice
    n0, n2 = np.linalg.norm(A0), np.linalg.norm(A2)
    gamma = math.sqrt(n0 / n2) if n0 > 0 else 1.0
    L = np.zeros((24, 24))
    L[:12, 12:] = np.eye(12)
    try:
        L[12:, :12] = -np.linalg.solve(A2, A0 / (gamma * gamma))
        L[12:, 12:] = -np.linalg.solve(A2, A1 / gamma)
        if not np.isfinite(L).all():
            return None
        x = gamma * np.linalg.eigvals(L)
    except np.linalg.LinAlgError:
        return None
    with np.errstate(divide="ignore", invalid="ignore"):
        z = (1.0 + 1j * x) / (1.0 - 1j * x)  # (x = +-i: z = 0 or infinity, dropped)
    z = z[np.abs(np.log(np.abs(z) + 1e-300)) < _RR_CIRCLE]
    return z / np.abs(z) * complex(math.cos(phi), math.sin(phi))


def _rr_solve(P, Q, degree, samples, prismatic=(False, False, False, False), eig=False):
    """The real roots of the eliminated system and the joints they determine.

    Args:
        P: (14, 27) coefficients over (1, cos, sin)(u) x (1, cos, sin)(a) x (1, cos, sin)(b), column
            9 m_u + 3 m_a + m_b ((1, q, q^2) in place of (1, cos, sin) for a prismatic joint).
        Q: (14, 9) coefficients over (1, cos, sin)(1) x (1, cos, sin)(2), column 3 m_1 + m_2.
        degree: trigonometric degree of det M(theta_u) (8 for a general 6R).
        samples: determinants sampled on the circle (at least 2 degree + 1).
        prismatic: which of a, b, 1, 2 are prismatic (u is revolute).
        eig: the roots as eigenvalues of M's linearization (`_rr_pencil_roots`) instead of from its
            determinant's polynomial (`_rr_det_roots`): for arms whose determinant has clusters of roots.

    Returns:
        (k, 10) array: cos, sin of theta_u, theta_a, theta_b, theta_1, theta_2 for each real root
        (DH angles [rad]; for a prismatic joint its value [m], then 0); k = 0 when the pose has no
        solution.
    """
    A = P.copy()
    A[:, 0] -= Q[:, 0]
    if not np.isfinite(A).all() or not np.isfinite(Q).all():
        return np.empty((0, 10))
    Qf, Rf = np.linalg.qr(Q[:, 1:], mode="complete")
    N = Qf[:, 8:].T  # left null space of the pair's 8 monomial columns
    E = (N @ A).reshape(6, 3, 9)
    Ha = _RR_I3 if prismatic[0] else _RR_HX  # x = q itself for a prismatic joint
    Hb = _RR_I3 if prismatic[1] else _RR_HX
    H = np.einsum("ai,bj->abij", Ha, Hb).reshape(9, 9)
    F = np.einsum("kuc,cd->ukd", E, H)  # (1, cos u, sin u) parts, each 6 x 9 over x_a^i x_b^j
    if eig:
        z = _rr_pencil_roots(F)
        g = None
        if z is None:
            return np.empty((0, 10))
    else:
        z, g = _rr_det_roots(F, degree, samples)
    if len(z) == 0:
        return np.empty((0, 10))
    z = z[np.argsort(np.angle(z))]
    tu = np.angle(z)
    cu, su = np.cos(tu), np.sin(tu)
    M = _rr_sylvester(F[0] + cu[:, None, None] * F[1] + su[:, None, None] * F[2])
    _, sv, Vt = np.linalg.svd(M)
    v = Vt[:, -1, :]  # null vectors: x_a^i x_b^j, up to scale
    # A multiple root (several solutions with one theta_u, frequent at round angles) splits into a
    # cluster of roots about eps^(1 / m) apart; their mean is accurate, and the null space there holds
    # one vector of monomial form per solution. So do near-multiple roots, one vector per root.
    gaps = _rr_gaps(z)
    first = (int(np.argmax(gaps)) + 1) % len(z)  # clusters start after the largest gap
    order = (first + np.arange(len(z))) % len(z)
    cuts = [i + 1 for i in range(len(z) - 1) if gaps[order[i]] > _RR_CLUSTER]
    bounds = [0] + cuts + [len(z)]
    def rank_gap(svr, least):
        return min(max(least, int(np.count_nonzero(svr < _RR_MULTIPLE * svr[0]))), 4)

    weight = 1 if g is None else 2
    multiple = np.ones(len(z), dtype=bool) if g is not None else sv[:, -2] < _RR_MULTIPLE * sv[:, 0]
    points = [(r, tu[r], Vt[r], rank_gap(sv[r], 2)) for r in np.flatnonzero(multiple)]
    for a, b in zip(bounds[:-1], bounds[1:]):
        if b - a > 1:
            t = np.angle(z[order[a:b]].mean())
            _, svt, Vtt = np.linalg.svd(_rr_sylvester(F[0] + np.cos(t) * F[1] + np.sin(t) * F[2]))
            points.append((-1, t, Vtt, rank_gap(svt, weight * (b - a))))
    own = np.full(len(z), g is None)  # a double root's own null vector is any mix of its two: only if need be
    for r, t, Vr, d in points:
        extra = _rr_monomial_points(Vr[12 - d:, :].T)
        if r >= 0 and not extra:
            own[r] = True
        tu = np.concatenate((tu, np.full(len(extra), t)))
        v = np.concatenate((v, np.array(extra).reshape(-1, 12)))
    keep = np.concatenate((own, np.ones(len(tu) - len(z), dtype=bool)))
    tu, v = tu[keep], v[keep]
    cu, su = np.cos(tu), np.sin(tu)
    v = v.reshape(-1, 4, 3)
    k = np.arange(len(tu))
    wa = (v[:, :3, :] ** 2 + v[:, 1:, :] ** 2).reshape(-1, 9).argmax(axis=1)  # best (i, i + 1) pair
    ia, ja = wa // 3, wa % 3
    ca, sa = _rr_values_from(v[k, ia + 1, ja], v[k, ia, ja], prismatic[0])
    wb = (v[:, :, :2] ** 2 + v[:, :, 1:] ** 2).reshape(-1, 8).argmax(axis=1)
    ib, jb = wb // 2, wb % 2
    cb, sb = _rr_values_from(v[k, ib, jb + 1], v[k, ib, jb], prismatic[1])
    one = np.ones_like(tu)
    mu = np.stack((one, cu, su), axis=1)
    ma = np.stack((one, ca, ca * ca if prismatic[0] else sa), axis=1)  # (1, q, q^2) for a prismatic joint
    mb = np.stack((one, cb, cb * cb if prismatic[1] else sb), axis=1)
    m3 = (mu[:, :, None, None] * ma[:, None, :, None] * mb[:, None, None, :]).reshape(-1, 27)
    rhs = Qf[:, :8].T @ (A @ m3.T)  # the pair's monomials, least squares: R m_12 = Q^T A m_uab
    try:
        m12 = np.linalg.solve(Rf[:8, :8], rhs)
    except np.linalg.LinAlgError:
        return np.empty((0, 10))
    out = [cu, su, ca, sa, cb, sb]
    for (c, s), prism in (((m12[2], m12[5]), prismatic[2]), ((m12[0], m12[1]), prismatic[3])):
        if prism:  # the monomial q itself (s holds q^2)
            out += [c, np.zeros_like(c)]
        else:
            n = np.hypot(c, s)
            n[n == 0] = 1.0
            out += [c / n, s / n]
    return np.stack(out, axis=1)


def _rr_links(q, offsets, rows, revolute, standard):
    """(k, n) joint values -> (k, n, 4, 4) link transforms; rows: (a, cos alpha, sin alpha, d) per
    joint; offsets: theta per joint; revolute: flags (a prismatic joint adds its value to d)."""
    k, n = q.shape
    rev = np.asarray(revolute, dtype=bool)
    theta = np.where(rev, q, 0.0) + np.asarray(offsets, dtype=float)
    ct, st = np.cos(theta), np.sin(theta)
    A = np.zeros((k, n, 4, 4))
    a, ca, sa, d = (np.array(x, dtype=float) for x in zip(*rows))
    d = d + np.where(rev, 0.0, q)
    if standard:
        A[..., 0, 0], A[..., 0, 1], A[..., 0, 2], A[..., 0, 3] = ct, -st * ca, st * sa, a * ct
        A[..., 1, 0], A[..., 1, 1], A[..., 1, 2], A[..., 1, 3] = st, ct * ca, -ct * sa, a * st
        A[..., 2, 1], A[..., 2, 2], A[..., 2, 3] = sa, ca, d
    else:
        A[..., 0, 0], A[..., 0, 1], A[..., 0, 3] = ct, -st, a
        A[..., 1, 0], A[..., 1, 1], A[..., 1, 2], A[..., 1, 3] = st * ca, ct * ca, -sa, -sa * d
        A[..., 2, 0], A[..., 2, 1], A[..., 2, 2], A[..., 2, 3] = st * sa, ct * sa, ca, ca * d
    A[..., 3, 3] = 1.0
    return A


def _rr_error(T, tgt):
    """(k, 4, 4) poses vs the (3, 4) target -> (k, 6): position error and rotation error vector."""
    K = np.einsum("ij,kmj->kim", tgt[:, :3], T[:, :3, :3])  # Rt R^T: w = vee of its skew part
    e = np.empty((T.shape[0], 6))
    e[:, :3] = tgt[None, :, 3] - T[:, :3, 3]
    e[:, 3] = 0.5 * (K[:, 2, 1] - K[:, 1, 2])
    e[:, 4] = 0.5 * (K[:, 0, 2] - K[:, 2, 0])
    e[:, 5] = 0.5 * (K[:, 1, 0] - K[:, 0, 1])
    return e


def _rr_fk_frames(q, off, rows, revolute, standard):
    """(k, n + 1, 4, 4): the base frame and the frames after each link, at joint values q (k, n)."""
    A = _rr_links(q, off, rows, revolute, standard)
    n = q.shape[1]
    F = np.empty((q.shape[0], n + 1, 4, 4))
    F[:, 0] = np.eye(4)
    for i in range(n):
        F[:, i + 1] = F[:, i] @ A[:, i]
    return F


def _rr_jacobian(F, rev, mov, standard):
    """(k, m, 6): the rows z x (p - o), z of the m moving joints (a prismatic one moves along its axis) from
    the frames F (k, n + 1, 4, 4) of _rr_fk_frames."""
    n = F.shape[1] - 1
    axes = F[:, :n] if standard else F[:, 1:]
    z, o = axes[:, :, :3, 2], axes[:, :, :3, 3]
    r = F[:, n, None, :3, 3] - o
    J = np.empty((F.shape[0], n, 6))  # (k, joint, row)
    J[:, :, 0] = z[:, :, 1] * r[:, :, 2] - z[:, :, 2] * r[:, :, 1]
    J[:, :, 1] = z[:, :, 2] * r[:, :, 0] - z[:, :, 0] * r[:, :, 2]
    J[:, :, 2] = z[:, :, 0] * r[:, :, 1] - z[:, :, 1] * r[:, :, 0]
    J[:, :, 3:] = z
    J[:, ~rev, :3] = z[:, ~rev]
    J[:, ~rev, 3:] = 0.0
    return J[:, mov]


def _rr_polish(q, tgt, offsets, rows, revolute, standard, steps=_RR_POLISH_STEPS, moving=None):
    """Levenberg-Marquardt steps on the full FK (Gauss-Newton where the Jacobian is regular); a step
    is kept only where it lowers the error, else the damping grows.

    Args:
        q: (k, n) candidate joint values [rad]; tgt: (3, 4) target DH pose.
        offsets: the n theta offsets [rad]; rows: (a, cos alpha, sin alpha, d) per joint;
        revolute: per joint, False for a prismatic one ([m]).
        moving: per joint, whether the polish may move it (None: all; the free joints of a redundant
            arm stay at their given values).

    Returns:
        (k, n) polished joint values, and (k, 4, 4) their poses.
    """
    tgt = np.asarray(tgt, dtype=float)
    q = np.array(q, dtype=float)
    off = np.asarray(offsets, dtype=float)
    F = _rr_fk_frames(q, off, rows, revolute, standard)
    n = q.shape[1]
    rev = np.asarray(revolute, dtype=bool)
    mov = np.ones(n, dtype=bool) if moving is None else np.asarray(moving, dtype=bool)
    m = int(mov.sum())
    e = _rr_error(F[:, n], tgt)
    size = np.abs(e).max(axis=1)
    lam = np.full(q.shape[0], 1e-12)
    done = ~(np.isfinite(size) & np.isfinite(q).all(axis=1)) | (size <= _RR_EXACT)
    for _ in range(steps):
        live = ~done
        if not live.any():
            break
        i = np.flatnonzero(live)
        J = _rr_jacobian(F[i], rev, mov, standard)
        H = J @ J.transpose(0, 2, 1)
        H += (lam[i] * (np.trace(H, axis1=1, axis2=2) + 1e-300))[:, None, None] * np.eye(m)
        g = J @ e[i, :, None]
        try:
            dq = np.linalg.solve(H, g)[:, :, 0]
        except np.linalg.LinAlgError:  # an exactly singular one: least squares for each
            dq = np.array([np.linalg.lstsq(h, x[:, 0], rcond=None)[0] for h, x in zip(H, g)])
        # a step longer than _RR_MAX_STEP scaled down to it (the factor is exactly 1.0 below it)
        dq = dq * (_RR_MAX_STEP / np.maximum(np.abs(dq).max(axis=1, initial=0.0), _RR_MAX_STEP))[:, None]
        qn = q[i].copy()
        qn[:, mov] += dq
        Fn = _rr_fk_frames(qn, off, rows, revolute, standard)
        en = _rr_error(Fn[:, n], tgt)
        sn = np.abs(en).max(axis=1)
        better = sn < size[i]
        k = i[better]
        q[k], F[k], e[k], size[k] = qn[better], Fn[better], en[better], sn[better]
        lam[k] *= 0.1
        lam[i[~better]] *= 100.0
        # done: at rounding level, or no longer improving once accurate (a singular Jacobian), or hopeless
        done[i] = (size[i] <= _RR_EXACT) | (~better & (size[i] < 1e-10)) | (lam[i] >= 1e3)
    return q, F[:, n]


def _rr_finish(cands, tgt, offsets, rows, revolute, standard, scale, tol, clip, limits, n, moving=None):
    """Polish, certify (FK residual <= tol), wrap to (-pi, pi], drop duplicates and apply the limits.

    Args:
        cands: flat candidates, n joint values then the free-family mask each.
        moving: the joints the polish may move (None: all; not the free joints of a redundant arm).
        scale: length scale [m]: the residual is the largest rotation-entry error and position
            error / scale, as in _residual; clip: sol -> sol within limits or None (None: no limits).

    Returns:
        The flat solution list of _solve_raw.
    """
    if not cands:
        return []
    C = np.array(cands, dtype=float).reshape(-1, n + 1)
    rev = np.asarray(revolute, dtype=bool)
    if len(C) > 1:  # candidates closer than the recall tolerance polish to one solution: keep the first
        d = C[:, None, :n] - C[None, :, :n]
        d[..., rev] = np.remainder(d[..., rev] + _PI, _TWO_PI) - _PI
        C = C[~np.triu(np.abs(d).max(axis=2) < 1e-6, 1).any(axis=0)]
    tgt = np.asarray(tgt, dtype=float)

    def polished(Q):
        Qp, Tp = _rr_polish(Q, tgt, offsets, rows, revolute, standard, moving=moving)
        res = np.maximum(np.abs(Tp[:, :3, :3] - tgt[None, :, :3]).max(axis=(1, 2)),
                         np.abs(Tp[:, :3, 3] - tgt[None, :, 3]).max(axis=1) / scale)
        return Qp, res

    Qp, res = polished(C[:, :n])
    out, kept = [], []

    def take(Q, masks, resq):
        """Keep every certified row of Q that is no kept solution yet."""
        W = Q - _TWO_PI * np.round(Q / _TWO_PI)
        Q = np.where(rev, np.where(W <= -_PI, W + _TWO_PI, W), Q)  # revolute values in (-pi, pi]
        for sol, mask, r in zip(Q.tolist(), masks, resq):
            sol = tuple(sol)
            if not r <= tol or any(max(abs(math.remainder(x - y, _TWO_PI) if rv else x - y)
                                       for x, y, rv in zip(sol, s, revolute)) < _RR_SAME for s in kept):
                continue
            kept.append(sol)
            if limits and clip is not None:
                sol = clip(sol)
                if sol is None:
                    continue
            out.extend(sol + (mask,))

    take(Qp, C[:, n].tolist(), res.tolist())
    # a candidate the polish moved far onto a regular solution (taken at the mean of a cluster of roots, between
    # two solutions that close) has its mirror image through that solution polished too, after every candidate:
    # the other solution of the pair (at a family's member, J singular, no mirror)
    mov = np.ones(n, dtype=bool) if moving is None else np.asarray(moving, dtype=bool)

    def jacobians(Q):
        return _rr_jacobian(_rr_fk_frames(Q, np.asarray(offsets, dtype=float), rows, revolute, standard), rev, mov,
                            standard)

    moved = np.abs(np.where(rev, np.remainder(Qp - C[:, :n] + _PI, _TWO_PI) - _PI, (Qp - C[:, :n]) / scale)).max(axis=1)
    far = np.flatnonzero((moved > _RR_MIRROR) & (res <= tol))
    if len(far):
        sv = np.linalg.svd(jacobians(Qp[far]), compute_uv=False)
        far = far[sv[:, -1] > _RR_REGULAR * sv[:, 0]]
    if len(far):
        Qm, resm = polished(2.0 * C[far, :n] - Qp[far])
        take(Qm, C[far, n].tolist(), resm.tolist())
    # a candidate whose polish stopped short of the pose (its residual above tol, at most _RR_FOLD) sits between two
    # solutions that close (a fold: their near-double root of det M split off the circle by rounding, taken at the
    # pair's mean), where the error's gradient vanishes: from _RR_FOLD_STEP along J's null direction, each way, the
    # polish descends onto one of the two (after every candidate and mirror)
    fold = np.flatnonzero((res > tol) & (res <= _RR_FOLD))
    if len(fold):
        v = np.linalg.svd(jacobians(Qp[fold]))[0][:, :, -1]  # (k, moving joints): J's rows are joints, so its left singular vectors
        v *= np.where(v[np.arange(len(v)), np.abs(v).argmax(axis=1)] < 0.0, -1.0, 1.0)[:, None]  # (a sign for both kernels)
        d = np.zeros((len(fold), n))
        d[:, mov] = v * np.where(rev[mov], 1.0, scale)[None, :]
        starts = np.stack((Qp[fold] + _RR_FOLD_STEP * d, Qp[fold] - _RR_FOLD_STEP * d), axis=1).reshape(-1, n)
        Qf, resf = polished(starts)
        take(Qf, np.repeat(C[fold, n], 2).tolist(), resf.tolist())
    return out

def source_text() -> str:
    """The kernel as it goes into a generated solver: this file from the marker line to this function."""
    with open(__file__, encoding="utf-8") as fh:
        text = fh.read()
    start = text.index("# ----- ikgen general 6R kernel")
    end = text.index("\n\ndef source_text")
    return text[start:end].rstrip() + "\n"
