"""Redundant arms: free joints as runtime inputs (iiwa 14, Panda, an 8-joint gantry arm), the sweep
without them, solve_nearest, the automatic choice, one-line errors for choices without a closed form,
and the C library's solve_free / solve_sweep / solve_nearest against the Python module."""

from __future__ import annotations

import dataclasses
import os

import numpy as np
import pytest

from conftest import ARMS, EXAMPLES, ROOT, cached_plan
from ikgen.cli import main
from ikgen.derive import derive
from ikgen.errors import RobotFileError
from ikgen.kinematics import NumericFK
from ikgen.robot import load_robot
from ikgen.verify import sample_q, verify

PATHS = {os.path.splitext(os.path.basename(p))[0]: p for p in EXAMPLES + ARMS}


def _fk(plan, params):
    values = {p.name: float(p.value) for p in plan.robot.parameters if p.value is not None}
    return NumericFK(plan.robot, {**values, **params})


def _wrapped(a, b, robot):
    d = np.asarray(a, float) - np.asarray(b, float)
    for i, j in enumerate(robot.joints):
        if j.revolute:
            d[i] = (d[i] + np.pi) % (2 * np.pi) - np.pi
    return np.abs(d)


@pytest.mark.parametrize("name,free,count", [("iiwa14", (5,), 8), ("panda", (7,), 8)])
def test_free_joints_at_the_generating_values(name, free, count, solver):
    plan, module, params = solver(PATHS[name])
    assert module.FREE_JOINTS == free == plan.robot.free and plan.max_solutions == count
    report = verify(plan.robot, module, n=600, seed=4, params=params, n_special=60)
    assert report.wrong == 0 and report.recalled == report.samples, report.failures
    assert report.special_wrong == 0 and report.special_recalled == report.special_samples
    # without free values: a valid solution for every reachable pose (the sweep)
    assert report.sweep_samples > 0 and report.sweep_found == report.sweep_samples and report.sweep_wrong == 0


def test_round_angle_poses_at_the_inner_reach_boundary(solver):
    """The LWR4-like arm folded (q4 = pi, the wrist centre 1 cm from the shoulder) with q2 = 0 and q6 = pi: the
    pose is on a reach boundary and in a singular case at once. Rounding there once left the measure of the
    singular case just above its tolerance while the boundary's merged square root had made its quantity
    exactly 0 (0.16 - 0.16*c2**2 against s2 = 0), and no solution came back; the measure is printed as
    0.16*s2**2 now. Every round-angle configuration is recovered (with its free family)."""
    path = os.path.join(os.path.dirname(__file__), "arms_redundant", "lwr4_like.yaml")
    plan, module, params = solver(path)
    report = verify(plan.robot, module, n=50, seed=5, params=params, n_special=400, n_sweep=10)
    assert report.wrong == 0 and report.special_wrong == 0 and report.recalled == report.samples, report.failures
    assert report.special_recalled == report.special_samples, report.failures
    assert report.sweep_found == report.sweep_samples


def test_the_automatic_choice_is_the_cheapest_and_says_so():
    plan = cached_plan(PATHS["iiwa14"])  # the file names no free joint
    assert plan.robot.free == (5,)  # of the five choices with a closed form, the fewest singular cases
    assert "7 choices, 5 leave a closed form; q5 gives" in plan.free_note
    held = derive(dataclasses.replace(plan.robot, free=(3,)))  # the user's choice of another one stands
    assert held.robot.free == (3,) and held.max_solutions == 8 and not held.free_note
    gantry = cached_plan(PATHS["p8_gantry"])  # eight joints: two free
    assert len(gantry.robot.free) == 2 and "28 choices" in gantry.free_note


def test_the_sweep_finds_narrow_feasible_intervals(solver):
    """Poses whose free values must lie in a narrow interval: the edges are bisected, and when no sample
    of a coarse sweep has a solution, Newton-Raphson on the whole arm finds a point of the self-motion."""
    plan, module, params = solver(PATHS["iiwa14"])
    fk = _fk(plan, params)
    rng = np.random.default_rng(3)
    found = 0
    for _ in range(40):
        q = sample_q(plan.robot, rng, 1.0)
        q[3] = np.sign(q[3] or 1.0) * 0.02  # an elbow almost straight: far poses reached by few values of q3
        T = fk(q)
        Q = module.solve(T, samples=3)
        assert len(Q) >= 1
        assert all(np.abs(fk(s) - T).max() < 1e-9 for s in Q)
        fv = [q[j - 1] for j in plan.robot.free]
        found += any(_wrapped(s, q, plan.robot).max() < 1e-6 for s in module.solve(T, free=fv))
    assert found == 40


def test_solve_nearest_tracks_a_path(solver):
    plan, module, params = solver(PATHS["panda"])
    fk = _fk(plan, params)
    q = np.array([0.2, -0.4, 0.3, -2.0, 0.4, 1.8, 0.5])
    prev = q.copy()
    for t in np.linspace(0.0, 0.2, 11):
        target = q + t * np.array([0.1, 0.2, -0.1, 0.3, 0.2, -0.2, 0.4])
        T = fk(target)
        s = module.solve_nearest(T, prev)
        assert s is not None and np.abs(fk(s) - T).max() < 1e-9
        # at least as near as every solution with the seed's own free value
        at_seed = module.solve(T, free=[prev[6]])
        if len(at_seed):
            assert np.sum(_wrapped(s, prev, plan.robot) ** 2) <= min(np.sum(_wrapped(x, prev, plan.robot) ** 2)
                                                                     for x in at_seed) + 1e-12
        assert _wrapped(s, prev, plan.robot).max() < 0.2  # no branch jump along the path
        prev = s


def test_free_values_are_checked(solver):
    plan, module, params = solver(PATHS["iiwa14"])
    with pytest.raises(ValueError, match="1 value"):
        module.solve(np.eye(4), free=[0.1, 0.2])
    with pytest.raises(ValueError, match="needs the free joint values"):
        module.solve_batch(np.eye(4)[None])
    Q, counts = module.solve_batch(np.stack([module.fk(np.full(7, 0.3))] * 3), free=[0.3])
    assert counts.min() >= 1 and np.allclose(Q[0, : counts[0]], module.solve(module.fk(np.full(7, 0.3)), free=[0.3]))


def test_a_choice_without_closed_form_names_a_better_one(capsys):
    assert main(["plan", PATHS["panda"], "--free", "1", "-q"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "holding q1 free leaves no closed form" in err[0] and "free: [7]" in err[0]


def test_too_few_free_joints_is_one_line(capsys, tmp_path):
    robot = dataclasses.replace(load_robot(PATHS["p8_gantry"]), free=(1,))
    with pytest.raises(RobotFileError, match="2 free joints are needed, 1 given"):
        derive(robot)
    bad = tmp_path / "bad.yaml"
    bad.write_text(open(PATHS["iiwa14"]).read() + "free: [9]\n")
    assert main(["plan", str(bad), "-q"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "bad.yaml: free: '9' is not a joint of iiwa14" in err[0]


def test_c_solves_free_joints_like_python(tmp_path, solver):
    import ikgen
    from ikgen.pipeline import outputs, write_outputs

    plan, module, params = solver(PATHS["iiwa14"])
    write_outputs(outputs(plan, ("c",)), str(tmp_path))
    native = ikgen.load(str(tmp_path), name="iiwa14")
    assert native.free_joints == plan.robot.free
    assert "#define IIWA14_IK_N_FREE 1" in (tmp_path / "iiwa14_ik.h").read_text()
    fk = _fk(plan, params)
    rng = np.random.default_rng(9)
    for i in range(60):
        q = sample_q(plan.robot, rng, 1.0)
        T = fk(q)
        fv = [q[j - 1] for j in plan.robot.free]
        a, b = native.solve(T, fv), module.solve(T, fv)
        assert a.shape == b.shape and (not len(a) or np.abs(a - b).max() < 1e-9)
        if i < 10:
            a, b = native.solve(T, samples=16), module.solve(T, samples=16)  # the sweep, in the same order
            assert a.shape == b.shape and (not len(a) or np.abs(a - b).max() < 1e-9)
            s, t = native.solve_nearest(T, q + 0.01), module.solve_nearest(T, q + 0.01)
            assert np.abs(s - t).max() < 1e-7


def test_a_long_chain_without_structure_ends_at_its_time_limit(tmp_path):
    """Twelve joints without structure: after the closed-form search runs out of time, the general path's trials
    of all 924 choices of six free joints would take half an hour (each ~0.15 s, one line each); a one-line error
    names the way out instead (exit 3, within seconds of the limit)."""
    import subprocess
    import sys
    import time

    path = os.path.join(ROOT, "tests", "arms_redundant", "twelve_joints.yaml")
    t0 = time.monotonic()
    res = subprocess.run([sys.executable, "-m", "ikgen", "generate", path, "-o", str(tmp_path), "--time-limit", "5",
                          "-q"], capture_output=True, text=True, timeout=600)
    assert res.returncode == 3 and "Traceback" not in res.stderr and len(res.stderr.strip().splitlines()) == 1
    assert "924 choices of 6 free joints" in res.stderr and "name the free joints (free: [...])" in res.stderr
    assert time.monotonic() - t0 < 120
