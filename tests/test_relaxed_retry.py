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
