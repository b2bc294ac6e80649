"""The C linear-algebra kernels (templates/c/linalg.c.j2) on their own, against numpy.

The template is rendered with every routine and a few extern wrappers, compiled with strict C99 flags
(and once as C++, once under AddressSanitizer/UBSan, and once per routine alone to check the dependency
table), and called through ctypes on: random matrices, matrices with known eigenvalues (Q D Q^-1),
repeated and Jordan eigenvalues, symmetric and highly non-normal matrices, polynomials and trigonometric
polynomials with known (double, near-double, large, zero) roots, and quadratic matrix polynomials built from
known real roots, with roots at infinity, ill-conditioned leading matrices and double roots. A missing compiler
fails the tests.
"""

from __future__ import annotations

import ctypes
import os
import re
import shutil
import subprocess

import numpy as np
import pytest

from ikgen.codegen.linalg import DEPENDS, PUBLIC, c_linalg, closure

STRICT_C = ["-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic"]
STRICT_CXX = ["-x", "c++", "-std=c++11", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic"]
EPS = np.finfo(float).eps
EBADARG, ENOCONV, EDEGEN = -1, -2, -3

# one extern wrapper per public routine (ctypes cannot call static functions)
WRAPPERS = {
    "norm1": "double t_norm1(int m, int k, const double *a) { return ikgen_la_norm1(m, k, a); }",
    "lu": "int t_lu(int n, double *a, int *p) { return ikgen_la_lu(n, a, p); }",
    "lu_solve": "void t_lu_solve(int n, const double *a, const int *p, double *b) { ikgen_la_lu_solve(n, a, p, b); }",
    "lu_solve_t": "void t_lu_solve_t(int n, const double *a, const int *p, double *b) { ikgen_la_lu_solve_t(n, a, p, b); }",
    "lu_det": "double t_lu_det(int n, const double *a, const int *p, int *e) { return ikgen_la_lu_det(n, a, p, e); }",
    "lu_rcond": "double t_lu_rcond(int n, const double *a, const int *p, double an) { return ikgen_la_lu_rcond(n, a, p, an); }",
    "qr": "void t_qr(int m, int k, double *a, double *tau, int *perm) { ikgen_la_qr(m, k, a, tau, perm); }",
    "qr_qt": "void t_qr_qt(int m, int k, const double *a, const double *t, double *b) { ikgen_la_qr_qt(m, k, a, t, b); }",
    "qr_q": "void t_qr_q(int m, int k, const double *a, const double *t, double *b) { ikgen_la_qr_q(m, k, a, t, b); }",
    "null_left": "int t_null_left(int m, int k, const double *a, double r, int d, double *N) "
                 "{ return ikgen_la_null_left(m, k, a, r, d, N); }",
    "null_right": "int t_null_right(int m, int k, const double *a, double r, int d, double *N) "
                  "{ return ikgen_la_null_right(m, k, a, r, d, N); }",
    "lstsq": "int t_lstsq(int m, int k, const double *a, const double *b, double r, double *x) "
             "{ return ikgen_la_lstsq(m, k, a, b, r, x); }",
    "hqr": "int t_hqr(int n, double *h, double *wr, double *wi) { return ikgen_la_hqr(n, h, wr, wi); }",
    "eig": "int t_eig(int n, const double *a, double *wr, double *wi) { return ikgen_la_eig(n, a, wr, wi); }",
    "null_vec": "int t_null_vec(int n, const double *s, double *v, double *w) { return ikgen_la_null_vec(n, s, v, w); }",
    "eigvec": "int t_eigvec(int n, const double *a, double l, double *v) { return ikgen_la_eigvec(n, a, l, v); }",
    "poly_roots": "int t_poly_roots(int d, const double *c, double tol, double *x, int *m) "
                  "{ return ikgen_la_poly_roots(d, c, tol, x, m); }",
    "trig_roots": "int t_trig_roots(int k, const double *a, const double *b, double tol, double *x, int *m) "
                  "{ return ikgen_la_trig_roots(k, a, b, tol, x, m); }",
    "qep_eval": "void t_qep_eval(int n, const double *A, const double *B, const double *C, double p, double q, double *s) "
                "{ ikgen_la_qep_eval(n, A, B, C, p, q, s); }",
    "qep_roots": "int t_qep_roots(int n, const double *A, const double *B, const double *C, double tol, double *pq, "
                 "double *V, int *m) { return ikgen_la_qep_roots(n, A, B, C, tol, pq, V, m); }",
    "qep_roots_det": "int t_qep_roots_det(int n, const double *A, const double *B, const double *C, int K, double tol, "
                     "double *pq, double *V, int *m) { return ikgen_la_qep_roots_det(n, A, B, C, K, tol, pq, V, m); }",
}

# Runs every routine over its whole size range and on degenerate and non-finite input, for the sanitizers.
SELFTEST = r"""
#include <stdio.h>
static unsigned long s_ = 12345;
static double rnd(void) { s_ = s_ * 6364136223846793005UL + 1442695040888963407UL; return ((double)(s_ >> 11) / 9007199254740992.0) * 2.0 - 1.0; }
static void fill(double *a, int n, int mode) {
    int i;
    for (i = 0; i < n; ++i) a[i] = mode == 0 ? rnd() : mode == 1 ? 0.0 : (i % 3 == 0 ? rnd() : 0.0);
}
int main(void) {
    double a[1024], b[1024], c[1024], w1[1024], w2[1024], v[64], u[64], x[64], pq[128], V[1024];
    int piv[64], mu[64], n, m, k, mode, e, r;
    double acc = 0.0;
    for (mode = 0; mode < 3; ++mode) {
        for (n = 1; n <= 32; ++n) {
            fill(a, n * n, mode);
            for (k = 0; k < n * n; ++k) b[k] = a[k];
            ikgen_la_lu(n, b, piv);
            fill(v, n, 0);
            ikgen_la_lu_solve(n, b, piv, v);
            ikgen_la_lu_solve_t(n, b, piv, v);
            acc += ikgen_la_lu_det(n, b, piv, &e) + ikgen_la_lu_rcond(n, b, piv, ikgen_la_norm1(n, n, a));
            acc += ikgen_la_eig(n, a, w1, w2);
            for (k = 0; k < n * n; ++k) b[k] = a[k];
            acc += ikgen_la_hqr(n, b, w1, w2);
            acc += ikgen_la_eigvec(n, a, w1[0], v) + ikgen_la_null_vec(n, a, v, u);
            for (m = 1; m <= 32; m += 5) {
                fill(c, m * n, mode);
                acc += ikgen_la_null_left(m, n, c, 1e-9, 1, V) + ikgen_la_null_right(m, n, c, 0.0, 0, V);
                fill(x, m, 0);
                acc += ikgen_la_lstsq(m, n, c, x, 0.0, v);
                for (k = 0; k < m * n; ++k) b[k] = c[k];
                ikgen_la_qr(m, n, b, w1, NULL);
                ikgen_la_qr_qt(m, n, b, w1, x);
                ikgen_la_qr_q(m, n, b, w1, x);
            }
            if (n <= 16) {
                fill(b, n * n, mode);
                fill(c, n * n, 0);
                r = ikgen_la_qep_roots(n, a, b, c, 1e-6, pq, V, mu);
                acc += r;
                for (k = 1; k <= n; k += 3) acc += ikgen_la_qep_roots_det(n, a, b, c, k, 1e-6, pq, V, k % 2 ? mu : NULL);
                ikgen_la_qep_eval(n, a, b, c, 0.6, 0.8, w1);
                r = ikgen_la_trig_roots(n, a, b, 1e-6, x, mu);
                acc += r;
            }
            acc += ikgen_la_poly_roots(n, a, 1e-6, x, mu) + ikgen_la_poly_roots(n, a, 1e-6, x, NULL);
        }
    }
    for (n = 0; n < 4; ++n) {  /* non-finite and out-of-range input: error codes, no crash */
        a[0] = n == 0 ? NAN : n == 1 ? INFINITY : -INFINITY;
        r = ikgen_la_eig(3, a, w1, w2) + ikgen_la_poly_roots(3, a, 1e-6, x, mu) + ikgen_la_trig_roots(2, a, a + 3, 1e-6, x, mu)
            + ikgen_la_qep_roots(3, a, b, c, 1e-6, pq, V, mu) + ikgen_la_qep_roots_det(3, a, b, c, 2, 1e-6, pq, V, mu)
            + ikgen_la_null_left(3, 2, a, 0.0, 0, V) + ikgen_la_lstsq(3, 2, a, x, 0.0, v) + ikgen_la_null_vec(2, a, v, u);
        if (n < 3 && r != 8 * IKGEN_LA_EBADARG) { printf("bad %d\n", r); return 1; }
    }
    if (ikgen_la_eig(33, a, w1, w2) != IKGEN_LA_EBADARG || ikgen_la_qep_roots(17, a, b, c, 1e-6, pq, V, NULL) != IKGEN_LA_EBADARG
        || ikgen_la_poly_roots(33, a, 1e-6, x, mu) != IKGEN_LA_EBADARG) return 1;
    printf("ok %d\n", acc == acc);
    return 0;
}
"""


def _tool(*names: str) -> str:
    for n in names:
        path = shutil.which(n)
        if path:
            return path
    raise AssertionError(f"none of {', '.join(names)} found: the C kernel tests need a C/C++ compiler")


def _run(cmd: list[str], **kw) -> subprocess.CompletedProcess:
    res = subprocess.run(cmd, capture_output=True, text=True, **kw)
    assert res.returncode == 0, f"{' '.join(cmd)} failed ({res.returncode}):\n{res.stdout}\n{res.stderr}"
    return res


def _source(parts=PUBLIC, extra: str = "") -> str:
    return c_linalg(parts) + "\n" + "\n".join(WRAPPERS[p] for p in parts) + "\n" + extra


D = np.ctypeslib.ndpointer(dtype=np.float64, flags="C_CONTIGUOUS")
I32 = np.ctypeslib.ndpointer(dtype=np.int32, flags="C_CONTIGUOUS")
ci, cd = ctypes.c_int, ctypes.c_double
SIGS = {
    "norm1": (cd, ci, ci, D), "lu": (ci, ci, D, I32), "lu_solve": (None, ci, D, I32, D),
    "lu_solve_t": (None, ci, D, I32, D), "lu_det": (cd, ci, D, I32, ctypes.POINTER(ci)),
    "lu_rcond": (cd, ci, D, I32, cd), "qr": (None, ci, ci, D, D, I32), "qr_qt": (None, ci, ci, D, D, D),
    "qr_q": (None, ci, ci, D, D, D), "null_left": (ci, ci, ci, D, cd, ci, D), "null_right": (ci, ci, ci, D, cd, ci, D),
    "lstsq": (ci, ci, ci, D, D, cd, D), "hqr": (ci, ci, D, D, D), "eig": (ci, ci, D, D, D),
    "null_vec": (ci, ci, D, D, D), "eigvec": (ci, ci, D, cd, D), "poly_roots": (ci, ci, D, cd, D, I32),
    "trig_roots": (ci, ci, D, D, cd, D, I32), "qep_eval": (None, ci, D, D, D, cd, cd, D),
    "qep_roots": (ci, ci, D, D, D, cd, D, D, I32), "qep_roots_det": (ci, ci, D, D, D, ci, cd, D, D, I32),
}


def _c(a) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64)


class LA:
    """numpy-facing calls of the compiled kernels."""

    def __init__(self, path: str):
        self.lib = ctypes.CDLL(path)
        for name, (res, *args) in SIGS.items():
            f = getattr(self.lib, "t_" + name)
            f.restype = res
            f.argtypes = args

    def lu(self, A):
        a, n = _c(A).copy(), len(A)
        piv = np.zeros(n, np.int32)
        info = self.lib.t_lu(n, a, piv)
        return a, piv, info

    def solve(self, lu, piv, b, trans=False):
        x = _c(b).copy()
        (self.lib.t_lu_solve_t if trans else self.lib.t_lu_solve)(len(piv), lu, piv, x)
        return x

    def det(self, lu, piv):
        e = ci(0)
        m = self.lib.t_lu_det(len(piv), lu, piv, ctypes.byref(e))
        return m, e.value

    def rcond(self, A):
        lu, piv, _ = self.lu(A)
        return self.lib.t_lu_rcond(len(A), lu, piv, self.lib.t_norm1(len(A), len(A), _c(A)))

    def null_left(self, A, rtol=0.0, min_dim=0):
        m, k = A.shape
        N = np.zeros(m * m)
        d = self.lib.t_null_left(m, k, _c(A), rtol, min_dim, N)
        return N[: max(d, 0) * m].reshape(-1, m), d

    def null_right(self, A, rtol=0.0, min_dim=0):
        m, k = A.shape
        N = np.zeros(k * k)
        d = self.lib.t_null_right(m, k, _c(A), rtol, min_dim, N)
        return N[: max(d, 0) * k].reshape(-1, k), d

    def lstsq(self, A, b, rtol=0.0):
        m, k = A.shape
        x = np.zeros(k)
        r = self.lib.t_lstsq(m, k, _c(A), _c(b), rtol, x)
        return x, r

    def qr(self, A, pivot=True):
        m, k = A.shape
        a, tau, perm = _c(A).copy(), np.zeros(min(m, k)), np.zeros(k, np.int32)
        if pivot:
            self.lib.t_qr(m, k, a, tau, perm)
        else:
            self.lib.t_qr.argtypes = [ci, ci, D, D, ctypes.c_void_p]
            self.lib.t_qr(m, k, a, tau, None)
            self.lib.t_qr.argtypes = list(SIGS["qr"][1:])
        return a, tau, perm

    def eig(self, A):
        n = len(A)
        wr, wi = np.zeros(n), np.zeros(n)
        r = self.lib.t_eig(n, _c(A), wr, wi)
        return wr + 1j * wi, wr, wi, r

    def hqr(self, H):
        n = len(H)
        wr, wi = np.zeros(n), np.zeros(n)
        r = self.lib.t_hqr(n, _c(H).copy(), wr, wi)
        return wr + 1j * wi, r

    def eigvec(self, A, lam):
        v = np.zeros(len(A))
        assert self.lib.t_eigvec(len(A), _c(A), lam, v) == 0
        return v

    def null_vec(self, S):
        v, w = np.zeros(len(S)), np.zeros(len(S))
        assert self.lib.t_null_vec(len(S), _c(S), v, w) == 0
        return v, w

    def poly(self, c, tol=1e-6):
        """Real roots of sum c[k] x^k."""
        d = len(c) - 1
        x, m = np.zeros(max(d, 1)), np.zeros(max(d, 1), np.int32)
        r = self.lib.t_poly_roots(d, _c(c), tol, x, m)
        return x[: max(r, 0)], m[: max(r, 0)], r

    def trig(self, a, b, tol=1e-6):
        K = len(a) - 1
        x, m = np.zeros(max(2 * K, 1)), np.zeros(max(2 * K, 1), np.int32)
        r = self.lib.t_trig_roots(K, _c(a), _c(b), tol, x, m)
        return x[: max(r, 0)], m[: max(r, 0)], r

    def qep(self, A, B, C, tol=1e-6, K=None, mult=False):
        n = len(A)
        pq, V, m = np.zeros(4 * n), np.zeros(2 * n * n), np.zeros(2 * n, np.int32)
        if K is None:
            r = self.lib.t_qep_roots(n, _c(A), _c(B), _c(C), tol, pq, V, m)
        else:
            r = self.lib.t_qep_roots_det(n, _c(A), _c(B), _c(C), K, tol, pq, V, m)
        k = max(r, 0)
        out = pq[: 2 * k].reshape(k, 2), V[: k * n].reshape(k, n), r
        return out + (m[:k],) if mult else out

    def qep_eval(self, A, B, C, p, q):
        S = np.zeros(A.size)
        self.lib.t_qep_eval(len(A), _c(A), _c(B), _c(C), p, q, S)
        return S.reshape(A.shape)


@pytest.fixture(scope="module")
def la(tmp_path_factory) -> LA:
    d = tmp_path_factory.mktemp("linalg")
    src = d / "la.c"
    src.write_text(_source(), encoding="utf-8")
    lib = d / "la.so"
    _run([_tool("cc", "gcc", "clang"), *STRICT_C, "-shared", "-fPIC", str(src), "-o", str(lib), "-lm"])
    return LA(str(lib))


# ---------------------------------------------------------------------------------------- build
def test_compiles_strict_c99_and_cxx(tmp_path):
    src = tmp_path / "la.c"
    src.write_text(_source(), encoding="utf-8")
    _run([_tool("cc", "gcc", "clang"), *STRICT_C, "-c", str(src), "-o", str(tmp_path / "c.o")])
    _run([_tool("g++", "c++", "clang++"), *STRICT_CXX, "-c", str(src), "-o", str(tmp_path / "cxx.o")])


@pytest.mark.parametrize("part", PUBLIC)
def test_each_routine_alone_compiles_without_unused_code(part, tmp_path):
    """DEPENDS is complete (it compiles) and minimal (-Werror: no unused static function)."""
    src = tmp_path / f"{part}.c"
    src.write_text(_source((part,)), encoding="utf-8")
    _run([_tool("cc", "gcc", "clang"), *STRICT_C, "-c", str(src), "-o", str(tmp_path / "o.o")])


def test_two_inclusions_share_one_definition(tmp_path):
    """Guards: two solvers' copies of the kernels in one translation unit (say, an amalgamation) compile."""
    src = tmp_path / "twice.c"
    src.write_text(c_linalg(["lu", "eig"]) + c_linalg(["qep_roots", "lu"]) + "\n" + WRAPPERS["eig"] + "\n"
                   + WRAPPERS["qep_roots"] + "\n" + WRAPPERS["lu"] + "\n", encoding="utf-8")
    _run([_tool("cc", "gcc", "clang"), *STRICT_C, "-c", str(src), "-o", str(tmp_path / "o.o")])


def test_closure_order_and_errors():
    assert closure(["eig"]) == ("finite_", "nrm2_", "hyp_", "balance_", "hessenberg_", "eig2_", "hqr", "eig")
    assert set(closure(PUBLIC)) == set(DEPENDS)
    assert list(closure(PUBLIC)) == list(DEPENDS)
    with pytest.raises(ValueError, match="unknown linear-algebra routine 'svd'"):
        closure(["svd"])


def test_rendered_text_is_plain_and_repeatable():
    text = c_linalg(PUBLIC)
    assert text == c_linalg(reversed(PUBLIC))
    assert "malloc" not in text and "M_PI" not in text and "{{" not in text and "{%" not in text
    for line in text.splitlines():  # no file-scope objects at all (only functions, macros, typedefs)
        assert not re.match(r"^(static\s+)?(const\s+)?(double|int|unsigned|char)\b[^(]*[=;]", line), line
    defined = set(re.findall(r"^static [^(]* (ikgen_la_\w+)\(", text, re.M))
    helpers = {"unit_", "newton_", "illinois_", "qep_at_", "qep_fn_", "qep_refine_", "qep_finish_", "poly_fn_"}
    assert defined == {"ikgen_la_" + p for p in (set(DEPENDS) - {"qep_core_"}) | helpers}


def test_sanitizers_run_clean(tmp_path):
    src = tmp_path / "selftest.c"
    src.write_text(_source(extra=SELFTEST), encoding="utf-8")
    exe = tmp_path / "selftest"
    _run([_tool("cc", "gcc", "clang"), "-std=c99", "-g", "-O1", "-fno-omit-frame-pointer", "-fsanitize=address,undefined",
          "-fno-sanitize-recover=all", "-Wall", "-Wextra", "-Werror", str(src), "-o", str(exe), "-lm"])
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=1:abort_on_error=0", UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1")
    res = _run([str(exe)], env=env)
    assert res.stdout.startswith("ok 1"), res.stdout
    assert "runtime error" not in res.stderr and "Sanitizer" not in res.stderr, res.stderr


# ---------------------------------------------------------------------------------------- LU
def test_lu_solve_det_rcond(la):
    rng = np.random.default_rng(1)
    for n in range(1, 33):
        A = rng.standard_normal((n, n))
        lu, piv, info = la.lu(A)
        assert info == 0
        b = rng.standard_normal(n)
        x, xt = la.solve(lu, piv, b), la.solve(lu, piv, b, trans=True)
        cond = np.linalg.cond(A, 1)
        assert np.linalg.norm(x - np.linalg.solve(A, b)) <= 1e3 * EPS * cond * np.linalg.norm(x)
        assert np.linalg.norm(xt - np.linalg.solve(A.T, b)) <= 1e3 * EPS * cond * np.linalg.norm(xt)
        m, e = la.det(lu, piv)
        sign, logdet = np.linalg.slogdet(A)
        assert 0.5 <= abs(m) < 1.0 and np.sign(m) == sign
        assert abs(np.log(abs(m)) + e * np.log(2.0) - logdet) <= 1e3 * EPS * cond
        est = la.rcond(A)
        assert 1.0 / cond <= est * (1 + 1e-12) and est <= 10.0 / cond  # a lower bound of ||A^-1||, within 10


def test_lu_det_does_not_overflow_and_reports_singular(la):
    rng = np.random.default_rng(2)
    A = rng.standard_normal((32, 32)) * 1e200  # det ~ 1e6400
    lu, piv, _ = la.lu(A)
    m, e = la.det(lu, piv)
    sign, logdet = np.linalg.slogdet(A)
    assert np.sign(m) == sign and abs(np.log(abs(m)) + e * np.log(2) - logdet) < 1e-9 * abs(logdet)
    S = rng.standard_normal((6, 6))
    S[:, 3] = 0.0
    lu, piv, info = la.lu(S)
    assert info == 4 and la.det(lu, piv) == (0.0, 0)
    assert la.lib.t_lu_rcond(6, lu, piv, 1.0) == 0.0


# ---------------------------------------------------------------------------------------- QR
def test_qr_factors_and_left_null_space(la):
    rng = np.random.default_rng(3)
    for m, k in [(14, 8), (6, 6), (32, 24), (9, 1), (3, 7), (32, 32)]:
        A = rng.standard_normal((m, k))
        for pivot in (True, False):
            qr, tau, perm = la.qr(A, pivot)
            R = np.triu(qr)[: min(m, k)]
            Q = np.column_stack([_apply_q(la, qr, tau, np.eye(m)[:, j]) for j in range(m)])
            P = A[:, perm] if pivot else A
            assert np.abs(Q.T @ Q - np.eye(m)).max() < 1e-14
            assert np.abs(Q[:, : min(m, k)] @ R - P).max() < 1e-13 * np.abs(A).max()
            if pivot:
                assert np.all(np.diff(np.abs(np.diag(R))) <= 1e-14 * abs(R[0, 0]))
        N, d = la.null_left(A)
        assert d == max(m - k, 0) and N.shape == (d, m)
        if d:
            assert np.abs(N @ A).max() < 1e-14 * np.abs(A).max() * m
            assert np.abs(N @ N.T - np.eye(d)).max() < 1e-14


def _apply_q(la, qr, tau, b):
    m, k = qr.shape
    out = _c(b).copy()
    la.lib.t_qr_q(m, k, _c(qr), tau, out)
    back = out.copy()
    la.lib.t_qr_qt(m, k, _c(qr), tau, back)
    assert np.abs(back - b).max() < 1e-14
    return out


def test_rank_revealing_null_spaces_and_lstsq(la):
    rng = np.random.default_rng(4)
    for m, k, r in [(12, 12, 10), (14, 8, 5), (8, 14, 6), (20, 20, 1), (5, 5, 5)]:
        A = rng.standard_normal((m, r)) @ rng.standard_normal((r, k))
        Nl, dl = la.null_left(A, rtol=1e-10)
        Nr, dr = la.null_right(A, rtol=1e-10)
        assert dl == m - r and dr == k - r
        if dl:
            assert np.abs(Nl @ A).max() < 1e-13 * np.abs(A).max() and np.allclose(Nl @ Nl.T, np.eye(dl), atol=1e-14)
        if dr:
            assert np.abs(A @ Nr.T).max() < 1e-13 * np.abs(A).max() and np.allclose(Nr @ Nr.T, np.eye(dr), atol=1e-14)
        b = rng.standard_normal(m)
        x, rank = la.lstsq(A, b)
        assert rank == r
        ref = np.linalg.lstsq(A, b, rcond=None)[0]
        assert abs(np.linalg.norm(A @ x - b) - np.linalg.norm(A @ ref - b)) < 1e-10 * np.linalg.norm(b)
    _, d = la.null_right(rng.standard_normal((6, 6)), rtol=1e-9, min_dim=2)
    assert d == 2  # min_dim: the two most nearly null directions even of a regular matrix
    A = rng.standard_normal((10, 4))
    x, r = la.lstsq(A, A @ np.arange(4.0))
    assert r == 4 and np.abs(x - np.arange(4.0)).max() < 1e-13


# ---------------------------------------------------------------------------------------- eigenvalues
def _match(got, ref) -> np.ndarray:
    """|got_i - ref_pi| for the nearest-first matching p of two eigenvalue lists."""
    got, ref = list(got), list(ref)
    assert len(got) == len(ref)
    D = np.abs(np.subtract.outer(np.asarray(got), np.asarray(ref)))
    err = np.zeros(len(got))
    for _ in range(len(got)):
        i, j = np.unravel_index(np.argmin(D), D.shape)
        err[i] = D[i, j]
        D[i, :] = np.inf
        D[:, j] = np.inf
    return err


def _conds(A) -> tuple[np.ndarray, np.ndarray]:
    w, X = np.linalg.eig(A)
    Y = np.linalg.inv(X)
    return w, np.linalg.norm(X, axis=0) * np.linalg.norm(Y, axis=1)


def test_eig_random_matrices_match_numpy(la):
    rng = np.random.default_rng(5)
    for n in range(4, 33):
        for _ in range(4):
            A = rng.standard_normal((n, n))
            w, wr, wi, r = la.eig(A)
            assert r == n
            ref, kappa = _conds(A)
            err = _match(w, ref)
            nrm = np.linalg.norm(A, 2)
            # both are backward stable: the difference is within a few eps ||A|| kappa
            assert np.all(err <= 64 * n * EPS * nrm * np.maximum(kappa, 1.0)), (n, (err / (EPS * nrm * kappa)).max())
            well = kappa <= 100.0
            assert np.all(err[well] <= 1e-10 * nrm)
            pos = wi > 0  # complex pairs, positive imaginary part first
            assert np.array_equal(wr[np.flatnonzero(pos) + 1], wr[pos]) and np.array_equal(wi[np.flatnonzero(pos) + 1], -wi[pos])


def test_eig_known_real_spectra(la):
    rng = np.random.default_rng(6)
    for n in (4, 12, 24, 32):
        d = np.sort(rng.uniform(-3, 3, n))
        X = rng.standard_normal((n, n)) + 3 * np.eye(n)
        A = X @ np.diag(d) @ np.linalg.inv(X)
        w, wr, wi, r = la.eig(A)
        _, kappa = _conds(A)
        assert np.all(wi == 0.0)
        err = _match(wr, d)
        assert err.max() <= 1e-10 * np.abs(d).max() * max(1.0, kappa.max() / 100), (n, err.max(), kappa.max())


def test_eig_repeated_and_jordan(la):
    rng = np.random.default_rng(7)
    Q = np.linalg.qr(rng.standard_normal((12, 12)))[0]
    d = np.array([1.0, 1, 1, 2, 2, -1, -1, 0.5, 0.5, 0.5, 0.5, 3])  # semisimple: well conditioned
    w, _, wi, _ = la.eig(Q @ np.diag(d) @ Q.T)
    assert _match(w, d).max() < 1e-13 * 3 and np.abs(wi).max() < 1e-13
    J = np.diag(np.full(6, 2.0)) + np.diag(np.ones(5), 1)  # one 6x6 Jordan block: errors ~ eps^(1/6)
    X = rng.standard_normal((6, 6)) + 2 * np.eye(6)
    w, _, _, _ = la.eig(X @ J @ np.linalg.inv(X))
    assert np.abs(w - 2.0).max() < 1e-2 and abs(np.mean(w) - 2.0) < 1e-12  # the mean is well conditioned
    w, _, _, _ = la.eig(np.array([[3.0, 1.0], [0.0, 3.0]]))
    assert np.all(w == 3.0)


def test_eig_symmetric_and_nonnormal(la):
    rng = np.random.default_rng(8)
    for n in (5, 16, 32):
        S = rng.standard_normal((n, n))
        S = S + S.T
        w, wr, wi, _ = la.eig(S)
        nrm = np.linalg.norm(S, 2)
        assert np.abs(wi).max() <= 1e-13 * nrm
        assert _match(wr, np.linalg.eigvalsh(S)).max() <= 1e-13 * nrm
    # graded (badly scaled, strongly non-normal) similarity of a triangular matrix: balancing recovers the diagonal
    n = 16
    T = np.triu(rng.standard_normal((n, n))) + np.diag(np.arange(1.0, n + 1))
    Dg = np.diag(10.0 ** np.linspace(-6, 6, n))
    w, wr, wi, _ = la.eig(Dg @ T @ np.linalg.inv(Dg))
    assert np.all(wi == 0) and _match(wr, np.diag(T)).max() < 1e-10 * n
    # Grcar matrix: eigenvalues very sensitive; compare with numpy within the pseudospectral scale
    n = 20
    G = np.diag(-np.ones(n - 1), -1) + sum(np.diag(np.ones(n - k), k) for k in range(4))
    w, _, _, r = la.eig(G)
    assert r == n and _match(w, np.linalg.eigvals(G)).max() < 1e-8


def test_eig_special_structures(la):
    C = np.roll(np.eye(7), 1, axis=0)  # cyclic permutation: the classic stall of unshifted QR
    w, _, _, r = la.eig(C)
    assert r == 7 and _match(w, np.exp(2j * np.pi * np.arange(7) / 7)).max() < 1e-13
    assert la.eig(np.zeros((5, 5)))[0].tolist() == [0.0] * 5
    assert la.eig(np.array([[2.5]]))[0].tolist() == [2.5]
    B = np.triu(np.arange(1.0, 26).reshape(5, 5))  # triangular: isolated by the permutations
    assert sorted(la.eig(B)[1]) == sorted(np.diag(B))
    H = np.triu(np.random.default_rng(9).standard_normal((10, 10)), -1)  # already Hessenberg
    w, r = la.hqr(H)
    assert r == 10 and _match(w, np.linalg.eigvals(H)).max() < 1e-12 * np.linalg.norm(H)
    bad = np.eye(3)
    bad[1, 2] = np.nan
    assert la.eig(bad)[3] == EBADARG and la.hqr(bad)[1] == EBADARG
    assert la.lib.t_eig(33, _c(np.zeros(33 * 33)), np.zeros(33), np.zeros(33)) == EBADARG


def test_eigvec_and_null_vec(la):
    rng = np.random.default_rng(10)
    for n in (3, 12, 24):
        d = rng.uniform(-2, 2, n)
        X = rng.standard_normal((n, n)) + 2 * np.eye(n)
        A = X @ np.diag(d) @ np.linalg.inv(X)
        _, wr, wi, _ = la.eig(A)
        for lam in wr[wi == 0]:
            v = la.eigvec(A, lam)
            assert abs(np.linalg.norm(v) - 1) < 1e-14
            assert np.linalg.norm(A @ v - lam * v) <= 1e-12 * np.linalg.norm(A, 2)
        S = rng.standard_normal((n, n - 1)) @ rng.standard_normal((n - 1, n))  # rank n - 1
        v, w = la.null_vec(S)
        assert np.linalg.norm(S @ v) <= 1e-13 * np.linalg.norm(S, 2) and np.linalg.norm(w @ S) <= 1e-13 * np.linalg.norm(S, 2)


# ---------------------------------------------------------------------------------------- polynomials
P = np.polynomial.polynomial


def test_poly_known_real_roots(la):
    rng = np.random.default_rng(11)
    for d in range(1, 17):
        for _ in range(5):
            nreal = rng.integers(0, d // 2 + 1) * 2 + d % 2
            roots = np.sort(rng.uniform(-3, 3, nreal))
            while nreal > 1 and np.diff(roots).min() < 0.05:
                roots = np.sort(rng.uniform(-3, 3, nreal))
            c = P.polyfromroots(roots)
            for _ in range((d - nreal) // 2):  # complex pairs
                z = complex(rng.uniform(-2, 2), rng.uniform(0.3, 2))
                c = P.polymul(c, [abs(z) ** 2, -2 * z.real, 1.0])
            c *= rng.uniform(0.5, 2) * rng.choice([-1, 1])
            x, m, r = la.poly(c)
            assert r == nreal and np.all(m == 1), (d, roots, x)
            assert np.abs(x - roots).max(initial=0) <= 1e-10 * max(1.0, np.abs(roots).max(initial=0))


def test_poly_double_near_double_large_and_zero_roots(la):
    x, m, _ = la.poly(P.polymul(P.polyfromroots([1.0, 1.0, -2.0, 0.5]), [1, 0, 1]))
    assert x.tolist() == pytest.approx([-2.0, 0.5, 1.0], abs=1e-9) and m.tolist() == [1, 1, 2]
    x, m, _ = la.poly(P.polyfromroots([1.0, 1.0 + 1e-4, 3.0]))  # a pair the signs of p separate: both
    assert np.abs(x - [1.0, 1.0001, 3.0]).max() < 1e-10 and m.tolist() == [1, 1, 1]
    x, m, _ = la.poly(P.polyfromroots([0.7, 0.7 + 1e-9, 3.0]))  # closer than double precision resolves: once, never lost
    assert len(x) == 2 and abs(x[0] - 0.7) < 1e-8 and m[0] == 2
    x, m, _ = la.poly(P.polyfromroots([0.0, 0.0, 0.0, 2.0]))
    assert x.tolist() == [0.0, 2.0] and m.tolist() == [3, 1]
    roots = [-3e-5, 2.0, 5e7, -1e12]
    x, m, _ = la.poly(P.polyfromroots(roots))
    assert np.abs(x / np.sort(roots) - 1).max() < 1e-12
    c = np.append(P.polyfromroots([1.0, 2.0]), 1e-14)  # tiny leading coefficient: a root near -1e14
    x, m, _ = la.poly(c)
    assert len(x) == 3 and abs(x[0] / -1e14 - 1) < 1e-10 and np.abs(x[1:] - [1, 2]).max() < 1e-12
    x, m, _ = la.poly(np.append(P.polyfromroots([1.0, 2.0]), [0.0, 0.0]))  # exactly zero leading coefficients
    assert x.tolist() == pytest.approx([1.0, 2.0], abs=1e-14)
    x, m, _ = la.poly(P.polyfromroots(range(1, 11)))  # Wilkinson-like: all ten, to the attainable accuracy
    assert len(x) == 10 and np.abs(x - np.arange(1, 11)).max() < 1e-8
    assert la.poly([0.0, 0.0, 0.0])[2] == EDEGEN and la.poly([2.0])[2] == 0 and la.poly([1.0, np.inf])[2] == EBADARG


def test_poly_random_coefficients_against_numpy(la):
    rng = np.random.default_rng(12)
    for d in range(1, 33):
        for _ in range(6):
            c = rng.standard_normal(d + 1)
            x, m, r = la.poly(c)
            ref = np.roots(c[::-1])
            real = np.sort(ref[np.abs(ref.imag) <= 1e-9 * (1 + np.abs(ref))].real)
            assert r == len(real), (d, x, ref)
            assert np.abs(x - real).max(initial=0) <= 1e-8 * (1 + np.abs(real).max(initial=0))
            assert np.abs(P.polyval(x, c)).max(initial=0) <= 1e-10 * np.abs(c).sum() * np.maximum(1, np.abs(x).max(initial=0)) ** d


def _trig_from_roots(roots, extra=()):
    """a, b of prod_j sin((t - r_j) / 2) * prod (c - cos(t - s)) (an even number of roots): degree len/2 + len(extra)."""
    N = 128
    th = np.arange(N) * 2 * np.pi / N
    f = np.ones(N)
    for r in roots:
        f = f * np.sin((th - r) / 2)
    for c, s in extra:
        f = f * (c - np.cos(th - s))
    K = len(roots) // 2 + len(extra)
    F = np.fft.rfft(f) / N
    a, b = np.zeros(K + 1), np.zeros(K + 1)
    a[0] = F[0].real
    a[1:] = 2 * F[1:K + 1].real
    b[1:] = -2 * F[1:K + 1].imag
    return a, b


def _wrap(x):
    return (np.asarray(x) + np.pi) % (2 * np.pi) - np.pi


def test_trig_known_roots(la):
    rng = np.random.default_rng(13)
    for K in range(1, 17):
        for _ in range(4):
            nreal = 2 * rng.integers(0, K + 1)
            roots = np.sort(rng.uniform(-np.pi, np.pi, nreal))
            while nreal > 1 and np.diff(np.append(roots, roots[0] + 2 * np.pi)).min() < 0.05:
                roots = np.sort(rng.uniform(-np.pi, np.pi, nreal))
            extra = [(rng.uniform(1.3, 3), rng.uniform(-3, 3)) for _ in range(K - nreal // 2)]
            a, b = _trig_from_roots(roots, extra)
            th, m, r = la.trig(a, b)
            assert r == nreal and np.all(m == 1), (K, roots, th)
            assert np.abs(_wrap(th - roots)).max(initial=0) < 1e-10


def test_trig_double_near_double_and_pi(la):
    a, b = _trig_from_roots([0.3, 0.3, 2.0, -1.0])
    th, m, _ = la.trig(a, b)
    assert np.abs(th - [-1.0, 0.3, 2.0]).max() < 1e-9 and m.tolist() == [1, 2, 1]
    a, b = _trig_from_roots([0.3, 0.3 + 1e-5, 2.0, -1.0])
    th, m, _ = la.trig(a, b)
    assert np.abs(th - [-1.0, 0.3, 0.30001, 2.0]).max() < 1e-10 and m.tolist() == [1, 1, 1, 1]
    a, b = _trig_from_roots([np.pi, 0.5])  # theta = pi comes back as -pi
    th, _, _ = la.trig(a, b)
    assert np.abs(th - [-np.pi, 0.5]).max() < 1e-12
    a, b = _trig_from_roots([np.pi, np.pi, 1.0, -2.0])  # a double root at the wrap point
    th, m, _ = la.trig(a, b)
    assert np.abs(_wrap(th - np.array([-np.pi, -2.0, 1.0]))).max() < 1e-8 and m.tolist() == [2, 1, 1]
    a, b = _trig_from_roots([], extra=[(2.0, 0.1)])
    assert la.trig(a, b)[2] == 0
    assert la.trig([0.0, 0.0], [0.0, 0.0])[2] == EDEGEN and la.trig([1.0, np.nan], [0.0, 1.0])[2] == EBADARG


def test_trig_random_against_dense_scan(la):
    rng = np.random.default_rng(14)
    t = np.linspace(-np.pi, np.pi, 20001)
    for K in range(1, 17):
        for _ in range(3):
            a, b = rng.standard_normal(K + 1), rng.standard_normal(K + 1)
            k = np.arange(K + 1)
            f = np.cos(np.outer(t, k)) @ a + np.sin(np.outer(t, k)) @ b
            brackets = np.flatnonzero(np.sign(f[:-1]) != np.sign(f[1:]))
            th, m, r = la.trig(a, b)
            for i in brackets:  # every sign change on the grid holds a reported root
                assert np.any((th >= t[i] - 1e-12) & (th <= t[i + 1] + 1e-12)), (K, t[i], th)
            fv = np.cos(np.outer(th, k)) @ a + np.sin(np.outer(th, k)) @ b
            assert np.abs(fv).max(initial=0) < 1e-12 * (np.abs(a).sum() + np.abs(b).sum())


# ---------------------------------------------------------------------------------------- quadratic eigenproblem
def _orth(rng, n):
    q, r = np.linalg.qr(rng.standard_normal((n, n)))
    return q * np.sign(np.diag(r))


def _factor(rng, roots, pairs=(), jordan=()):
    """F(x) = E x + G = Q diag(alpha x - beta) R with homogeneous roots (alpha, beta) (x = beta / alpha, theta =
    2 atan2(beta, alpha)), plus 2x2 blocks [[x - u, v], [-v, x - u]] (complex roots u +- i v) and Jordan couplings."""
    n = len(roots) + 2 * len(pairs)
    E, G = np.zeros((n, n)), np.zeros((n, n))
    for i, (al, be) in enumerate(roots):
        E[i, i], G[i, i] = al, -be
    for i in jordan:
        G[i, i + 1] = 1.0
    k = len(roots)
    for u, v in pairs:
        E[k, k] = E[k + 1, k + 1] = 1.0
        G[k, k] = G[k + 1, k + 1] = -u
        G[k, k + 1], G[k + 1, k] = v, -v
        k += 2
    Q, R = _orth(rng, n), _orth(rng, n)
    return Q @ E @ R, Q @ G @ R


def _qep(rng, roots1, roots2, pairs1=(), pairs2=(), jordan1=()):
    """A x^2 + B x + C = F1(x) F2(x); its real roots as angles theta."""
    E1, G1 = _factor(rng, roots1, pairs1, jordan1)
    E2, G2 = _factor(rng, roots2, pairs2)
    theta = np.sort(_wrap(2 * np.arctan2([b for _, b in roots1 + roots2], [a for a, _ in roots1 + roots2])))
    return (E1 @ E2, E1 @ G2 + G1 @ E2, G1 @ G2), theta


def _angles(pq):
    return 2 * np.arctan2(pq[:, 0], pq[:, 1])


def _check_vectors(A, B, C, pq, V):
    scale = np.linalg.norm(A) + np.linalg.norm(B) + np.linalg.norm(C)
    assert np.allclose(pq[:, 0] ** 2 + pq[:, 1] ** 2, 1.0, atol=1e-15) and np.all(pq[:, 1] >= 0)
    res = [np.linalg.norm((p * p * A + p * q * B + q * q * C) @ v) for (p, q), v in zip(pq, V)]
    assert max(res, default=0.0) <= 1e-12 * scale, max(res) / scale
    assert np.allclose(np.linalg.norm(V, axis=1), 1.0, atol=1e-14)


def _circ(a, b):
    """Angle distance on the circle."""
    return np.abs(_wrap(np.asarray(a) - np.asarray(b)))


@pytest.mark.parametrize("route", ["eig", "det"])
def test_qep_from_random_real_roots(la, route):
    rng = np.random.default_rng(15)
    for n in (1, 2, 6, 12, 16):
        for _ in range(4):
            def draw():
                n1, n2 = rng.integers(0, n // 2 + 1, size=2)  # complex pairs in each n x n factor
                r1 = [(1.0, rng.standard_normal()) for _ in range(n - 2 * n1)]
                r2 = [(1.0, rng.standard_normal()) for _ in range(n - 2 * n2)]
                p1 = [(rng.standard_normal(), rng.uniform(0.3, 2)) for _ in range(n1)]
                p2 = [(rng.standard_normal(), rng.uniform(0.3, 2)) for _ in range(n2)]
                return _qep(rng, r1, r2, p1, p2)
            (A, B, C), theta = draw()
            while len(theta) > 1 and np.diff(theta).min() < 1e-3:
                (A, B, C), theta = draw()
            pq, V, r = la.qep(A, B, C, K=None if route == "eig" else n)
            assert r == len(theta), (n, theta, _angles(pq))
            assert _circ(_angles(pq), theta).max(initial=0) < 1e-11
            _check_vectors(A, B, C, pq, V)


@pytest.mark.parametrize("route", ["eig", "det"])
def test_qep_roots_at_infinity_and_singular_leading_matrix(la, route):
    rng = np.random.default_rng(16)
    K = None if route == "eig" else 3
    for al in (0.0, 1e-9, 1e-4):  # x = 1 / al: theta = pi, or close to it (A singular or ill-conditioned)
        roots1 = [(al, 1.0)] + [(1.0, rng.standard_normal()) for _ in range(2)]
        roots2 = [(1.0, rng.standard_normal()) for _ in range(3)]
        (A, B, C), theta = _qep(rng, roots1, roots2)
        pq, V, r = la.qep(A, B, C, K=K)
        assert r == 6 and _circ(np.sort(_angles(pq)), theta).max() < 1e-11, (al, _angles(pq), theta)
        _check_vectors(A, B, C, pq, V)
    roots1 = [(0.0, 1.0), (0.0, 1.0), (1.0, 0.3)]  # A of rank 4 out of 6: a double root at infinity
    (A, B, C), theta = _qep(rng, roots1, [(1.0, -0.2), (1.0, 2.0), (1.0, -1.5)])
    pq, V, r = la.qep(A, B, C, K=K)
    assert r == 6 and _circ(_angles(pq), np.pi).min() < 1e-12 and np.sum(_circ(_angles(pq), np.pi) < 1e-10) == 2
    _check_vectors(A, B, C, pq, V)
    assert np.linalg.matrix_rank(V[_circ(_angles(pq), np.pi) < 1e-10]) == 2  # two independent null vectors


@pytest.mark.parametrize("route", ["eig", "det"])
def test_qep_double_and_near_double_roots(la, route):
    rng = np.random.default_rng(17)
    K = None if route == "eig" else 3
    base2 = [(1.0, -1.3), (1.0, 0.9), (1.0, 2.2)]
    # semisimple double root (two solutions share theta): reported twice, with two orthonormal null vectors
    (A, B, C), theta = _qep(rng, [(1.0, 0.4), (1.0, 0.4), (1.0, -0.6)], base2)
    pq, V, r = la.qep(A, B, C, K=K)
    th = _angles(pq)
    twin = _circ(th, 2 * np.arctan(0.4)) < 1e-10
    assert r == 6 and twin.sum() == 2 and abs(V[twin][0] @ V[twin][1]) < 1e-12
    _check_vectors(A, B, C, pq, V)
    # defective double root (a Jordan block, det has a double root, one null vector): reported once
    (A, B, C), theta = _qep(rng, [(1.0, 0.4), (1.0, 0.4), (1.0, -0.6)], base2, jordan1=[0])
    pq, V, r = la.qep(A, B, C, K=K)
    assert r == 5 and _circ(_angles(pq), np.unique(theta)).max() < 1e-7
    _check_vectors(A, B, C, pq[_circ(_angles(pq), 2 * np.arctan(0.4)) > 1e-6], V[_circ(_angles(pq), 2 * np.arctan(0.4)) > 1e-6])
    # near-double pairs, 1e-5 and 1e-9 apart: both roots
    for gap in (1e-5, 1e-9):
        (A, B, C), theta = _qep(rng, [(1.0, 0.4), (1.0, 0.4 + gap), (1.0, -0.6)], base2)
        pq, V, r = la.qep(A, B, C, K=K)
        assert r == 6 and _circ(_angles(pq), theta).max() < max(1e-11, 1e-3 * gap), (gap, _angles(pq) - theta)
        _check_vectors(A, B, C, pq, V)


def test_qep_det_route_with_spurious_factor(la):
    """det(A x^2 + B x + C) = (1 + x^2)^4 P16(x), as in Raghavan-Roth: the determinant has trigonometric degree 8."""
    rng = np.random.default_rng(18)
    for _ in range(5):
        r1 = [(1.0, rng.standard_normal()) for _ in range(8)]
        r2 = [(1.0, rng.standard_normal()) for _ in range(8)]
        (A, B, C), theta = _qep(rng, r1, r2, [(0.0, 1.0)] * 2, [(0.0, 1.0)] * 2)
        pq, V, r = la.qep(A, B, C, K=8)
        pe, Ve, re_ = la.qep(A, B, C)
        assert r == re_ == 16 and _circ(_angles(pq), theta).max() < 1e-11 and _circ(_angles(pe), theta).max() < 1e-11
        _check_vectors(A, B, C, pq, V)
        # a degree guessed too low is detected, and the eigenvalue route answers
        pq, V, r = la.qep(A, B, C, K=7)
        assert r == 16 and _circ(_angles(pq), theta).max() < 1e-11


def test_qep_random_coefficients_against_numpy(la):
    rng = np.random.default_rng(19)
    for n in (3, 8, 12):
        for _ in range(10):
            A, B, C = (rng.standard_normal((n, n)) for _ in range(3))
            L = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(A, C), -np.linalg.solve(A, B)]])
            y = np.linalg.eigvals(L)
            imag = 2 * np.abs(y.imag) / (1 + np.abs(y) ** 2)
            ref = np.sort(2 * np.arctan(y[imag < 1e-9].real))
            pq, V, r = la.qep(A, B, C)
            assert r == len(ref), (n, ref, _angles(pq))
            assert _circ(_angles(pq), ref).max(initial=0) < 1e-9
            _check_vectors(A, B, C, pq, V)


def test_qep_degenerate_and_bad_input(la):
    rng = np.random.default_rng(20)
    A, B = rng.standard_normal((4, 4)), rng.standard_normal((4, 4))
    A[:, 0] = B[:, 0] = 0.0
    C = rng.standard_normal((4, 4))
    C[:, 0] = 0.0  # a common null vector: det vanishes for every x
    assert la.qep(A, B, C)[2] == EDEGEN and la.qep(A, B, C, K=4)[2] == EDEGEN
    Z = np.zeros((3, 3))
    assert la.qep(Z, Z, Z)[2] == EDEGEN
    A[1, 1] = np.nan
    assert la.qep(A, B, C)[2] == EBADARG
    X = rng.standard_normal((3, 3))
    S = la.qep_eval(X, 2 * X, 3 * X, 0.6, 0.8)
    assert np.allclose(S, (0.36 + 2 * 0.48 + 3 * 0.64) * X, atol=1e-15)
    x = 0.7  # n = 1: a scalar quadratic, 2 x^2 - 3 x + 1 = (2x - 1)(x - 1)
    pq, V, r = la.qep(np.array([[2.0]]), np.array([[-3.0]]), np.array([[1.0]]))
    assert r == 2 and np.allclose(pq[:, 0] / pq[:, 1], [0.5, 1.0], atol=1e-15) and x == 0.7


# ---------------------------------------------------------------------------------------- cluster sweeps
def _spread(rng, lo, hi, k, sep):
    """k sorted uniform values in [lo, hi) at least sep apart (also across the wrap when hi - lo = 2 pi)."""
    while True:
        v = np.sort(rng.uniform(lo, hi, k))
        if k < 2 or (np.diff(v).min() >= sep and v[0] + (hi - lo) - v[-1] >= sep):
            return v


def test_poly_cluster_sweep(la):
    """Random polynomials with one designed pair: exact doubles once (mult 2) and never lost; pairs 1e-4 apart
    or more always twice."""
    rng = np.random.default_rng(21)
    for _ in range(300):
        d = int(rng.integers(2, 17))
        roots = list(_spread(rng, -3, 3, d, 0.05))
        kind = rng.integers(3)
        roots[1] = roots[0] if kind == 0 else roots[0] + 10.0 ** rng.uniform(-4, -1) if kind == 1 else roots[0] + 10.0 ** rng.uniform(-12, -4)
        x, m, r = la.poly(P.polyfromroots(roots))
        dist = np.array([np.abs(x - t).min(initial=9) for t in roots])
        assert dist.max() <= 1e-5 * (1 + max(np.abs(roots))), (roots, x, m)
        if kind == 0:
            assert r == d - 1 and m[np.argmin(np.abs(x - roots[0]))] == 2, (roots, x, m)
        if kind == 1:
            assert r == d and np.all(m == 1) and dist.max() < 1e-7, (roots, x, m)


def test_trig_cluster_sweep(la):
    rng = np.random.default_rng(22)
    for _ in range(300):
        K = int(rng.integers(1, 9))
        roots = list(_spread(rng, -np.pi, np.pi, 2 * K, 0.05))
        kind = rng.integers(3)
        roots[1] = roots[0] if kind == 0 else roots[0] + 10.0 ** rng.uniform(-4, -1) if kind == 1 else roots[0] + 10.0 ** rng.uniform(-12, -4)
        a, b = _trig_from_roots(roots)
        th, m, r = la.trig(a, b)
        dist = np.array([_circ(th, t).min(initial=9) for t in roots])
        assert dist.max() <= 1e-5, (roots, th, m)
        if kind == 0:
            assert r == 2 * K - 1 and m[np.argmin(_circ(th, roots[0]))] == 2, (roots, th, m)
        if kind == 1:
            assert r == 2 * K and np.all(m == 1) and dist.max() < 1e-7, (roots, th, m)


@pytest.mark.parametrize("route", ["eig", "det"])
def test_qep_cluster_sweep(la, route):
    """Close pairs with their own null vectors (two solutions with nearly equal theta) are both found by the
    eigenvalue route down to 1e-10 apart (the determinant route: 1e-6); defective ones (one null vector) down to
    1e-5; exact defective doubles once. Residuals: <= 1e-12 for roots 1e-3 from any other, <= 1e-9 for all
    simple roots."""
    rng = np.random.default_rng(23)
    for _ in range(60):
        n = int(rng.integers(2, 13))
        th0 = _spread(rng, -2.6, 2.6, 2 * n, 0.02)
        rng.shuffle(th0)
        x0 = np.tan(th0 / 2)
        r1, r2 = [(1.0, v) for v in x0[:n]], [(1.0, v) for v in x0[n:]]
        kind = rng.integers(3)
        if kind == 0:  # within one factor: a semisimple-like pair
            gap = 10.0 ** rng.uniform(-10 if route == "eig" else -6, -2)
            r1[1] = (1.0, r1[0][1] + gap)
        elif kind == 1:  # across the factors: defective when the gap closes
            gap = 10.0 ** rng.uniform(-5, -2)
            r2[0] = (1.0, r1[0][1] + gap)
        else:
            gap = 0.0
            r2[0] = r1[0]
        E1, G1 = _factor(rng, r1, jordan=[0] if kind == 2 else ())
        E2, G2 = _factor(rng, r2)
        A, B, C = E1 @ E2, E1 @ G2 + G1 @ E2, G1 @ G2
        theta = np.sort(_wrap(2 * np.arctan([b for _, b in r1 + r2])))
        pq, V, r, mu = la.qep(A, B, C, K=None if route == "eig" else n, mult=True)
        th = _angles(pq)
        dist = np.array([_circ(th, t).min(initial=9) for t in theta])
        if kind == 2:
            assert r == 2 * n - 1 and dist.max() < 1e-6, (n, theta, th, mu)
        else:
            assert r == 2 * n and np.all(mu == 1) and dist.max() < 1e-9, (kind, n, gap, theta, th, mu)
        scale = np.linalg.norm(A) + np.linalg.norm(B) + np.linalg.norm(C)
        res = np.array([np.linalg.norm((p * p * A + p * q * B + q * q * C) @ v) for (p, q), v in zip(pq, V)]) / scale
        apart = np.array([np.sort(_circ(th, t))[1] > 1e-3 for t in th])
        assert res[mu == 1].max() <= 1e-9 and res[apart & (mu == 1)].max() <= 1e-12, (res, mu, apart)
