"""Candidates of a pose near a double root or a singular configuration get Newton steps on the FK.

A two-root step (a cos + b sin = e, a quadratic) at a near-tangency turns the rounding eps of its discriminant
into ~sqrt(eps) ~ 1e-8 rad, and the regular path just off a singular case (an atan2 of two numbers ~|s5|) loses
eps / |s5|: pose errors of 1e-9..1e-7 (docs/findings/urdf_sweep.md F7, random_tables.md F3). The tree marks such
poses (its "near" node: the discriminant below NEAR_REL of its scale, the singular measure below NEAR_SINGULAR
times its tolerance), and the module refines their candidates after the tree (`_refine`: the module's `_newton`,
columns scaled so that along a null direction the step stays ~0, kept only where the error halves). Python, C
and JavaScript return the same solutions, now within 1e-10; ordinary poses never take the refinement.
"""

from __future__ import annotations

import math
import os

import numpy as np
import pytest

import ikgen
import jsnode
from conftest import ROOT, cached_plan
from ikgen.pipeline import build_plan, outputs, write_outputs
from ikgen.robot import load_any
from ikgen.verify import load_module

KINOVA = os.path.join(ROOT, "tests", "data", "kinova_j2s6s300.urdf")  # unsnapped URDF: not polished on its own
IRB140 = os.path.join(ROOT, "tests", "arms", "irb140.yaml")  # a spherical wrist
POSE_TOL = 1e-10  # every returned solution reproduces the pose to this (rotation entries, position / length scale)
MATCH_TOL = 1e-9  # C and JavaScript against Python [rad] ...
ILL_TOL = 1e-7  # ... and just off a singularity, where the pose fixes q4 - q6 only to ~eps / s5^2: the languages' raw
# candidates differ by an ulp (their own operation order) and their Newton steps end that far apart along it


def _written(plan, tmp_path_factory, tag):
    out = str(tmp_path_factory.mktemp(tag))
    write_outputs(outputs(plan, ("python", "c", "js")), out)
    name = plan.robot.name
    return (load_module(os.path.join(out, f"{name}_ik.py"), f"near_{tag}_ik"), ikgen.load(out),
            os.path.join(out, f"{name}_ik.js"))


@pytest.fixture(scope="module")
def kinova(tmp_path_factory):
    plan = build_plan(load_any(KINOVA, tip="j2s6s300_end_effector"))
    assert plan.robot.exact is None and not plan.numeric  # no snapping: the closed form alone
    return _written(plan, tmp_path_factory, "kinova")


@pytest.fixture(scope="module")
def irb140(tmp_path_factory):
    return _written(cached_plan(IRB140), tmp_path_factory, "irb140")


def _error(module, q, T) -> float:
    E = module.fk(q) - T
    E[:3, 3] /= module._LENGTH_SCALE
    return float(np.abs(E[:3]).max())


def _tangency_poses(module, n=24, seed=3):
    """The Kinova arm at q = (0, pi, pi, 0, pi, pi/2): the wrist centre on the circle the shoulder offset sweeps
    (q1 a double root of a cos + b sin = e), elbow and wrist straight; the pose rounded anew (~1 ulp) each time."""
    rng = np.random.default_rng(seed)
    T0 = module.fk([0.0, math.pi, math.pi, 0.0, math.pi, 0.5 * math.pi])
    poses = [T0]
    for _ in range(n - 1):
        T = T0.copy()
        T[:3, :] += rng.normal(size=(3, 4)) * 3e-16
        poses.append(T)
    return poses


def _wrist_poses(module, n=12, seed=0):
    """Random configurations with |q5| = 3e-7..3e-6: just off the wrist singularity, on its regular path."""
    rng = np.random.default_rng(seed)
    poses = []
    for k in range(n):
        q = rng.uniform(-2.0, 2.0, module.N_JOINTS)
        q[4] = (3e-7, 1e-6, 3e-6)[k % 3] * rng.choice([-1.0, 1.0])
        poses.append(module.fk(q))
    return poses


def _check_languages(module, native, js_path, poses, regular_only=False, tol=MATCH_TOL):
    """Every solution of every pose within POSE_TOL in Python, C and JavaScript, the three lists equal (to tol)."""
    calls = [("solveEx", [T, {"limits": False}]) for T in poses]
    results = jsnode.run(js_path, calls)
    solutions = 0
    for T, res in zip(poses, results):
        Q, masks = module.solve_ex(T, limits=False)[:2]
        QC = native.solve(T, limits=False)
        QJ = np.array(res["Q"], dtype=float).reshape(-1, module.N_JOINTS)
        assert len(Q) > 0
        assert np.asarray(QC).shape == Q.shape == QJ.shape, (Q, QC, QJ)
        assert np.abs(np.asarray(QC) - Q).max() <= tol and np.abs(QJ - Q).max() <= tol, (Q, QC, QJ)
        for q, qc, qj, mask in zip(Q, QC, QJ, masks):
            if regular_only and mask:
                continue
            solutions += 1
            for x in (q, qc, qj):
                assert _error(module, x, T) <= POSE_TOL, (x, _error(module, x, T))
    return solutions


def test_solutions_at_a_tangency_reproduce_the_pose_in_every_language(kinova):
    """q1 ~ +-1e-7 (truth 0) with pose errors up to 6e-9 before; now within 1e-10, Python = C = JS."""
    module, native, js_path = kinova
    assert _check_languages(module, native, js_path, _tangency_poses(module)) >= 24


def test_regular_solutions_just_off_a_wrist_singularity_reproduce_the_pose(irb140):
    """|s5| = 3e-7..3e-6, the regular path: q4 and q6 from an atan2 of two numbers ~|s5| lost eps / |s5| (pose
    errors up to 1.2e-9 before); now within 1e-10 in Python, C and JS (which agree to ILL_TOL there)."""
    module, native, js_path = irb140
    assert _check_languages(module, native, js_path, _wrist_poses(module), regular_only=True, tol=ILL_TOL) >= 24


def test_ordinary_poses_are_not_refined(irb140, kinova, monkeypatch):
    """Random poses take the closed form alone (the fast path): _refine is never called; the near poses call it."""
    for module, near in ((irb140[0], _wrist_poses(irb140[0])), (kinova[0], _tangency_poses(kinova[0], n=4))):
        calls = []
        original = module._refine
        monkeypatch.setattr(module, "_refine", lambda out, T, limits: calls.append(1) or original(out, T, limits))
        rng = np.random.default_rng(11)
        for _ in range(200):
            module.solve(module.fk(rng.uniform(-math.pi, math.pi, module.N_JOINTS)))
        assert not calls
        for T in near:
            module.solve(T, limits=False)
        assert len(calls) >= len(near)


def test_batches_hand_near_poses_to_the_scalar_solver(kinova, irb140):
    """The numpy batch and the C batch (its SIMD kernel included) give the refined solutions too."""
    for module, native, _ in (kinova, irb140):
        rng = np.random.default_rng(5)
        poses = [module.fk(rng.uniform(-math.pi, math.pi, module.N_JOINTS)) for _ in range(40)]
        poses += _tangency_poses(module, n=8) if module is kinova[0] else _wrist_poses(module)
        Ts = np.array(poses)
        QB, counts = module.solve_batch(Ts, limits=False)[:2]
        for simd in (False, None):
            QN, countsN = native.solve_batch(Ts, limits=False, simd=simd)
            assert np.array_equal(counts, countsN)
            for k, T in enumerate(poses):
                Q = module.solve(T, limits=False)[:module.MAX_SOLUTIONS]
                assert counts[k] == len(Q)
                assert np.abs(QB[k, :len(Q)] - Q).max(initial=0.0) <= MATCH_TOL  # the same code: the same bits
                assert np.abs(QN[k, :len(Q)] - Q).max(initial=0.0) <= ILL_TOL
