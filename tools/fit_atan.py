"""Fit the polynomial of the generated C's atan2 (ikgen's own, no libm call).

atan(t) = t * P(t^2) on |t| <= tan(pi/8), after the reductions |y| <= |x| and t -> (t-1)/(t+1).
P is fitted in the Chebyshev basis at Chebyshev nodes against 50-digit values, then printed in the
monomial basis for Horner evaluation. Run: python tools/fit_atan.py
"""

import mpmath as mp
import numpy as np

mp.mp.dps = 50
T8 = mp.tan(mp.pi / 8)
U = float(T8 * T8)


def g(u):
    u = mp.mpf(u)
    if u == 0:
        return mp.mpf(1)
    r = mp.sqrt(u)
    return mp.atan(r) / r


def fit(deg: int, nodes: int = 400):
    k = np.arange(nodes)
    x = np.cos(np.pi * (k + 0.5) / nodes)  # Chebyshev nodes in [-1, 1]
    u = (x + 1) * U / 2
    y = np.array([float(g(v)) for v in u])
    cheb = np.polynomial.chebyshev.Chebyshev.fit(u, y, deg, domain=[0, U])
    return cheb.convert(kind=np.polynomial.Polynomial, domain=[0, U], window=[0, U]).coef


def max_error(coef, samples: int = 20000):
    worst = 0.0
    for t in np.linspace(0, float(T8), samples):
        p = 0.0
        for c in coef[::-1]:
            p = p * (t * t) + c
        worst = max(worst, abs(float(mp.atan(mp.mpf(t)) - mp.mpf(t * p))))
    return worst


if __name__ == "__main__":
    for deg in (9, 10, 11, 12):
        coef = fit(deg)
        print(deg, max_error(coef))
    coef = fit(11)
    print(", ".join(repr(float(c)) for c in coef))
