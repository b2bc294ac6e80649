"""The derivation engine: plan structure, singular cases, unsolvable arms, the time limit."""

from __future__ import annotations

import os

import pytest

from conftest import ARMS, EXAMPLES, cached_plan
from ikgen.derive import derive
from ikgen.errors import DerivationError
from ikgen.robot import load_robot


def _path(name):
    return [p for p in EXAMPLES + ARMS if os.path.splitext(os.path.basename(p))[0] == name][0]


def _walk(steps):
    for st in steps:
        yield st
        if st.singular is not None:
            yield from _walk(st.singular.rest)


def test_puma_plan_decouples_the_wrist():
    plan = cached_plan(_path("puma560"))
    order = [st.var for st in plan.steps]
    assert set(order[:3]) == {"q1", "q2", "q3"} and set(order[3:]) == {"q4", "q5", "q6"}
    assert plan.max_solutions == 8
    methods = {st.var: st.method for st in plan.steps}
    assert methods["q3"] in ("acos_bsin", "cos", "sin")  # elbow: from a sum of squares
    assert any(e.kind == "sum_of_squares" for st in plan.steps for e in st.equations)
    # the wrist singularity s5 = 0 has its own branch with a free family
    fams = {st.singular.family for st in plan.steps if st.singular is not None}
    assert any(set(f) == {4, 6} for f in fams)


def test_ur5_uses_a_sum_of_parallel_angles():
    plan = cached_plan(_path("ur5"))
    assert any(st.is_compound and set(st.joints) == {2, 3, 4} for st in plan.steps)
    assert any(st.method == "sum_of_angles" for st in plan.steps)
    assert plan.max_solutions == 8


def test_every_division_has_a_case():
    """Steps that divide by a non-constant quantity either carry a singular case or guard it."""
    for path in EXAMPLES:
        plan = cached_plan(path)
        for st in _walk(plan.steps):
            if st.measure is not None and not st.measure.is_number and st.method != "pair":
                assert st.tol > 0


def test_planar_2r_symbolic_lengths():
    plan = cached_plan(_path("planar_2r"))
    syms = {str(s) for st in plan.steps for _, e in st.inputs for s in e.free_symbols}
    assert {"a1", "a2"} <= syms  # lengths stay symbols
    # the seed's task: the position (x, y) of a planar arm, two dimensions for two joints, both elbows
    assert plan.task.kind == "position" and plan.task.dims == 2 and plan.task.plane_z == 0.0
    assert plan.max_solutions == 2 and [st.method for st in plan.steps] == ["cos", "pair"]
    assert plan.steps[0].equations[0].kind == "sum_of_squares"


def test_unsolvable_arm_says_which_joints_remain():
    with pytest.raises(DerivationError) as exc:
        derive(load_robot(_path("random5r")), time_limit=60)
    msg = str(exc.value)
    assert "no closed-form solution" in msg and "q1" in msg and "six joints" in msg


def test_time_limit():
    """Five joints (no general path to fall back on): the search's time limit is the error."""
    with pytest.raises(DerivationError, match="time limit"):
        derive(load_robot(_path("random5r")), time_limit=0.001)


def test_a_six_joint_arm_whose_search_runs_out_of_time_takes_the_general_path():
    """The CRX-like arm (parallel axes: the closed-form and quartic searches run, and fail) with a limit that
    ends its search at once, as a slow or busy machine would: the general path derives it all the same, with the
    arrangement and the bound of the unhurried derivation."""
    messages = []
    plan = derive(load_robot(_path("crx10ia")), time_limit=0.01, progress=messages.append)
    full = cached_plan(_path("crx10ia"))
    assert full.general and plan.general
    assert any("ran past the time limit of 0.01 s: the general path" in m for m in messages)
    step, ref = plan.steps[0].elimination, full.steps[0].elimination
    assert step.arrangement == ref.arrangement and plan.max_solutions == full.max_solutions


def test_modified_and_standard_puma_have_the_same_solution_count():
    assert cached_plan(_path("puma560_craig")).max_solutions == cached_plan(_path("puma560")).max_solutions


def test_coaxial_joints_are_reported_as_redundant():
    with pytest.raises(DerivationError) as exc:
        derive(load_robot(_path("coaxial")), time_limit=60)
    assert "q1 and q2" in str(exc.value) and "redundant" in str(exc.value)


@pytest.mark.parametrize("lower", [0.0, -1.0], ids=["from_0", "through_0"])
def test_a_prismatic_joint_that_can_be_zero_gives_the_free_family(lower, tmp_path):
    """The Stanford arm with its prismatic q3 allowed down to 0 (or through it): at q3 = 0 the wrist centre lies
    on the shoulder's circle, q2 is free (the singular case q3^2 ~ 0) and the pose is on q3's reach boundary.
    The quadratic's discriminant is then a difference of lengths squared that rounds to either side of 0, and
    the guard's slack relative to b^2 + 4|a e| alone was 0: 28 % of the round-angle poses came back empty. With
    the slack relative to the length scale too, every round-angle configuration is recovered."""
    import dataclasses

    from ikgen.codegen.python_backend import emit_python
    from ikgen.verify import load_module, verify

    robot = load_robot(_path("stanford"))
    joints = tuple(dataclasses.replace(j, limits=(lower, 1.0)) if not j.revolute else j for j in robot.joints)
    robot = dataclasses.replace(robot, joints=joints)
    plan = derive(robot)
    path = tmp_path / "stanford_ik.py"
    path.write_text(emit_python(plan), encoding="utf-8")
    module = load_module(str(path), f"_stanford_zero_{int(lower)}_ik")
    report = verify(plan.robot, module, n=100, seed=5, n_special=300)
    assert report.wrong == 0 and report.special_wrong == 0 and report.recalled == report.samples, report.failures
    assert report.special_recalled == report.special_samples, report.failures
