"""Build a generated C solver into a shared library and call it from Python (ctypes + numpy).

    solver = ikgen.load("out/puma560_ik")      # or the directory, or the .c file
    Q = solver.solve(T)                         # (k, n)
    Q, counts = solver.solve_batch(Ts)          # (m, MAX, n) NaN-padded, (m,)

The library is compiled once with `$CC` (default `cc`) and cached under `$IKGEN_CACHE` (default
`~/.cache/ikgen`), keyed by a hash of the C source, the header and the compile command.

By default (`flags="native"`) it is compiled for the machine it runs on, with `NATIVE_FLAGS` (-O3,
-march=native, no errno from libm, no floating-point traps, unrolled loops; floating-point contraction stays
off, so every result is the same bits as the portable build's) and a batch spread over the cores with POSIX
threads, or OpenMP when the compiler has no POSIX threads (OpenMP on request: threads="openmp"; its thread pool does not survive a fork). Options the compiler rejects are dropped (a probe compiles a small file once per compiler
and option set). `flags="portable"` is the plain C99 build in one thread. `solver.cflags` lists the options
used and `solver.threads` says "openmp", "pthreads" or "none". A closed-form arm without free joints also
has a vectorised batch kernel (`-fopenmp-simd`: every branch of LANES poses at once, the same bits as the
scalar solver); the native build's solve_batch uses it from SIMD_MIN poses on, each thread over its share,
and `solver.simd` gives its lanes (0: none, or a portable build).
"""

from __future__ import annotations

import ctypes
import math
import glob
import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
import threading

import numpy as np

from .errors import IkgenError

CFLAGS = ("-std=c99", "-O2", "-shared", "-fPIC")  # the portable build
# -fopenmp-simd (no libgomp) lets the batch kernel's `#pragma omp simd` vectorise it
SIMD_FLAGS = ("-fopenmp-simd", "-DIKGEN_OMP_SIMD")
# value-preserving (benchmarks/PROFILE.md): -fno-trapping-math lets gcc schedule a division or square root ahead
# of the branch that guards it, the same IEEE results (only the exception flags may differ; 11-17 % of a
# closed-form solve), -funroll-loops ~3 %; -ffp-contract=off keeps a * b + c two roundings, as in the portable build
# -fno-tree-slp-vectorize: gcc 12's SLP vectoriser fuses a * b - c * d pairs into AVX-512 vfmsubadd instructions
# even under -ffp-contract=off (in the Newton polish's Jacobian, the FK, the branch values): other bits than the
# portable build's, and at an ill-conditioned pose another answer (a UR5 pose got none; tests/test_c_backend.py);
# the vectorised batch kernel is the loop vectoriser's, which it leaves alone
NATIVE_FLAGS = ("-O3", "-march=native", "-fno-math-errno", "-fno-trapping-math", "-ffp-contract=off",
                "-funroll-loops", "-fno-tree-slp-vectorize") + SIMD_FLAGS
OPENMP_FLAGS = ("-fopenmp",)
SIMD_MIN = 8  # batches from this many poses go through the vectorised kernel (when the arm has one)

_PROBES = {  # a small C file per feature, compiled (as a shared library) to see whether the options work
    "base": "double ikgen_probe(double x) { return x * x; }\n",
    "openmp": ("double ikgen_probe(const double *x, int n)\n{\n    double s = 0.0;\n    int i;\n"
               "#pragma omp parallel for reduction(+ : s)\n    for (i = 0; i < n; ++i) s += x[i];\n    return s;\n}\n"),
    "pthreads": ("#include <pthread.h>\n#include <stddef.h>\nstatic void *run(void *p) { return p; }\n"
                 "int ikgen_probe(void)\n{\n    pthread_t t;\n    if (pthread_create(&t, NULL, run, NULL) != 0) return 0;\n"
                 "    return pthread_join(t, NULL) == 0;\n}\n"),
}


class NativeBuildError(IkgenError):
    """The generated C could not be found or compiled."""


def cache_dir() -> str:
    path = os.environ.get("IKGEN_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"), "ikgen")
    os.makedirs(path, exist_ok=True)
    return path


def _find_source(prefix_or_dir: str, name: str | None) -> tuple[str, str]:
    """(path of <name>_ik.c, name)."""
    p = os.fspath(prefix_or_dir)
    if os.path.isdir(p):
        if name is not None:
            cands = [os.path.join(p, f"{name}_ik.c")]
        else:
            cands = sorted(glob.glob(os.path.join(p, "*_ik.c")))
            if len(cands) != 1:
                found = ", ".join(os.path.basename(c) for c in cands) or "none"
                raise NativeBuildError(f"{p}: expected exactly one *_ik.c (found {found}); pass name=")
    elif p.endswith(("_ik.c", "_ik.h")):
        cands = [p[:-2] + ".c"]
    else:  # a prefix: out/puma560 or out/puma560_ik
        cands = [p + "_ik.c"] + ([p + ".c"] if p.endswith("_ik") else [])
    src = next((c for c in cands if os.path.isfile(c)), cands[0])
    if not os.path.isfile(src):
        raise NativeBuildError(f"{src}: no such file (generate it with `ikgen generate ROBOT -o DIR --lang c`)")
    base = os.path.basename(src)[: -len("_ik.c")]
    if name is not None and name != base:
        raise NativeBuildError(f"{src}: the file is for robot {base!r}, not {name!r}")
    return src, base


def _cpu_count() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def _cpu_id() -> str:
    """What -march=native compiles for: the CPU's model and feature flags (a cache shared between machines
    must not hand one CPU's library to another)."""
    import platform

    try:
        with open("/proc/cpuinfo", encoding="utf-8", errors="replace") as fh:
            lines = [ln for ln in fh.read().splitlines() if ln.split(":")[0].strip() in ("model name", "flags", "Features")]
        return "\n".join(sorted(set(lines)))
    except OSError:
        return f"{platform.machine()} {platform.processor()}"


def _accepts(cc: str, flags: tuple, probe: str) -> bool:
    """Whether `cc` compiles and links the probe as a shared library with these options (cached on disk)."""
    key = hashlib.sha256(" ".join((cc, probe) + flags).encode() + _PROBES[probe].encode()).hexdigest()[:20]
    probes = os.path.join(cache_dir(), "probes")
    os.makedirs(probes, exist_ok=True)
    mark = os.path.join(probes, key)
    for verdict in (True, False):
        if os.path.isfile(f"{mark}.{'ok' if verdict else 'no'}"):
            return verdict
    with tempfile.TemporaryDirectory(dir=probes) as tmp:
        src = os.path.join(tmp, "probe.c")
        with open(src, "w", encoding="utf-8") as fh:
            fh.write(_PROBES[probe])
        try:
            res = subprocess.run([cc, *flags, src, "-o", os.path.join(tmp, "probe.so")], capture_output=True,
                                 text=True, timeout=60)
            ok = res.returncode == 0 and not res.stderr.strip()  # a warning about an option counts as no
        except (OSError, subprocess.TimeoutExpired):
            ok = False
    open(f"{mark}.{'ok' if ok else 'no'}", "w").close()
    return ok


def compile_options(cc: str, flags: str = "native", threads=True) -> tuple[tuple, str]:
    """(options, threading) for `cc`: threading is "openmp", "pthreads" or "none".

    Args:
        cc: the C compiler command.
        flags: "native" (tuned for this machine, falling back to the portable options the compiler
            rejects) or "portable" (CFLAGS, one thread).
        threads: spread batches over the cores when the compiler can: True (POSIX threads, else OpenMP),
            "pthreads", "openmp" (that one only) or False.
    """
    if flags not in ("native", "portable"):
        raise ValueError(f"flags must be 'native' or 'portable', not {flags!r}")
    if threads not in (True, False, "openmp", "pthreads"):
        raise ValueError(f"threads must be True, False, 'openmp' or 'pthreads', not {threads!r}")
    if flags == "portable":
        return CFLAGS, "none"
    tuned = CFLAGS[:1] + NATIVE_FLAGS + CFLAGS[2:]
    plain = tuple(f for f in tuned if f not in SIMD_FLAGS)  # a compiler without -fopenmp-simd
    base = next((f for f in (tuned, plain) if _accepts(cc, f, "base")), CFLAGS)
    # POSIX threads first: they are started per call, so a process forked after a batch (multiprocessing's
    # default on Linux) solves batches too, where libgomp's thread pool hangs the child
    pthreads = base + (f"-DIKGEN_PTHREADS={_cpu_count()}", "-pthread")
    if threads in (True, "pthreads") and _accepts(cc, pthreads, "pthreads"):
        return pthreads, "pthreads"
    if threads in (True, "openmp") and _accepts(cc, base + OPENMP_FLAGS, "openmp"):
        return base + OPENMP_FLAGS, "openmp"
    return base, "none"


def build(src: str, name: str, flags: str = "native", threads=True) -> tuple[str, tuple, str]:
    """Compile <name>_ik.c into the cache (unless already there).

    Returns:
        (library path, compile options, threading: "openmp", "pthreads" or "none").
    """
    header = os.path.join(os.path.dirname(src), f"{name}_ik.h")
    cc = os.environ.get("CC") or "cc"
    if shutil.which(cc) is None:
        raise NativeBuildError(f"C compiler {cc!r} not found (set $CC)")
    options, threading = compile_options(cc, flags, threads)
    try:
        return _build(cc, options, src, header, name), options, threading
    except NativeBuildError:
        if options == CFLAGS:
            raise
        # the tuned options passed the probe but not this source: the portable build decides
        return _build(cc, CFLAGS, src, header, name), CFLAGS, "none"


def _build(cc: str, options: tuple, src: str, header: str, name: str) -> str:
    h = hashlib.sha256()
    for part in (open(src, "rb").read(), open(header, "rb").read() if os.path.isfile(header) else b"",
                 " ".join((cc,) + options).encode(), sys.platform.encode(),
                 _cpu_id().encode() if "-march=native" in options else b""):
        h.update(hashlib.sha256(part).digest())
    ext = ".dylib" if sys.platform == "darwin" else ".so"
    out = os.path.join(cache_dir(), f"{name}_ik_{h.hexdigest()[:20]}{ext}")
    if os.path.isfile(out):
        return out
    fd, tmp = tempfile.mkstemp(suffix=ext, dir=os.path.dirname(out))
    os.close(fd)
    cmd = [cc, *options, "-I", os.path.dirname(os.path.abspath(src)), src, "-o", tmp, "-lm"]
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        os.unlink(tmp)
        raise NativeBuildError(f"{src}: compilation failed ({' '.join(cmd)}):\n{res.stderr.strip()}")
    os.replace(tmp, out)  # atomic: concurrent builders of the same source agree
    return out


class _Options(ctypes.Structure):
    _fields_ = [("limits", ctypes.c_int), ("check", ctypes.c_int), ("q_seed", ctypes.POINTER(ctypes.c_double))]


class _NumericOptions(ctypes.Structure):
    _fields_ = [("tol", ctypes.c_double), ("max_iter", ctypes.c_int), ("restarts", ctypes.c_int),
                ("seed", ctypes.c_uint64), ("limits", ctypes.c_int)]


_dp = ctypes.POINTER(ctypes.c_double)
_ip = ctypes.POINTER(ctypes.c_int)
_up = ctypes.POINTER(ctypes.c_uint)
_SCALAR = {np.dtype(np.float64): ctypes.c_double, np.dtype(np.intc): ctypes.c_int, np.dtype(np.uintc): ctypes.c_uint}


def _ptr(a: np.ndarray):
    """A pointer argument to the data of a writable C-contiguous array (cheaper than a.ctypes)."""
    return ctypes.byref(_SCALAR[a.dtype].from_buffer(a))


_vp = ctypes.c_void_p


class _Scratch:
    """One thread's buffers for the single-pose calls and their addresses. The C reads the pose from T and writes
    into Q / masks, and each call copies its rows out: an int address with a c_void_p argument type converts several
    times faster than a pointer object, and new arrays per call cost as much as the C solve itself."""

    def __init__(self, n: int, rows: int, n_free: int):
        self.T = np.empty((4, 4))
        self.free = np.zeros(max(n_free, 1))
        self.Q = np.empty((rows, n))
        self.masks = np.zeros(rows, dtype=np.uintc)
        self.q = np.empty(n)  # fk's input and output
        self.P = np.empty((4, 4))
        self.at = tuple(a.ctypes.data for a in (self.T, self.free, self.Q, self.masks, self.q, self.P))


def _doubles(a, shape: tuple, what: str) -> np.ndarray:
    """A private, writable, C-contiguous float64 copy of `a` with the given shape."""
    out = np.array(a, dtype=np.float64, order="C")
    if out.shape != shape:
        raise ValueError(f"{what} must have shape {shape}, not {out.shape}")
    return out


class NativeSolver:
    """A compiled solver. Mirrors the generated Python module: solve, solve_ex, solve_batch, fk.

    Runtime parameters (robot parameters without a value) are keyword arguments, as in the Python
    module; `parameters` lists their names in the order of the C `params` array.
    """

    def __init__(self, path: str, name: str, source: str, cflags: tuple = CFLAGS, threads: str = "none"):
        self.name = name
        self.path = path
        self.source = source
        self.cflags = tuple(cflags)  # the compile options of the library
        self.threads = threads  # how a batch is spread over the cores: "openmp", "pthreads" or "none"
        if threads == "openmp":
            # idle OpenMP threads sleep instead of spinning between calls: a spinning thread takes the core
            # the caller needs next, which on a busy machine made a threaded batch 50x slower than one thread
            # (libgomp reads this when it is first loaded; a value the user set stays)
            os.environ.setdefault("OMP_WAIT_POLICY", "passive")
        self._lib = lib = ctypes.CDLL(path)

        def fn(suffix, res, *args):
            f = lib[f"{name}_{suffix}"]  # (a function object of its own: getattr's is shared, and so its argtypes)
            f.restype = res
            f.argtypes = list(args)
            return f

        self.n_joints = fn("ik_n_joints", ctypes.c_int)()
        self.max_solutions = fn("ik_max_solutions", ctypes.c_int)()
        n_params = fn("ik_n_params", ctypes.c_int)()
        self.check_default = bool(fn("ik_check_default", ctypes.c_int)())
        pname = fn("ik_param_name", ctypes.c_char_p, ctypes.c_int)
        self.parameters = tuple(pname(i).decode() for i in range(n_params))
        P = [_dp] if n_params else []
        self._batch_ex = fn("ik_solve_batch_ex", ctypes.c_int, ctypes.c_int, _dp, *P, ctypes.POINTER(_Options),
                            _dp, _ip, _up)
        # the vectorised batch kernel (poses per pass; 0: the arm has none, the batch solves pose by pose)
        # (used only when built for vector code: unvectorised, computing every branch costs more than it saves)
        vector = "-fopenmp-simd" in self.cflags or "-fopenmp" in self.cflags
        self.simd = fn("ik_simd_lanes", ctypes.c_int)() if vector and hasattr(lib, f"{name}_ik_simd_lanes") else 0
        self._batch_simd = fn("ik_solve_batch_simd", ctypes.c_int, ctypes.c_int, _dp, *P, ctypes.POINTER(_Options),
                              _dp, _ip, _up) if self.simd else self._batch_ex
        # the single-pose entry points take address arguments (see _Scratch)
        V = [_vp] if n_params else []
        self._solve_ex_at = fn("ik_solve_ex", ctypes.c_int, _vp, *V, _vp, _vp, _vp)
        self._fk_at = fn("fk", None, _vp, *V, _vp)
        self._local = threading.local()
        self._nearest = fn("ik_solve_nearest", ctypes.c_int, _dp, *P, _dp, _dp)
        self._jacobian = fn("ik_jacobian", None, _dp, *P, _dp)
        self._numeric_ex = fn("ik_solve_numeric_ex", ctypes.c_int, _dp, *P, _dp, ctypes.POINTER(_NumericOptions),
                              _dp, _ip)
        self._numeric_defaults = _NumericOptions()
        fn("ik_default_numeric_options", None, ctypes.POINTER(_NumericOptions))(ctypes.byref(self._numeric_defaults))
        self.task = fn("ik_task", ctypes.c_char_p)().decode()
        self.revolute = _revolute(source, name, self.n_joints)
        if hasattr(lib, f"{name}_ik_n_free"):
            nf = fn("ik_n_free", ctypes.c_int)()
            joint = fn("ik_free_joint", ctypes.c_int, ctypes.c_int)
            self.free_joints = tuple(joint(i) for i in range(nf))  # (0: the arm angle of a swivel plan)
            self._free_values = fn("ik_free_values", None, _dp, *P, _dp)
            self._solve_free_ex_at = fn("ik_solve_free_ex", ctypes.c_int, _vp, *V, _vp, _vp, _vp, _vp)
            self._sweep_at = fn("ik_solve_sweep", ctypes.c_int, _vp, *V, ctypes.c_int, _vp, _vp, _vp, ctypes.c_int)
            self._free_batch = fn("ik_solve_free_batch", ctypes.c_int, ctypes.c_int, _dp, *P, _dp,
                                  ctypes.POINTER(_Options), _dp, _ip, _up)
            self.free_samples = _free_samples(source, name)
        else:
            self.free_joints = ()
        self.N_FREE = len(self.free_joints)
        self._branch_values = fn("ik_branch_values", ctypes.c_int, _dp, *P, _dp)
        table = fn("ik_branches", ctypes.c_char_p)().decode()
        self.branches = tuple((name, int(joint), plus, minus) for name, joint, plus, minus in
                              (row.split(",") for row in table.split(";") if row))
        self._opts: dict = {}
        n = self.n_joints
        self._families = [tuple(j + 1 for j in range(n) if m >> j & 1) for m in range(1 << n)]

    def __repr__(self) -> str:
        return (f"<NativeSolver {self.name}: {self.n_joints} joints, up to {self.max_solutions} solutions, "
                f"{' '.join(self.cflags)}, threads: {self.threads}, simd: {self.simd or 'none'}, {self.path}>")

    # ------------------------------------------------------------------ helpers
    def _param_array(self, kw: dict):
        """The runtime parameters' values in the order of `parameters` (None when the arm has none)."""
        if not self.parameters and not kw:
            return None
        unknown = sorted(set(kw) - set(self.parameters))
        if unknown:
            raise TypeError(f"{self.name}: unknown parameter(s) {', '.join(unknown)}; runtime parameters: "
                            f"{', '.join(self.parameters) or 'none'}")
        missing = [p for p in self.parameters if p not in kw]
        if missing:
            raise TypeError(f"{self.name}: values needed for parameter(s) {', '.join(missing)}")
        return np.array([float(kw[p]) for p in self.parameters], dtype=np.float64)

    def _params(self, kw: dict) -> list:
        a = self._param_array(kw)
        return [] if a is None else [_ptr(a)]

    def _params_at(self, kw: dict) -> tuple:
        """(the parameter array, [its address]) for an address call, ((), []) without parameters."""
        a = self._param_array(kw)
        return ((), []) if a is None else (a, [a.ctypes.data])

    def _option_struct(self, limits, check, seed=None):
        """(the options, what the caller keeps alive during the call): one cached struct per (limits, check)
        without a seed."""
        key = (bool(limits), None if check is None else bool(check))
        if seed is None:
            opt = self._opts.get(key)
            if opt is None:
                opt = self._opts[key] = _Options(int(key[0]), -1 if check is None else int(key[1]), None)
            return opt, None
        opt = _Options(int(key[0]), -1 if check is None else int(key[1]), None)
        opt.q_seed = ctypes.cast(seed.ctypes.data, _dp)
        return opt, (opt, seed)

    def _options(self, limits, check, seed=None):
        opt, keep = self._option_struct(limits, check, seed)
        return ctypes.byref(opt), keep

    def _options_at(self, limits, check, seed=None):
        """(the address of the options, what the caller keeps alive during the call)."""
        opt, keep = self._option_struct(limits, check, seed)
        return ctypes.addressof(opt), keep

    def _pose(self, T) -> np.ndarray:
        """The 4x4 the C reads, from a 4x4 or the task's vector form (as the Python module accepts)."""
        A = np.array(T, dtype=np.float64)
        if A.shape != (4, 4):
            A = pose_of_vector(self.task, A)
        return _doubles(A, (4, 4), "T")

    def _scratch(self, rows: int) -> _Scratch:
        """This thread's buffers, with room for at least `rows` solutions."""
        s = getattr(self._local, "s", None)
        if s is None or len(s.masks) < rows:
            s = self._local.s = _Scratch(self.n_joints, max(rows, self.max_solutions), len(self.free_joints))
        return s

    def _pose_into(self, T, out: np.ndarray) -> None:
        if type(T) is np.ndarray and T.dtype == np.float64 and T.shape == (4, 4):
            np.copyto(out, T)
        else:
            np.copyto(out, self._pose(T))

    def branch_values(self, q, **params) -> np.ndarray:
        """The value whose sign names each branch of `branches` at joint values q."""
        q = _doubles(q, (self.n_joints,), "q")
        v = np.empty(max(len(self.branches), 1))
        k = self._branch_values(_ptr(q), *self._params(params), _ptr(v))
        return v[:k]

    def branch_label(self, q, **params) -> str:
        """The name of the branch a solution q is on, as the generated Python module names it."""
        return branch_label(self.branches, self.branch_values(q, **params))

    def _config_keep(self, Q, config, params) -> np.ndarray:
        return np.array([config_matches(self.branches, self.branch_values(q, **params), config) for q in Q],
                        dtype=bool)

    # ------------------------------------------------------------------ API
    def _raw(self, T, free, samples, seed, limits, check, params, masks=True):
        """(Q, masks) of T: at the free values, over the sweep (a redundant arm without them), or the
        closed form, nearest seed first when one is given (masks None unless asked for)."""
        sweep = bool(self.free_joints) and free is None
        if sweep:
            samples = int(self.free_samples if samples is None else samples)
            cap = self.max_solutions * 2 * max(samples, 2) ** len(self.free_joints)
        else:
            cap = self.max_solutions
        s = self._scratch(cap)
        self._pose_into(T, s.T)
        pa, pv = self._params_at(params)  # (pa: kept alive during the call)
        seed = None if seed is None else _doubles(seed, (self.n_joints,), "q_seed")
        opt, keep = self._options_at(limits, check, seed)
        T_at, free_at, Q_at, masks_at, _, _ = s.at
        if sweep:
            k = self._sweep_at(T_at, *pv, samples, opt, Q_at, masks_at, cap)
            Q, masks = s.Q[:k].copy(), s.masks[:k].copy()
            if seed is not None and k > 1:
                d = Q - seed[None, :]
                rev = np.array(self.revolute)
                d[:, rev] = (d[:, rev] + np.pi) % (2 * np.pi) - np.pi
                order = np.argsort(np.einsum("ij,ij->i", d, d), kind="stable")
                Q, masks = Q[order], masks[order]
            return Q, masks
        if self.free_joints:
            nf = len(self.free_joints)
            if np.shape(free) != (nf,):
                raise ValueError(f"free must have shape {(nf,)}, not {np.shape(free)}")
            s.free[:nf] = free
            k = self._solve_free_ex_at(T_at, *pv, free_at, opt, Q_at, masks_at)
        else:
            if free is not None and len(free):
                raise ValueError(f"{self.name} has no free joints")
            k = self._solve_ex_at(T_at, *pv, opt, Q_at, masks_at)
        return s.Q[:k].copy(), s.masks[:k].copy() if masks else None

    def solve_ex(self, T, *args, limits=True, check=None, config=None, free=None, q_seed=None, samples=None, **params):
        """(Q (k, n), free, labels): free[i] is the tuple of joints (1-based) of solution i's free family,
        labels[i] the name of its branch. Positional arguments as the Python module's: (T, q_seed) or,
        for a redundant arm, (T, free, q_seed)."""
        free, q_seed = self._positional(args, free, q_seed)
        Q, masks = self._raw(T, free, samples, q_seed, limits, check, params)
        fams = [self._families[m] for m in masks.tolist()]
        if config is not None and len(Q):
            sel = self._config_keep(Q, config, params)
            Q, fams = Q[sel], [f for f, s in zip(fams, sel) if s]
        return Q, fams, [self.branch_label(q, **params) for q in Q]

    def solve(self, T, *args, limits=True, check=None, config=None, free=None, q_seed=None, samples=None,
              **params) -> np.ndarray:
        """All solutions of the pose T (4, 4), shape (k, n); sorted nearest first when q_seed is given;
        with config (letters such as "ru"), only the named branches. A redundant arm takes the free joint
        values (free=..., or the second positional argument), or sweeps them when they are None."""
        free, q_seed = self._positional(args, free, q_seed)
        Q, _ = self._raw(T, free, samples, q_seed, limits, check, params, masks=False)
        return Q if config is None or not len(Q) else Q[self._config_keep(Q, config, params)]

    def _positional(self, args, free, q_seed):
        if len(args) > (2 if self.free_joints else 1):
            raise TypeError("too many positional arguments")
        if self.free_joints:
            free = args[0] if len(args) > 0 else free
            q_seed = args[1] if len(args) > 1 else q_seed
        elif args:
            q_seed = args[0]
        return free, q_seed

    def solve_nearest(self, T, q_seed, **params):
        """The solution nearest q_seed (angles compared modulo 2 pi), or None."""
        T = _doubles(T, (4, 4), "T")
        pv = self._params(params)
        seed = _doubles(q_seed, (self.n_joints,), "q_seed")
        q = np.empty(self.n_joints)
        return q if self._nearest(_ptr(T), *pv, _ptr(seed), _ptr(q)) else None

    def solve_batch_ex(self, Ts, q_seeds=None, *, limits=True, check=None, free=None, simd=None, **params):
        """(Q (m, MAX, n) NaN-padded, counts (m,), masks (m, MAX)) in one C call.

        simd: through the vectorised kernel (`self.simd` poses per pass; the same bits): None (the
        default) from SIMD_MIN poses on when the library has one, False never (the pose-by-pose loop).
        q_seeds: optional (m, n), one seed per pose; each pose's solutions are then nearest first.
        free: a redundant arm's free joint values, (len(free_joints),) for every pose or (m, len(free_joints));
        required for such an arm, as in the Python module (solve(T) sweeps one pose).
        """
        Ts = np.array(Ts, dtype=np.float64, order="C")
        if Ts.ndim != 3 or Ts.shape[1:] != (4, 4):
            raise ValueError(f"Ts must have shape (m, 4, 4), not {Ts.shape}")
        m = Ts.shape[0]
        pv = self._params(params)
        seeds = None if q_seeds is None else _doubles(q_seeds, (m, self.n_joints), "q_seeds")
        Q = np.empty((m, self.max_solutions, self.n_joints))
        counts = np.zeros(m, dtype=np.intc)
        masks = np.zeros((m, self.max_solutions), dtype=np.uintc)
        if self.free_joints:
            if free is None:
                raise ValueError("solve_batch needs the free joint values (free=...); solve(T) sweeps them for one pose")
            fv = np.array(np.broadcast_to(np.asarray(free, dtype=np.float64), (m, len(self.free_joints))), order="C")
        elif free is not None and np.size(free):
            raise ValueError(f"{self.name} has no free joints")
        if m:
            opt, keep = self._options(limits, check, seeds)
            if self.free_joints:
                self._free_batch(m, _ptr(Ts), *pv, _ptr(fv), opt, _ptr(Q), _ptr(counts), _ptr(masks))
            else:
                vector = self.simd and (m >= SIMD_MIN if simd is None else simd)
                batch = self._batch_simd if vector else self._batch_ex
                batch(m, _ptr(Ts), *pv, opt, _ptr(Q), _ptr(counts), _ptr(masks))
        return Q, counts.astype(np.int64), masks

    def solve_batch(self, Ts, *, limits=True, check=None, free=None, simd=None, **params):
        """Solve many poses Ts (m, 4, 4): (Q (m, MAX, n) padded with NaN, counts (m,)); simd as solve_batch_ex."""
        Q, counts, _ = self.solve_batch_ex(Ts, limits=limits, check=check, free=free, simd=simd, **params)
        return Q, counts

    def jacobian(self, q, **params) -> np.ndarray:
        """The (6, n) geometric Jacobian of the tool point at q, in the base frame."""
        q = _doubles(q, (self.n_joints,), "q")
        pv = self._params(params)
        J = np.empty((6, self.n_joints))
        self._jacobian(_ptr(q), *pv, _ptr(J))
        return J

    def solve_numeric_ex(self, T, q0=None, *, tol=None, max_iter=None, restarts=None, seed=0, limits=True, **params):
        """(q (n,) or None, Newton steps over all starts), as the Python module's solve_numeric_ex
        without the start count; None options keep the C defaults."""
        T = _doubles(T, (4, 4), "T")
        pv = self._params(params)
        d = self._numeric_defaults
        opt = _NumericOptions(d.tol if tol is None else float(tol), d.max_iter if max_iter is None else int(max_iter),
                              d.restarts if restarts is None else int(restarts), int(seed) & 0xFFFFFFFFFFFFFFFF,
                              int(bool(limits)))
        q0p = None if q0 is None else _ptr(_doubles(q0, (self.n_joints,), "q0"))
        q = np.empty(self.n_joints)
        steps = ctypes.c_int(0)
        ok = self._numeric_ex(_ptr(T), *pv, q0p, ctypes.byref(opt), _ptr(q), ctypes.byref(steps))
        return (q if ok else None), steps.value

    def solve_numeric(self, T, q0=None, **kw):
        """One solution by Newton-Raphson (see the Python module's solve_numeric), or None."""
        return self.solve_numeric_ex(T, q0, **kw)[0]

    def free_values(self, q, **params) -> tuple[float, ...]:
        """The free inputs of joint values q: the free joints' values, or the arm angle [rad] of a swivel plan."""
        q = _doubles(q, (self.n_joints,), "q")
        v = np.zeros(max(self.N_FREE, 1))
        if self.N_FREE:
            self._free_values(_ptr(q), *self._params(params), _ptr(v))
        return tuple(float(x) for x in v[:self.N_FREE])

    def fk(self, q, **params) -> np.ndarray:
        """Tool pose (4, 4) at joint values q."""
        s = self._scratch(0)
        if np.shape(q) != (self.n_joints,):
            raise ValueError(f"q must have shape {(self.n_joints,)}, not {np.shape(q)}")
        s.q[:] = q
        pa, pv = self._params_at(params)  # (pa: kept alive during the call)
        self._fk_at(s.at[4], *pv, s.at[5])
        return s.P.copy()


def _revolute(source: str, name: str, n: int) -> tuple[bool, ...]:
    """The revolute flags of the joints, from the C source's table."""
    import re

    with open(source, encoding="utf-8") as fh:
        m = re.search(rf"static const int {re.escape(name)}_ik_revolute_\[{n}\] = \{{([01, ]*)\}};", fh.read())
    if m is None:
        raise NativeBuildError(f"{source}: no table of revolute joints")
    return tuple(v.strip() == "1" for v in m.group(1).split(","))


def _free_samples(source: str, name: str) -> int:
    """<NAME>_IK_FREE_SAMPLES from the header next to the C source."""
    header = source[:-2] + ".h"
    token = f"#define {name.upper()}_IK_FREE_SAMPLES "
    with open(header, encoding="utf-8") as fh:
        for line in fh:
            if line.startswith(token):
                return int(line[len(token):].split()[0])
    raise NativeBuildError(f"{header}: no {token.strip()}")


_WORDS = {"r": "right", "l": "left", "u": "up", "d": "down", "f": "flip", "n": "no-flip"}
_SINGULAR = 1e-9


def branch_label(branches, values) -> str:
    """A label from the branch table (name, joint, letter+, letter-) and the values' signs, worded as the
    generated Python module words it."""
    parts = []
    for (name, _, plus, minus), v in zip(branches, values):
        if plus:
            parts.append(f"{name} {_WORDS[plus] if v > _SINGULAR else _WORDS[minus] if v < -_SINGULAR else 'singular'}")
        else:
            parts.append(name + ("+" if v > 0 else "-" if v < 0 else "="))
    return ", ".join(parts)


def config_matches(branches, values, config: str) -> bool:
    """Whether values match the configuration letters (ValueError for letters the arm has not)."""
    letters = {}
    for i, (name, _, plus, minus) in enumerate(branches):
        if plus:
            letters[plus], letters[minus] = (name, i, 1), (name, i, -1)
    want = {}
    for ch in str(config):
        if ch not in letters:
            raise ValueError(f"config {config!r}: no branch is named {ch!r} on this arm (letters: "
                             f"{''.join(sorted(letters)) or 'none'})")
        name, i, sign = letters[ch]
        if want.get(i, sign) != sign:
            raise ValueError(f"config {config!r} asks for both branches of the {name}")
        want[i] = sign
    return all((values[i] > 0) == (sign > 0) and abs(values[i]) > _SINGULAR for i, sign in want.items())


def pose_of_vector(task: str, A: np.ndarray) -> np.ndarray:
    """A 4x4 whose task entries are the vector form's: (x, y, z) / (x, y), (x, y, z, ux, uy, uz), (x, y, phi), 3x3."""
    P = np.eye(4)
    if task == "rotation" and A.shape == (3, 3):
        P[:3, :3] = A
    elif task == "position" and A.shape in ((3,), (2,)):
        P[: len(A), 3] = A
    elif task == "position+direction" and A.shape == (6,):
        P[:3, 3], P[:3, 2] = A[:3], A[3:]  # the C reads the tool position and z axis (and normalises it)
    elif task == "planar" and A.shape == (3,):
        c, s = math.cos(A[2]), math.sin(A[2])
        P[:2, :2] = ((c, -s), (s, c))
        P[:2, 3] = A[:2]
    else:
        raise ValueError(f"T must be a (4, 4) pose or the {task} target's vector form, not shape {A.shape}")
    return P


def load(prefix_or_dir, name: str | None = None, *, flags: str = "native", threads=True) -> NativeSolver:
    """Compile (once, cached) and load a generated C solver.

    Args:
        prefix_or_dir: the output directory of `ikgen generate`, the `<name>_ik.c` file, or its prefix
            (`out/puma560_ik` or `out/puma560`).
        name: the robot name, needed when the directory holds several solvers.
        flags: "native" (the default: tuned for this machine, see NATIVE_FLAGS) or "portable" (CFLAGS).
        threads: spread large batches over the cores: True (POSIX threads, else OpenMP), "pthreads",
            "openmp" (not fork-safe: a process forked after a threaded batch hangs in its next one) or
            False; the results are the same in value and order either way.
    """
    src, base = _find_source(prefix_or_dir, name)
    path, cflags, threading = build(src, base, flags, threads)
    return NativeSolver(path, base, src, cflags, threading)
