"""Task types: position, position+direction, planar (x, y, phi) and rotation targets, as the seed chapter
poses them: every solution (both elbows of the 2R, four for the spatial elbow, eight for a 5-joint arm),
the pose and the vector paths agreeing exactly, C equal to Python, and one-line errors for tasks an arm
cannot have."""

from __future__ import annotations

import dataclasses
import math
import os

import numpy as np
import pytest

from conftest import ARMS, EXAMPLES, cached_plan
from ikgen.cli import main
from ikgen.derive import derive
from ikgen.errors import RobotFileError
from ikgen.kinematics import NumericFK
from ikgen.robot import load_robot
from ikgen.verify import pose_errors, sample_q

PATHS = {os.path.splitext(os.path.basename(p))[0]: p for p in EXAMPLES + ARMS}

# (robot file, task, solutions of a generic target)
CASES = [("planar_2r", "position", 2), ("planar_2r_num", "position", 2), ("elbow_position", "position", 4),
         ("rrr_position_offset", "position", 4), ("puma5_direction", "position+direction", 8),
         ("ur5_direction", "position+direction", 8), ("planar_3r", "planar", 2), ("planar_3r_base", "planar", 2),
         ("zyz_wrist", "rotation", 2)]


def _fk(plan, params):
    values = {p.name: float(p.value) for p in plan.robot.parameters if p.value is not None}
    return NumericFK(plan.robot, {**values, **params})


def _vector(task: str, T: np.ndarray):
    if task == "position":
        return T[:3, 3].copy()
    if task == "position+direction":
        return np.r_[T[:3, 3], T[:3, 2]]
    if task == "planar":
        return np.array([T[0, 3], T[1, 3], math.atan2(T[1, 0], T[0, 0])])
    return T[:3, :3].copy()


@pytest.mark.parametrize("name,task,count", CASES)
def test_every_solution_of_the_task(name, task, count, solver):
    plan, module, params = solver(PATHS[name])
    assert module.TASK == task == plan.task.kind
    assert plan.max_solutions == count
    fk = _fk(plan, params)  # an FK outside the generated module
    scale = max(module._LENGTH_SCALE, 1e-9)
    rng = np.random.default_rng(4)
    counts = []
    for _ in range(300):
        q = sample_q(plan.robot, rng, scale)
        T = fk(q)
        Q = module.solve(T, limits=False, **params)
        counts.append(len(Q))
        assert any(np.abs(np.angle(np.exp(1j * (s - q)))).max() < 1e-7 for s in Q), (q, Q)
        for s in Q:
            pe, de = pose_errors(fk(s), T, scale, task)
            assert pe < 1e-9 and de < 1e-9, (q, s)
        # the solver reads only the task's parts: the vector form gives the same solutions, bit for bit
        assert np.array_equal(module.solve(_vector(task, T), limits=False, **params), Q)
    assert max(counts) == count


def test_the_2r_from_x_y_has_both_elbows(solver):
    plan, module, params = solver(PATHS["planar_2r_num"])
    q = np.array([0.4, 1.1])
    x, y = module.fk(q)[:2, 3]
    Q = module.solve((x, y))
    assert len(Q) == 2
    elbows = sorted(Q[:, 1])
    assert np.allclose(elbows, [-1.1, 1.1])  # theta2 = +-acos((x^2 + y^2 - a1^2 - a2^2) / (2 a1 a2))
    c2 = (x * x + y * y - 0.7 ** 2 - 0.45 ** 2) / (2 * 0.7 * 0.45)
    assert np.isclose(abs(elbows[0]), math.acos(c2))
    assert module.solve((x + 5.0, y)).shape == (0, 2)  # out of reach: no solution
    assert module.solve((math.nan, y)).shape == (0, 2)


def test_the_derivation_follows_the_seed_for_the_2r():
    plan = cached_plan(PATHS["planar_2r"])
    first, second = plan.steps
    assert first.var == "q2" and first.method == "cos" and first.equations[0].kind == "sum_of_squares"
    assert second.var == "q1" and second.method == "pair"
    # the position equations x = a1 c1 + a2 c12, y = a1 s1 + a2 s12 are the rows it starts from
    doc_rows = {(e.entries[0][0], e.entries[0][1]) for e in second.equations}
    assert doc_rows == {(1, 4), (2, 4)}


def test_the_zyz_wrist_cases(solver):
    """Case I: two solutions (s5 > 0 and s5 < 0); Case II (r33 = +-1): one member of the family q4 + q6."""
    plan, module, params = solver(PATHS["zyz_wrist"])
    q = np.array([0.3, 0.7, -0.5])
    Q, fams = module.solve_ex(module.fk(q))[:2]
    assert len(Q) == 2 and fams == [(), ()] and sorted(np.sign(Q[:, 1])) == [-1, 1]
    for q5, combine in ((0.0, 1), (math.pi, -1)):
        q = np.array([0.3, q5, -0.5])
        R = module.fk(q)[:3, :3]
        Q, fams = module.solve_ex(R)[:2]
        assert len(Q) >= 1 and all(f and set(f) == {1, 3} for f in fams)
        for s in Q:
            assert np.abs(module.fk(s)[:3, :3] - R).max() < 1e-12
            assert abs(math.remainder(s[0] + combine * s[2] - (0.3 + combine * -0.5), 2 * math.pi)) < 1e-9


def test_c_solves_the_tasks_like_python(tmp_path):
    from ikgen import load
    from ikgen.pipeline import outputs, write_outputs

    for name in ("elbow_position", "puma5_direction", "planar_3r_base", "zyz_wrist"):
        plan = cached_plan(PATHS[name])
        write_outputs(outputs(plan, ("python", "c")), str(tmp_path))
        native = load(str(tmp_path), name=name)
        from ikgen.verify import load_module

        module = load_module(str(tmp_path / f"{name}_ik.py"), f"task_c_{name}")
        assert f'_IK_TASK "{plan.task.kind}"' in (tmp_path / f"{name}_ik.h").read_text()
        rng = np.random.default_rng(2)
        for _ in range(200):
            T = module.fk(sample_q(plan.robot, rng, 1.0))
            a, b = native.solve(T), module.solve(T)
            assert a.shape == b.shape and (len(a) == 0 or np.abs(a - b).max() < 1e-9)


def test_a_redundant_task_chooses_free_joints_and_says_why(capsys):
    """More joints than the task has dimensions: ikgen holds the cheapest set of joints free and says so."""
    assert main(["plan", PATHS["planar_3r"], "--task", "position"]) == 0  # (x, y) for three joints
    err = capsys.readouterr().err
    assert "free joints chosen: q1 " in err and "3 joints for a 2-dimensional task: 1 joint is free" in err
    plan = derive(dataclasses.replace(load_robot(PATHS["ur5"]), task="position"))
    assert len(plan.robot.free) == 3 and plan.free_note.startswith("The arm has 6 joints for a 3-dimensional task")
    assert main(["plan", PATHS["ur5"], "--task", "position", "--free", "1,2,3", "-q"]) == 2  # no closed form: named
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "leaves no closed form" in err[0] and "q1, q4, q6" in err[0]


def test_planar_on_a_spatial_arm_is_refused(capsys):
    assert main(["plan", PATHS["elbow_position"], "--task", "planar", "-q"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "planar" in err[0] and "joint 2" in err[0]
    with pytest.raises(RobotFileError):
        derive(dataclasses.replace(load_robot(PATHS["elbow_position"]), task="planar"))


def test_the_task_option_overrides_the_file(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["generate", PATHS["planar_3r"], "--task", "pose", "-o", str(out), "--lang", "python", "-q",
                 "--verify-n", "20"]) == 0
    assert "TASK = 'pose'" in (out / "planar_3r_ik.py").read_text()


def test_a_bad_task_in_the_file_names_the_field(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\ntask: orientation\njoints:\n  - {type: revolute}\n")
    assert main(["plan", str(bad), "-q"]) == 2
    err = capsys.readouterr().err.strip()
    assert "bad.yaml: task:" in err and "'rotation'" in err


def test_a_task_its_joints_cannot_span_is_refused_naming_the_rank(tmp_path, capsys):
    """A random spatial 3R for a position task whose tool point lies on axis 3 (fuzz seed 2030): q3 moves nothing
    the task reads, so the reachable points form a surface. The refusal names the task Jacobian's rank and the
    joint, in one line (it said no equation isolates q3)."""
    path = os.path.join(os.path.dirname(__file__), "arms_conditioning", "pos3r_tool_on_axis3.yaml")
    assert main(["generate", path, "-o", str(tmp_path / "out"), "-q"]) == 3
    err = capsys.readouterr().err.strip()
    assert "rank 2 < 3" in err and "q3 moves none of the task's quantities" in err and "\n" not in err
    # a position arm its joints do span is not refused
    assert main(["generate", os.path.join(os.path.dirname(__file__), "arms", "rrr_position_offset.yaml"), "-o",
                 str(tmp_path / "ok"), "-q", "--lang", "python"]) == 0
