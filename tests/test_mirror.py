"""The second root of a two-root step from the first's values (ikgen.codegen.mirror): which statements it
skips, negates or computes again, and that the solvers printed with it give the solutions of the solvers
printed without it (Python and C), at random and at round-angle configurations."""

from __future__ import annotations

import math
import os

import numpy as np
import pytest
import sympy as sp

from ikgen import native
from ikgen.codegen import c_backend, python_backend
from ikgen.pipeline import outputs
from ikgen.codegen.mirror import EVEN, ODD, _Mirror, _offset, mirror_loops
from ikgen.verify import load_module

from conftest import cached_plan

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
R = lambda n: sp.Symbol(n, real=True)  # noqa: E731
k, q, e, a, b, C, Sn, n = (R(x) for x in ("_k4", "_q4", "_e4", "_a", "_b", "_C5", "_S5", "_n5"))


ANGLES = {j: sp.atan2(R(f"s{j}"), R(f"c{j}")) for j in range(1, 7)}


def _wrist_loop():
    """A spherical wrist's q5 loop as TreeBuilder makes it: c5 even, s5 odd; q6 from a pair whose common
    factor s5 gives the sign; q4 from a pair in c6, s6 and s5; a q3-like elbow whose cos mixes both."""
    c5, s5, c6, s6 = R("c5"), R("s5"), R("c6"), R("s6")
    body = [
        ("assign", [("c5", -e), ("s5", -k * q)]),
        ("assign", [("_h4", a * s5)]),
        ("guard", n > 0, [
            ("select", s5 < 0, [("c6", -C / n), ("s6", -Sn / n)], [("c6", C / n), ("s6", Sn / n)]),
            ("assign", [("_C6", b * c6 + a * s6), ("_S6", R("_h4") + c5 * (a * c6 - b * s6))]),
            ("assign", [("_n6", R("_C6") ** 2 + R("_S6") ** 2)]),
            ("guard", R("_n6") > 0, [
                ("assign", [("c4", R("_C6")), ("s4", R("_S6"))]),
                ("assign", [("c3", a * e + b * k * q), ("s3", b * e - a * k * q)]),
                ("emit", [sp.atan2(R(f"s{j}"), R(f"c{j}")) for j in range(1, 7)], 0),
            ]),
        ]),
    ]
    return [("loop2", "_k4", sp.Eq(q, 0), body)]


def _flat(nodes):
    for node in nodes:
        yield node
        for block in ([node[3], node[4]] if node[0] == "loop2m" else
                      [node[2]] if node[0] == "guard" else []):
            yield from _flat(block)


def test_the_second_root_negates_shifts_and_recomputes_by_parity():
    (node,) = mirror_loops(_wrist_loop(), ANGLES)
    assert node[0] == "loop2m"
    body2 = list(_flat(node[4]))
    assigned = [(name, expr) for nd in body2 if nd[0] == "assign" for name, expr in nd[1]]
    names = [name for name, _ in assigned]
    assert ("_qa5", -R("_qa5")) in assigned  # (c, s) -> (c, -s): the angle negated
    shifts = [nd for nd in body2 if nd[0] == "select" and nd[1] == (R("_qa6") > 0)]
    assert len(shifts) == 1 and shifts[0][2] == [("_qa6", R("_qa6") - sp.pi)]  # (-c, -s): +-pi
    assert any(nd[0] == "select" and nd[1] == (R("_qa4") > 0) for nd in body2)  # q4 too: C6, S6 odd
    # even values are not computed again (c5, the norms), nor odd ones nothing reads (_h4, c6, s6, _C6, _S6)
    for name in ("c5", "_n6", "_h4", "c6", "s6", "_C6", "_S6", "c4", "s4"):
        assert name not in names, name
    # c3 mixes an even and an odd term: computed again from k = -1 (and its angle with it, by the printer)
    assert ("c3", a * e + b * k * q) in assigned and ("s3", b * e - a * k * q) in assigned
    assert not any(nd[0] == "select" and nd[1] == (R("_qa3") > 0) for nd in body2)
    assert sum(nd[0] == "emit" for nd in body2) == 1


def test_an_angle_with_a_joint_offset_is_mirrored_by_its_offset():
    """q = theta + k: the second root's angle is 2k - q, pi + 2k - q or q + pi, wrapped to (-pi, pi], equal
    to the angle of the second root's (c, s) on a grid of DH angles and at the cut."""
    rng = np.random.default_rng(2)
    thetas = np.concatenate([rng.uniform(-math.pi, math.pi, 400), [0.0, math.pi, -math.pi / 2, math.pi / 2]])
    c5, s5 = R("c5"), R("s5")
    for q in (sp.atan2(-s5, -c5), sp.atan2(c5, -s5), sp.atan2(s5 - c5, c5 + s5), sp.atan2(s5, c5)):
        for sc, ss in ((1, -1), (-1, 1), (-1, -1)):  # the parities of c5 and s5
            mi = _Mirror("_k4", {5}, {5: _offset(q, 5)})
            mi.env = {"c5": EVEN if sc > 0 else ODD, "s5": EVEN if ss > 0 else ODD}
            nodes = mi.angle(5)
            for t in thetas:
                first = float(q.subs({c5: math.cos(t), s5: math.sin(t)}))
                truth = float(q.subs({c5: sc * math.cos(t), s5: ss * math.sin(t)}))
                val = first
                for nd in nodes:
                    if nd[0] == "assign":
                        val = float(nd[1][0][1].subs(R("_qa5"), val))
                    else:
                        branch = nd[2] if bool(nd[1].subs(R("_qa5"), val)) else nd[3]
                        val = float(branch[0][1].subs(R("_qa5"), val)) if branch else val
                assert abs(math.remainder(val - truth, 2 * math.pi)) < 1e-12, (q, sc, ss, t, val, truth)
                assert -math.pi - 1e-15 <= val <= math.pi + 1e-15


def test_an_angle_that_is_not_its_dh_angle_plus_a_constant_is_computed_again():
    c5, s5 = R("c5"), R("s5")
    body = [("assign", [("c5", -e), ("s5", -k * q)]), ("emit", [sp.atan2(s5 * c5, c5)], 0)]
    (node,) = mirror_loops([("loop2", "_k4", sp.Eq(q, 0), body)], {5: sp.atan2(s5 * c5, c5)})
    assert node[0] == "loop2"


def test_a_body_that_reads_what_it_reassigns_is_not_mirrored():
    body = [("assign", [("_t", R("_t") + k)]), ("assign", [("c5", R("_t")), ("s5", -k * q)]),
            ("emit", [sp.atan2(R("s5"), R("c5"))], 0)]
    (node,) = mirror_loops([("loop2", "_k4", sp.Eq(q, 0), body)], {5: ANGLES[5]})
    assert node[0] == "loop2"


def test_an_angle_whose_cos_or_sin_mixes_parities_is_computed_again():
    body = [("assign", [("c5", a + k * q), ("s5", -k * q)]), ("emit", [sp.atan2(R("s5"), R("c5"))], 0)]
    (node,) = mirror_loops([("loop2", "_k4", sp.Eq(q, 0), body)], {5: ANGLES[5]})
    assert node[0] == "loop2"  # nothing saved: left as it was


def _structured(rng, n_joints, m):
    base = rng.integers(-2, 3, size=(m, n_joints)) * (math.pi / 2)
    offs = rng.choice([0.0, 1e-9, -1e-9, 1e-6, -1e-6, 1e-3, -1e-3], size=(m, n_joints))
    return base + offs * (rng.random((m, n_joints)) < 0.5)


def _c_solver(plan, out):
    out.mkdir()
    for name, text in outputs(plan, langs=("c",)).items():
        (out / name).write_text(text)
    return native.load(str(out), plan.robot.name)


def _same(robot, A, B):
    if A.shape != B.shape:
        return False
    if not len(A):
        return True
    rev = np.array([j.revolute for j in robot.joints])
    used = [False] * len(B)
    for x in A:
        for i, y in enumerate(B):
            d = x - y
            d[rev] = (d[rev] + np.pi) % (2 * np.pi) - np.pi
            if not used[i] and np.abs(d).max() <= 1e-9:
                used[i] = True
                break
        else:
            return False
    return True


# (robot file, whether a loop is mirrored)
ARMS = [("examples/puma560.yaml", True), ("examples/kuka_kr6.csv", True), ("examples/ur5.yaml", True),
        ("examples/stanford.yaml", True), ("examples/zyz_wrist.yaml", True), ("tests/arms/p8_gantry.yaml", True),
        ("tests/arms/planar_3r_base.yaml", True), ("tests/arms/irb140.yaml", True)]


@pytest.mark.parametrize("path, mirrored", ARMS)
def test_solvers_with_and_without_the_mirror_agree(path, mirrored, tmp_path, monkeypatch):
    plan = cached_plan(os.path.join(ROOT, path))
    robot = plan.robot
    with_mirror = python_backend.emit_python(plan)
    monkeypatch.setattr(python_backend, "mirror_loops", lambda nodes, angles: nodes)
    monkeypatch.setattr(c_backend, "mirror_loops", lambda nodes, angles: nodes)
    without = python_backend.emit_python(plan)
    c_without = _c_solver(plan, tmp_path / "plain")
    monkeypatch.undo()
    assert (with_mirror != without) == mirrored
    c_with = _c_solver(plan, tmp_path / "mirror")
    mods = []
    for tag, text in (("m", with_mirror), ("p", without)):
        f = tmp_path / f"{robot.name}_{tag}.py"
        f.write_text(text)
        mods.append(load_module(str(f), f"mirror_{tag}_{robot.name}"))
    fk = mods[1].fk
    rng = np.random.default_rng(7)
    lo = np.array([j.limits[0] if j.limits is not None else -math.pi for j in robot.joints])
    hi = np.array([j.limits[1] if j.limits is not None else math.pi for j in robot.joints])
    qs = np.vstack([rng.uniform(lo, hi, size=(150, robot.n)), _structured(rng, robot.n, 150)])
    free = [j - 1 for j in robot.free]
    for q in qs:
        T = fk(q)
        kw = {"free": q[free]} if free else {}
        got, ref = mods[0].solve(T, **kw), mods[1].solve(T, **kw)
        assert _same(robot, got, ref), (q.tolist(), got, ref)
        cg, cr = c_with.solve(T, **kw), c_without.solve(T, **kw)
        assert _same(robot, cg, cr), (q.tolist(), cg, cr)
