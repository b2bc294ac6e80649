"""Double roots of the quartic pattern (k0 + kc cos + ks sin + kcc cos^2 + kcs cos sin = 0).

At a double root Newton on the equation converges only linearly and rounding leaves the root ~sqrt(eps) away
(1e-8 rad); an arm's round-angle configurations are often such double roots, and the error grows through a
nearly singular wrist to 1e-4 rad: the configuration was missed, and `ikgen generate` refused such an arm.
Each root is now also refined on the derivative, whose root is simple, and kept there when the equation is as
small there. Python, C and JavaScript alike.
"""

from __future__ import annotations

import math
import os

import numpy as np
import pytest

from conftest import ROOT, cached_plan
from ikgen.pipeline import outputs, write_outputs
from ikgen.verify import load_module, verify

WRIST = os.path.join(ROOT, "tests", "arms", "general3r_wrist.yaml")  # the quartic pattern
SKEW = os.path.join(ROOT, "tests", "arms_conditioning", "pieper_skew_wrist.yaml")  # (see its header)


@pytest.mark.parametrize("theta0", [0.3, 1.2, 2.5, -0.7])
def test_a_double_root_is_found_to_full_precision(theta0, tmp_path):
    """(cos t - cos t0)^2 (sin t + 2) = 0 has double roots at +-t0: both found once, to 1e-12."""
    plan = cached_plan(WRIST)
    write_outputs(outputs(plan, ("python",)), str(tmp_path))
    m = load_module(str(tmp_path / f"{plan.robot.name}_ik.py"), f"double_root_{abs(theta0)}")
    c0 = math.cos(theta0)
    # (c - c0)^2 = c^2 - 2 c0 c + c0^2; scaled by 3.7 and with a sin term that keeps the roots double
    k = [3.7 * v for v in (c0 * c0, -2.0 * c0, 0.0, 1.0, 0.0)]
    roots = sorted(math.atan2(s, c) for c, s in m._trig_roots2(*k))
    assert len(roots) == 2, roots
    for got, want in zip(roots, sorted((-abs(theta0), abs(theta0)))):
        assert abs(got - want) < 1e-12, (got, want)


def test_an_arm_with_a_skew_axis_recovers_its_round_angle_configurations(tmp_path):
    """A Pieper arm whose positioning part has a skew axis (the quartic pattern) and whose wrist is not orthogonal:
    300 round-angle configurations recalled in Python and in C (41/50 in Python before; `ikgen generate` refused
    the arm)."""
    import ikgen

    plan = cached_plan(SKEW)
    assert any(st.method == "quartic" for st in plan.steps)
    write_outputs(outputs(plan, ("python", "c")), str(tmp_path))
    module = load_module(str(tmp_path / f"{plan.robot.name}_ik.py"), "skew_wrist_ik")

    class Native:  # the generated C through ikgen.load, as verify() reads a module
        _LENGTH_SCALE, FREE_JOINTS, TASK = module._LENGTH_SCALE, (), "pose"
        solve_ex = staticmethod(ikgen.load(str(tmp_path)).solve_ex)

    for solver in (module, Native):
        report = verify(plan.robot, solver, n=300, seed=6, n_special=300)
        assert report.wrong == 0 and report.special_wrong == 0, report.failures
        assert report.recalled == report.samples and report.special_recalled == report.special_samples, report.failures
