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
    """A way to solve one unknown (token) from equations of the pool."""

    token: object
    method: str
    inputs: tuple[tuple[str, PolyElement], ...]
    eqs: tuple
    branches: int
    measure: PolyElement | None  # None when the pattern never degenerates
    measure_constant: bool
    guard: PolyElement | None = None
    complexity: int = 0
    compound: tuple | None = None  # (members, signs) for a sum of angles
    extra: dict = field(default_factory=dict)

    @property
    def score(self) -> tuple:
        return (self.branches, 0 if self.measure_constant else 1, self.complexity)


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
    key = ("lin", id(eq), ci)
    if key not in cache:
        parts = split_linear_cs(eq.poly, ci, si)
        if parts is not None and alg.is_zero(parts[0]) and alg.is_zero(parts[1]):
            parts = None  # vacuous on real configurations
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
    (eq1, a1, b1, e1), (eq2, a2, b2, e2) = lin1, lin2
    D = alg.nf(a1 * b2 - a2 * b1)
    if not D or alg.is_zero(D):
        return None
    const = alg.is_constant(D)
    if not const:
        # the pair must lose rank completely where D vanishes: a1^2+b1^2+a2^2+b2^2 ~ |D|
        vn, _ = alg.evaluate(alg.nf(a1 * a1 + b1 * b1 + a2 * a2 + b2 * b2))
        vd, _ = alg.evaluate(D)
        r = vn / np.abs(vd)
        if not (r.max() - r.min() <= 1e-7 * r.max()):
            return None
    inputs = (("a1", a1), ("b1", b1), ("e1", e1), ("a2", a2), ("b2", b2), ("e2", e2))
    return Candidate(token, "pair", inputs, (eq1, eq2), 1, D, const, complexity=_size(a1, b1, e1, a2, b2, e2), compound=compound)


def single_candidate(alg, token, lin, compound=None) -> Candidate:
    """a cos + b sin = e -> two atan2 branches, guard a^2 + b^2 - e^2 >= 0 (cos/sin when b/a vanish)."""
    eq, a, b, e = lin
    zero_a, zero_b = (not a) or alg.is_zero(a), (not b) or alg.is_zero(b)
    method = "cos" if zero_b else ("sin" if zero_a else "acos_bsin")
    if zero_b:
        b = b.ring.zero
    if zero_a:
        a = a.ring.zero
    D = alg.nf(a * a + b * b)
    guard = alg.nf(D - e * e)
    return Candidate(token, method, (("a", a), ("b", b), ("e", e)), (eq,), 2, D, alg.is_constant(D), guard=guard,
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
            if alg.is_zero(a):
                continue
            lin.append((eq, a, -r))
        elif len(coefs) == 3:
            e, b, a = coefs
            if alg.is_constant(a):
                quad.append((eq, a, b, e))
    lin.sort(key=lambda t: (_size(t[1], t[2]), t[0].order))
    out = []
    for size in range(1, MAX_LINEAR_SUBSET + 1):
        for combo in itertools.combinations(lin[:8], size):
            den = sum((a * a for _, a, _ in combo), lin[0][1].ring.zero)
            num = sum((a * e for _, a, e in combo), lin[0][1].ring.zero)
            den, num = alg.nf(den), alg.nf(num)
            if alg.is_zero(den):
                continue
            const = alg.is_constant(den)
            out.append(Candidate(token, "linear", (("num", num), ("den", den)), tuple(c[0] for c in combo), 1, den, const,
                                 complexity=_size(num, den) + 4 * size))
    for eq, a, b, e in quad:
        guard = alg.nf(b * b - 4 * a * e)
        out.append(Candidate(token, "quadratic", (("a", a), ("b", b), ("e", e)), (eq,), 2, None, True, guard=guard,
                             complexity=_size(a, b, e)))
    return out
