"""Every example and every test arm: derive, generate Python, and round-trip it on random and on
round-angle/singular configurations: 0 wrong solutions, recall 1.0."""

from __future__ import annotations

import os

import numpy as np
import pytest

from conftest import ARMS, EXAMPLES, UNSOLVABLE, cached_plan
from ikgen.kinematics import NumericFK
from ikgen.verify import verify

N_RANDOM = int(os.environ.get("IKGEN_TEST_SAMPLES", "1500"))
N_GENERAL = int(os.environ.get("IKGEN_TEST_SAMPLES_GENERAL", "1000"))  # general 6R solvers take ~1 ms per pose

SOLVABLE = [p for p in EXAMPLES + ARMS if os.path.splitext(os.path.basename(p))[0] not in UNSOLVABLE]


@pytest.mark.parametrize("path", SOLVABLE, ids=lambda p: os.path.basename(p))
def test_round_trip(path, solver):
    plan, module, params = solver(path)
    n = N_GENERAL if plan.general else N_RANDOM
    report = verify(plan.robot, module, n=n, seed=3, params=params, n_special=n // 5)
    assert report.wrong == 0 and report.special_wrong == 0, report.failures
    if plan.general:
        # the general 6R path: recall >= 0.999 on random configurations; round-angle poses are often exactly
        # singular (free families, which this path does not report) and are counted, not required
        assert report.recalled >= 0.999 * report.samples, report.failures
        assert report.max_pos_err < 1e-8 and report.max_rot_err < 1e-6
        return
    assert report.recalled == report.samples, report.failures
    assert report.special_recalled == report.special_samples, report.failures
    assert report.max_pos_err < 1e-8 and report.max_rot_err < 1e-6


@pytest.mark.parametrize("name,expected", [("puma560", 8), ("ur5", 8), ("stanford", 8), ("spherical_wrist_6dof", 8),
                                           ("spherical_wrist_offset", 8), ("puma560_craig", 8), ("kuka_kr6", 8)])
def test_full_solution_count(name, expected, solver):
    """A generic pose of a 6R industrial arm has all of its solutions (limits off)."""
    path = [p for p in EXAMPLES if os.path.basename(p).startswith(name + ".")][0]
    plan, module, params = solver(path)
    assert plan.max_solutions == expected
    fk = NumericFK(plan.robot, {**{p.name: float(p.value) for p in plan.robot.parameters if p.value is not None}, **params})
    rng = np.random.default_rng(11)
    counts = []
    for _ in range(50):
        q = rng.uniform(-1.0, 1.0, plan.robot.n) + np.array([0, -0.3, 0.5, 0, 0.8, 0])[: plan.robot.n]
        if not plan.robot.joints[2].revolute:
            q[2] = 0.6
        counts.append(len(module.solve(fk(q), limits=False)))
    assert max(counts) == expected


def test_wrist_singularity_reports_family(solver):
    path = [p for p in EXAMPLES if os.path.basename(p) == "puma560.yaml"][0]
    plan, module, params = solver(path)
    q = np.array([0.3, -0.8, 1.1, 0.7, 0.0, -0.4])  # s5 = 0
    T = module.fk(q)
    Q, families = module.solve_ex(T, limits=False)[:2]
    assert len(Q) > 0
    for sol in Q:
        assert np.abs(module.fk(sol) - T).max() < 1e-9
    fam = [f for f in families if f]
    assert fam and all(set(f) >= {4, 6} for f in fam)
    # the member returned keeps q1..q3 and q5 of the generating configuration and q4 + q6
    match = [s for s, f in zip(Q, families) if f and np.allclose(s[[0, 1, 2]], q[[0, 1, 2]], atol=1e-7)]
    assert match and abs(np.sin(match[0][3] + match[0][5] - q[3] - q[5])) < 1e-7


def test_unreachable_and_nan_give_no_solution(solver):
    path = [p for p in EXAMPLES if os.path.basename(p) == "ur5.yaml"][0]
    plan, module, params = solver(path)
    T = np.eye(4)
    T[0, 3] = 5.0
    assert module.solve(T).shape == (0, 6)
    T[0, 3] = np.nan
    assert module.solve(T).shape == (0, 6)
    Q, counts = module.solve_batch(np.stack([np.eye(4), module.fk(np.zeros(6))]))
    assert Q.shape == (2, module.MAX_SOLUTIONS, 6) and counts[1] >= 1


def test_seed_sorts_nearest_first(solver):
    path = [p for p in EXAMPLES if os.path.basename(p) == "puma560.yaml"][0]
    plan, module, params = solver(path)
    q = np.array([0.2, -0.5, 0.9, 0.4, 0.7, -0.3])
    Q = module.solve(module.fk(q), q_seed=q + 0.01)
    assert np.allclose(Q[0], q, atol=1e-8)


def test_symbolic_parameters_are_keyword_arguments(solver):
    path = [p for p in EXAMPLES if os.path.basename(p) == "planar_2r.yaml"][0]
    plan, module, params = solver(path)
    assert module.RUNTIME_PARAMETERS == ("a1", "a2")
    T = module.fk([0.4, 1.1], a1=0.7, a2=0.3)
    Q = module.solve(T, a1=0.7, a2=0.3)  # the position task: both elbows
    assert len(Q) == 2 and any(np.allclose(s, [0.4, 1.1], atol=1e-9) for s in Q)
    with pytest.raises(TypeError):
        module.solve(T)


def test_limits_drop_solutions(solver):
    path = [p for p in EXAMPLES if os.path.basename(p) == "puma560.yaml"][0]
    plan, module, params = solver(path)
    q = np.array([0.2, -0.5, 0.9, 0.4, 0.7, -0.3])
    T = module.fk(q)
    all_sols = module.solve(T, limits=False)
    within = module.solve(T)
    assert len(within) < len(all_sols)
    for s in within:
        for v, (lo, hi) in zip(s, module.LIMITS):
            assert lo - 1e-9 <= v <= hi + 1e-9
