"""The vectorised C batch kernel (ikgen/codegen/c_simd.py, templates/c/simd.c.j2).

For every example (and the test arms with base/tool frames or runtime parameters) that the kernel
covers: the batch through the kernel returns the scalar `_ik_solve_ex`'s solutions bit for bit, in the
same order, with the same free-family masks, on random, structured (joints at k pi/2 plus 0, +-1e-9,
+-1e-6, +-1e-3), unreachable and non-finite poses, with and without joint limits and seeds; the kernel
itself (not its fallback to the scalar solver) solves most random poses; gcc reports its lane loop
vectorised; the C with the SIMD pragmas on builds strictly as C99 and C++. Which plans are covered
is asserted too (free joints and the general path keep the scalar loop).
"""

from __future__ import annotations

import ctypes
import math
import os
import re
import shutil
import subprocess

import numpy as np
import pytest

import ikgen
from conftest import ROOT, cached_plan
from ikgen.codegen.c_simd import LANES
from ikgen.native import NATIVE_FLAGS, SIMD_MIN, _ptr
from ikgen.pipeline import outputs, sample_params
from ikgen.verify import random_pose, sample_q
from test_c_backend import CASES, IDS, _private_cache  # noqa: F401  (the per-session library cache)

# every covered case; the redundant arms (free joints) keep the scalar batch loop
NOT_COVERED = {"iiwa14", "iiwa14_swivel", "panda"}
EPS = (0.0, 1e-9, -1e-9, 1e-6, -1e-6, 1e-3, -1e-3)


def _cc() -> str:
    path = shutil.which(os.environ.get("CC") or "cc") or shutil.which("gcc")
    assert path, "the SIMD tests need a C compiler"
    return path


def _is_gcc(cc: str) -> bool:
    res = subprocess.run([cc, "--version"], capture_output=True, text=True)
    return "Free Software Foundation" in res.stdout or "gcc" in os.path.basename(cc)


def _written(path: str, root) -> tuple[object, str]:
    plan = cached_plan(path)
    out = os.path.join(str(root), plan.robot.name)
    os.makedirs(out, exist_ok=True)
    for fname, text in outputs(plan, langs=("c",)).items():
        with open(os.path.join(out, fname), "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
    return plan, out


@pytest.fixture(scope="module")
def simd_root(tmp_path_factory):
    return tmp_path_factory.mktemp("simd_out")


def _poses(plan, native, params, rng) -> np.ndarray:
    """Random configurations, structured ones (k pi/2 + small offsets), random (mostly unreachable)
    transforms and non-finite poses."""
    robot = plan.robot
    scale = plan.length_scale
    qs = [sample_q(robot, rng, scale) for _ in range(300)]
    for _ in range(300):
        q = sample_q(robot, rng, scale)
        for j, joint in enumerate(robot.joints):
            if joint.revolute and rng.random() < 0.8:
                q[j] = rng.integers(-2, 3) * (math.pi / 2) + EPS[rng.integers(len(EPS))]
        qs.append(q)
    Ts = [native.fk(q, **params) for q in qs]
    Ts += [random_pose(rng, 1.5 * scale) for _ in range(40)]
    bad = np.eye(4)
    bad[0, 3] = np.nan
    inf = np.eye(4)
    inf[1, 1] = np.inf
    Ts += [bad, inf]
    return np.array(Ts)


def _shim(name: str, n_params: int) -> str:
    """C that includes the solver and counts the poses the kernel solves itself (no fallback, a live branch)."""
    P = ", params" if n_params else ""
    Pd = ", const double *params" if n_params else ""
    N = name.upper()
    return f"""#include "{name}_ik.c"
int ikgen_shim_kernel_solved(int m, const double *Ts{Pd})
{{
    double tg[12 * {N}_IK_SIMD_LANES_], t[12];
    double out[{N}_IK_SIMD_BRANCHES_ * {N}_IK_N_JOINTS * {N}_IK_SIMD_LANES_];
    double ok[{N}_IK_SIMD_BRANCHES_ * {N}_IK_SIMD_LANES_], fb[{N}_IK_SIMD_LANES_];
    int i, l, j, b, solved = 0;
    for (i = 0; i + {N}_IK_SIMD_LANES_ <= m; i += {N}_IK_SIMD_LANES_) {{
        for (l = 0; l < {N}_IK_SIMD_LANES_; ++l) {{
            {name}_ik_simd_target_(Ts + 16 * (i + l), t);
            for (j = 0; j < 12; ++j) tg[j * {N}_IK_SIMD_LANES_ + l] = t[j];
        }}
        {name}_ik_simd_kernel_(tg{P}, out, ok, fb);
        for (l = 0; l < {N}_IK_SIMD_LANES_; ++l) {{
            int live = 0;
            for (b = 0; b < {N}_IK_SIMD_BRANCHES_; ++b) live |= ok[b * {N}_IK_SIMD_LANES_ + l] != 0.0;
            solved += fb[l] == 0.0 && live;
        }}
    }}
    return solved;
}}
"""


@pytest.mark.parametrize("path", CASES, ids=IDS)
def test_simd_batch_is_the_scalar_solver(path, simd_root):
    plan, out = _written(path, simd_root)
    name = plan.robot.name
    native = ikgen.load(out)
    assert "-fopenmp-simd" in native.cflags
    if name in NOT_COVERED:
        assert native.simd == 0 and "simd: none" in repr(native)
        return
    assert native.simd == LANES and f"simd: {LANES}" in repr(native), native
    params = sample_params(plan)
    rng = np.random.default_rng(17)
    Ts = _poses(plan, native, params, rng)
    assert len(Ts) >= SIMD_MIN and len(Ts) % LANES != 0  # a partial last pass of the kernel too
    seeds = np.array([sample_q(plan.robot, rng, plan.length_scale) for _ in Ts])
    for kw in (dict(), dict(limits=False), dict(q_seeds=seeds)):
        Q, counts, masks = native.solve_batch_ex(Ts, **kw, **params)
        for i, T in enumerate(Ts):
            seed = seeds[i] if "q_seeds" in kw else None
            Qi, mi = native._raw(T, None, None, seed, kw.get("limits", True), None, params)
            assert counts[i] == len(Qi), (name, i, kw, counts[i], len(Qi))
            assert Q[i, : counts[i]].tobytes() == Qi.tobytes(), (name, i, kw, Q[i, : counts[i]] - Qi)
            assert masks[i, : counts[i]].tolist() == mi.tolist(), (name, i, kw)
            assert np.isnan(Q[i, counts[i]:]).all() and not masks[i, counts[i]:].any()


def _kernel_lines(source: str) -> range:
    """1-based lines of the kernel's lane loop in the generated C (the loop has no inner loop; gcc reports
    it at the first statement of its body)."""
    lines = source.splitlines()
    start = next(i for i, ln in enumerate(lines) if "_ik_simd_kernel_(const double *_tg" in ln)
    head = next(i for i in range(start, len(lines)) if re.match(r"\s*for \(_l = 0; _l < \w+_IK_SIMD_LANES_", lines[i]))
    end = next(i for i in range(head, len(lines)) if lines[i] == "}")
    return range(head + 1, end + 1)


@pytest.mark.parametrize("path", [p for p, i in zip(CASES, IDS)
                                  if os.path.splitext(os.path.basename(p))[0] not in NOT_COVERED],
                         ids=[i for i in IDS if os.path.splitext(os.path.basename(i))[0] not in NOT_COVERED])
def test_kernel_is_vectorised_and_solves_most_poses(path, simd_root, tmp_path):
    """gcc -O3 -march=native -fopt-info-vec-optimized reports the lane loop vectorised, and the
    kernel (not the scalar fallback) solves at least 90 % of random reachable poses."""
    plan, out = _written(path, simd_root)
    name = plan.robot.name
    cc = _cc()
    assert _is_gcc(cc), f"{cc}: the vectorisation report is gcc's"
    with open(os.path.join(out, f"{name}_ik.c"), encoding="utf-8") as fh:
        loop = _kernel_lines(fh.read())
    shim = tmp_path / "shim.c"
    n_params = len(plan.robot.free_parameters)
    shim.write_text(_shim(name, n_params), encoding="utf-8")
    lib = tmp_path / "shim.so"
    cmd = [cc, "-std=c99", *NATIVE_FLAGS, "-shared", "-fPIC", "-fopt-info-vec-optimized", "-I", out, str(shim),
           "-o", str(lib), "-lm"]
    res = subprocess.run(cmd, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    report = res.stdout + res.stderr
    found = [int(m.group(1)) for m in re.finditer(rf"{name}_ik\.c:(\d+):\d+: optimized: loop vectorized using", report)]
    assert any(n in loop for n in found), (
        f"{name}: the kernel's loop (lines {loop.start}-{loop.stop - 1}) is not reported vectorised:\n"
        + "\n".join(ln for ln in report.splitlines() if "loop vectorized" in ln))
    solved = ctypes.CDLL(str(lib)).ikgen_shim_kernel_solved
    native = ikgen.load(out)
    params = sample_params(plan)
    rng = np.random.default_rng(3)
    Ts = np.array([native.fk(sample_q(plan.robot, rng, plan.length_scale), **params) for _ in range(40 * LANES)])
    pv = [np.array([params[p] for p in native.parameters])] if native.parameters else []
    solved.restype = ctypes.c_int
    k = solved(ctypes.c_int(len(Ts)), _ptr(Ts), *[_ptr(v) for v in pv])
    assert k >= 0.9 * len(Ts), f"{name}: the kernel solved {k} of {len(Ts)} reachable poses itself"


@pytest.mark.parametrize("path", [os.path.join(ROOT, "examples", "ur5.yaml"),
                                  os.path.join(ROOT, "tests", "arms", "scara_tool.yaml")], ids=["ur5", "scara_tool"])
def test_simd_pragmas_build_strictly(path, simd_root, tmp_path):
    """With the pragmas on (-fopenmp-simd -DIKGEN_OMP_SIMD), the C is still strict C99 and C++."""
    plan, out = _written(path, simd_root)
    src = os.path.join(out, f"{plan.robot.name}_ik.c")
    cc = _cc()
    on = ["-fopenmp-simd", "-DIKGEN_OMP_SIMD"]
    for flags in (["-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic"], ["-x", "c++", "-Wall", "-Wextra", "-Werror"]):
        compiler = cc if "c++" not in flags else (shutil.which("g++") or shutil.which("c++"))
        assert compiler, "no C++ compiler"
        res = subprocess.run([compiler, *flags, *on, "-c", src, "-o", str(tmp_path / "x.o")], capture_output=True, text=True)
        assert res.returncode == 0, res.stderr
