"""The arm angle (free: swivel) of SRS arms: ikgen.swivel, printed by every backend.

The arm angle psi of a configuration is free_values(q); solve(T, free=[psi]) must return every solution at that
arm angle: the generating configuration among them (recall), each reproducing T (0 wrong, through ikgen's
NumericFK, which shares no code with the generated solvers) and each at arm angle psi.
"""

from __future__ import annotations

import dataclasses
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT
from ikgen.derive import derive
from ikgen.errors import RobotFileError
from ikgen.kinematics import NumericFK
from ikgen.pipeline import outputs, write_outputs
from ikgen.robot import load_robot
from ikgen.verify import angle_diff, load_module, sample_q, special_q, verify

EXAMPLE = os.path.join(ROOT, "examples", "iiwa14_swivel.yaml")
ARMS = {
    "iiwa14": EXAMPLE,
    "lwr4_like": os.path.join(ROOT, "tests", "arms_redundant", "lwr4_like.yaml"),  # no limits, folded elbow
    "modified": os.path.join(ROOT, "tests", "arms_redundant", "srs_modified.yaml"),  # base, tool, offsets
    "elbow_offset": os.path.join(ROOT, "tests", "arms_redundant", "srs_elbow_offset.yaml"),  # a3, a4 != 0
}
_CACHE: dict = {}


def _swivel_robot(path):
    return dataclasses.replace(load_robot(path), free=(), swivel=True)


def _build(name, tmp_path_factory, langs=("python",)):
    key = (name, langs)
    if key not in _CACHE:
        plan = derive(_swivel_robot(ARMS[name]))
        out = tmp_path_factory.mktemp(f"swivel_{name}")
        write_outputs(outputs(plan, langs), str(out))
        module = load_module(str(out / f"{plan.robot.name}_ik.py"), f"swivel_{name}_{len(langs)}_ik")
        _CACHE[key] = plan, module, out
    return _CACHE[key]


def _fk(robot):
    return NumericFK(robot, {p.name: float(p.value) for p in robot.parameters if p.value is not None})


def _angle(a, b):
    return abs(math.remainder(a - b, 2 * math.pi))


@pytest.mark.parametrize("name", sorted(ARMS))
def test_every_solution_at_the_arm_angle(name, tmp_path_factory):
    """Random and round-angle configurations (joints at multiples of pi/2: straight and folded elbows, the shoulder
    and the wrist singular, SW vertical): recall 1.0 and 0 wrong (verify, free families counted), the sweep finds
    every pose; and every solution at the arm angle asked for (away from a vertical SW, where the reference
    changes)."""
    plan, module, _ = _build(name, tmp_path_factory)
    robot = plan.robot
    assert module.N_FREE == 1 and module.FREE_JOINTS == () and module.FREE_NAMES == ("swivel",)
    assert plan.steps[0].var == "q4" and plan.steps[1].method == "swivel" and plan.max_solutions == 8
    report = verify(robot, module, n=600, seed=4, n_special=600, n_sweep=60)
    assert report.wrong == 0 and report.special_wrong == 0 and report.sweep_wrong == 0, report.failures
    assert report.recalled == report.samples and report.special_recalled == report.special_samples, report.failures
    assert report.sweep_found == report.sweep_samples
    fk, rng = _fk(robot), np.random.default_rng(8)
    moved = 0
    for _ in range(200):
        q = sample_q(robot, rng, 1.0)
        T = fk(q)
        psi = module.free_values(q)[0]
        for target in (psi, psi + 0.7):  # the configuration's own arm angle, and another
            Q = module.solve(T, [target], limits=False)
            assert len(Q) or target != psi
            for s in Q:
                assert np.abs(fk(s) - T).max() < 1e-9
                assert _angle(module.free_values(s)[0], target) < 1e-8
            moved += target != psi and len(Q) > 0
    assert moved > 150  # (the other arm angle leaves the joint limits out: every solution exists)


def test_c_and_js_give_the_python_solutions(tmp_path_factory):
    """The C (strict C99 and C++, through ikgen.load) and the JavaScript: the same arm angle of a configuration
    (free_values / freeValues), the same solutions at it in the same order, the same sweep and solve_nearest."""
    import ikgen
    import jsnode

    plan, module, out = _build("modified", tmp_path_factory, ("python", "c", "js"))
    robot = plan.robot
    c = str(out / f"{robot.name}_ik.c")
    for cmd in (["cc", "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic", "-c", c, "-o", str(out / "c.o")],
                ["c++", "-x", "c++", "-Wall", "-Wextra", "-Werror", "-c", c, "-o", str(out / "cxx.o")]):
        res = subprocess.run(cmd, capture_output=True, text=True)
        assert res.returncode == 0, res.stderr
    native = ikgen.load(str(out))
    assert native.N_FREE == 1
    fk, rng = _fk(robot), np.random.default_rng(9)
    calls, want = [], []
    for i in range(60):
        q = sample_q(robot, rng, 1.0) if i % 2 else special_q(robot, rng, 1.0)
        T = fk(q)
        psi = module.free_values(q)
        assert _angle(native.free_values(q)[0], psi[0]) < 1e-12
        Qp = module.solve(T, psi)
        Qc = native.solve(T, free=psi)
        assert Qp.shape == Qc.shape and (not len(Qp) or np.abs(angle_diff(robot, Qc, Qp)).max() < 1e-9), i
        calls += [("freeValues", [q]), ("solve", [T, {"free": list(psi)}])]
        want += [("psi", psi), ("solve", Qp)]
        if i < 6:
            Sp = module.solve(T)
            assert native.solve(T).shape == Sp.shape
            seed = q + rng.uniform(-0.05, 0.05, robot.n)
            near_p, near_c = module.solve_nearest(T, seed), native.solve_nearest(T, seed)
            assert np.abs(angle_diff(robot, np.asarray(near_c), near_p)).max() < 1e-7
            assert np.abs(angle_diff(robot, near_p, q)).max() < 0.2  # the seed's neighbourhood
            calls.append(("solve", [T, {}]))
            want.append(("sweep", Sp))
    for (kind, w), got in zip(want, jsnode.run(str(out / f"{robot.name}_ik.js"), calls)):
        assert not (isinstance(got, dict) and "error" in got), got
        if kind == "psi":
            assert _angle(got[0], w[0]) < 1e-12
        elif kind == "solve":
            assert len(got) == len(w) and (not len(w) or np.abs(angle_diff(robot, np.array(got), w)).max() < 1e-9)
        else:
            assert len(got) == len(w)


def test_solve_batch_takes_the_arm_angle(tmp_path_factory):
    """solve_batch(Ts, free=psi per pose): each pose's solve(T, free) (the vectorised numpy path)."""
    plan, module, _ = _build("iiwa14", tmp_path_factory)
    fk, rng = _fk(plan.robot), np.random.default_rng(10)
    qs = [sample_q(plan.robot, rng, 1.0) for _ in range(40)]
    Ts = np.array([fk(q) for q in qs])
    psis = np.array([module.free_values(q) for q in qs])
    Q, counts = module.solve_batch(Ts, free=psis)
    for i in range(len(qs)):
        one = module.solve(Ts[i], psis[i])
        assert counts[i] == len(one) and np.allclose(Q[i, :counts[i]], one, atol=1e-12)


def test_an_arm_without_a_spherical_shoulder_and_wrist_is_refused(tmp_path):
    """The Panda's wrist axes do not meet: free: swivel is refused in one line that says why and what to do,
    from the robot file and from the command line (exit 2, no traceback)."""
    with pytest.raises(RobotFileError) as exc:
        derive(_swivel_robot(os.path.join(ROOT, "examples", "panda.yaml")))
    text = str(exc.value)
    assert "\n" not in text and "free" in text and "q5, q6, q7 do not meet" in text
    assert "omit free to let ikgen choose free joints" in text
    path = tmp_path / "panda_swivel.yaml"
    text = open(os.path.join(ROOT, "examples", "panda.yaml"), encoding="utf-8").read()
    assert "\nfree: [7]\n" in text
    path.write_text(text.replace("\nfree: [7]\n", "\nfree: swivel\n"), encoding="utf-8")
    res = subprocess.run([sys.executable, "-m", "ikgen", "generate", str(path), "-o", str(tmp_path / "out")],
                         capture_output=True, text=True)
    assert res.returncode == 2 and "Traceback" not in res.stderr
    assert "panda_swivel.yaml: free:" in res.stderr and len(res.stderr.strip().splitlines()) == 1
    res = subprocess.run([sys.executable, "-m", "ikgen", "verify", os.path.join(ROOT, "examples", "ur5.yaml"),
                          "--free", "swivel", "--n", "10"], capture_output=True, text=True)
    assert res.returncode == 2 and "Traceback" not in res.stderr and "seven revolute joints" in res.stderr


def test_the_document_explains_the_arm_angle(tmp_path_factory):
    """The derivation: the arm angle in the introduction, Step 2 with the vectors of R03, the shoulder's equations
    read from R03 (not from T)."""
    from ikgen.codegen.latex_backend import emit_markdown

    plan, _, _ = _build("iiwa14", tmp_path_factory)
    text = emit_markdown(plan)
    assert "the arm angle as the free input (free: swivel)" in text
    assert r"### Step 2: $R_{03}$ from the arm angle $\psi$" in text
    assert r"e_2 = \cos\psi\, r + \sin\psi\, (u \times r)" in text
    assert r"of $R_{03} A_{3}^{-1} = A_{1} A_{2}$" in text


def test_a_snapped_urdf_is_refused_and_an_exact_one_solved(tmp_path):
    """The iiwa URDF (its twists exact): the arm angle works through the URDF path too. With one twist 4e-5 rad
    off (snapped to the iiwa's structure, then polished onto the exact chain, which would move the arm angle) it
    is refused in one line."""
    from ikgen.urdf import load_urdf

    source = os.path.join(ROOT, "tests", "data", "kuka_iiwa_pybullet.urdf")
    robot = dataclasses.replace(load_urdf(source), free=(), swivel=True)
    plan = derive(robot)
    write_outputs(outputs(plan, ("python",)), str(tmp_path))
    module = load_module(str(tmp_path / f"{plan.robot.name}_ik.py"), "swivel_urdf_iiwa_ik")
    report = verify(plan.robot, module, n=200, seed=3, n_special=100, n_sweep=20)
    assert report.wrong == report.special_wrong == 0 and report.recalled == report.samples, report.failures
    text = open(source, encoding="utf-8").read()
    old = '<origin rpy="1.57079632679 0 0" xyz="0 0 0.2155"/>'
    path = tmp_path / "iiwa_calibrated.urdf"
    path.write_text(text.replace(old, old.replace("1.57079632679", "1.57083632679"), 1), encoding="utf-8")
    res = subprocess.run([sys.executable, "-m", "ikgen", "generate", str(path), "--free", "swivel", "-q", "-o",
                          str(tmp_path / "out")], capture_output=True, text=True)
    assert res.returncode == 2 and "Traceback" not in res.stderr and len(res.stderr.strip().splitlines()) == 1
    assert "iiwa_calibrated.urdf: free: 'swivel'" in res.stderr and "snapped" in res.stderr
