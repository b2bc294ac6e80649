"""Branch names: shoulder right/left, elbow up/down, wrist flip/no-flip where the geometry has that
meaning (as roboticstoolbox's ikine_a names the PUMA's solutions), the root's sign elsewhere; labels in
solve_ex, config filters in solve, and the names in documents and plots."""

from __future__ import annotations

import os

import numpy as np
import pytest

from conftest import ARMS, EXAMPLES, cached_plan
from ikgen.pipeline import build_plan
from ikgen.robot import load_robot
from ikgen.verify import sample_q

PATHS = {os.path.splitext(os.path.basename(p))[0]: p for p in EXAMPLES + ARMS}

RTB_PUMA = """name: rtb_puma
parameters: {d1: 0.6718, a2: 0.4318, d3: 0.15005, a3: 0.0203, d4: 0.4318}
joints:
  - {a: 0,  alpha: pi/2,  d: d1, theta: 0}
  - {a: a2, alpha: 0,     d: 0,  theta: 0}
  - {a: a3, alpha: -pi/2, d: d3, theta: 0}
  - {a: 0,  alpha: pi/2,  d: d4, theta: 0}
  - {a: 0,  alpha: -pi/2, d: 0,  theta: 0}
  - {a: 0,  alpha: 0,     d: 0,  theta: 0}
"""
# roboticstoolbox-python 1.5, rtb.models.DH.Puma560().ikine_a(fkine(q), config=c).q for
# q = (0.3, -0.6, 0.4, 0.5, 0.7, -0.2): the anchor of the names (recorded from that peer)
RTB_CONFIGS = {
    "lun": [2.813598, 1.816191, 0.4, 0.679403, -2.256801, -1.817745],
    "luf": [2.813598, 1.816191, 0.4, -2.462189, 2.256801, 1.323847],
    "ldn": [2.813598, -2.541593, 2.835548, 0.89787, -0.670944, -3.067317],
    "ldf": [2.813598, -2.541593, 2.835548, -2.243723, 0.670944, 0.074276],
    "run": [0.3, 1.325402, 2.835548, -2.608549, -2.488314, -2.507653],
    "ruf": [0.3, 1.325402, 2.835548, 0.533043, 2.488314, 0.633939],
    "rdn": [0.3, -0.6, 0.4, -2.641593, -0.7, 2.941593],
    "rdf": [0.3, -0.6, 0.4, 0.5, 0.7, -0.2],
}
WORDS = {"l": "shoulder left", "r": "shoulder right", "u": "elbow up", "d": "elbow down", "n": "wrist no-flip",
         "f": "wrist flip"}


@pytest.fixture(scope="module")
def rtb_puma(tmp_path_factory, solver):
    path = tmp_path_factory.mktemp("rtb") / "rtb_puma.yaml"
    path.write_text(RTB_PUMA)
    return solver(str(path))


def _wrap(d):
    return (np.asarray(d) + np.pi) % (2 * np.pi) - np.pi


def test_the_puma_names_are_roboticstoolboxs(rtb_puma):
    plan, module, _ = rtb_puma
    assert [(r.kind, r.joint) for r in plan.branches.roles] == [("shoulder", 1), ("elbow", 3), ("wrist", 5)]
    assert module.BRANCHES == (("shoulder", 1, "r", "l"), ("elbow", 3, "u", "d"), ("wrist", 5, "f", "n"))
    Q, _, labels = module.solve_ex(module.fk(RTB_CONFIGS["rdf"]), limits=False)
    assert len(Q) == 8
    for config, q in RTB_CONFIGS.items():
        match = [i for i, s in enumerate(Q) if np.abs(_wrap(s - q)).max() < 1e-5]
        assert len(match) == 1, config
        assert labels[match[0]] == ", ".join(WORDS[c] for c in config), (config, labels[match[0]])


def test_config_keeps_the_named_branches(rtb_puma):
    _, module, _ = rtb_puma
    T = module.fk(RTB_CONFIGS["rdf"])
    for config, q in RTB_CONFIGS.items():
        Q = module.solve(T, config=config, limits=False)
        assert len(Q) == 1 and np.abs(_wrap(Q[0] - q)).max() < 1e-5
    assert len(module.solve(T, config="r", limits=False)) == 4
    assert len(module.solve(T, config="un", limits=False)) == 2
    Q, free, labels = module.solve_ex(T, config="lu", limits=False)
    assert len(Q) == 2 and all(label.startswith("shoulder left, elbow up") for label in labels)
    with pytest.raises(ValueError, match="'x'"):
        module.solve(T, config="rx")
    with pytest.raises(ValueError, match="both branches"):
        module.solve(T, config="ud")


def test_the_seeds_2r_elbows():
    """Section 3.1: elbow up has theta2 < 0 (theta1 = Phi3 + Phi1, theta2 = Phi2 - pi), elbow down theta2 > 0."""
    plan = cached_plan(PATHS["planar_2r_num"])
    from ikgen.codegen.python_backend import emit_python
    from ikgen.verify import load_module

    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "p2r_names.py")
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(emit_python(plan))
        module = load_module(path, "p2r_names")
    rng = np.random.default_rng(5)
    for _ in range(50):
        q = rng.uniform(-3, 3, 2)
        Q, _, labels = module.solve_ex(module.fk(q)[:2, 3])
        assert sorted(labels) == ["elbow down", "elbow up"]
        for s, label in zip(Q, labels):
            assert (label == "elbow up") == (np.sin(s[1]) < 0)


@pytest.mark.parametrize("name", ["puma560", "ur5", "kuka_kr6", "stanford", "spherical_wrist_offset", "irb140",
                                  "elbow_position", "puma5_direction", "zyz_wrist", "scara", "lrmate"])
def test_every_solution_of_a_pose_has_its_own_name(name, solver):
    plan, module, params = solver(PATHS[name])
    assert not plan.branches.empty
    rng = np.random.default_rng(8)
    scale = max(plan.length_scale, 1e-9)
    for _ in range(40):
        q = sample_q(plan.robot, rng, scale)
        Q, fams, labels = module.solve_ex(module.fk(q, **params), limits=False, **params)
        if any(fams):
            continue
        assert len(set(labels)) == len(labels), labels
        assert all(label for label in labels)


def test_industrial_arms_are_named_in_words(solver):
    for name in ("puma560", "kuka_kr6", "irb140", "spherical_wrist_offset"):
        plan, module, _ = solver(PATHS[name])
        assert [r.kind for r in plan.branches.roles] == ["shoulder", "elbow", "wrist"], name
        assert plan.branches.signed == ()
    plan, module, _ = solver(PATHS["ur5"])
    assert {r.kind for r in plan.branches.roles} >= {"shoulder", "elbow", "wrist"}


def test_the_document_lists_the_names(tmp_path):
    from ikgen.codegen.latex_backend import emit_latex, emit_markdown

    plan = cached_plan(PATHS["puma560"])
    tex, md = emit_latex(plan), emit_markdown(plan)
    for text in (tex, md):
        assert "shoulder right (r) / left (l)" in text and "elbow up (u) / down (d)" in text
        assert "wrist flip (f) / no-flip (n)" in text
    assert "| r d f |" in md or "| r d n |" in md  # the branch column of the numeric check
