"""Benchmark: the C linear-algebra kernels (templates/c/linalg.c.j2) against numpy, per call.

    python benchmarks/bench_linalg.py [--reps 2000] [--cc cc] [--cflags "-O2"] [--accuracy]

Each kernel runs on a fixed set of inputs (seeded) in a C loop (the template compiled with -O2, as
`ikgen.load` builds solvers); numpy runs the same job through its Python API, where the per-call overhead
(a few µs) dominates at these sizes: that is the point of having C kernels, and it is reported as is. Medians
over 9 chunks of process CPU time (less disturbed by other load than wall time); the machine is
shared and noisy, so read the ratios of one run.

Jobs: 12x12 LU + solve; 24x24 eigenvalues; the 12x12 quadratic eigenproblem with 16 real roots and a factor
(1 + x^2)^4 in its determinant (as in Raghavan-Roth), by linearization and by the determinant (K = 8), and a
random 12x12 one; degree-16 polynomial roots; degree-8 trigonometric roots; the 14x8 left null space.
With --accuracy, also the measured accuracy on the test constructions (tests/test_c_linalg.py), the figures
quoted in docs/linalg.md.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "src"))

from ikgen.codegen.linalg import PUBLIC, c_linalg  # noqa: E402

CHUNKS = 9

HEAD = "#define _POSIX_C_SOURCE 199309L\n#include <time.h>\n"  # before the kernels' <math.h>
DRIVER = r"""
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
static double now(void) { struct timespec t; clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }
static int cmp(const void *a, const void *b) { double x = *(const double *)a, y = *(const double *)b; return x < y ? -1 : x > y; }
volatile double sink;
#define NSET 16
/* data: per set, A[144] (lu), E[576] (eig 24), Q[3 * 144] (rr-like qep), R[3 * 144] (random qep),
   C[17] (poly 16), T[18] (trig 8: a[9], b[9]), N[112] (14 x 8) */
#define SZ (144 + 576 + 432 + 432 + 17 + 18 + 112)
static double data[NSET * SZ];
#define TIME(label, body) do { \
    double med[9]; int k_, r_, s_; \
    for (k_ = 0; k_ < 9; ++k_) { double t0 = now(); \
        for (r_ = 0; r_ < reps; ++r_) { s_ = r_ % NSET; { const double *d = data + s_ * SZ; body } } \
        med[k_] = (now() - t0) / reps * 1e6; } \
    qsort(med, 9, sizeof(double), cmp); printf("%s %.3f\n", label, med[4]); } while (0)
int main(int argc, char **argv) {
    int reps = atoi(argv[2]);
    FILE *f = fopen(argv[1], "rb");
    double M[1024], wr[32], wi[32], pq[64], V[512], x[64], N[256];
    int piv[32], mu[64];
    if (!f || fread(data, sizeof(double), NSET * SZ, f) != NSET * SZ) return 1;
    fclose(f);
    TIME("lu12", { memcpy(M, d, 144 * sizeof(double)); ikgen_la_lu(12, M, piv); memcpy(x, d, 12 * sizeof(double));
                   ikgen_la_lu_solve(12, M, piv, x); sink = x[0]; });
    TIME("eig24", { ikgen_la_eig(24, d + 144, wr, wi); sink = wr[0]; });
    TIME("qep12_rr_eig", { sink = ikgen_la_qep_roots(12, d + 720, d + 864, d + 1008, 1e-6, pq, V, mu); });
    TIME("qep12_rr_det", { sink = ikgen_la_qep_roots_det(12, d + 720, d + 864, d + 1008, 8, 1e-6, pq, V, mu); });
    TIME("qep12_random", { sink = ikgen_la_qep_roots(12, d + 1152, d + 1296, d + 1440, 1e-6, pq, V, mu); });
    TIME("poly16", { sink = ikgen_la_poly_roots(16, d + 1584, 1e-6, x, mu); });
    TIME("trig8", { sink = ikgen_la_trig_roots(8, d + 1601, d + 1610, 1e-6, x, mu); });
    TIME("null_left14x8", { sink = ikgen_la_null_left(14, 8, d + 1619, 0.0, 0, N); });
    return 0;
}
"""


def _orth(rng, n):
    q, r = np.linalg.qr(rng.standard_normal((n, n)))
    return q * np.sign(np.diag(r))


def _factor(rng, xs, pairs):
    n = len(xs) + 2 * len(pairs)
    E, G = np.eye(n), np.zeros((n, n))
    for i, x in enumerate(xs):
        G[i, i] = -x
    k = len(xs)
    for u, v in pairs:
        G[k, k] = G[k + 1, k + 1] = -u
        G[k, k + 1], G[k + 1, k] = v, -v
        k += 2
    Q, R = _orth(rng, n), _orth(rng, n)
    return Q @ E @ R, Q @ G @ R


def rr_like(rng):
    """12x12 A, B, C: det(A x^2 + B x + C) = (1 + x^2)^4 P16(x), P16 with 16 real roots."""
    E1, G1 = _factor(rng, rng.standard_normal(8), [(0.0, 1.0)] * 2)
    E2, G2 = _factor(rng, rng.standard_normal(8), [(0.0, 1.0)] * 2)
    return E1 @ E2, E1 @ G2 + G1 @ E2, G1 @ G2


def trig_poly(rng, K):
    a, b = rng.standard_normal(K + 1), rng.standard_normal(K + 1)
    b[0] = 0.0
    return a, b


def half_angle_poly(a, b):
    """Ascending coefficients of (1 + x^2)^K f(2 atan x) (numpy's side of the trigonometric job)."""
    K = len(a) - 1
    P = np.polynomial.polynomial
    out = np.zeros(2 * K + 1)
    for k in range(K + 1):
        w = P.polymul(P.polypow([1.0, 1j], 2 * k), P.polypow([1.0, 0.0, 1.0], K - k))
        out[: len(w)] += a[k] * w.real + b[k] * w.imag
    return out


def numpy_qep(A, B, C):
    n = len(A)
    L = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(A, C), -np.linalg.solve(A, B)]])
    y = np.linalg.eigvals(L)
    out = []
    for r in y[np.abs(y.imag) <= 1e-9 * (1 + np.abs(y))].real:
        out.append(np.linalg.svd(A * r * r + B * r + C)[2][-1])
    return out


def numpy_median(fn, args_list, reps) -> float:
    med = []
    for _ in range(CHUNKS):
        t0 = time.process_time()
        for i in range(reps):
            fn(*args_list[i % len(args_list)])
        med.append((time.process_time() - t0) / reps * 1e6)
    return float(np.median(med))


def accuracy() -> None:
    """Errors on inputs with known answers, through the test module's ctypes wrapper."""
    sys.path.insert(0, os.path.join(ROOT, "tests"))
    import test_c_linalg as T  # noqa: E402

    with tempfile.TemporaryDirectory() as tmp:
        src, lib = os.path.join(tmp, "la.c"), os.path.join(tmp, "la.so")
        with open(src, "w", encoding="utf-8") as fh:
            fh.write(T._source())
        subprocess.run(["cc", *T.STRICT_C, "-shared", "-fPIC", src, "-o", lib, "-lm"], check=True)
        la = T.LA(lib)
        rng = np.random.default_rng(7)
        eps = np.finfo(float).eps
        rows = []
        worst = 0.0
        for n in range(4, 33):
            for _ in range(10):
                A = rng.standard_normal((n, n))
                w = la.eig(A)[0]
                ref, kappa = T._conds(A)
                worst = max(worst, (T._match(w, ref) / (eps * np.linalg.norm(A, 2) * np.maximum(kappa, 1))).max())
        rows.append(("eig, random n = 4..32: max |l - l_numpy| / (eps ||A|| kappa)", worst))
        worst = 0.0
        for n in (4, 12, 24, 32):
            for _ in range(10):
                d = np.sort(rng.uniform(-3, 3, n))
                Q = np.linalg.qr(rng.standard_normal((n, n)))[0]
                worst = max(worst, T._match(la.eig(Q @ np.diag(d) @ Q.T)[1], d).max() / np.abs(d).max())
        rows.append(("eig, Q D Q^T with known D, n = 4..32: max error / max |d|", worst))
        worst = 0.0
        for n in range(1, 33):
            A = rng.standard_normal((n, n))
            lu, piv, _ = la.lu(A)
            b = rng.standard_normal(n)
            x = la.solve(lu, piv, b)
            worst = max(worst, np.linalg.norm(A @ x - b) / (np.linalg.norm(A, 2) * np.linalg.norm(x) * eps))
        rows.append(("LU solve, n = 1..32: max ||Ax - b|| / (eps ||A|| ||x||)", worst))
        import mpmath  # a SymPy dependency: the exact roots of the rounded coefficients

        mpmath.mp.dps = 50
        P = np.polynomial.polynomial
        worst = worst2 = worst_np = 0.0
        for _ in range(300):
            d = int(rng.integers(2, 17))
            roots = T._spread(rng, -3, 3, d, 0.05)
            c = P.polyfromroots(roots)
            x, m, r = la.poly(c)
            exact = np.sort([float(mpmath.re(z)) for z in mpmath.polyroots([mpmath.mpf(v) for v in c[::-1]],
                                                                            maxsteps=200, extraprec=200)])
            scale = 1 + np.abs(exact).max()
            worst = max(worst, np.abs(x - exact).max() / scale if r == d else np.inf)
            worst_np = max(worst_np, np.abs(np.sort(np.roots(c[::-1]).real) - exact).max() / scale)
            dbl = list(roots)
            dbl[1] = dbl[0]
            x, m, r = la.poly(P.polyfromroots(dbl))
            worst2 = max(worst2, np.abs(x[np.argmin(np.abs(x - dbl[0]))] - dbl[0]) if r == d - 1 else np.inf)
        rows.append(("poly, degree 2..16, roots 0.05 apart in [-3, 3]: max error / (1 + max |root|)", worst))
        rows.append(("  (np.roots on the same, against the same exact roots)", worst_np))
        rows.append(("poly, same with one exact double root: max error of the double root", worst2))
        worst = worst2 = 0.0
        for _ in range(300):
            K = int(rng.integers(1, 9))
            roots = T._spread(rng, -np.pi, np.pi, 2 * K, 0.05)
            th, m, r = la.trig(*T._trig_from_roots(roots))
            worst = max(worst, T._circ(th, roots).max() if r == 2 * K else np.inf)
            dbl = list(roots)
            dbl[1] = dbl[0]
            th, m, r = la.trig(*T._trig_from_roots(dbl))
            worst2 = max(worst2, T._circ(th, dbl[0]).min() if r == 2 * K - 1 else np.inf)
        rows.append(("trig, degree 1..8, roots 0.05 apart: max angle error [rad]", worst))
        rows.append(("trig, same with one exact double root: its max error [rad]", worst2))
        for route in ("eig", "det"):
            worst = res = 0.0
            for _ in range(100):
                n = int(rng.integers(2, 13))
                th0 = T._spread(rng, -3.0, 3.0, 2 * n, 0.02)
                rng.shuffle(th0)
                x0 = np.tan(th0 / 2)
                (A, B, C), theta = T._qep(rng, [(1.0, v) for v in x0[:n]], [(1.0, v) for v in x0[n:]])
                pq, V, r = la.qep(A, B, C, K=None if route == "eig" else n)
                worst = max(worst, T._circ(T._angles(pq), theta).max() if r == 2 * n else np.inf)
                scale = np.linalg.norm(A) + np.linalg.norm(B) + np.linalg.norm(C)
                res = max(res, max(np.linalg.norm((p * p * A + p * q * B + q * q * C) @ v) for (p, q), v in zip(pq, V))
                          / scale)
            rows.append((f"QEP ({route}), n = 2..12, 2n real roots 0.02 apart: max angle error [rad]", worst))
            rows.append((f"QEP ({route}), same: max ||S(theta) v|| / (||A|| + ||B|| + ||C||)", res))
    for label, value in rows:
        print(f"{label:<84} {value:.2e}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=2000, help="C calls per chunk (numpy: a tenth)")
    ap.add_argument("--cc", default=os.environ.get("CC", "cc"))
    ap.add_argument("--cflags", default="-O2")
    ap.add_argument("--accuracy", action="store_true", help="also print the measured accuracy")
    args = ap.parse_args()
    if args.accuracy:
        accuracy()

    rng = np.random.default_rng(2024)
    sets = []
    for _ in range(16):
        A = rng.standard_normal((12, 12))
        E = rng.standard_normal((24, 24))
        Q = rr_like(rng)
        R = tuple(rng.standard_normal((12, 12)) for _ in range(3))
        roots = np.sort(rng.uniform(-3, 3, 8))
        c = np.polynomial.polynomial.polyfromroots(roots)
        for _ in range(4):
            z = complex(rng.uniform(-2, 2), rng.uniform(0.2, 2))
            c = np.polynomial.polynomial.polymul(c, [abs(z) ** 2, -2 * z.real, 1.0])
        a, b = trig_poly(rng, 8)
        Nm = rng.standard_normal((14, 8))
        sets.append(dict(A=A, E=E, Q=Q, R=R, c=c, a=a, b=b, N=Nm))
    blob = np.concatenate([np.concatenate([s["A"].ravel(), s["E"].ravel(), *(M.ravel() for M in s["Q"]),
                                           *(M.ravel() for M in s["R"]), s["c"], s["a"], s["b"], s["N"].ravel()])
                           for s in sets])
    with tempfile.TemporaryDirectory() as tmp:
        data = os.path.join(tmp, "data.bin")
        blob.astype(np.float64).tofile(data)
        src = os.path.join(tmp, "bench.c")
        with open(src, "w", encoding="utf-8") as fh:
            fh.write(HEAD + c_linalg(["lu", "lu_solve", "eig", "qep_roots", "qep_roots_det", "poly_roots", "trig_roots",
                               "null_left"]) + DRIVER)
        exe = os.path.join(tmp, "bench")
        subprocess.run([args.cc, "-std=c99", *args.cflags.split(), "-o", exe, src, "-lm"], check=True)
        out = subprocess.run([exe, data, str(args.reps)], capture_output=True, text=True, check=True).stdout
    c_us = {k: float(v) for k, v in (line.split() for line in out.splitlines())}

    nreps = max(args.reps // 10, 20)
    np_us = {
        "lu12": numpy_median(np.linalg.solve, [(s["A"], s["A"][:, 0]) for s in sets], nreps),
        "eig24": numpy_median(np.linalg.eigvals, [(s["E"],) for s in sets], nreps),
        "qep12_rr_eig": numpy_median(numpy_qep, [s["Q"] for s in sets], nreps),
        "qep12_rr_det": float("nan"),
        "qep12_random": numpy_median(numpy_qep, [s["R"] for s in sets], nreps),
        "poly16": numpy_median(lambda c: np.roots(c[::-1]), [(s["c"],) for s in sets], nreps),
        "trig8": numpy_median(lambda c: np.roots(c[::-1]), [(half_angle_poly(s["a"], s["b"]),) for s in sets], nreps),
        "null_left14x8": numpy_median(lambda M: np.linalg.qr(M, mode="complete")[0][:, 8:], [(s["N"],) for s in sets],
                                      nreps),
    }
    what = {
        "lu12": ("12x12 LU + one solve", "np.linalg.solve"),
        "eig24": ("24x24 real eigenvalues", "np.linalg.eigvals"),
        "qep12_rr_eig": ("QEP 12x12, 16 real roots, linearized", "eigvals(2n) + svd per real root"),
        "qep12_rr_det": ("QEP 12x12, same, by the determinant K=8", "-"),
        "qep12_random": ("QEP 12x12, random coefficients", "eigvals(2n) + svd per real root"),
        "poly16": ("degree-16 polynomial, 8 real roots", "np.roots"),
        "trig8": ("trigonometric degree 8 (16 in x)", "np.roots of the half-angle poly"),
        "null_left14x8": ("left null space of 14x8", "np.linalg.qr complete"),
    }
    print(f"{'job':<44} {'C [us]':>9} {'numpy [us]':>11} {'numpy / C':>10}   numpy call")
    for k, (label, ref) in what.items():
        ratio = np_us[k] / c_us[k] if np.isfinite(np_us[k]) else float("nan")
        print(f"{label:<44} {c_us[k]:>9.2f} {np_us[k]:>11.2f} {ratio:>10.1f}   {ref}")
    print(f"(C: {args.cc} {args.cflags}, median of {CHUNKS} chunks of {args.reps} calls over 16 input sets; "
          f"numpy {np.__version__}: {nreps} calls per chunk)")


if __name__ == "__main__":
    main()
