"""The C backend and ikgen.load, on every example robot.

For each example: the generated C compiles with strict C99 flags and as C++; called through
`ikgen.load`, it round-trips random configurations (0 wrong solutions, recall 1.0) and returns the
same solutions as the generated Python module, in the same order; a driver built with
AddressSanitizer and UBSan runs clean on random, singular, unreachable and non-finite poses.

Each robot is derived once per session (conftest.cached_plan). A missing compiler fails the tests.
"""

from __future__ import annotations

import functools
import math
import os
import re
import shutil
import struct
import subprocess
import sys

import numpy as np
import pytest

import ikgen
from conftest import ARMS, EXAMPLES, ROOT, UNSOLVABLE, cached_plan
from ikgen.codegen.c_backend import emit_c
from ikgen.kinematics import NumericFK
from ikgen.native import NativeBuildError
from ikgen.pipeline import outputs, sample_params
from ikgen.robot import load_robot
from ikgen.verify import POSE_TOL, RECALL_TOL, angle_diff, pose_errors, random_pose, sample_q, special_q

N_SAMPLES = int(os.environ.get("IKGEN_C_TEST_SAMPLES", "300"))
STRICT_C = ["-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic"]
STRICT_CXX = ["-x", "c++", "-Wall", "-Wextra", "-Werror"]


def _needs_extra_code(path: str) -> bool:
    robot = load_robot(path)
    return robot.base is not None or robot.tool is not None or bool(robot.free_parameters)


# every example, and the test arms that exercise base/tool frames or runtime parameters
CASES = EXAMPLES + [p for p in ARMS if os.path.splitext(os.path.basename(p))[0] not in UNSOLVABLE
                    and _needs_extra_code(p)]
IDS = [os.path.relpath(p, ROOT) for p in CASES]


def _tool(*names: str) -> str:
    for n in names:
        path = shutil.which(n)
        if path:
            return path
    raise AssertionError(f"none of {', '.join(names)} found: the C backend tests need a C/C++ compiler")


def _run(cmd: list[str], **kw) -> subprocess.CompletedProcess:
    res = subprocess.run(cmd, capture_output=True, text=True, **kw)
    assert res.returncode == 0, f"{' '.join(cmd)} failed ({res.returncode}):\n{res.stdout}\n{res.stderr}"
    return res


@pytest.fixture(scope="session", autouse=True)
def _private_cache(tmp_path_factory):
    """Build libraries into a per-session cache, not ~/.cache/ikgen."""
    old = os.environ.get("IKGEN_CACHE")
    os.environ["IKGEN_CACHE"] = str(tmp_path_factory.mktemp("ikgen_cache"))
    yield
    if old is None:
        os.environ.pop("IKGEN_CACHE", None)
    else:
        os.environ["IKGEN_CACHE"] = old


@pytest.fixture(scope="session")
def c_root(tmp_path_factory):
    return str(tmp_path_factory.mktemp("c_out"))


@functools.lru_cache(maxsize=None)
def _written(path: str, root: str) -> str:
    """Directory holding <name>_ik.h, <name>_ik.c and <name>_ik.py of one example."""
    plan = cached_plan(path)
    out = os.path.join(root, plan.robot.name)
    os.makedirs(out, exist_ok=True)
    for fname, text in outputs(plan, langs=("python", "c")).items():
        with open(os.path.join(out, fname), "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
    return out


@functools.lru_cache(maxsize=None)
def _python_module(path: str, root: str):
    from ikgen.verify import load_module

    plan = cached_plan(path)
    return load_module(os.path.join(_written(path, root), f"{plan.robot.name}_ik.py"), f"_c_test_{plan.robot.name}_ik")


@pytest.fixture(scope="session")
def example(c_root):
    """example(path) -> (plan, output dir, native solver, Python module, runtime parameter values)."""

    def get(path: str):
        plan = cached_plan(path)
        out = _written(path, c_root)
        return plan, out, ikgen.load(out), _python_module(path, c_root), sample_params(plan)

    return get


def _fk_of(plan, params) -> NumericFK:
    values = {p.name: float(p.value) for p in plan.robot.parameters if p.value is not None}
    values.update(params)
    return NumericFK(plan.robot, values)


def _same(robot, A, B) -> float:
    """Max difference of two solution arrays (angles compared modulo 2 pi)."""
    if len(A) == 0:
        return 0.0
    return float(np.abs(angle_diff(robot, A, B)).max())


# ---------------------------------------------------------------------------------------- compile
@pytest.mark.parametrize("path", CASES, ids=IDS)
def test_compiles_strict_c99_and_cxx(path, c_root, tmp_path):
    plan = cached_plan(path)
    src = os.path.join(_written(path, c_root), f"{plan.robot.name}_ik.c")
    _run([_tool("cc", "gcc", "clang"), *STRICT_C, "-c", src, "-o", str(tmp_path / "c.o")])
    _run([_tool("g++", "c++", "clang++"), *STRICT_CXX, "-c", src, "-o", str(tmp_path / "cxx.o")])
    for threads in (["-fopenmp"], ["-DIKGEN_PTHREADS=4", "-pthread"]):  # the batch's threaded forms
        _run([_tool("cc", "gcc", "clang"), *STRICT_C, *threads, "-c", src, "-o", str(tmp_path / "t.o")])
        _run([_tool("g++", "c++", "clang++"), *STRICT_CXX, *threads, "-c", src, "-o", str(tmp_path / "t.o")])


# ---------------------------------------------------------------------------------------- contract
@pytest.mark.parametrize("path", CASES, ids=IDS)
def test_header_contract(path):
    plan = cached_plan(path)
    robot = plan.robot
    name, NAME = robot.name, robot.name.upper()
    files = emit_c(plan)
    assert sorted(files) == [f"{name}_ik.c", f"{name}_ik.h"]
    h, c = files[f"{name}_ik.h"], files[f"{name}_ik.c"]
    for text in (h, c):
        assert text.startswith(f"/* Generated by ikgen {ikgen.__version__} from {robot.source}, do not edit")
        assert "M_PI" not in text and "malloc" not in text and "M_E" not in text
    assert f"#define {NAME}_IK_N_JOINTS {robot.n}\n" in h
    assert f"#define {NAME}_IK_MAX_SOLUTIONS {plan.max_solutions}\n" in h
    assert f"#define {NAME}_IK_CHECK_DEFAULT {int(plan.needs_check)} " in h
    pdecl = ", const double *params" if robot.free_parameters else ""
    for proto in (f"int {name}_ik_solve(const double T[16]{pdecl}, double *q_out);",
                  f"void {name}_fk(const double *q{pdecl}, double T[16]);",
                  f"int {name}_ik_solve_nearest(const double T[16]{pdecl}, const double *q_seed, double *q_out);",
                  f"int {name}_ik_solve_batch(int m, const double *Ts{pdecl}, double *q_out, int *counts);"):
        assert proto in h, proto
    assert f"int {name}_ik_solve_ex(const double T[16]{pdecl}, const {name}_ik_options *opt" in h
    assert "#define IKGEN_PI 3.14159265358979323846" in c
    for j in robot.joints:  # the DH table is in the header comment
        assert re.search(rf"^ \*\s+{j.index}  {j.type}", h, re.M)
    # no mutable globals: every file-scope object is static const
    for line in c.splitlines():
        if re.match(r"^(static\s+)?(double|int|unsigned|char)\b[^(]*[=;]", line):
            assert line.startswith("static const "), line


@pytest.mark.parametrize("path", CASES, ids=IDS)
def test_emission_is_repeatable(path):
    plan = cached_plan(path)
    assert emit_c(plan) == emit_c(plan)


_DETERMINISM = """
import sys
from ikgen.codegen.c_backend import emit_c
from ikgen.pipeline import build_plan
from ikgen.robot import load_robot
for path in sys.argv[1:]:
    for fname, text in sorted(emit_c(build_plan(load_robot(path))).items()):
        sys.stdout.write("=== " + fname + "\\n" + text)
"""


def test_output_is_byte_identical_across_runs():
    """Fresh derivations in processes with different hash seeds give the same bytes as this one."""
    paths = [p for p in EXAMPLES if os.path.basename(p) in ("planar_2r.yaml", "scara.csv", "ur5.yaml")]
    assert len(paths) == 3
    expected = "".join(f"=== {f}\n{t}" for p in paths for f, t in sorted(emit_c(cached_plan(p)).items()))
    for seed in ("1", "12345"):
        env = dict(os.environ, PYTHONHASHSEED=seed)
        res = _run([sys.executable, "-c", _DETERMINISM, *paths], env=env, cwd=ROOT)
        assert res.stdout == expected, f"C output differs under PYTHONHASHSEED={seed}"


def test_pipeline_writes_c_files():
    plan = cached_plan([p for p in EXAMPLES if os.path.basename(p) == "planar_3r.yaml"][0])
    files = outputs(plan)
    assert {"planar_3r_ik.py", "planar_3r_ik.h", "planar_3r_ik.c"} <= set(files)


# ---------------------------------------------------------------------------------------- numbers
@pytest.mark.parametrize("path", CASES, ids=IDS)
def test_round_trip_and_python_equivalence(path, example):
    plan, _, native, module, params = example(path)
    robot = plan.robot
    assert native.n_joints == robot.n and native.max_solutions == plan.max_solutions
    assert native.check_default == plan.needs_check
    assert native.parameters == tuple(p.name for p in robot.free_parameters)
    fk = _fk_of(plan, params)
    scale = max(module._LENGTH_SCALE, 1e-9)
    rng = np.random.default_rng(7)
    wrong, missed, mismatched, poses, frees = 0, [], [], [], []
    for i in range(N_SAMPLES):
        q = sample_q(robot, rng, scale)
        T = fk(q)
        poses.append(T)
        frees.append(_at_free(module, q).get("free"))
        at = _at_free(module, q)  # a redundant arm: its free joints at the generating values
        Qc, fc, lc = native.solve_ex(T, **at, **params)
        Qp, fp, lp = module.solve_ex(T, **at, **params)
        if Qc.shape != Qp.shape or fc != fp or lc != lp or _same(robot, Qc, Qp) > 1e-9:
            mismatched.append((q.tolist(), Qc.tolist(), Qp.tolist(), fc, fp, lc, lp))
        w, found = _round_trip(robot, fk, scale, q, Qc, fc, plan.task.kind)
        wrong += w
        if not found:
            missed.append(q.tolist())
        # forward kinematics against the independent numpy FK
        assert np.abs(native.fk(q, **params) - T).max() < 1e-12
        # options: runtime check on, limits off; and the seed order
        if i < 40:
            for kw in (dict(limits=False), dict(check=True), dict(check=True, limits=False)):
                a, b = native.solve(T, **kw, **at, **params), module.solve(T, **kw, **at, **params)
                assert a.shape == b.shape and _same(robot, a, b) <= 1e-9, (kw, a, b)
            seed = sample_q(robot, rng, scale)
            a, b = native.solve(T, q_seed=seed, **at, **params), module.solve(T, q_seed=seed, **at, **params)
            assert a.shape == b.shape and _same(robot, a, b) <= 1e-9, ("seed", a, b)
            if not robot.n_free:  # (a redundant arm's solve_nearest refines the free joints: tests/test_free.py)
                near = native.solve_nearest(T, seed, **params)
                assert (near is None) == (len(b) == 0)
                if near is not None:
                    assert _same(robot, near[None], b[:1]) <= 1e-9
    assert not mismatched, f"{len(mismatched)} poses where C and Python differ; first: {mismatched[0]}"
    assert wrong == 0
    assert not missed, f"recall {1 - len(missed) / N_SAMPLES:.4f}; first missed q: {missed[0]}"

    # batch: one C call, NaN padding, same as the Python module's batch
    Ts = np.array(poses)
    at = {"free": np.array(frees)} if robot.n_free else {}
    Qb, counts = native.solve_batch(Ts, **at, **params)
    Qpb, countsp = module.solve_batch(Ts, **at, **params)
    assert Qb.shape == (len(Ts), plan.max_solutions, robot.n) and counts.shape == (len(Ts),)
    assert np.array_equal(counts, countsp)
    assert np.array_equal(np.isnan(Qb), np.isnan(Qpb))
    filled = ~np.isnan(Qb).any(axis=2)
    assert _same(robot, Qb[filled], Qpb[filled]) <= 1e-9
    for i in range(0, len(Ts), 37):
        one = {"free": frees[i]} if robot.n_free else {}
        assert np.array_equal(Qb[i, : counts[i]], native.solve(Ts[i], **one, **params))


def _at_free(solver, q) -> dict:
    """The keyword that holds a redundant arm's free inputs at q's values (its free joints, or its arm angle:
    the solver's free_values; nothing for other arms)."""
    return {"free": list(solver.free_values(q))} if getattr(solver, "N_FREE", 0) else {}


def _special_qs(plan, scale):
    """Round-angle configurations, and random ones with one joint at 0 (wrist/shoulder singularities)."""
    robot = plan.robot
    rng = np.random.default_rng(5)
    qs = [special_q(robot, rng, scale) for _ in range(80)]
    for j, joint in enumerate(robot.joints):
        if joint.limits is not None and not joint.limits[0] <= 0.0 <= joint.limits[1]:
            continue  # 0 is not a configuration of this joint
        for _ in range(4):
            q = sample_q(robot, rng, scale)
            q[j] = 0.0
            qs.append(q)
    return qs


def _round_trip(robot, fk, scale, q, Q, families, task="pose") -> tuple[int, bool]:
    """(wrong solutions, whether q or a member of its free family is among them); poses compared in
    the entries the task reads."""
    wrong, found = 0, False
    for sol, fam in zip(Q, families):
        pe, re_ = pose_errors(fk(sol), fk(q), scale, task)
        if pe > POSE_TOL or re_ > POSE_TOL:
            wrong += 1
            continue
        d = np.abs(angle_diff(robot, sol, q))
        d[[not j.revolute for j in robot.joints]] /= scale
        if fam:
            d[[j - 1 for j in fam]] = 0.0  # a member of the free family stands for the family
        found |= bool(d.max() < RECALL_TOL)
    return wrong, found


@pytest.mark.parametrize("path", CASES, ids=IDS)
def test_special_poses_round_trip(path, example):
    """Singular and round-angle configurations: every C solution is right, and q is recalled."""
    plan, _, native, module, params = example(path)
    fk = _fk_of(plan, params)
    scale = max(module._LENGTH_SCALE, 1e-9)
    failures = []
    for q in _special_qs(plan, scale):
        Q, fams = native.solve_ex(fk(q), **_at_free(native, q), **params)[:2]
        wrong, found = _round_trip(plan.robot, fk, scale, q, Q, fams, plan.task.kind)
        if wrong or not found:
            failures.append((q.tolist(), wrong, Q.tolist(), fams))
    assert not failures, f"{len(failures)} failures; first: {failures[0]}"


@pytest.mark.parametrize("path", CASES, ids=IDS)
def test_special_poses_match_python(path, example):
    """On singular and round-angle configurations C takes the same branches as Python (the free
    joint loops included: both stop at the first held value that gives a solution)."""
    plan, _, native, module, params = example(path)
    fk = _fk_of(plan, params)
    scale = max(module._LENGTH_SCALE, 1e-9)
    for q in _special_qs(plan, scale):
        T = fk(q)
        for kw in (dict(), dict(limits=False)):
            kw.update(_at_free(native, q))
            Qc, fc = native.solve_ex(T, **kw, **params)[:2]
            Qp, fp = module.solve_ex(T, **kw, **params)[:2]
            assert Qc.shape == Qp.shape and fc == fp and _same(plan.robot, Qc, Qp) <= 1e-9, \
                (q.tolist(), kw, Qc.tolist(), Qp.tolist(), fc, fp)


@pytest.mark.parametrize("path", CASES, ids=IDS)
def test_unreachable_and_non_finite_poses(path, example):
    plan, _, native, module, params = example(path)
    n, m = plan.robot.n, plan.max_solutions
    far = np.eye(4)
    far[:3, 3] = 1e3 * max(module._LENGTH_SCALE, 1.0)
    bad = []
    for entry in (0, 5, 3, 11):
        for value in (math.nan, math.inf, -math.inf):
            T = np.eye(4)
            T[divmod(entry, 4)] = value
            bad.append(T)
    bad.append(np.full((4, 4), math.nan))
    if any(c == 4 for _, c in plan.task.entries):  # a far position (an orientation task reaches every rotation)
        assert native.solve(far, **params).shape == (0, n)
    else:
        far = np.full((4, 4), math.nan)
    for T in bad:
        for kw in (dict(), dict(limits=False, check=False), dict(check=True)):
            assert native.solve(T, **kw, **params).shape == (0, n)
        assert native.solve_nearest(T, np.zeros(n), **params) is None
    at = _at_free(native, np.zeros(n))
    for T in bad[:3]:  # the free joints held: nothing either
        assert native.solve(T, **at, **params).shape == (0, n)
    Q, counts = native.solve_batch(np.array([far] + bad), **at, **params)
    assert Q.shape == (len(bad) + 1, m, n) and not counts.any() and np.isnan(Q).all()
    Q, counts = native.solve_batch(np.zeros((0, 4, 4)), **at, **params)
    assert Q.shape == (0, m, n) and counts.shape == (0,)


# ---------------------------------------------------------------------------------------- parameters
def test_runtime_parameters_are_an_array():
    path = [p for p in EXAMPLES if os.path.basename(p) == "planar_2r.yaml"][0]
    plan = cached_plan(path)
    h = emit_c(plan)["planar_2r_ik.h"]
    assert "#define PLANAR_2R_IK_N_PARAMS 2 " in h
    assert "#define PLANAR_2R_IK_PARAM_a1 0\n#define PLANAR_2R_IK_PARAM_a2 1\n" in h
    assert "params[0] = a1" in h and "params[1] = a2" in h


def test_runtime_parameter_values(example):
    path = [p for p in EXAMPLES if os.path.basename(p) == "planar_2r.yaml"][0]
    plan, _, native, module, _ = example(path)
    rng = np.random.default_rng(2)
    for params in ({"a1": 0.7, "a2": 0.3}, {"a1": 1.5, "a2": 2.5}):
        fk = _fk_of(plan, params)
        for _ in range(50):
            q = rng.uniform(-math.pi, math.pi, 2)
            T = fk(q)
            Q = native.solve(T, **params)
            assert len(Q) >= 1 and any(np.abs(angle_diff(plan.robot, s, q)).max() < 1e-9 for s in Q)
            assert np.abs(native.fk(q, **params) - T).max() < 1e-12
            assert _same(plan.robot, Q, module.solve(T, **params)) <= 1e-9
    with pytest.raises(TypeError):
        native.solve(np.eye(4), a1=1.0)
    with pytest.raises(TypeError):
        native.solve(np.eye(4), a1=1.0, a2=1.0, a3=1.0)


# ---------------------------------------------------------------------------------------- ikgen.load
def test_load_paths_and_cache(tmp_path, monkeypatch, c_root):
    path = [p for p in EXAMPLES if os.path.basename(p) == "planar_3r.yaml"][0]
    out = _written(path, c_root)
    cache = tmp_path / "cache"
    monkeypatch.setenv("IKGEN_CACHE", str(cache))
    a = ikgen.load(out)
    libs = sorted(os.listdir(cache))  # the library, and the compiler's option probes (decided once)
    assert len(libs) == 2 and libs[0].startswith("planar_3r_ik_") and libs[1] == "probes", libs
    assert any(f.endswith(".ok") for f in os.listdir(cache / "probes"))
    mtime = os.path.getmtime(a.path)
    for spec in (out, os.path.join(out, "planar_3r"), os.path.join(out, "planar_3r_ik"),
                 os.path.join(out, "planar_3r_ik.c")):
        b = ikgen.load(spec)
        assert b.path == a.path and b.n_joints == 3
    assert ikgen.load(out, name="planar_3r").path == a.path
    assert sorted(os.listdir(cache)) == libs and os.path.getmtime(a.path) == mtime  # not rebuilt
    # another source, another library
    copy = tmp_path / "copy"
    copy.mkdir()
    for f in ("planar_3r_ik.h", "planar_3r_ik.c"):
        text = open(os.path.join(out, f), encoding="utf-8").read()
        (copy / f).write_text(text + ("\n/* changed */\n" if f.endswith(".c") else ""), encoding="utf-8")
    assert ikgen.load(str(copy)).path != a.path
    with pytest.raises(NativeBuildError):
        ikgen.load(str(tmp_path / "nowhere"))
    with pytest.raises(NativeBuildError):
        ikgen.load(out, name="ur5")



def test_single_pose_calls_own_their_results_and_are_thread_safe(example):
    """solve and fk write into per-thread buffers: each call's arrays are its own, and threads solving at once
    get what one thread gets."""
    import threading

    path = [p for p in EXAMPLES if os.path.basename(p) == "puma560.yaml"][0]
    plan, _, solver, _, params = example(path)
    rng = np.random.default_rng(5)
    qs = rng.uniform(-np.pi, np.pi, (200, plan.robot.n))
    Ts = [solver.fk(q) for q in qs]
    assert not np.shares_memory(Ts[0], Ts[1]) and np.abs(Ts[0] - Ts[1]).max() > 1e-3
    first = solver.solve(Ts[0])
    kept = first.copy()
    solver.solve(Ts[1])
    solver.solve_ex(Ts[2])
    assert np.array_equal(first, kept)
    expected = [solver.solve(T) for T in Ts]
    got: dict = {}

    def work(k):
        for rep in range(5):
            for i in range(k, len(Ts), 4):
                got[(k, rep, i)] = solver.solve(Ts[i])

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(got) == 5 * len(Ts)
    for (_, _, i), Q in got.items():
        assert np.array_equal(Q, expected[i]), i

# ---------------------------------------------------------------------------------------- native builds
@pytest.mark.parametrize("path", CASES, ids=IDS)
def test_tuned_and_threaded_builds_match_portable(path, example):
    """ikgen.load's default build (tuned for this machine, batches over POSIX threads) and the OpenMP
    build return the portable build's bits in the same order, and a threaded batch equals the poses
    solved one by one (seeds and limits off included)."""
    from ikgen.native import CFLAGS

    plan, out, native, module, params = example(path)
    robot = plan.robot
    assert native.threads == "pthreads" and "-march=native" in native.cflags, native  # gcc has both
    portable = ikgen.load(out, flags="portable")
    openmp = ikgen.load(out, threads="openmp")
    assert portable.cflags == CFLAGS and portable.threads == "none"
    assert openmp.threads == "openmp" and "-fopenmp" in openmp.cflags and portable.path != native.path != openmp.path
    rng = np.random.default_rng(29)
    Ts = np.array(_driver_poses(plan, module, params, rng))  # random, singular, unreachable, non-finite
    assert len(Ts) >= 2 * 64  # above the batch size that starts threads
    seeds = np.array([sample_q(robot, rng, 1.0) for _ in Ts])
    at = {"free": np.array([native.free_values(sample_q(robot, rng, 1.0)) for _ in Ts])} if robot.n_free else {}
    for kw in (dict(), dict(limits=False), dict(q_seeds=seeds)):
        ref = portable.solve_batch_ex(Ts, **kw, **at, **params)
        for lib in (native, openmp):
            got = lib.solve_batch_ex(Ts, **kw, **at, **params)
            for a, b in zip(got, ref):  # bit for bit (NaN padding included)
                assert a.shape == b.shape and a.tobytes() == b.tobytes(), (lib, kw)
        Q, counts, masks = ref
        for i in range(len(Ts)):  # the batch is the scalar solver, pose by pose
            one = dict(limits=kw.get("limits", True))
            if "q_seeds" in kw:
                one["q_seed"] = seeds[i]
            if robot.n_free:
                one["free"] = at["free"][i]
            Qi = native.solve(Ts[i], **one, **params)
            assert counts[i] == len(Qi) and Q[i, : counts[i]].tobytes() == Qi.tobytes(), (i, kw)


@pytest.mark.parametrize("path", CASES, ids=IDS)
def test_the_tuned_build_computes_the_portable_builds_bits(path, example):
    """fk, the Jacobian and the branch values of ikgen.load's tuned build are the portable build's bits (gcc's SLP
    vectoriser had fused multiply-adds into them under -march=native despite -ffp-contract=off); and at a UR5 pose
    where that changed the answer (the elbow straight, the wrist singular, the arm upright: the Newton polish of
    the relaxed retry's candidate), both builds give the same solution."""
    plan, out, native, module, params = example(path)
    portable = ikgen.load(out, flags="portable")
    rng = np.random.default_rng(31)
    for _ in range(200):
        q = sample_q(plan.robot, rng, 1.0)
        for name in ("fk", "jacobian", "branch_values"):
            a, b = getattr(native, name)(q, **params), getattr(portable, name)(q, **params)
            assert a.tobytes() == b.tobytes(), (name, q)
    if plan.robot.name == "ur5":
        q = np.array([-0.001, -1.5717963267948964, 0.0, -1.5707963267948966, 0.0, -1.5707963267948966])
        T = module.fk(q)
        Q = native.solve(T, limits=False)
        assert len(Q) == 1 and Q.tobytes() == portable.solve(T, limits=False).tobytes()


@pytest.mark.parametrize("rejects, flags, threads", [
    ("-march=native", ("-std=c99", "-O2", "-shared", "-fPIC", "-DIKGEN_PTHREADS={n}", "-pthread"), "pthreads"),
    ("-pthread", ("-std=c99", "-O3", "-march=native", "-fno-math-errno", "-fno-trapping-math", "-ffp-contract=off",
                  "-funroll-loops", "-fno-tree-slp-vectorize", "-fopenmp-simd", "-DIKGEN_OMP_SIMD", "-shared", "-fPIC", "-fopenmp"), "openmp"),
    ("-fopenmp-simd", ("-std=c99", "-O3", "-march=native", "-fno-math-errno", "-fno-trapping-math", "-ffp-contract=off",
                       "-funroll-loops", "-fno-tree-slp-vectorize", "-shared", "-fPIC", "-DIKGEN_PTHREADS={n}", "-pthread"), "pthreads"),
    ("-pthread -fopenmp -march=native", ("-std=c99", "-O2", "-shared", "-fPIC"), "none"),
])
def test_rejected_options_fall_back(rejects, flags, threads, tmp_path, monkeypatch, c_root):
    """A compiler that rejects an option gets the build without it, and the solver says which it got."""
    from ikgen.native import _cpu_count

    path = [p for p in EXAMPLES if os.path.basename(p) == "planar_3r.yaml"][0]
    out = _written(path, c_root)
    cc = tmp_path / "picky-cc"
    real = _tool("cc", "gcc", "clang")
    cc.write_text("#!/bin/sh\nfor a in \"$@\"; do case \" %s \" in *\" $a \"*) echo \"picky-cc: $a: unknown option\" >&2; "
                  "exit 1;; esac; done\nexec %s \"$@\"\n" % (rejects, real), encoding="utf-8")
    cc.chmod(0o755)
    monkeypatch.setenv("CC", str(cc))
    monkeypatch.setenv("IKGEN_CACHE", str(tmp_path / "cache"))
    solver = ikgen.load(out)
    assert solver.cflags == tuple(f.format(n=_cpu_count()) for f in flags) and solver.threads == threads
    assert threads in repr(solver) and " ".join(solver.cflags) in repr(solver)
    # the vectorised batch only where the build vectorises it (-fopenmp-simd, or -fopenmp)
    assert (solver.simd > 0) == ("-fopenmp-simd" in flags or "-fopenmp" in flags), solver
    T = solver.fk([0.3, -0.4, 0.5])
    assert any(np.abs(q - [0.3, -0.4, 0.5]).max() < 1e-9 for q in solver.solve(T))


_FORKED = {}  # the solver and poses a forked child inherits


def _forked_batch(_):
    return _FORKED["solver"].solve_batch(_FORKED["Ts"])[1].tolist()


def test_threaded_batch_survives_fork(c_root):
    """A process forked after a threaded batch (multiprocessing's default on Linux) solves batches too."""
    import multiprocessing

    path = [p for p in EXAMPLES if os.path.basename(p) == "ur5.yaml"][0]
    solver = ikgen.load(_written(path, c_root))
    assert solver.threads != "none"
    rng = np.random.default_rng(3)
    Ts = np.array([solver.fk(rng.uniform(-3, 3, 6)) for _ in range(600)])  # above the threads' minimum
    counts = solver.solve_batch(Ts)[1].tolist()
    _FORKED.update(solver=solver, Ts=Ts)
    with multiprocessing.get_context("fork").Pool(2) as pool:
        assert pool.map_async(_forked_batch, range(2)).get(timeout=120) == [counts, counts]


# ---------------------------------------------------------------------------------------- sanitizers
_DRIVER = r"""
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include ROBOT_H

#define CAT2(a, b) a##b
#define CAT(a, b) CAT2(a, b)
#define F(x) CAT(ROBOT, x)
#define NJ CAT(ROBOT_UP, _IK_N_JOINTS)
#define MAXS CAT(ROBOT_UP, _IK_MAX_SOLUTIONS)
#define NP CAT(ROBOT_UP, _IK_N_PARAMS)

static int fail(const char *what, int i) { fprintf(stderr, "driver: %s (pose %d)\n", what, i); return 1; }

static int finite_rows(const double *q, int k) {
    int i;
    for (i = 0; i < k * NJ; ++i) if (!(q[i] - q[i] == 0.0)) return 0;
    return 1;
}

int main(int argc, char **argv) {
    FILE *f;
    int m, i, s, total = 0, batch_total;
    double *Ts, *q, *qn, *Qb, *seeds, params[NP + 1], Tfk[16];
    unsigned *fm;
    int *counts, *single;
    F(_ik_options) opt;
    if (argc != 2 || !(f = fopen(argv[1], "rb"))) return 2;
    if (fread(&m, sizeof m, 1, f) != 1) return 2;
    Ts = (double *)malloc(sizeof(double) * 16 * (size_t)m);
    seeds = (double *)malloc(sizeof(double) * NJ * (size_t)m);
    if (fread(Ts, sizeof(double), 16 * (size_t)m, f) != 16 * (size_t)m) return 2;
    if (fread(seeds, sizeof(double), NJ * (size_t)m, f) != NJ * (size_t)m) return 2;
    if (NP > 0 && fread(params, sizeof(double), NP, f) != NP) return 2;
    fclose(f);
    (void)params;
    q = (double *)malloc(sizeof(double) * MAXS * NJ);  /* exactly the documented room */
    qn = (double *)malloc(sizeof(double) * NJ);
    fm = (unsigned *)malloc(sizeof(unsigned) * MAXS);
    single = (int *)malloc(sizeof(int) * (size_t)m);
    for (i = 0; i < m; ++i) {
        const double *T = Ts + 16 * i;
        int bad = 0, j, k, limits, check, use_seed;
        for (j = 0; j < 12; ++j) if (!(T[j] - T[j] == 0.0)) bad = 1;
        k = F(_ik_solve)(T PARG, q);
        if (k < 0 || k > MAXS) return fail("count out of range", i);
        if (bad && k != 0) return fail("non-finite pose gave solutions", i);
        if (!finite_rows(q, k)) return fail("non-finite solution", i);
        for (s = 0; s < k; ++s) F(_fk)(q + NJ * s PARG, Tfk);
        single[i] = k;
        total += k;
        for (limits = 0; limits < 2; ++limits)
            for (check = -1; check < 2; ++check)
                for (use_seed = 0; use_seed < 2; ++use_seed) {
                    F(_ik_default_options)(&opt);
                    opt.limits = limits;
                    opt.check = check;
                    opt.q_seed = use_seed ? seeds + NJ * i : NULL;
                    k = F(_ik_solve_ex)(T PARG, &opt, q, fm);
                    if (k < 0 || k > MAXS || (bad && k != 0)) return fail("solve_ex count", i);
                    if (!finite_rows(q, k)) return fail("non-finite solution (ex)", i);
                    for (s = 0; s < k; ++s) if (fm[s] >> NJ) return fail("mask out of range", i);
                    k = F(_ik_solve_ex)(T PARG, &opt, q, NULL);
                    if (k < 0 || k > MAXS) return fail("solve_ex count", i);
                }
        k = F(_ik_solve_nearest)(T PARG, seeds + NJ * i, qn);
        if ((k != 0) != (single[i] != 0)) return fail("nearest disagrees with solve", i);
    }
    Qb = (double *)malloc(sizeof(double) * MAXS * NJ * (size_t)m);
    counts = (int *)malloc(sizeof(int) * (size_t)m);
    batch_total = F(_ik_solve_batch)(m, Ts PARG, Qb, counts);
    if (batch_total != total) return fail("batch total", -1);
    for (i = 0; i < m; ++i) {
        if (counts[i] != single[i]) return fail("batch count", i);
        for (s = counts[i] * NJ; s < MAXS * NJ; ++s) if (Qb[MAXS * NJ * i + s] == Qb[MAXS * NJ * i + s]) return fail("padding", i);
    }
    {
        unsigned *fb = (unsigned *)malloc(sizeof(unsigned) * MAXS * (size_t)m);
        F(_ik_default_options)(&opt);
        opt.q_seed = seeds;
        F(_ik_solve_batch_ex)(m, Ts PARG, &opt, Qb, counts, fb);
        opt.limits = 0;
        opt.check = 1;
        F(_ik_solve_batch_ex)(m, Ts PARG, &opt, Qb, NULL, NULL);
        /* the vectorised batch (the pose-by-pose loop when the arm has no kernel) */
        F(_ik_default_options)(&opt);
        if (F(_ik_solve_batch_simd)(m, Ts PARG, &opt, Qb, counts, fb) != total) return fail("simd batch total", -1);
        for (i = 0; i < m; ++i) {
            if (counts[i] != single[i]) return fail("simd batch count", i);
            for (s = counts[i] * NJ; s < MAXS * NJ; ++s) if (Qb[MAXS * NJ * i + s] == Qb[MAXS * NJ * i + s]) return fail("simd padding", i);
            if (!finite_rows(Qb + MAXS * NJ * i, counts[i])) return fail("non-finite solution (simd)", i);
        }
        opt.q_seed = seeds;
        F(_ik_solve_batch_simd)(m, Ts PARG, &opt, Qb, counts, fb);
        opt.q_seed = NULL;
        opt.limits = 0;
        opt.check = 1;
        F(_ik_solve_batch_simd)(m, Ts PARG, &opt, Qb, NULL, NULL);
        if (F(_ik_simd_lanes)() < 0) return fail("simd lanes", -1);
        free(fb);
    }
    if (F(_ik_n_joints)() != NJ || F(_ik_max_solutions)() != MAXS || F(_ik_n_params)() != NP) return fail("constants", -1);
    for (i = -1; i <= NP; ++i) {
        const char *name = F(_ik_param_name)(i);
        if ((name != NULL) != (i >= 0 && i < NP)) return fail("param_name", i);
    }
    printf("ok %d poses, %d solutions\n", m, total);
    free(Ts); free(seeds); free(q); free(qn); free(fm); free(single); free(Qb); free(counts);
    return 0;
}
"""


def _driver_poses(plan, module, params, rng) -> list[np.ndarray]:
    robot = plan.robot
    fk = _fk_of(plan, params)
    scale = max(module._LENGTH_SCALE, 1e-9)
    poses = [fk(sample_q(robot, rng, scale)) for _ in range(120)]
    poses += [fk(special_q(robot, rng, scale)) for _ in range(40)]
    poses.append(fk(np.zeros(robot.n)))
    for j in range(robot.n):  # singular: one joint at 0 or at +-pi/2 (q5 = 0 for a PUMA wrist)
        for v in (0.0, math.pi / 2, -math.pi / 2):
            for _ in range(3):
                q = sample_q(robot, rng, scale)
                q[j] = v
                poses.append(fk(q))
    reach = scale * max(1, robot.n)
    poses += [random_pose(rng, reach) for _ in range(40)]  # mostly unreachable
    poses += [random_pose(rng, 1e3 * reach) for _ in range(10)]
    skew = fk(sample_q(robot, rng, scale))
    skew[:3, :3] = rng.normal(size=(3, 3))  # not a rotation
    poses.append(skew)
    poses.append(np.zeros((4, 4)))
    for value in (math.nan, math.inf, -math.inf, 1e300, -1e300, 5e-324):
        for entry in (0, 3, 6, 11, 15):
            T = fk(sample_q(robot, rng, scale))
            T[divmod(entry, 4)] = value
            poses.append(T)
    poses.append(np.full((4, 4), math.nan))
    return poses


@pytest.mark.parametrize("path", CASES, ids=IDS)
def test_sanitizers_run_clean(path, example, tmp_path):
    plan, out, _, module, params = example(path)
    robot = plan.robot
    name = robot.name
    rng = np.random.default_rng(13)
    poses = _driver_poses(plan, module, params, rng)
    seeds = [sample_q(robot, rng, 1.0) for _ in poses]
    data = tmp_path / "poses.bin"
    with open(data, "wb") as fh:
        fh.write(struct.pack("i", len(poses)))
        fh.write(np.ascontiguousarray(poses, dtype=np.float64).tobytes())
        fh.write(np.ascontiguousarray(seeds, dtype=np.float64).tobytes())
        fh.write(np.array([params[p.name] for p in robot.free_parameters], dtype=np.float64).tobytes())
    driver = tmp_path / "driver.c"
    driver.write_text(_DRIVER, encoding="utf-8")
    exe = tmp_path / "driver"
    parg = ",params" if robot.free_parameters else ""
    _run([_tool("cc", "gcc", "clang"), "-std=c99", "-g", "-O1", "-fno-omit-frame-pointer",
          "-fsanitize=address,undefined", "-fno-sanitize-recover=all", "-Wall", "-Wextra", "-Werror",
          "-fopenmp-simd", "-DIKGEN_OMP_SIMD", f"-DROBOT={name}", f"-DROBOT_UP={name.upper()}", f'-DROBOT_H="{name}_ik.h"', f"-DPARG={parg}",
          "-I", out, str(driver), os.path.join(out, f"{name}_ik.c"), "-o", str(exe), "-lm"])
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=1:abort_on_error=0",
               UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1")
    res = _run([str(exe), str(data)], env=env)
    assert res.stdout.startswith(f"ok {len(poses)} poses"), res.stdout
    assert "runtime error" not in res.stderr and "Sanitizer" not in res.stderr, res.stderr
