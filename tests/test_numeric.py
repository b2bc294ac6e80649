"""The numeric solver (Newton-Raphson, seed chapter section 3.3) of every generated module.

- jacobian() equals finite differences of fk() on every example and test arm;
- solve_numeric from q* + 0.05 noise converges to q* (>= 99.9 % where q* is an isolated root, >= 99.5 %
  over all samples), from no guess with restarts it succeeds on >= 99.5 %, and it never returns an
  invalid answer (a miss is None or another valid root);
- the same seed gives the same answer, in Python and in C (to 1e-9; in fact bitwise);
- every task type (pose, position, position+direction, planar, rotation) on suitable arms;
- `ikgen generate --numeric` for an arm without a closed form (jaco): a module whose solve() finds
  solutions of reachable poses, every one valid, and says plainly that it is numeric;
- the C numeric solver runs clean under AddressSanitizer and UBSan.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import os
import shutil
import struct
import subprocess

import numpy as np
import pytest

import ikgen
from conftest import ARMS, EXAMPLES, ROOT, cached_plan
from ikgen.cli import main
from ikgen.codegen.python_backend import emit_python
from ikgen.numeric import NUMERIC_MAX_SOLUTIONS, numeric_plan
from ikgen.pipeline import outputs, sample_params
from ikgen.robot import TASKS, load_robot
from ikgen.verify import angle_diff, load_module, random_pose, sample_q

NOISE = 0.05  # [rad], prismatic joints: times the length scale


def _path(name: str) -> str:
    return next(p for p in EXAMPLES + ARMS if os.path.splitext(os.path.basename(p))[0] == name)


@pytest.fixture(scope="module")
def out_root(tmp_path_factory):
    return str(tmp_path_factory.mktemp("numeric"))


@pytest.fixture(scope="module", autouse=True)
def _private_cache(tmp_path_factory):
    old = os.environ.get("IKGEN_CACHE")
    os.environ["IKGEN_CACHE"] = str(tmp_path_factory.mktemp("ikgen_cache"))
    yield
    if old is None:
        os.environ.pop("IKGEN_CACHE", None)
    else:
        os.environ["IKGEN_CACHE"] = old


_MODULES: dict = {}


def _write(plan, root: str, tag: str, langs=("python",)) -> str:
    out = os.path.join(root, tag)
    os.makedirs(out, exist_ok=True)
    for fname, text in outputs(plan, langs=langs).items():
        with open(os.path.join(out, fname), "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
    return out


def module_of(plan, root: str, tag: str):
    """The generated Python module of a plan (written once per tag)."""
    if tag not in _MODULES:
        out = _write(plan, root, tag)
        _MODULES[tag] = load_module(os.path.join(out, f"{plan.robot.name}_ik.py"), f"_numeric_{tag}")
    return _MODULES[tag]


def plan_of(name: str):
    """The closed-form plan of an arm, or its numeric plan when it has no closed form."""
    if name in ("jaco", "coaxial"):
        return numeric_plan(load_robot(_path(name)))
    return cached_plan(_path(name))


def _params(plan) -> dict:
    return sample_params(plan)


def _scale(robot, L) -> np.ndarray:
    return np.array([1.0 if j.revolute else L for j in robot.joints])


def _pose_error(m, q, T, params) -> tuple[float, float]:
    F = m.fk(q, **params)
    return float(np.abs(F[:3, 3] - T[:3, 3]).max() / m._LENGTH_SCALE), float(np.abs(F[:3, :3] - T[:3, :3]).max())


def _within_limits(robot, q) -> bool:
    return all(j.limits is None or j.limits[0] - 1e-9 <= v <= j.limits[1] + 1e-9 for v, j in zip(q, robot.joints))


# ------------------------------------------------------------------------------------------- Jacobian
@pytest.mark.parametrize("path", EXAMPLES + ARMS, ids=[os.path.relpath(p, ROOT) for p in EXAMPLES + ARMS])
def test_jacobian_matches_finite_differences(path, out_root):
    # the Jacobian is printed from the robot model alone: a numeric plan carries the same code, fast
    plan = numeric_plan(load_robot(path))
    robot = plan.robot
    m = module_of(plan, out_root, "fd_" + robot.name)
    params = _params(plan)
    L = m._LENGTH_SCALE
    rng = np.random.default_rng(3)
    h = 1e-6
    for _ in range(5):
        q = sample_q(robot, rng, L)
        J = m.jacobian(q, **params)
        assert J.shape == (6, robot.n)
        R = m.fk(q, **params)[:3, :3]
        for c, j in enumerate(robot.joints):
            dq = np.zeros(robot.n)
            dq[c] = h * (1.0 if j.revolute else L)
            Tp, Tm = m.fk(q + dq, **params), m.fk(q - dq, **params)
            v = (Tp[:3, 3] - Tm[:3, 3]) / (2 * dq[c])
            W = (Tp[:3, :3] - Tm[:3, :3]) / (2 * dq[c]) @ R.T
            w = np.array([W[2, 1], W[0, 2], W[1, 0]])
            col = np.concatenate([v, w])
            assert np.abs(col - J[:, c]).max() <= 1e-7 * max(1.0, L), (c, col, J[:, c])
            if not j.revolute:
                assert np.abs(J[3:, c]).max() == 0.0


# ------------------------------------------------------------------------------------------- near a guess
NEAR_ARMS = ["puma560", "ur5", "kr5", "irb140", "staubli", "lrmate", "ur10e_mod", "stanford"]


def test_from_a_near_guess_it_converges_to_that_solution(out_root):
    """Over all NEAR_ARMS: q* + noise -> q* for >= 99.9 % of the samples whose q* is an isolated root (no
    other root within 2 x the noise, where a guess can be as close to another root), >= 99 % of all."""
    n = int(os.environ.get("IKGEN_NUMERIC_SAMPLES", "300"))
    isolated = isolated_ok = total = total_ok = 0
    for name in NEAR_ARMS:
        plan = plan_of(name)
        robot = plan.robot
        m = module_of(plan, out_root, name)
        params = _params(plan)
        L = m._LENGTH_SCALE
        scale = _scale(robot, L)
        rng = np.random.default_rng(17)
        for _ in range(n):
            q = sample_q(robot, rng, L)
            T = m.fk(q, **params)
            q0 = q + rng.uniform(-NOISE, NOISE, robot.n) * scale
            sol = m.solve_numeric(T, q0, restarts=0, **params)
            ok = sol is not None and np.abs(angle_diff(robot, sol, q) / scale).max() < 1e-6
            total += 1
            total_ok += ok
            if sol is not None and not ok:  # another root: it must be a valid one
                pe, re = _pose_error(m, sol, T, params)
                assert pe <= 1e-9 and re <= 1e-9, (name, q, sol)
                assert _within_limits(robot, sol)
            others = [np.abs(angle_diff(robot, r, q) / scale).max() for r in m.solve(T, limits=False, **params)]
            others = [d for d in others if d > 1e-6]
            if not others or min(others) > 2 * NOISE:
                isolated += 1
                isolated_ok += ok
    assert isolated >= 0.9 * total
    assert isolated_ok >= 0.999 * isolated, (isolated_ok, isolated)
    assert total_ok >= 0.99 * total, (total_ok, total)


def test_from_a_near_guess_on_an_arm_without_closed_form(out_root):
    """jaco: the roots known besides q* are those the multi-start solve() finds, and the one reached."""
    plan = plan_of("jaco")
    robot = plan.robot
    m = module_of(plan, out_root, "jaco")
    rng = np.random.default_rng(5)
    n, ok, isolated = 600, 0, 0
    for _ in range(n):
        q = sample_q(robot, rng, 1.0)
        T = m.fk(q)
        sol = m.solve_numeric(T, q + rng.uniform(-NOISE, NOISE, robot.n), restarts=0)
        if sol is not None:
            pe, re = _pose_error(m, sol, T, {})
            assert pe <= 1e-9 and re <= 1e-9
        if sol is not None and np.abs(angle_diff(robot, sol, q)).max() < 1e-6:
            ok += 1
            isolated += 1
            continue
        known = list(m.solve(T, limits=False)) + ([sol] if sol is not None else [])
        others = [np.abs(angle_diff(robot, r, q)).max() for r in known]
        isolated += all(d <= 1e-6 or d > 2 * NOISE for d in others)
    assert ok >= 0.999 * isolated and ok >= 0.99 * n, (ok, isolated, n)


# ------------------------------------------------------------------------------------------- restarts
@pytest.mark.parametrize("name", ["puma560", "ur5", "kr5", "staubli", "stanford", "jaco"])
def test_restarts_from_no_guess_succeed(name, out_root):
    plan = plan_of(name)
    robot = plan.robot
    m = module_of(plan, out_root, name)
    params = _params(plan)
    rng = np.random.default_rng(23)
    n, found = 150, 0
    for i in range(n):
        q = sample_q(robot, rng, m._LENGTH_SCALE)
        T = m.fk(q, **params)
        sol = m.solve_numeric(T, seed=i, **params)
        if sol is None:
            continue
        found += 1
        pe, re = _pose_error(m, sol, T, params)
        assert pe <= 1e-9 and re <= 1e-9, (q, sol)
        assert _within_limits(robot, sol)
        # revolute angles in (-pi, pi], or one turn away where only that fits the limits
        assert all(-math.pi < v <= math.pi or (j.limits is not None and not j.limits[0] <= v + 2 * math.pi * round(-v / (2 * math.pi)) <= j.limits[1])
                   for v, j in zip(sol, robot.joints) if j.revolute)
    assert found >= 0.995 * n, found


def test_unreachable_non_finite_and_bad_arguments(out_root):
    plan = plan_of("puma560")
    m = module_of(plan, out_root, "puma560")
    T = m.fk(np.zeros(6))
    far = T.copy()
    far[:3, 3] = [10.0, 0.0, 0.0]
    q, steps, starts = m.solve_numeric_ex(far, restarts=3)
    assert q is None and starts == 4 and steps > 0
    bad = T.copy()
    bad[0, 0] = math.nan
    assert m.solve_numeric(bad) is None
    # max_iter = 0: a start is only accepted when it already meets tol
    assert np.array_equal(m.solve_numeric(T, q0=np.zeros(6), max_iter=0, restarts=0), np.zeros(6))
    assert m.solve_numeric(T, q0=np.full(6, 0.01), max_iter=0, restarts=0) is None
    with pytest.raises(ValueError):
        m.solve_numeric(np.eye(3))
    with pytest.raises(ValueError):
        m.solve_numeric(T, q0=np.zeros(5))
    # limits: a root outside them is rejected, with limits off it is returned
    rng = np.random.default_rng(2)
    while True:  # a pose with roots within the limits, sampled beyond joint 2's upper limit 0.7854
        q = sample_q(plan.robot, rng, 1.0)
        q[1] = 1.5
        if len(m.solve(m.fk(q))):
            break
    sol = m.solve_numeric(m.fk(q), q + 0.01, restarts=0, limits=False)
    assert sol is not None and np.abs(angle_diff(plan.robot, sol, q)).max() < 1e-9
    assert m.solve_numeric(m.fk(q), q + 0.01, restarts=0) is None  # the root it converges to is out of limits
    inside = m.solve_numeric(m.fk(q), q + 0.01)  # restarts find one within them
    assert inside is not None and _within_limits(plan.robot, inside)


def test_the_same_seed_gives_the_same_answer(out_root):
    plan = plan_of("ur5")
    m = module_of(plan, out_root, "ur5")
    rng = np.random.default_rng(8)
    varied = 0
    for _ in range(10):
        T = m.fk(sample_q(plan.robot, rng, 1.0))
        a, b = m.solve_numeric_ex(T, seed=5), m.solve_numeric_ex(T, seed=5)
        assert a[1:] == b[1:] and np.array_equal(a[0], b[0])
        roots = {tuple(np.round(m.solve_numeric(T, seed=s), 6)) for s in range(8)}
        varied += len(roots) > 1
    assert varied >= 5  # the seed chooses the starts, so different seeds reach different roots


# ------------------------------------------------------------------------------------------- Python = C
C_ARMS = ["puma560", "stanford_bt", "planar_2r", "scara", "jaco"]


@functools.lru_cache(maxsize=None)
def _c_pair(name: str, root: str):
    plan = plan_of(name)
    out = _write(plan, root, "c_" + name, langs=("python", "c"))
    return plan, load_module(os.path.join(out, f"{plan.robot.name}_ik.py"), f"_numeric_c_{name}"), ikgen.load(out)


@pytest.mark.parametrize("name", C_ARMS)
def test_python_and_c_give_the_same_answer(name, out_root):
    plan, m, lib = _c_pair(name, out_root)
    robot = plan.robot
    params = _params(plan)
    L = m._LENGTH_SCALE
    rng = np.random.default_rng(31)
    for i in range(60):
        q = sample_q(robot, rng, L)
        T = m.fk(q, **params)
        assert np.abs(m.jacobian(q, **params) - lib.jacobian(q, **params)).max() <= 1e-12
        for q0 in (q + rng.uniform(-NOISE, NOISE, robot.n) * _scale(robot, L), None):
            a, steps_a, _ = m.solve_numeric_ex(T, q0, seed=i, **params)
            b, steps_b = lib.solve_numeric_ex(T, q0, seed=i, **params)
            assert (a is None) == (b is None)
            assert steps_a == steps_b
            if a is not None:
                assert np.abs(a - b).max() <= 1e-9
    if plan.numeric:  # the multi-start solve() of a numeric plan, too
        for _ in range(5):
            T = m.fk(sample_q(robot, rng, L), **params)
            A, B = m.solve(T, **params), lib.solve(T, **params)
            assert A.shape == B.shape and (len(A) == 0 or np.abs(A - B).max() <= 1e-9)


# ------------------------------------------------------------------------------------------- tasks
def _task_module(name: str, task: str, root: str):
    robot = dataclasses.replace(load_robot(_path(name)), task=task)
    plan = numeric_plan(robot)  # solve_numeric does not depend on the closed form
    return plan, module_of(plan, root, f"task_{name}_{task.replace('+', '_')}")


def _task_error(task: str, m, q, T) -> float:
    F = m.fk(q)
    L = m._LENGTH_SCALE
    dp = np.abs(F[:3, 3] - T[:3, 3]) / L
    if task == "pose":
        return max(dp.max(), np.abs(F[:3, :3] - T[:3, :3]).max())
    if task == "position":
        return dp.max()
    if task == "position+direction":
        return max(dp.max(), np.abs(F[:3, 2] - T[:3, 2]).max())
    if task == "planar":
        dphi = math.atan2(F[1, 0], F[0, 0]) - math.atan2(T[1, 0], T[0, 0])
        return max(dp[:2].max(), abs((dphi + math.pi) % (2 * math.pi) - math.pi))
    return np.abs(F[:3, :3] - T[:3, :3]).max()


TASK_ARMS = [("pose", "planar_3r"), ("position", "elbow3r"), ("position", "ur5"), ("position+direction", "lynx5"),
             ("position+direction", "ur5"), ("planar", "planar_3r"), ("planar", "scara"), ("rotation", "ur5"),
             ("rotation", "wrist5")]


@pytest.mark.parametrize("task,name", TASK_ARMS, ids=[f"{t}-{n}" for t, n in TASK_ARMS])
def test_every_task_type(task, name, out_root):
    assert task in TASKS
    plan, m = _task_module(name, task, out_root)
    robot = plan.robot
    assert m.TASK == task
    L = m._LENGTH_SCALE
    rng = np.random.default_rng(41)
    n, near, free = 100, 0, 0
    for i in range(n):
        q = sample_q(robot, rng, L)
        T = m.fk(q)
        # what the task leaves free may be anything in the target: it must not matter
        if task in ("position", "planar"):
            T[:3, :3] = random_pose(rng, 1.0)[:3, :3] if task == "position" else T[:3, :3]
        if task == "rotation":
            T[:3, 3] = rng.uniform(-5, 5, 3)
        q0 = q + rng.uniform(-NOISE, NOISE, robot.n) * _scale(robot, L)
        lo = [j.limits[0] if j.limits else -np.inf for j in robot.joints]
        hi = [j.limits[1] if j.limits else np.inf for j in robot.joints]
        q0 = np.clip(q0, lo, hi)  # a joint the task leaves free keeps its (valid) guess
        sol = m.solve_numeric(T, q0, restarts=0)
        if sol is not None:
            assert _task_error(task, m, sol, T) <= 1e-9
            near += 1
        sol = m.solve_numeric(T, seed=i)
        if sol is not None:
            assert _task_error(task, m, sol, T) <= 1e-9
            free += 1
    assert near >= 0.98 * n and free >= 0.995 * n, (near, free)


def test_a_position_target_leaves_the_orientation_free(out_root):
    plan, m = _task_module("ur5", "position", out_root)
    q = np.array([0.3, -1.0, 1.2, 0.1, 0.5, -0.4])
    T = m.fk(q)
    T[:3, :3] = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # not the arm's orientation at q
    sol = m.solve_numeric(T, q + 0.05, restarts=0)
    assert sol is not None and _task_error("position", m, sol, T) <= 1e-12
    assert np.abs(m.fk(sol)[:3, :3] - T[:3, :3]).max() > 0.1  # the orientation was not matched
    assert np.abs(angle_diff(plan.robot, sol, q + 0.05)).max() < 0.2  # a minimum-norm move from the guess


# ------------------------------------------------------------------------------------------- --numeric
def test_the_numeric_solver_of_a_position_arm_is_judged_by_the_position(tmp_path, capsys):
    """A position task's solutions may turn the tool any way: `ikgen generate --numeric` accepts the numeric solver
    of a spatial RRP arm without closed form (it counted 175 of 200 right solutions wrong by their orientation)."""
    from ikgen.pipeline import build_plan, outputs, write_outputs
    from ikgen.verify import verify_numeric

    path = os.path.join(ROOT, "tests", "arms_conditioning", "spatial_rrp_position.yaml")
    assert main(["generate", path, "-o", str(tmp_path), "-q", "--numeric", "--lang", "python"]) == 0
    assert "failed its check" not in capsys.readouterr().err
    plan = build_plan(load_robot(path), numeric=True)
    assert plan.numeric and plan.task.kind == "position"
    write_outputs(outputs(plan, ("python",)), str(tmp_path / "again"))
    m = load_module(str(tmp_path / "again" / "spatial_rrp_position_ik.py"), "_numeric_rrp_position")
    report = verify_numeric(plan.robot, m, n=60)
    assert report.wrong == 0 and report.found_any == report.samples, report.failures
    T = m.fk(np.array([0.67, 1.44, 0.57]))
    turned = [s for s in m.solve(T) if np.abs(m.fk(s)[:3, :3] - T[:3, :3]).max() > 1e-3]
    assert turned and all(np.abs(m.fk(s)[:3, 3] - T[:3, 3]).max() < 1e-9 for s in turned)  # what was counted wrong


def test_generate_numeric_for_an_arm_without_closed_form(tmp_path, capsys):
    path = _path("random5r")  # a general 5R: no closed form, and not six joints for the general path
    assert main(["generate", path, "-o", str(tmp_path / "refused"), "-q"]) == 3
    err = capsys.readouterr().err
    assert "--numeric" in err and err.count("\n") == 1
    out = tmp_path / "out"
    assert main(["generate", path, "-o", str(out), "-q", "--numeric", "--verify-n", "20"]) == 0
    err = capsys.readouterr().err
    assert "NUMERIC" in err and "may miss solutions" in err
    py = (out / "random5r_ik.py").read_text(encoding="utf-8")
    header = (out / "random5r_ik.h").read_text(encoding="utf-8")
    for text in (py[:2000], header[:2000]):
        assert "NUMERIC" in text and "MAY MISS SOLUTIONS" in text and "Closed-form" not in text
    m = load_module(str(out / "random5r_ik.py"), "_numeric_cli_random5r")
    assert m.MAX_SOLUTIONS == NUMERIC_MAX_SOLUTIONS
    robot = load_robot(path)
    rng = np.random.default_rng(9)
    n, found, recalled = 40, 0, 0
    for _ in range(n):
        q = sample_q(robot, rng, 1.0)
        T = m.fk(q)
        Q, free = m.solve_ex(T)[:2]
        assert len(Q) <= m.MAX_SOLUTIONS and all(f == () for f in free)
        for sol in Q:
            pe, re = _pose_error(m, sol, T, {})
            assert pe <= 1e-9 and re <= 1e-9
        d = np.abs(angle_diff(robot, Q[:, None, :], Q[None, :, :])).max(axis=2) if len(Q) else np.zeros((0, 0))
        assert (d + np.eye(len(Q)) > 1e-6).all()  # distinct modulo 2 pi
        found += len(Q) > 0
        recalled += any(np.abs(angle_diff(robot, s, q)).max() < 1e-6 for s in Q)
    assert found == n and recalled >= 0.9 * n, (found, recalled)
    far = np.eye(4)
    far[0, 3] = 5.0
    assert len(m.solve(far)) == 0
    Qb, counts = m.solve_batch(np.array([m.fk(sample_q(robot, rng, 1.0)) for _ in range(3)] + [far]))
    assert counts[-1] == 0 and (counts[:3] > 0).all()


# ------------------------------------------------------------------------------------------- C
STRICT_C = ["-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic"]

_DRIVER = r"""
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include ROBOT_H

#define CAT2(a, b) a##b
#define CAT(a, b) CAT2(a, b)
#define F(x) CAT(ROBOT, x)
#define NJ CAT(ROBOT_UP, _IK_N_JOINTS)
#define MAXS CAT(ROBOT_UP, _IK_MAX_SOLUTIONS)
#define NP CAT(ROBOT_UP, _IK_N_PARAMS)

static int fail(const char *what, int i) { fprintf(stderr, "driver: %s (case %d)\n", what, i); return 1; }

int main(int argc, char **argv) {
    FILE *f;
    int m, i, j, k, it, found = 0;
    double *Ts, *qs, *q0s, params[NP + 1], *J, *q, *Q, Tfk[16];
    F(_ik_numeric_options) opt;
    if (argc != 2 || !(f = fopen(argv[1], "rb"))) return 2;
    if (fread(&m, sizeof m, 1, f) != 1) return 2;
    Ts = (double *)malloc(sizeof(double) * 16 * (size_t)m);
    qs = (double *)malloc(sizeof(double) * NJ * (size_t)m);
    q0s = (double *)malloc(sizeof(double) * NJ * (size_t)m);
    if (fread(Ts, sizeof(double), 16 * (size_t)m, f) != 16 * (size_t)m) return 2;
    if (fread(qs, sizeof(double), NJ * (size_t)m, f) != NJ * (size_t)m) return 2;
    if (fread(q0s, sizeof(double), NJ * (size_t)m, f) != NJ * (size_t)m) return 2;
    if (NP > 0 && fread(params, sizeof(double), NP, f) != NP) return 2;
    fclose(f);
    (void)params;
    J = (double *)malloc(sizeof(double) * 6 * NJ);  /* exactly the documented room */
    q = (double *)malloc(sizeof(double) * NJ);
    Q = (double *)malloc(sizeof(double) * MAXS * NJ);
    for (i = 0; i < m; ++i) {
        const double *T = Ts + 16 * i;
        F(_ik_jacobian)(qs + NJ * i PARG, J);
        for (j = 0; j < 6 * NJ; ++j) if (!(J[j] - J[j] == 0.0)) return fail("non-finite Jacobian", i);
        k = F(_ik_solve_numeric)(T PARG, q0s + NJ * i, q);
        if (k != 0 && k != 1) return fail("return value", i);
        if (k) {
            F(_fk)(q PARG, Tfk);
            for (j = 0; j < 12; ++j) if (TASK_MASK & (1u << j) && fabs(Tfk[j] - T[j]) > 1e-6) return fail("wrong solution", i);
            ++found;
        }
        k = F(_ik_solve_numeric)(T PARG, NULL, q);
        F(_ik_default_numeric_options)(&opt);
        opt.seed = (uint64_t)i * 0x9E3779B97F4A7C15ULL;
        opt.restarts = i % 3;
        opt.max_iter = i % 5 == 0 ? 0 : 50;
        opt.tol = i % 7 == 0 ? 0.0 : 1e-12;
        opt.limits = i % 2;
        k = F(_ik_solve_numeric_ex)(T PARG, i % 4 ? q0s + NJ * i : NULL, &opt, q, &it);
        if (k != 0 && k != 1) return fail("ex return value", i);
        if (it < 0) return fail("iterations", i);
        k = F(_ik_solve_numeric_ex)(T PARG, NULL, NULL, q, NULL);
        k = F(_ik_solve)(T PARG, Q);
        if (k < 0 || k > MAXS) return fail("solve count", i);
    }
    printf("ok %d cases, %d found\n", m, found);
    free(Ts); free(qs); free(q0s); free(J); free(q); free(Q);
    return 0;
}
"""


def _task_mask(plan) -> int:
    """Bit 4 (r - 1) + (c - 1) for every pose entry (r, c) the plan's task reads."""
    return sum(1 << (4 * (r - 1) + (c - 1)) for r, c in plan.task.entries)


def _tool(*names: str) -> str:
    for n in names:
        path = shutil.which(n)
        if path:
            return path
    raise AssertionError(f"none of {', '.join(names)} found: the C tests need a C/C++ compiler")


def _run(cmd, **kw):
    res = subprocess.run(cmd, capture_output=True, text=True, **kw)
    assert res.returncode == 0, f"{' '.join(cmd)} failed ({res.returncode}):\n{res.stdout}\n{res.stderr}"
    return res


@pytest.mark.parametrize("name", ["jaco", "stanford_bt", "planar_2r"])
def test_c_numeric_solver_compiles_strictly_and_runs_clean_under_sanitizers(name, out_root, tmp_path):
    plan, m, _ = _c_pair(name, out_root)
    robot = plan.robot
    out = os.path.join(out_root, "c_" + name)
    src = os.path.join(out, f"{robot.name}_ik.c")
    _run([_tool("cc", "gcc", "clang"), *STRICT_C, "-c", src, "-o", str(tmp_path / "c.o")])
    _run([_tool("g++", "c++", "clang++"), "-x", "c++", "-Wall", "-Wextra", "-Werror", "-c", src, "-o", str(tmp_path / "x.o")])
    params = _params(plan)
    L = m._LENGTH_SCALE
    rng = np.random.default_rng(4)
    Ts, qs, q0s = [], [], []
    for i in range(40):
        q = sample_q(robot, rng, L)
        T = m.fk(q, **params)
        if i % 10 == 3:
            T[0, 3] += 100.0  # unreachable
        if i % 10 == 7:
            T[1, 1] = math.nan
        q0 = q + rng.uniform(-NOISE, NOISE, robot.n)
        if i % 10 == 9:
            q0[0] = math.inf
        Ts.append(T)
        qs.append(q)
        q0s.append(q0)
    data = tmp_path / "cases.bin"
    with open(data, "wb") as fh:
        fh.write(struct.pack("i", len(Ts)))
        for arr in (Ts, qs, q0s):
            fh.write(np.ascontiguousarray(arr, dtype=np.float64).tobytes())
        fh.write(np.array([params[p.name] for p in robot.free_parameters], dtype=np.float64).tobytes())
    driver = tmp_path / "driver.c"
    driver.write_text(_DRIVER, encoding="utf-8")
    exe = tmp_path / "driver"
    parg = ",params" if robot.free_parameters else ""
    _run([_tool("cc", "gcc", "clang"), "-std=c99", "-g", "-O1", "-fno-omit-frame-pointer",
          "-fsanitize=address,undefined", "-fno-sanitize-recover=all", "-Wall", "-Wextra", "-Werror",
          f"-DROBOT={robot.name}", f"-DROBOT_UP={robot.name.upper()}", f'-DROBOT_H="{robot.name}_ik.h"',
          f"-DPARG={parg}", f"-DTASK_MASK={_task_mask(plan)}u", "-I", out, str(driver), src, "-o", str(exe), "-lm"])
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=1:abort_on_error=0", UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1")
    res = _run([str(exe), str(data)], env=env)
    assert res.stdout.startswith(f"ok {len(Ts)} cases"), res.stdout
    found = int(res.stdout.split()[3])
    assert found >= 25  # of the 28 reachable, finite cases from a near guess
    assert "runtime error" not in res.stderr and "Sanitizer" not in res.stderr, res.stderr
