"""The vectorised solve_batch of the generated Python solvers: the same solutions, in the same order,
as [solve(T) for T in Ts], on random, round-angle (singular), unreachable and non-finite poses."""

from __future__ import annotations

import math
import os

import numpy as np
import pytest
import sympy as sp

from conftest import ARMS, EXAMPLES, cached_plan
from ikgen.codegen.batch_backend import NumpyPrinter, batch_lines
from ikgen.verify import sample_q, special_q

ROBOTS = ["puma560.yaml", "ur5.yaml", "stanford.yaml", "planar_3r.yaml", "planar_2r.yaml", "scara.csv", "kuka_kr6.csv"]
PATHS = {os.path.basename(p): p for p in EXAMPLES + ARMS}
N_RANDOM = 1200
N_SPECIAL = 600


def poses(plan, module, params, seed: int) -> np.ndarray:
    """Random and round-angle configurations through fk, plus far-away, NaN, inf and zero poses."""
    rng = np.random.default_rng(seed)
    robot = plan.robot
    fk = lambda q: module.fk(q, **params)  # noqa: E731
    out = [fk(sample_q(robot, rng, plan.length_scale)) for _ in range(N_RANDOM)]
    out += [fk(special_q(robot, rng, plan.length_scale)) for _ in range(N_SPECIAL)]
    wide = [fk(rng.uniform(-math.pi, math.pi, robot.n) if all(j.revolute for j in robot.joints)
               else sample_q(robot, rng, plan.length_scale)) for _ in range(200)]  # outside the limits
    out += wide
    far = [T.copy() for T in wide[:50]]
    for T in far:
        T[:3, 3] *= 50.0
    out += far
    bad = [T.copy() for T in wide[50:60]]
    for k, T in enumerate(bad):
        T[k % 3, (k // 3) % 4] = [np.nan, np.inf, -np.inf][k % 3]
    out += bad + [np.zeros((4, 4)), np.eye(4)]
    return np.array(out)


def scalar_batch(module, Ts, **kw):
    Q = np.full((len(Ts), module.MAX_SOLUTIONS, module.N_JOINTS), np.nan)
    counts = np.zeros(len(Ts), dtype=np.int64)
    for i, T in enumerate(Ts):
        sols = module.solve(T, **kw)[: module.MAX_SOLUTIONS]
        Q[i, : len(sols)] = sols
        counts[i] = len(sols)
    return Q, counts


def assert_same(module, Ts, **kw):
    Q, counts = module.solve_batch(Ts, **kw)
    Q0, counts0 = scalar_batch(module, Ts, **kw)
    assert Q.shape == Q0.shape and counts.shape == counts0.shape
    wrong = np.flatnonzero(counts != counts0)
    assert not len(wrong), f"{len(wrong)} counts differ, e.g. pose {wrong[0]}: {counts[wrong[0]]} != {counts0[wrong[0]]}"
    assert np.array_equal(np.isnan(Q), np.isnan(Q0))
    diff = Q - Q0
    # an angle within one rounding of +-pi may lie on either side of the cut: the scalar solver shifts a wrist
    # flip's angle by pi from the first root's (mirror.py) where the batch takes atan2 of each root
    rev = np.array(module.REVOLUTE)
    diff[..., rev] = (diff[..., rev] + np.pi) % (2 * np.pi) - np.pi
    err = np.nan_to_num(np.abs(diff), nan=0.0)
    assert err.max(initial=0.0) <= 1e-9, f"pose {np.unravel_index(err.argmax(), err.shape)[0]}: {err.max()}"
    return Q, counts


@pytest.fixture(scope="module")
def setups(solver):
    cache = {}

    def get(name):
        if name not in cache:
            plan, module, params = solver(PATHS[name])
            cache[name] = plan, module, params, poses(plan, module, params, seed=len(cache) + 5)
        return cache[name]

    return get


@pytest.mark.parametrize("name", ROBOTS)
def test_batch_equals_scalar(name, setups):
    plan, module, params, Ts = setups(name)
    Q, counts = assert_same(module, Ts, **params)
    assert counts[:N_RANDOM].mean() >= 1.0  # the random poses are reachable
    # the vectorised path, not the scalar fallback, took the random poses
    fallback = module._solve_batch_regular(Ts[:N_RANDOM], module.CHECK_DEFAULT, True, **params)[2]
    assert fallback.mean() < 0.02


@pytest.mark.parametrize("name", ["puma560.yaml", "kuka_kr6.csv", "planar_2r.yaml"])
def test_batch_options(name, setups):
    """limits off (no wrap of -pi, more solutions) and the runtime FK check on."""
    plan, module, params, Ts = setups(name)
    assert_same(module, Ts, limits=False, **params)
    assert_same(module, Ts[::3], check=True, **params)


def test_singular_poses_go_to_solve(setups):
    plan, module, params, _ = setups("puma560.yaml")
    rng = np.random.default_rng(2)
    qs = rng.uniform(-1.0, 1.0, (40, 6))
    qs[:, 4] = 0.0  # wrist singularity: q4 and q6 form a free family
    Ts = np.array([module.fk(q) for q in qs])
    fallback = module._solve_batch_regular(Ts, False, True)[2]
    assert fallback.all()
    assert_same(module, Ts)
    Q, counts = assert_same(module, Ts, limits=False)
    assert (counts > 0).all()


def test_base_and_tool_frames(solver):
    plan, module, params = solver(PATHS["stanford_bt.yaml"])
    assert plan.robot.base is not None and plan.robot.tool is not None
    assert_same(module, poses(plan, module, params, seed=1)[::2], **params)


def test_runtime_parameters(setups):
    plan, module, params, Ts = setups("planar_2r.yaml")
    assert module.RUNTIME_PARAMETERS
    other = {k: 1.5 * v for k, v in params.items()}
    assert_same(module, Ts, **other)


def test_empty_and_shapes(setups):
    plan, module, params, Ts = setups("ur5.yaml")
    Q, counts = module.solve_batch(np.zeros((0, 4, 4)))
    assert Q.shape == (0, module.MAX_SOLUTIONS, module.N_JOINTS) and counts.shape == (0,)
    Q, counts = module.solve_batch(Ts[:3].tolist())
    assert Q.shape == (3, module.MAX_SOLUTIONS, module.N_JOINTS)
    big = np.concatenate([Ts] * 3)  # more than one chunk
    assert_same(module, big[module._CHUNK - 5: module._CHUNK + 900])


def test_atan2_batch(setups):
    plan, module, params, _ = setups("ur5.yaml")
    rng = np.random.default_rng(0)
    th = rng.uniform(-math.pi, math.pi, 20000)
    y, x = np.sin(th), np.cos(th)
    near_pi = rng.uniform(-6e-16, 6e-16, 4000)  # rounding of pi - tiny decides the wrap
    vals = [0.0, -0.0, 1.0, -1.0, 1e-17, -1e-17, 3.0, -3.0, 1e-310]
    grid = np.array([(a, b) for a in vals for b in vals])
    y = np.concatenate([y, near_pi, grid[:, 0]])
    x = np.concatenate([x, -np.ones(4000), grid[:, 1]])
    for wrap in (False, True):
        got = module._atan2_batch(y, x, wrap)
        ref = np.array([math.atan2(a, b) for a, b in zip(y, x)])
        if wrap:
            ref[ref == -math.pi] = math.pi
        assert np.abs(got - ref).max() <= 4.5e-16
        assert np.array_equal(np.signbit(got), np.signbit(ref))
    assert module._atan2_batch(-0.0, -1.0, True) == math.pi


def test_numpy_printer():
    x, y = sp.symbols("x y", real=True)
    p = NumpyPrinter({"fully_qualified_modules": False})
    assert p.doprint(sp.sqrt(x) + sp.atan2(y, x)) == "np.sqrt(x) + np.arctan2(y, x)"
    assert p.doprint(sp.Abs(x) < 1) == "(np.abs(x) < 1)"
    assert p.doprint(sp.Max(x, y, 1)) == "np.maximum(np.maximum(1, x), y)"
    assert p.doprint(sp.And(x < 1, y > 0)) in ("((x < 1) & (y > 0))", "((y > 0) & (x < 1))")


def test_unsupported_tree_falls_back(setups):
    """A regular path with two emits is not vectorised: every pose goes to solve()."""
    plan, module, params, _ = setups("planar_3r.yaml")
    qs = [sp.Symbol(f"q{j.index}", real=True) for j in plan.robot.joints]
    text = "\n".join(batch_lines(plan, [("emit", qs, 0), ("emit", qs, 0)]))
    assert "not vectorised" in text
    assert "not vectorised" not in "\n".join(batch_lines(cached_plan(PATHS["planar_3r.yaml"]), _tree(plan)))


def _tree(plan):
    from ikgen.codegen.tree import TreeBuilder

    return TreeBuilder(plan).build()
