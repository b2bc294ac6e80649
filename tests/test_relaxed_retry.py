"""The relaxed retry when the closed form finds nothing: a UR arm at its wrist singularity (s5 = 0) with the elbow
straight (q3 = 0). The singular case holds phi234 at its tried values, but the rest of the arm reaches only on a
narrow interval of it, which every held value can miss: the pose got no solution (3 of 300 such configurations
of the UR5). The retry's reach guards take a wide slack (0.1) and Newton brings the nearest candidate in."""

from __future__ import annotations

import os

import numpy as np

from conftest import ROOT, cached_plan
from ikgen.pipeline import outputs, write_outputs
from ikgen.verify import load_module


def test_a_ur5_at_two_singularities_gets_its_solution(tmp_path):
    import ikgen

    plan = cached_plan(os.path.join(ROOT, "examples", "ur5.yaml"))
    write_outputs(outputs(plan, ("python", "c")), str(tmp_path))
    module = load_module(str(tmp_path / "ur5_ik.py"), "relaxed_ur5_ik")
    native = ikgen.load(str(tmp_path))
    rng = np.random.default_rng(0)
    missed = {"python": [], "c": []}
    for _ in range(300):
        q = rng.uniform(-np.pi, np.pi, 6)
        q[2] = q[4] = 0.0  # the elbow straight, the wrist singular
        T = module.fk(q)
        for lang, solver in (("python", module), ("c", native)):
            Q, fams = solver.solve_ex(T, limits=False)[:2]
            assert all(np.abs(module.fk(s) - T).max() < 1e-9 for s in Q)
            found = False
            for s, fam in zip(Q, fams):  # a member of the free family stands for the whole family
                d = np.abs(np.angle(np.exp(1j * (s - q))))
                d[[j - 1 for j in fam]] = 0.0
                found |= d.max() < 1e-5
            if not found:
                missed[lang].append(q.tolist())
    assert not missed["python"] and not missed["c"], missed


def test_the_retry_polishes_a_doubly_singular_solution_to_the_end(tmp_path):
    """At a doubly singular solution (the elbow straight, the wrist singular: q3 = 0, q5 = pi) of a UR-like arm with
    offsets the closed form finds nothing and the retry's boundary candidate is 2e-3 away. Newton converges to it
    only linearly (30-120 steps); with the 20 steps of an ordinary polish the Python module returned no solution
    at all (the C one returned q3 = -4e-5, off the generating configuration)."""
    import ikgen
    import jsnode

    plan = cached_plan(os.path.join(ROOT, "tests", "arms", "ur_like_offsets.yaml"))
    write_outputs(outputs(plan, ("python", "c", "js")), str(tmp_path))
    module = load_module(str(tmp_path / "ur_like_offsets_ik.py"), "relaxed_ur_like_ik")
    native = ikgen.load(str(tmp_path))
    q = np.array([-2.8577304416679867, -0.2840673284670312, 0.0, -np.pi / 2, np.pi, np.pi])
    # its pose as the sweep's independent FK rounds it (the outcome there depends on the last bits)
    T = np.array([[0.26904644395487837, 0.9215082175791148, -0.2800653779555718, -0.7792439011245486],
                  [0.07849176138448691, 0.2688413274110921, 0.9599809290140106, -0.1436895604058482],
                  [0.9599234627771087, -0.28026228003426495, -2.1311128998558082e-16, 0.3964795951060757],
                  [0.0, 0.0, 0.0, 1.0]])
    assert np.abs(module.fk(q) - T).max() < 1e-15
    js = jsnode.run(str(tmp_path / "ur_like_offsets_ik.js"), [("solveEx", [T, {"limits": False}])])[0]
    answers = {"python": module.solve_ex(T, limits=False)[:2], "c": native.solve_ex(T, limits=False)[:2],
               "js": (js["Q"], js["free"])}
    for lang, (Q, fams) in answers.items():
        assert len(Q) > 0, lang
        assert all(np.abs(module.fk(s) - T).max() < 1e-9 for s in Q), lang
        found = False
        for s, fam in zip(Q, fams):
            d = np.abs(np.angle(np.exp(1j * (np.asarray(s) - q))))
            d[[j - 1 for j in fam]] = 0.0
            found |= d.max() < 1e-5
        assert found, (lang, Q)
