"""The C backend on the general 6R path and the quartic pattern: the generated C against the generated Python.

Arms (each derived once per session, and by tests/test_elimination.py too): Jaco (general 6R, up to 16
solutions), ArmRobo (5R1P: a prismatic joint in the elimination), the CRX-like cuspidal arm (every root of its
determinant is double) and a general 3-axis arm with a spherical wrist (the quartic pattern). The C compiles
strictly as C99 and C++; through `ikgen.load` it gives the Python module's solutions (random configurations:
the same rows to 1e-9; round-angle ones: see test_round_angle_poses); joint limits, seeds, solve_ex, batches
and solve_nearest behave as in Python; a driver runs clean under AddressSanitizer and UBSan. The kernel's root
search is checked on its own against numpy's eigenvalue roots.
"""

from __future__ import annotations

import ctypes
import dataclasses
import functools
import math
import os
import re
import struct
import subprocess

import numpy as np
import pytest

import ikgen
from conftest import ARMS, cached_plan
from ikgen.codegen import c_backend, js_backend
from ikgen.codegen.c_backend import elim_kernels, emit_c, rr_plan_table
from ikgen.kinematics import NumericFK
from ikgen.pipeline import outputs, printable_langs
from ikgen.verify import angle_diff, load_module, pose_errors, random_pose, sample_q, special_q

STRICT_C = ["-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic"]
STRICT_CXX = ["-x", "c++", "-Wall", "-Wextra", "-Werror"]
GENERAL = ["jaco", "armrobo", "crx10ia"]
QUARTIC = "general3r_wrist"


def _path(name: str) -> str:
    return [p for p in ARMS if os.path.splitext(os.path.basename(p))[0] == name][0]


def _run(cmd: list[str], **kw) -> subprocess.CompletedProcess:
    res = subprocess.run(cmd, capture_output=True, text=True, **kw)
    assert res.returncode == 0, f"{' '.join(cmd)} failed ({res.returncode}):\n{res.stdout}\n{res.stderr}"
    return res


@pytest.fixture(scope="module", autouse=True)
def _private_cache(tmp_path_factory):
    """Build libraries into a per-module cache, not ~/.cache/ikgen."""
    old = os.environ.get("IKGEN_CACHE")
    os.environ["IKGEN_CACHE"] = str(tmp_path_factory.mktemp("ikgen_cache_general"))
    yield
    if old is None:
        os.environ.pop("IKGEN_CACHE", None)
    else:
        os.environ["IKGEN_CACHE"] = old


@pytest.fixture(scope="module")
def out_root(tmp_path_factory):
    return str(tmp_path_factory.mktemp("c_general"))


@functools.lru_cache(maxsize=None)
def _written(plan, root: str, tag: str = "") -> str:
    """Directory holding the Python module and the C files of a plan."""
    out = os.path.join(root, plan.robot.name + tag)
    os.makedirs(out, exist_ok=True)
    for fname, text in outputs(plan, langs=("python", "c")).items():
        with open(os.path.join(out, fname), "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
    return out


def _written_js(plan, out: str) -> str:
    """The path of the plan's JavaScript module, written into out."""
    name = f"{plan.robot.name}_ik.js"
    with open(os.path.join(out, name), "w", encoding="utf-8", newline="\n") as fh:
        fh.write(outputs(plan, langs=("js",))[name])
    return os.path.join(out, name)


def _both(plan, root: str, tag: str = ""):
    """(directory, Python module, native solver) of a plan."""
    out = _written(plan, root, tag)
    module = load_module(os.path.join(out, f"{plan.robot.name}_ik.py"), f"_cg_{plan.robot.name}{tag}_ik")
    return out, module, ikgen.load(out)


def _fk(plan) -> NumericFK:
    return NumericFK(plan.robot, {p.name: float(p.value) for p in plan.robot.parameters if p.value is not None})


def _jacobian_smin(fk, q, h=1e-7) -> float:
    """Smallest singular value of the (finite-difference) pose Jacobian at q."""
    J = np.zeros((6, len(q)))
    T0 = fk(q)
    for i in range(len(q)):
        dq = np.zeros(len(q))
        dq[i] = h
        T1 = fk(q + dq)
        J[:3, i] = (T1[:3, 3] - T0[:3, 3]) / h
        W = (T1[:3, :3] @ T0[:3, :3].T - np.eye(3)) / h
        J[3:, i] = [W[2, 1], W[0, 2], W[1, 0]]
    return float(np.linalg.svd(J, compute_uv=False)[-1])


def _unmatched(robot, fk, A, B, regular_only=False) -> list:
    """Rows of A without a row of B within 1e-9 (1e-5 at a singular configuration, where a solution is only
    determined to about its residual over the smallest singular value of the Jacobian). regular_only: rows
    at singular configurations are not asked for."""
    out = []
    for s in A:
        d = np.abs(angle_diff(robot, B, s[None])).max(axis=1).min() if len(B) else math.inf
        if d <= 1e-9:
            continue
        smin = _jacobian_smin(fk, s)
        if smin < 1e-3 and (regular_only or d <= 1e-5):
            continue
        out.append((s.tolist(), d, smin))
    return out


def _sample(robot, rng):
    return np.array([rng.uniform(-math.pi, math.pi) if j.revolute else rng.uniform(0.1, 0.5) for j in robot.joints])


# ---------------------------------------------------------------------------------------- backend choice
@pytest.mark.parametrize("name", GENERAL + [QUARTIC])
def test_c_is_written_and_compiles_strictly(name, out_root, tmp_path):
    plan = cached_plan(_path(name))
    assert c_backend.unsupported(plan) == ""
    assert js_backend.unsupported(plan) == ""  # the JavaScript backend prints it too (tests/test_js_backend.py)
    langs, notes = printable_langs(plan, ("python", "c", "js"))
    assert langs == ("python", "c", "js") and not notes
    out = _written(plan, out_root)
    files = emit_c(plan)
    src = files[f"{name}_ik.c"]
    with open(os.path.join(out, f"{name}_ik.c"), encoding="utf-8") as fh:
        assert fh.read() == src  # deterministic: the same bytes from a second emission
    assert "malloc" not in src and "M_PI" not in src  # self-contained: no heap, no LAPACK, strict C99
    # (<pthread.h> only in a build that asks for threads: -DIKGEN_PTHREADS)
    assert sorted(set(re.findall(r"^#include (\S+)", src, re.M))) == ['"%s_ik.h"' % name, "<math.h>", "<pthread.h>",
                                                                        "<stddef.h>"]
    assert "#if !defined(_OPENMP) && defined(IKGEN_PTHREADS)\n#include <pthread.h>" in src
    c = os.path.join(out, f"{name}_ik.c")
    _run(["cc", *STRICT_C, "-c", c, "-o", str(tmp_path / "c.o")])
    _run(["c++", *STRICT_CXX, "-c", c, "-o", str(tmp_path / "cxx.o")])


# ---------------------------------------------------------------------------------------- against Python
@pytest.mark.parametrize("name,n", [("jaco", 200), ("armrobo", 100), (QUARTIC, 50)])
def test_random_poses_match_python(name, n, out_root):
    """Random configurations: the same solutions in the same order, with the limits, without, with the
    runtime check, with a seed; one batch call equals the poses one by one; 0 wrong."""
    plan = cached_plan(_path(name))
    robot = plan.robot
    _, module, native = _both(plan, out_root)
    assert native.max_solutions == module.MAX_SOLUTIONS == plan.max_solutions
    fk = _fk(plan)
    rng = np.random.default_rng(3)
    poses, bad = [], []
    for i in range(n):
        q = _sample(robot, rng)
        T = fk(q)
        poses.append(T)
        for kw in (dict(), dict(limits=False), dict(check=True), dict(q_seed=_sample(robot, rng))):
            Qc, Qp = native.solve(T, **kw), module.solve(T, **kw)
            if Qc.shape != Qp.shape or (len(Qc) and np.abs(angle_diff(robot, Qc, Qp)).max() > 1e-9):
                if Qc.shape != Qp.shape or _unmatched(robot, fk, Qc, Qp) or _unmatched(robot, fk, Qp, Qc):
                    bad.append((q.tolist(), kw, Qc.tolist(), Qp.tolist()))
        Qc, fc, lc = native.solve_ex(T)
        Qp, fp, lp = module.solve_ex(T)
        assert fc == fp and lc == lp
        assert all(max(pose_errors(fk(s), T, module._LENGTH_SCALE)) < 1e-9 for s in Qc)
    assert not bad, f"{len(bad)} differences; first: {bad[0]}"
    Qb, counts = native.solve_batch(np.array(poses))
    Qpb, countsp = module.solve_batch(np.array(poses))
    assert np.array_equal(counts, countsp) and Qb.shape == (n, plan.max_solutions, robot.n)
    for i in range(n):
        assert np.array_equal(Qb[i, :counts[i]], native.solve(poses[i]))
        assert np.isnan(Qb[i, counts[i]:]).all()


def test_cuspidal_arm_matches_python_but_for_clusters(out_root):
    """The CRX-like arm, whose determinant has only double roots: where its roots crowd within a few
    milliradians the solutions depend on rounding in both languages; elsewhere they agree. Every C solution is
    right, and C and Python agree on at least 97 % of random poses."""
    plan = cached_plan(_path("crx10ia"))
    robot = plan.robot
    _, module, native = _both(plan, out_root)
    fk = _fk(plan)
    rng = np.random.default_rng(4)
    n, differ = 150, 0
    for _ in range(n):
        T = fk(_sample(robot, rng))
        Qc, Qp = native.solve(T, limits=False), module.solve(T, limits=False)
        assert all(max(pose_errors(fk(s), T, 1.0)) < 1e-9 for s in Qc)
        differ += bool(_unmatched(robot, fk, Qc, Qp) or _unmatched(robot, fk, Qp, Qc))
    assert differ <= 0.03 * n, f"{differ} of {n} poses differ"


def _degenerate(module, T) -> bool:
    """Whether det M(theta) of the general path vanishes for every theta at this pose (relative to its rows):
    its roots, in C and in Python alike, then come from rounding."""
    seen = []
    real = module._rr_solve

    def spy(P, Q, degree, samples, prismatic=(False,) * 4):
        seen.append((np.array(P, dtype=float), np.array(Q, dtype=float), samples, prismatic))
        return real(P, Q, degree, samples, prismatic)

    module._rr_solve = spy
    try:
        module.solve(T, limits=False)
    finally:
        module._rr_solve = real
    if not seen:
        return False
    P, Q, samples, prismatic = seen[0]
    A = P.copy()
    A[:, 0] -= Q[:, 0]
    Qf = np.linalg.qr(Q[:, 1:], mode="complete")[0]
    E = (Qf[:, 8:].T @ A).reshape(6, 3, 9)
    Ha, Hb = (module._RR_I3 if p else module._RR_HX for p in prismatic[:2])
    F = np.einsum("kuc,cd->ukd", E, np.einsum("ai,bj->abij", Ha, Hb).reshape(9, 9))
    th = np.arange(samples) * (2.0 * np.pi / samples)
    Ms = module._rr_sylvester(F[0] + np.cos(th)[:, None, None] * F[1] + np.sin(th)[:, None, None] * F[2])
    return float((np.abs(np.linalg.det(Ms)) / np.prod(np.linalg.norm(Ms, axis=2), axis=1)).max()) < 1e-12


@pytest.mark.parametrize("name", ["jaco", "armrobo"])
def test_round_angle_poses(name, out_root):
    """Round-angle configurations (every revolute joint at a multiple of pi/2): every C solution is right; C
    recalls the configuration about as often as Python; where the determinant does not vanish identically,
    each solution of either at a regular configuration is a solution of the other (to 1e-9)."""
    plan = cached_plan(_path(name))
    robot = plan.robot
    _, module, native = _both(plan, out_root)
    fk = _fk(plan)
    rng = np.random.default_rng(6)
    recall_c = recall_p = 0
    bad = []
    n = 60
    for _ in range(n):
        q = special_q(robot, rng, 0.3)
        T = fk(q)
        Qc, Qp = native.solve(T, limits=False), module.solve(T, limits=False)
        assert all(max(pose_errors(fk(s), T, 1.0)) < 1e-9 for s in Qc)
        recall_c += bool(len(Qc)) and np.abs(angle_diff(robot, Qc, q[None])).max(axis=1).min() < 1e-5
        recall_p += bool(len(Qp)) and np.abs(angle_diff(robot, Qp, q[None])).max(axis=1).min() < 1e-5
        if not _degenerate(module, T):
            miss = _unmatched(robot, fk, Qc, Qp, True) + _unmatched(robot, fk, Qp, Qc, True)
            if miss:
                bad.append((q.tolist(), miss[0]))
    assert not bad, f"{len(bad)} poses differ at regular configurations; first: {bad[0]}"
    # (at a family's members where the polish stops differs between the kernels' candidates: within a tenth)
    assert recall_c >= recall_p - n // 10, (recall_c, recall_p)
    if name == "armrobo":  # 22 of 60 with 10-step polishes, 31 with 20
        assert recall_c >= 0.45 * n, recall_c


def test_recall_on_random_configurations(out_root):
    """Jaco: 0 wrong solutions and recall >= 0.999 on random configurations (one batch call)."""
    plan = cached_plan(_path("jaco"))
    robot = plan.robot
    _, _, native = _both(plan, out_root)
    fk = _fk(plan)
    rng = np.random.default_rng(9)
    qs = [_sample(robot, rng) for _ in range(1500)]
    Q, counts = native.solve_batch(np.array([fk(q) for q in qs]), limits=False)
    missed = wrong = 0
    for q, Qi, k in zip(qs, Q, counts):
        T = fk(q)
        wrong += sum(max(pose_errors(fk(s), T, 1.0)) > 1e-9 for s in Qi[:k])
        missed += not (k and np.abs(angle_diff(robot, Qi[:k], q[None])).max(axis=1).min() < 1e-5)
    assert wrong == 0 and missed <= 1, (wrong, missed)
    assert counts.max() <= 16


def test_joint_limits_seeds_and_nearest(out_root):
    """Jaco with limits on two joints: C applies them after polishing as Python does (the same rows, seeded
    orders, solve_nearest, batch with seeds). The C drops candidates past a limit before polishing them: what it
    returns with limits is exactly what it returns without them, less the solutions past a limit."""
    base = cached_plan(_path("jaco"))
    limited = dataclasses.replace(base.robot, joints=tuple(
        dataclasses.replace(j, limits=(-1.0, 1.2)) if j.index in (1, 4) else j for j in base.robot.joints))
    plan = dataclasses.replace(base, robot=limited)
    _, module, native = _both(plan, out_root, "_limited")
    fk = _fk(plan)
    rng = np.random.default_rng(12)
    fewer = 0
    for _ in range(40):
        q = _sample(limited, rng)
        q[0], q[3] = rng.uniform(-1.0, 1.2), rng.uniform(-1.0, 1.2)
        T = fk(q)
        everything, within = native.solve(T, limits=False), native.solve(T)
        fewer += len(within) < len(everything)
        assert all(-1.0 - 1e-9 <= s[0] <= 1.2 + 1e-9 and -1.0 - 1e-9 <= s[3] <= 1.2 + 1e-9 for s in within)
        inside = everything[[-1.0 <= s[0] <= 1.2 and -1.0 <= s[3] <= 1.2 for s in everything]]
        assert len(inside) == len(within) and (not len(inside) or
                                               np.abs(angle_diff(limited, inside, within)).max() <= 1e-12)
        seed = _sample(limited, rng)
        a, b = native.solve(T, q_seed=seed), module.solve(T, q_seed=seed)
        assert a.shape == b.shape and (not len(a) or np.abs(angle_diff(limited, a, b)).max() <= 1e-9)
        near = native.solve_nearest(T, seed)
        assert (near is None) == (len(b) == 0) and (near is None or np.abs(angle_diff(limited, near, b[0])).max() <= 1e-9)
        assert len(within) and np.abs(angle_diff(limited, within, q[None])).max(axis=1).min() < 1e-7
    assert fewer > 0
    Ts = np.array([fk(_sample(limited, rng)) for _ in range(10)])
    seeds = np.array([_sample(limited, rng) for _ in range(10)])
    Qb, counts = native.solve_batch_ex(Ts, seeds)[:2]
    for i in range(10):
        assert np.array_equal(Qb[i, :counts[i]], native.solve(Ts[i], q_seed=seeds[i]))


@pytest.mark.parametrize("name", ["jaco", QUARTIC])
def test_unreachable_and_non_finite_poses(name, out_root):
    plan = cached_plan(_path(name))
    _, _, native = _both(plan, out_root)
    far = np.eye(4)
    far[0, 3] = 50.0
    assert native.solve(far).shape == (0, 6)
    for value in (math.nan, math.inf):
        T = np.eye(4)
        T[1, 2] = value
        assert native.solve(T).shape == (0, 6) and native.solve_nearest(T, np.zeros(6)) is None
    Q, counts = native.solve_batch(np.array([far, np.full((4, 4), math.nan)]))
    assert not counts.any() and np.isnan(Q).all()


# Structured poses of the Gen3 lite's URDF model (tests/arms_conditioning/gen3_lite_urdf_dh.yaml) at a reach
# boundary and a wrist singularity at once: the kernel finds no root, and Newton reaches the pose from the 12th, 30th
# and 33rd start of the fallback's sequence (its first 8 starts gave nothing: no solution at all)
GEN3_LITE_HARD = [
    [1.5707963267948966, -3.141592653589793, -0.001, -1.5707963267948966, -3.141592653589793, 3.141592653589793],
    [1.5707963277948966, -3.141592653589793, 0.001, 3.141591653589793, 3.141591653589793, -3.141592653589793],
    [-3.141592653589793, 3.141592654589793, 0.0, 3.141592654589793, -0.001, 3.142592653589793],
]


def test_a_pose_the_kernel_finds_nothing_for_gets_the_fallbacks_solutions(out_root):
    """Newton's fallback runs its starts in rounds of 8 until one keeps a solution (at most 5): each hard pose gets
    valid solutions in Python and C alike; a target beyond the arm's reach (the sum of its link lengths) gets none,
    at once."""
    path = os.path.join(os.path.dirname(ARMS[0]), "..", "arms_conditioning", "gen3_lite_urdf_dh.yaml")
    plan = cached_plan(os.path.normpath(path), time_limit=600)
    assert plan.general
    _, module, native = _both(plan, out_root)
    fk = _fk(plan)
    scale = float(module._LENGTH_SCALE)
    for q in GEN3_LITE_HARD:
        T = fk(np.array(q))
        for solve in (module.solve, native.solve):
            Q = solve(T, limits=False)
            assert len(Q) > 0, q
            for s in Q:
                assert max(pose_errors(fk(s), T, scale)) < 1e-9, (q, s)
    reach = math.sqrt(module._REACH_SQ)
    subs = {p.symbol: p.value for p in plan.robot.parameters if p.value is not None}
    links = sum(math.hypot(float(j.a.xreplace(subs)), float(j.d.xreplace(subs))) for j in plan.robot.joints)
    assert 1.0 < reach / links < 1.01
    far = fk(np.array(GEN3_LITE_HARD[0]))
    far[:3, 3] = np.array(module._REACH_ORIGIN) + [0.0, 1.001 * reach, 0.0]
    draws = []
    draw = module._draw
    module._draw = lambda state: draws.append(state) or draw(state)
    try:
        assert len(module.solve(far, limits=False)) == 0 and not draws  # no Newton start drawn
        far[:3, 3] = np.array(module._REACH_ORIGIN) + [0.0, 0.999 * reach, 0.0]
        assert len(module.solve(far, limits=False)) == 0 and len(draws) == 40  # within it: every round runs
    finally:
        module._draw = draw
    assert len(native.solve(far, limits=False)) == 0


# A configuration of the Rokae xMate CR12 (tests/arms_conditioning/xmate_cr12_urdf_dh.yaml) 1.6 degrees from its
# singular wrist, from a random sample of the URDF check: its pose has four solutions, two at each of two roots of g
# 1.8e-3 rad apart (gap 760 times what rounding can move either). With the twins' margin at 1e3 every kernel took
# det M's roots instead, whose cluster of eight spread 1e-2 (half of them off the circle), and kept two solutions.
XMATE_TWINS = [-1.5401998051944779, -0.32592818563119863, 0.028577553857860316, 0.33613377652746435,
               3.1133201005782967, 1.838849070774832]


def test_twin_roots_of_g_near_a_singular_wrist_give_all_four_solutions(out_root):
    """Two roots of g milliradians apart but far apart against rounding stay on g's path (_RR_SHARP): each gives
    the two solutions of its double root of det M, in Python, C and JavaScript alike."""
    import jsnode

    path = os.path.join(os.path.dirname(ARMS[0]), "..", "arms_conditioning", "xmate_cr12_urdf_dh.yaml")
    plan = cached_plan(os.path.normpath(path), time_limit=600)
    assert plan.general
    robot = plan.robot
    out, module, native = _both(plan, out_root, "_tw")
    js = _written_js(plan, out)
    fk = _fk(plan)
    q = np.array(XMATE_TWINS)
    T = fk(q)
    (J,) = jsnode.run(js, [("solve", [T, {"limits": False}])])
    for Q in (module.solve(T, limits=False), native.solve(T, limits=False), np.array(J).reshape(-1, robot.n)):
        assert len(Q) == 4, Q
        assert all(max(pose_errors(fk(s), T, 1.0)) < 1e-9 for s in Q)
        assert np.abs(angle_diff(robot, Q, q[None, :])).max(axis=1).min() < 1e-9  # the configuration itself
        assert sorted(np.round(Q[:, 4], 4)) == [3.1133, 3.1133, 3.1151, 3.1151]  # two at each root


# Round-angle configurations of the CRX-like arm on a free family: the polish certifies 22 and 23 points of it
# (before the cap, Python returned them all; C kept MAX_SOLUTIONS = 16).
CRX_FAMILY = [[math.pi / 2, math.pi / 2, -math.pi / 2, math.pi, 0.0, -math.pi / 2],
              [0.0, -math.pi / 2, -math.pi / 2, -math.pi, -math.pi / 2, math.pi]]


@pytest.mark.parametrize("q", CRX_FAMILY)
def test_no_more_than_max_solutions_at_a_family_pose(q, out_root):
    """Where the general path certifies more points of a free family than MAX_SOLUTIONS, solve and solve_ex keep
    the first MAX_SOLUTIONS, or the nearest q_seed, in Python, C and JavaScript alike: MAX_SOLUTIONS bounds every
    answer (solve_batch's Q has that many rows)."""
    import jsnode

    plan = cached_plan(_path("crx10ia"))
    out, module, native = _both(plan, out_root)
    js = _written_js(plan, out)
    fk = _fk(plan)
    q = np.array(q)
    T = fk(q)
    cap = module.MAX_SOLUTIONS
    every = module._finish(module._candidates(T, None, None, None, False), None)[0]
    assert len(every) > cap  # what the cap is for
    for seed in (None, q):
        if seed is None:
            first = every[:cap]
        else:  # nearest the seed first, then the cap
            d = angle_diff(plan.robot, every, seed[None])
            first = every[np.argsort(np.einsum("ij,ij->i", d, d), kind="stable")][:cap]
        (J,) = jsnode.run(js, [("solve", [T, {"limits": False, **({} if seed is None else {"qSeed": seed})}])])
        answers = [module.solve(T, q_seed=seed, limits=False), module.solve_ex(T, q_seed=seed, limits=False)[0],
                   native.solve(T, q_seed=seed, limits=False), np.array(J).reshape(-1, plan.robot.n)]
        for Q in answers:
            assert len(Q) == cap, len(Q)
            assert all(max(pose_errors(fk(s), T, 1.0)) < 1e-9 for s in Q)
        assert np.abs(angle_diff(plan.robot, answers[0], first)).max() < 1e-12
        assert np.abs(angle_diff(plan.robot, answers[1], answers[0])).max() == 0.0


# ---------------------------------------------------------------------------------------- sanitizers
@pytest.mark.parametrize("name", ["jaco"])
def test_sanitizers_run_clean(name, out_root, tmp_path):
    from test_c_backend import _DRIVER  # the driver of the closed-form plans' sanitizer test

    plan = cached_plan(_path(name))
    robot = plan.robot
    out, module, _ = _both(plan, out_root)
    fk = _fk(plan)
    rng = np.random.default_rng(13)
    poses = [fk(sample_q(robot, rng, 0.3)) for _ in range(25)] + [fk(special_q(robot, rng, 0.3)) for _ in range(10)]
    poses += [random_pose(rng, 2.0) for _ in range(5)] + [np.full((4, 4), math.nan), np.zeros((4, 4))]
    seeds = [sample_q(robot, rng, 1.0) for _ in poses]
    data = tmp_path / "poses.bin"
    with open(data, "wb") as fh:
        fh.write(struct.pack("i", len(poses)))
        fh.write(np.ascontiguousarray(poses, dtype=np.float64).tobytes())
        fh.write(np.ascontiguousarray(seeds, dtype=np.float64).tobytes())
    driver = tmp_path / "driver.c"
    driver.write_text(_DRIVER, encoding="utf-8")
    exe = tmp_path / "driver"
    _run(["cc", "-std=c99", "-g", "-O1", "-fno-omit-frame-pointer", "-fsanitize=address,undefined",
          "-fno-sanitize-recover=all", "-Wall", "-Wextra", "-Werror", f"-DROBOT={name}", f"-DROBOT_UP={name.upper()}",
          f'-DROBOT_H="{name}_ik.h"', "-DPARG=", "-I", out, str(driver), os.path.join(out, f"{name}_ik.c"),
          "-o", str(exe), "-lm"])
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=1:abort_on_error=0", UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1")
    res = _run([str(exe), str(data)], env=env)
    assert res.stdout.startswith(f"ok {len(poses)} poses"), res.stdout
    assert "runtime error" not in res.stderr and "Sanitizer" not in res.stderr, res.stderr


# ---------------------------------------------------------------------------------------- the root search
@pytest.fixture(scope="module")
def kernel(tmp_path_factory):
    """The general path's C kernel alone (degree 8, 17 samples), with its two root searches exported."""
    d = tmp_path_factory.mktemp("rr_kernel")
    text = ("#include <math.h>\n#include <stddef.h>\n#define IKGEN_PI 3.14159265358979323846\n"
            "#define IKGEN_TWO_PI (2.0 * IKGEN_PI)\n" + "\n".join(elim_kernels({"roots"}))
            + rr_plan_table("t", 8, 17, (False,) * 4) + """
int t_circle(int K, const double *a, const double *b, double *root, int *weight)
{
    return ikgen_rr_circle_roots_(&t_ik_rr_plan_, K, a, b, root, weight);
}
int t_eig(int K, const double *a, const double *b, double *root, int *weight)
{
    return ikgen_rr_eig_roots_(K, a, b, root, weight);
}
""")
    (d / "k.c").write_text(text, encoding="utf-8")
    lib = d / "k.so"
    _run(["cc", "-std=c99", "-O2", "-shared", "-fPIC", str(d / "k.c"), "-o", str(lib), "-lm"])
    so = ctypes.CDLL(str(lib))

    def call(fn, a, b):
        a, b = np.ascontiguousarray(a, dtype=float), np.ascontiguousarray(b, dtype=float)
        root, weight = np.zeros(64), np.zeros(64, dtype=np.intc)
        n = getattr(so, fn)(len(a) - 1, a.ctypes.data_as(ctypes.c_void_p), b.ctypes.data_as(ctypes.c_void_p),
                            root.ctypes.data_as(ctypes.c_void_p), weight.ctypes.data_as(ctypes.c_void_p))
        return n, root[:max(n, 0)], weight[:max(n, 0)]

    return call


def _numpy_roots(a, b):
    """The roots of f = a0 + sum a_k cos k t + b_k sin k t as numpy finds them (the Python kernel's way): the
    eigenvalues of the companion matrix of the polynomial in z = exp(i t), with |log |z||."""
    K = len(a) - 1
    c = np.zeros(2 * K + 1, dtype=complex)
    c[K] = a[0]
    for k in range(1, K + 1):
        c[K + k], c[K - k] = 0.5 * (a[k] - 1j * b[k]), 0.5 * (a[k] + 1j * b[k])
    z = np.roots(c[::-1])
    return np.angle(z), np.abs(np.log(np.abs(z)))


def _trig_from_roots(thetas, pairs=(), rng=None):
    """Coefficients (normalized) of prod 2 sin((t - r) / 2) over the real roots r and prod (cosh e - cos(t - r))
    over the complex pairs (r, e): a trigonometric polynomial with exactly those roots."""
    t = np.arange(64) * (2 * np.pi / 64)
    f = np.ones_like(t)
    for r in thetas:
        f *= 2.0 * np.sin(0.5 * (t - r))
    for r, e in pairs:
        f *= np.cosh(e) - np.cos(t - r)
    K = (len(thetas) + 2 * len(pairs)) // 2
    C = np.fft.fft(f) / 64
    a = np.concatenate(([C[0].real], 2 * C[1:K + 1].real))
    b = np.concatenate(([0.0], -2 * C[1:K + 1].imag))
    s = max(abs(a[0]), np.abs(0.5 * (a[1:] - 1j * b[1:])).max())
    return a / s, b / s


def test_root_search_finds_numpys_roots(kernel):
    """Random trigonometric polynomials of degree 8, and ones built from given roots (close pairs, near-double
    complex pairs, clusters, a root at pi), against numpy's roots of the polynomial in exp(i t) (the Python
    kernel's way): every isolated real root to 1e-9 with weight 1; every root numpy has within 1e-2 of the real
    axis (random polynomials) or within 2e-3 (built ones: a pair farther out, beside another root, has no
    extremum of its own) found to a cluster's width; nothing numpy lacks. Where the search cannot decide (-1),
    the Aberth roots match numpy's."""
    rng = np.random.default_rng(21)
    cases = [(rng.normal(size=9), np.concatenate(([0.0], rng.normal(size=8))), 0.8e-2) for _ in range(200)]
    for _ in range(60):
        real = list(rng.uniform(-np.pi, np.pi, 2 * rng.integers(1, 4)))
        real += [real[0] + 10.0 ** rng.uniform(-6, -2)]  # a close pair
        real += [rng.uniform(-np.pi, np.pi)] * (len(real) % 2)
        pairs = [(rng.uniform(-np.pi, np.pi), 10.0 ** rng.uniform(-7, -0.5)) for _ in range((16 - len(real)) // 2)]
        cases.append(_trig_from_roots(real, pairs) + (2e-3,))
    cases.append(_trig_from_roots([np.pi, 1.0, -2.0, 0.5], [(0.2, 0.3)] * 6) + (2e-3,))
    decided = 0
    for a, b, band in cases:
        n, roots, weights = kernel("t_circle", a, b)
        ang, off = _numpy_roots(a, b)
        if n < 0:
            m, r2, _ = kernel("t_eig", a, b)
            near = ang[off < 1e-2]
            assert m == len(near)
            for t in near:  # to 1e-6 where the root is simple; within a cluster its members' places are loose
                alone = np.sort(np.abs(np.angle(np.exp(1j * (ang - t)))))[1] > 1e-2
                assert np.abs(np.angle(np.exp(1j * (r2 - t)))).min() < (1e-6 if alone else 1e-2), (t, r2)
            continue
        decided += 1
        assert np.all(np.diff(roots) > 0) and np.all((roots > -np.pi) & (roots <= np.pi))
        for t in ang[off < band]:  # numpy's roots by the circle are ours (to a cluster's width)
            assert np.abs(np.angle(np.exp(1j * (roots - t)))).min() < 2e-3, (t, roots)
        for t in ang[off < 1e-12]:  # a simple real root, well apart from the others: to 1e-9, weight 1
            if np.sort(np.abs(np.angle(np.exp(1j * (ang - t)))))[1] > 1e-2:
                k = np.argmin(np.abs(np.angle(np.exp(1j * (roots - t)))))
                assert abs(np.angle(np.exp(1j * (roots[k] - t)))) < 1e-9 and weights[k] == 1
        want = ang[off < 1.25e-2]
        for r in roots:  # nothing that numpy does not have by the circle
            assert np.abs(np.angle(np.exp(1j * (want - r)))).min() < 2e-3
        assert weights.sum() <= len(want) + 2
    assert decided >= 0.9 * len(cases)


@pytest.mark.parametrize("name", GENERAL)
def test_no_round_angle_pose_without_a_solution(name, out_root):
    """Round-angle configurations where det M vanishes for every angle or its roots crowd: the kernels work from
    rounding and often found no root at all (ArmRobo 23 of 100 such poses, the CRX-like arm 15-16, Jaco 6-10, in
    Python and C). Newton from fixed starts then answers (_fallback): every pose of a configuration gets a right
    solution in Python, C and JavaScript (which solutions, where both kernels work from rounding, may differ)."""
    import jsnode

    plan = cached_plan(_path(name))
    robot = plan.robot
    out, module, native = _both(plan, out_root, "_fb")
    js = _written_js(plan, out)
    fk = _fk(plan)
    rng = np.random.default_rng(11)
    poses = [fk(special_q(robot, rng, 0.3)) for _ in range(60)]
    got_js = jsnode.run(js, [("solve", [T, {"limits": False}]) for T in poses])
    for T, J in zip(poses, got_js):
        Qp, Qc = module.solve(T, limits=False), native.solve(T, limits=False)
        for Q in (Qp, Qc, np.array(J).reshape(-1, robot.n)):
            assert len(Q), T
            assert all(max(pose_errors(fk(s), T, 1.0)) < 1e-9 for s in Q)
