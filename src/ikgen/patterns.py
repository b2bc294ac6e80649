"""Named pattern solvers. Each turns equations in one unknown into a candidate step.

An equation is a polynomial E == 0 over the derivation ring. For a revolute unknown with
cos/sin generators (c, s) it must be linear: E = a c + b s - e. For a prismatic unknown q it is
linear (a q - e) or quadratic (a q^2 + b q + e).

Patterns:
    pair       a1 c + b1 s = e1, a2 c + b2 s = e2        -> theta = atan2(a1 e2 - a2 e1, e1 b2 - e2 b1)
    acos_bsin  a c + b s = e                              -> theta = atan2(b, a) +- atan2(sqrt(a^2+b^2-e^2), e)
    cos / sin  the same with b = 0 / a = 0
    linear     a_i q = e_i (least squares over i)         -> q = sum(a_i e_i) / sum(a_i^2)
    quadratic  a q^2 + b q + e = 0                        -> two roots, guard b^2 - 4 a e >= 0
    quartic    k0 + kc c + ks s + kcc c^2 + kcs c s = 0   -> a quartic in tan(theta / 2): up to four roots
               (from two equations whose coefficient vectors in another joint are orthogonal: squaring
               and adding eliminates that joint, as in Pieper's positioning arms)

Each function here is pure: ring elements in, `Candidate`s out; the numeric judgement (is a
coefficient zero or constant on real configurations) is delegated to the `Algebra`.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import numpy as np
from sympy.polys.rings import PolyElement

MAX_PAIR_EQUATIONS = 10
MAX_LINEAR_SUBSET = 3


@dataclass
class Candidate:
    """A way to solve one unknown (token) from equations of the pool.

    Numeric properties (is the divisor constant?) are judged on sampled configurations; the
    symbolic measure and guard are formed only when asked for.
    """

    token: object
    method: str
    inputs: tuple[tuple[str, PolyElement], ...]
    eqs: tuple
    branches: int
    measure_constant: bool
    alg: object = None
    complexity: int = 0
    compound: tuple | None = None
    _cache: dict = field(default_factory=dict)

    @property
    def score(self) -> tuple:
        return (self.branches, 0 if self.measure_constant else 1, self.complexity)

    def _get(self, name: str):
        return dict(self.inputs)[name]

    @property
    def measure(self) -> PolyElement | None:
        """The quantity whose vanishing makes this step degenerate (None if it never does)."""
        if "measure" not in self._cache:
            nf = self.alg.nf
            g = self._get
            if self.method == "pair":
                m = nf(g("a1") * g("b2") - g("a2") * g("b1"))
            elif self.method in ("acos_bsin", "cos", "sin"):
                m = nf(g("a") * g("a") + g("b") * g("b"))
            elif self.method == "linear":
                m = g("den")
            else:
                m = None
            self._cache["measure"] = m
        return self._cache["measure"]

    @property
    def guard(self) -> PolyElement | None:
        """Must be >= 0 for a real solution."""
        if "guard" not in self._cache:
            g = self._get
            if self.method in ("acos_bsin", "cos", "sin"):
                gd = self.alg.nf(self.measure - g("e") * g("e"))
            elif self.method == "quadratic":
                gd = self.alg.nf(g("b") * g("b") - 4 * g("a") * g("e"))
            else:
                gd = None
            self._cache["guard"] = gd
        return self._cache["guard"]


def _zero(vals, scale) -> bool:
    return bool(np.all(np.abs(vals) <= 1e-9 * scale + 1e-300))


def _constant(vals, scale) -> bool:
    ref = np.max(np.abs(vals))
    return bool(ref > 0 and np.ptp(vals) <= 1e-9 * max(ref, float(np.max(scale))))


def split_linear_cs(E: PolyElement, ci: int, si: int):
    """E = a c + b s + r with a, b, r free of c and s. Returns (a, b, -r) or None."""
    R = E.ring
    a, b, r = {}, {}, {}
    for monom, coeff in E.items():
        ec, es = monom[ci], monom[si]
        if ec + es > 1:
            return None
        m = list(monom)
        m[ci] = m[si] = 0
        m = tuple(m)
        target = a if ec else (b if es else r)
        target[m] = target.get(m, 0) + coeff
    return R.from_dict(a), R.from_dict(b), -R.from_dict(r)


def split_poly_q(E: PolyElement, qi: int):
    """E = sum_k coef_k q^k. Returns [coef_0, coef_1, ...]."""
    R = E.ring
    parts: dict[int, dict] = {}
    for monom, coeff in E.items():
        k = monom[qi]
        m = list(monom)
        m[qi] = 0
        parts.setdefault(k, {})[tuple(m)] = coeff
    deg = max(parts) if parts else 0
    return [R.from_dict(parts.get(k, {})) for k in range(deg + 1)]


def _size(*polys) -> int:
    return sum(len(p) for p in polys)


def _linear_part(alg, eq, ci, si, cache):
    """(a, b, e) of a c + b s = e, with their sampled values, or None if not linear or vacuous."""
    key = ("lin", id(eq), ci)
    if key not in cache:
        parts = split_linear_cs(eq.poly, ci, si)
        if parts is not None:
            (va, sa), (vb, sb), (ve, se) = (alg.evaluate(x) for x in parts)
            if _zero(va, sa) and _zero(vb, sb):
                parts = None  # vacuous on real configurations
            else:
                parts = parts + ((va, sa, vb, sb, ve, se),)
        cache[key] = parts
    return cache[key]


def _related(e1, e2) -> bool:
    """Entries of one form that share a row or a column: components of one rotated vector."""
    if e1.form != e2.form or e1.kind != "entry" or e2.kind != "entry":
        return False
    (r1, c1), (r2, c2) = e1.entries[0], e2.entries[0]
    return r1 == r2 or c1 == c2


def pair_candidate(alg, token, lin1, lin2, compound=None) -> Candidate | None:
    """sin/cos pair -> atan2: two equations a_i c + b_i s = e_i with a non-degenerate 2x2 system."""
    (eq1, a1, b1, e1, n1), (eq2, a2, b2, e2, n2) = lin1, lin2
    va1, sa1, vb1, sb1 = n1[:4]
    va2, sa2, vb2, sb2 = n2[:4]
    D = va1 * vb2 - va2 * vb1
    scale = (sa1 + sb1) * (sa2 + sb2)
    if _zero(D, scale):
        return None
    const = _constant(D, scale)
    if not const:
        # the pair must lose rank completely where D vanishes: a1^2+b1^2+a2^2+b2^2 ~ |D|
        r = (va1 ** 2 + vb1 ** 2 + va2 ** 2 + vb2 ** 2) / np.abs(D)
        if not (r.max() - r.min() <= 1e-7 * r.max()):
            return None
    inputs = (("a1", a1), ("b1", b1), ("e1", e1), ("a2", a2), ("b2", b2), ("e2", e2))
    return Candidate(token, "pair", inputs, (eq1, eq2), 1, const, alg, complexity=_size(a1, b1, e1, a2, b2, e2),
                     compound=compound)


def single_candidate(alg, token, lin, compound=None) -> Candidate:
    """a cos + b sin = e -> two atan2 branches, guard a^2 + b^2 - e^2 >= 0 (cos/sin when b/a vanish)."""
    eq, a, b, e, (va, sa, vb, sb, ve, se) = lin
    zero_a, zero_b = (not a) or _zero(va, sa), (not b) or _zero(vb, sb)
    method = "cos" if zero_b else ("sin" if zero_a else "acos_bsin")
    if zero_b:
        b, vb = b.ring.zero, 0 * vb
    if zero_a:
        a, va = a.ring.zero, 0 * va
    D = va * va + vb * vb
    return Candidate(token, method, (("a", a), ("b", b), ("e", e)), (eq,), 2, _constant(D, (sa + sb) ** 2), alg,
                     complexity=_size(a, b, e), compound=compound)


def revolute_candidates(alg, token, eqs, ci: int, si: int, compound=None, cache=None) -> list[Candidate]:
    """Candidates for an angle whose cos/sin are generators ci/si."""
    cache = {} if cache is None else cache
    lin = []
    for eq in eqs:
        parts = _linear_part(alg, eq, ci, si, cache)
        if parts is not None:
            lin.append((eq, *parts))
    lin.sort(key=lambda t: (_size(t[1], t[2], t[3]), t[0].order))
    small = {id(t[0]) for t in lin[:MAX_PAIR_EQUATIONS]}
    out = []
    for x, y in itertools.combinations(lin, 2):
        if not (_related(x[0], y[0]) or (id(x[0]) in small and id(y[0]) in small)):
            continue
        key = ("pair", id(x[0]), id(y[0]), ci, id(compound))
        if key not in cache:
            cache[key] = pair_candidate(alg, token, x, y, compound)
        if cache[key] is not None:
            out.append(cache[key])
    for x in lin:
        key = ("single", id(x[0]), ci, id(compound))
        if key not in cache:
            cache[key] = single_candidate(alg, token, x, compound)
        out.append(cache[key])
    return out


def prismatic_candidates(alg, token, eqs, qi: int) -> list[Candidate]:
    """Candidates for a prismatic joint value (generator qi)."""
    lin, quad = [], []
    for eq in eqs:
        coefs = split_poly_q(eq.poly, qi)
        if len(coefs) == 2:
            a, r = coefs[1], coefs[0]
            va, sa = alg.evaluate(a)
            if _zero(va, sa):
                continue
            lin.append((eq, a, -r, va, sa))
        elif len(coefs) == 3:
            e, b, a = coefs
            va, sa = alg.evaluate(a)
            if _constant(va, sa):
                quad.append((eq, a, b, e))
    lin.sort(key=lambda t: (_size(t[1], t[2]), t[0].order))
    out = []
    for size in range(1, MAX_LINEAR_SUBSET + 1):
        for combo in itertools.combinations(lin[:8], size):
            dv = sum(c[3] ** 2 for c in combo)
            ds = sum(c[4] ** 2 for c in combo)
            if _zero(dv, ds):
                continue
            den = alg.nf(sum((a * a for _, a, _, _, _ in combo), lin[0][1].ring.zero))
            num = alg.nf(sum((a * e for _, a, e, _, _ in combo), lin[0][1].ring.zero))
            out.append(Candidate(token, "linear", (("num", num), ("den", den)), tuple(c[0] for c in combo), 1,
                                 _constant(dv, ds), alg, complexity=_size(num, den) + 4 * size))
    for eq, a, b, e in quad:
        out.append(Candidate(token, "quadratic", (("a", a), ("b", b), ("e", e)), (eq,), 2, True, alg,
                             complexity=_size(a, b, e)))
    return out


def split_quadratic_cs(E: PolyElement, ci: int, si: int):
    """E = k0 + kc c + ks s + kcc c^2 + kcs c s (normal form: s^2 -> 1 - c^2). Returns the five
    coefficients (free of c and s), or None when E has a higher degree in c, s."""
    R = E.ring
    parts: dict[tuple[int, int], dict] = {}
    for monom, coeff in E.items():
        key = (monom[ci], monom[si])
        if key not in ((0, 0), (1, 0), (0, 1), (2, 0), (1, 1)):
            return None
        m = list(monom)
        m[ci] = m[si] = 0
        parts.setdefault(key, {})[tuple(m)] = coeff
    return tuple(R.from_dict(parts.get(k, {})) for k in ((0, 0), (1, 0), (0, 1), (2, 0), (1, 1)))


def quartic_candidates(alg, token, eqs, ci: int, si: int) -> list[Candidate]:
    """Candidates for an angle from one equation of degree 2 in its cos/sin (a quartic in the half-angle
    tangent); equations of degree 1 are left to the linear patterns."""
    out = []
    for eq in eqs:
        parts = split_quadratic_cs(eq.poly, ci, si)
        if parts is None:
            continue
        vals = [alg.evaluate(x) for x in parts]
        if all(_zero(v, sc) for v, sc in vals[3:]):
            continue  # degree 1: a linear pattern's equation
        inputs = tuple(zip(("k0", "kc", "ks", "kcc", "kcs"), parts))
        out.append(Candidate(token, "quartic", inputs, (eq,), 4, True, alg, complexity=_size(*parts)))
    return out


def _ratio_poly(alg, num, den):
    """num / den as (n, d), ring elements free of joints, when the ratio of the two polynomials is a
    constant of the arm (exactly: d num == n den); else None."""
    import sympy as sp

    n_expr, d_expr = sp.fraction(sp.cancel(num.as_expr() / den.as_expr()))
    R = num.ring
    try:
        n, d = R(n_expr), R(d_expr)
    except Exception:  # not a polynomial of the ring: leave it
        return None
    if alg.tokens(n) or alg.tokens(d) or alg.nf(d * num - n * den):
        return None
    return n, d


def orthogonal_pair(alg, lin1, lin2):
    """Two equations a_k c + b_k s = e_k (k = 1, 2) that lose the angle when squared and added:

    first E1 + mu E2 with the constant mu that makes (a1, b1) orthogonal to (a2, b2), if there is one
    (Pieper's |p|^2 - 2 d1 p_z); then, when the squared lengths are in a constant ratio lambda^2 = n / d,
    c^2 + s^2 = 1 gives n e1^2 + d e2^2 = d (a2^2 + b2^2). Returns (lhs, rhs) of that equation, or None.
    """
    (a1, b1, e1, n1), (a2, b2, e2, n2) = lin1, lin2
    va1, sa1, vb1, sb1 = n1[:4]
    va2, sa2, vb2, sb2 = n2[:4]
    scale = (sa1 + sb1) * (sa2 + sb2) + 1e-300
    N2 = va2 * va2 + vb2 * vb2
    if np.any(N2 <= 1e-12 * scale):
        return None
    dot = va1 * va2 + vb1 * vb2
    nf = alg.nf
    if not _zero(dot, scale):
        mu = -dot / N2
        if np.ptp(mu) > 1e-9 * (np.max(np.abs(mu)) + 1e-300):
            return None
        mu_nd = _ratio_poly(alg, nf(-(a1 * a2 + b1 * b2)), nf(a2 * a2 + b2 * b2))
        if mu_nd is None:
            return None
        n, d = mu_nd
        a1, b1, e1 = nf(d * a1 + n * a2), nf(d * b1 + n * b2), nf(d * e1 + n * e2)
        va1, vb1 = alg.evaluate(a1)[0], alg.evaluate(b1)[0]
    N1 = va1 * va1 + vb1 * vb1
    if np.any(N1 <= 1e-12 * scale):
        return None
    ratio = N2 / N1
    if np.ptp(ratio) > 1e-9 * np.max(ratio):
        return None
    P1, P2 = nf(a1 * a1 + b1 * b1), nf(a2 * a2 + b2 * b2)
    if nf(a1 * a2 + b1 * b2):
        return None  # orthogonal only at the samples
    lam = _ratio_poly(alg, P2, P1)
    if lam is None:
        return None
    n, d = lam
    return nf(n * e1 * e1 + d * e2 * e2), nf(d * P2)
