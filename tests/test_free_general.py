"""Redundant arms whose free joint leaves a general 6R (no closed form for any choice): the general path
(Raghavan-Roth elimination) with the free joint as a runtime input. A Rizon-4-like arm (standard DH, the
free joint chosen automatically) and a Kassow-like arm (modified DH, the free joint named by the user).

Each derivation takes about a minute (the closed-form search of every choice first), so each arm is
derived once per session and every test here reuses it."""

from __future__ import annotations

import dataclasses
import functools
import math
import os

import numpy as np
import pytest

from conftest import ROOT, cached_plan
from ikgen.codegen import c_backend, js_backend
from ikgen.codegen.latex_backend import emit_latex, emit_markdown
from ikgen.codegen.python_backend import emit_python
from ikgen.elimination import arrangements, numeric_rows, numeric_system
from ikgen.kinematics import NumericFK
from ikgen.robot import load_robot
from ikgen.verify import angle_diff, load_module, pose_errors, sample_q, verify

ARMS = os.path.join(ROOT, "tests", "arms_redundant")
RIZON = os.path.join(ARMS, "rizon_like.yaml")
KASSOW = os.path.join(ARMS, "kassow_like.yaml")
KASSOW_FREE = 5  # the user's choice on the Kassow-like arm: its link and the pose's are on one side of the loop
TIME_LIMIT = 600.0  # [s] the derivation's limit: a loaded machine must not fail these


@functools.lru_cache(maxsize=None)
def _robot(path: str):
    robot = load_robot(path)
    return dataclasses.replace(robot, free=(KASSOW_FREE,)) if path == KASSOW else robot


@functools.lru_cache(maxsize=None)
def _plan(path: str):
    if path == KASSOW:
        from ikgen.pipeline import build_plan

        return build_plan(_robot(path), time_limit=TIME_LIMIT)
    return cached_plan(path, TIME_LIMIT)


@pytest.fixture(scope="module")
def general(tmp_path_factory):
    """general(path) -> (plan, imported generated module)."""
    out = tmp_path_factory.mktemp("general7r")
    cache = {}

    def get(path):
        if path not in cache:
            plan = _plan(path)
            target = out / f"{plan.robot.name}_ik.py"
            target.write_text(emit_python(plan), encoding="utf-8")
            cache[path] = plan, load_module(str(target), f"test_general_{plan.robot.name}_ik")
        return cache[path]

    return get


def _fk(robot):
    return NumericFK(robot, {p.name: float(p.value) for p in robot.parameters if p.value is not None})


def test_rizon_like_takes_the_general_path_with_a_chosen_free_joint():
    plan = _plan(RIZON)
    assert plan.general and len(plan.robot.free) == 1 and plan.max_solutions == 16
    free = plan.robot.free[0]
    assert [st.method for st in plan.steps[:2]] == ["free", "elimination"]
    elim = plan.steps[1].elimination
    assert free not in elim.arrangement.joints and len(elim.arrangement.joints) == 6
    # the entries are polynomials in the pose and the free joint's cos/sin (the symbols of closed-form free plans)
    names = {str(x) for e in elim.quantities for x in e[1].free_symbols}
    assert {f"c{free}", f"s{free}"} & names and {"px", "r11"} & names
    assert "None of the 7 choices leaves a closed form" in plan.free_note
    assert f"that of q{free} is the best conditioned" in plan.free_note


def test_the_symbolic_matrices_take_the_free_value():
    """With the free joint in a fixed link, the printed coefficient matrices equal the numeric fit of the loop at
    the free joint's value, and the sampled configuration satisfies the 14 equations."""
    plan = _plan(RIZON)
    robot, elim = plan.robot, plan.steps[1].elimination
    arr, free = elim.arrangement, plan.robot.free[0]
    values = {p.name: float(p.value) for p in robot.parameters if p.value is not None}
    rows, offsets = numeric_rows(robot, values)
    q = np.random.default_rng(5).uniform(-2.0, 2.0, robot.n)
    T = _fk(robot)(q)
    P, Q = numeric_system(robot, rows, offsets, T, arr, {free: q[free - 1]})
    import sympy as sp

    subs = {sp.Symbol(n, real=True): v for n, v in values.items()}
    subs.update({sp.Symbol(n, real=True): float(T[i // 4, i % 4]) for i, n in enumerate(
        ("r11", "r12", "r13", "px", "r21", "r22", "r23", "py", "r31", "r32", "r33", "pz"))})
    subs[sp.Symbol(f"c{free}", real=True)] = math.cos(q[free - 1] + offsets[free - 1])
    subs[sp.Symbol(f"s{free}", real=True)] = math.sin(q[free - 1] + offsets[free - 1])
    for name, expr in plan.constants:
        subs[sp.Symbol(name, real=True)] = float(sp.N(expr.xreplace(subs)))
    for name, expr in elim.quantities:
        subs[sp.Symbol(name, real=True)] = float(expr.xreplace(subs))
    got = np.array([[float(sp.sympify(e).xreplace(subs)) for e in row] for row in elim.lhs])
    assert np.allclose(got, P, atol=1e-9)

    def mono(j):
        v = q[j - 1] + offsets[j - 1]
        return (1.0, math.cos(v), math.sin(v))

    m3 = np.einsum("i,j,k->ijk", *(mono(j) for j in (arr.univariate,) + arr.others)).ravel()
    m2 = np.einsum("i,j->ij", *(mono(j) for j in arr.pair)).ravel()
    assert np.allclose(P @ m3, Q @ m2, atol=1e-10)
    assert len(arrangements(arr.joints)) == 12 and arr in arrangements(arr.joints)


@pytest.mark.parametrize("path", [RIZON, KASSOW], ids=["rizon_like", "kassow_like"])
def test_free_joint_at_the_generating_values_and_the_sweep(path, general):
    """Recall >= 0.999 and no wrong solution with the free joint at the sampled value (the independent NumericFK
    makes the poses and judges the solutions), and every swept pose gets a valid solution."""
    plan, module = general(path)
    assert module.FREE_JOINTS == plan.robot.free
    report = verify(plan.robot, module, n=1000, seed=3, n_special=40, n_sweep=24)
    assert report.wrong == 0 and report.special_wrong == 0, report.failures
    assert report.recalled >= math.ceil(0.999 * report.samples), report.failures
    assert report.sweep_samples == 24 and report.sweep_found == report.sweep_samples and report.sweep_wrong == 0


@pytest.mark.parametrize("path", [RIZON, KASSOW], ids=["rizon_like", "kassow_like"])
def test_round_free_values_lose_no_solution(path, general):
    """A free joint at 0 or +-pi/2 makes two axes of the remaining loop exactly parallel on these arms (their
    twists alternate +-pi/2), where the elimination's matrix loses rank: the solutions there are those of the
    free value displaced by 1e-6 (the same count, each nearby), and the generating configuration is among
    them."""
    plan, module = general(path)
    robot, fk = plan.robot, _fk(plan.robot)
    rng = np.random.default_rng(13)
    k = np.array(robot.free) - 1
    missed, counts = [], []
    for i in range(40):
        q = sample_q(robot, rng, 1.0)
        q[k] = rng.choice([0.0, math.pi / 2, -math.pi / 2], len(k))
        T = fk(q)
        Q = module.solve(T, free=list(q[k]), limits=False)
        near = module.solve(T, free=list(q[k] + 1e-6), limits=False)
        assert all(max(pose_errors(fk(s), T, 1.0)) < 1e-9 for s in Q)
        if not len(Q) or np.abs(angle_diff(robot, Q, q[None])).max(axis=1).min() > 1e-7:
            missed.append(q.tolist())
        counts.append((len(Q), len(near)))
        for s in near:  # each displaced solution next to an exact one
            assert len(Q) and np.abs(angle_diff(robot, Q, s[None])).max(axis=1).min() < 1e-3, (q.tolist(), s)
    assert not missed, missed[:3]
    assert all(a == b for a, b in counts), counts


def test_the_users_free_joint_stands_on_the_kassow_like_arm():
    plan = _plan(KASSOW)
    assert plan.robot.convention == "modified" and plan.general and plan.robot.free == (KASSOW_FREE,)
    assert not plan.free_note  # the file's choice, not an automatic one
    # the quantities of the link after the pose use those of the free joint's link by name (printed in that order)
    elim = next(st.elimination for st in plan.steps if st.method == "elimination")
    names = {n for n, _ in elim.quantities}
    assert any({str(x) for x in e.free_symbols} & names for _, e in elim.quantities)


def test_free_values_and_solve_nearest(general):
    plan, module = general(RIZON)
    robot, fk = plan.robot, _fk(plan.robot)
    free = robot.free[0]
    rng = np.random.default_rng(11)
    q = sample_q(robot, rng, 1.0)
    T = fk(q)
    Q = module.solve(T, free=[q[free - 1]])
    assert len(Q) and np.allclose(Q[:, free - 1], math.remainder(q[free - 1], 2 * math.pi))  # held at its value
    assert min(np.abs(angle_diff(robot, s, q)).max() for s in Q) < 1e-7
    with pytest.raises(ValueError, match="1 value"):
        module.solve(T, free=[0.1, 0.2])
    # solve_nearest: from a seed near q, a solution at least as near the seed as q (the free joint refined
    # continuously along the self-motion through q)
    seed = q + 0.02
    near = module.solve_nearest(T, seed)
    assert near is not None and max(pose_errors(fk(near), T, 1.0)) < 1e-9
    assert np.linalg.norm(angle_diff(robot, near, seed)) <= np.linalg.norm(angle_diff(robot, q, seed)) + 1e-9
    assert np.abs(angle_diff(robot, near, q)).max() < 0.05
    # the sweep: every solution reproduces the pose, several values of the free joint among them
    S = module.solve(T)
    assert len(S) > len(Q) and all(max(pose_errors(fk(s), T, 1.0)) < 1e-9 for s in S)
    assert len({round(v, 6) for v in S[:, free - 1]}) > 4


def _same(robot, A, B, tol=1e-9) -> bool:
    A, B = np.asarray(A, dtype=float).reshape(-1, robot.n), np.asarray(B, dtype=float).reshape(-1, robot.n)
    return A.shape == B.shape and (not len(A) or float(np.abs(angle_diff(robot, A, B)).max()) <= tol)


def _same_sweep(robot, A, B) -> bool:
    """Two sweeps of one pose alike: the same rows in order, or, where an edge of the self-motion was refined
    (bisection on the free value to where two solutions meet, so that rounding at the 1e-12 level moves the
    point found by up to ~1e-6, and the two solutions there, which part as the square root of the distance to
    the edge, by ~1e-3), every row of each within 1e-2 of a row of the other."""
    if _same(robot, A, B):
        return True
    A, B = np.asarray(A, dtype=float).reshape(-1, robot.n), np.asarray(B, dtype=float).reshape(-1, robot.n)
    if not len(A) or not len(B):
        return False
    d = np.abs(angle_diff(robot, A[:, None], B[None])).max(axis=2)
    return bool(d.min(axis=1).max() < 1e-2 and d.min(axis=0).max() < 1e-2)


@pytest.mark.parametrize("path", [RIZON, KASSOW], ids=["rizon_like", "kassow_like"])
def test_c_and_js_print_the_general_path_with_free_joints(path, general, tmp_path):
    """The C (strict C99 and C++, through ikgen.load) and the JavaScript (node) give the Python module's
    solutions in the same order to 1e-9: with the free joint at given values (with and without limits, one
    batch call), swept (free=None, default and coarse grids) and solve_nearest; 0 wrong by the independent FK."""
    import subprocess

    import ikgen
    import jsnode
    from ikgen.pipeline import outputs, printable_langs

    plan, module = general(path)
    robot, fk = plan.robot, _fk(plan.robot)
    assert c_backend.unsupported(plan) == "" and js_backend.unsupported(plan) == ""
    langs, notes = printable_langs(plan, ("python", "c", "js"))
    assert langs == ("python", "c", "js") and not notes
    files = outputs(plan, langs=("c", "js"))
    for fname, text in files.items():
        (tmp_path / fname).write_text(text, encoding="utf-8")
    c = str(tmp_path / f"{robot.name}_ik.c")
    assert "malloc" not in files[f"{robot.name}_ik.c"]
    for cmd in (["cc", "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic", "-c", c, "-o", str(tmp_path / "c.o")],
                ["c++", "-x", "c++", "-Wall", "-Wextra", "-Werror", "-c", c, "-o", str(tmp_path / "cxx.o")]):
        res = subprocess.run(cmd, capture_output=True, text=True)
        assert res.returncode == 0, res.stderr
    native = ikgen.load(str(tmp_path))
    assert native.free_joints == robot.free and native.max_solutions == plan.max_solutions
    rng = np.random.default_rng(7)
    poses, frees, calls, want, bad = [], [], [], [], []
    for i in range(60):
        q = sample_q(robot, rng, 1.0)
        if i % 3 == 0:  # a round free value: see test_round_free_values_lose_no_solution
            q[np.array(robot.free) - 1] = rng.choice([0.0, math.pi / 2, -math.pi / 2], len(robot.free))
        T = fk(q)
        free = [float(q[j - 1]) for j in robot.free]
        poses.append(T)
        frees.append(free)
        for kw in (dict(free=free), dict(free=free, limits=False)):
            Qp = module.solve(T, **kw)
            assert all(max(pose_errors(fk(s), T, 1.0)) < 1e-9 for s in Qp)
            if not _same(robot, native.solve(T, **kw), Qp):
                bad.append(("c", i, kw))
            calls.append(("solve", [T, kw]))
            want.append((i, kw, Qp, T))
        if i < 6:  # the sweep, in C and in the JavaScript
            for kw in (dict(), dict(samples=3, limits=False)):
                Qp = module.solve(T, **kw)
                assert len(Qp) and all(max(pose_errors(fk(s), T, 1.0)) < 1e-9 for s in Qp)
                if not _same_sweep(robot, native.solve(T, **kw), Qp):
                    bad.append(("c sweep", i, kw))
                calls.append(("solve", [T, kw]))
                want.append((i, kw, Qp, T))
        if i < 4:  # solve_nearest from a seed near q
            seed = q + rng.uniform(-0.05, 0.05, robot.n)
            sp_ = module.solve_nearest(T, seed)
            sc = native.solve_nearest(T, seed)
            assert sp_ is not None and sc is not None and np.abs(angle_diff(robot, np.asarray(sc), sp_)).max() < 1e-7
            calls.append(("solveNearest", [T, seed]))
            want.append((i, "nearest", sp_, T))
    assert not bad, bad[:3]
    Qb, counts = native.solve_batch(np.array(poses), free=np.array(frees))
    for i, (T, free) in enumerate(zip(poses, frees)):
        assert _same(robot, Qb[i, :counts[i]], native.solve(T, free=free))
    for (i, kw, Qp, T), got in zip(want, jsnode.run(str(tmp_path / f"{robot.name}_ik.js"), calls)):
        assert not (isinstance(got, dict) and "error" in got), (i, kw, got)
        if kw == "nearest":
            assert got is not None and np.abs(angle_diff(robot, np.array(got), Qp)).max() < 1e-7, i
        elif "free" in kw:
            assert _same(robot, got, Qp), ("js", i, kw)
        else:
            assert _same_sweep(robot, got, Qp) and all(max(pose_errors(fk(s), T, 1.0)) < 1e-9 for s in
                                                      np.array(got).reshape(-1, robot.n)), ("js sweep", i, kw)


def test_the_document_builds(tmp_path):
    plan = _plan(RIZON)
    tex, md = emit_latex(plan), emit_markdown(plan)
    free = plan.robot.free[0]
    for text in (tex, md):
        assert "the general 6R elimination" in text and "free" in text
    assert f"Z_{{{free}}}$ in $G_" in tex  # the free joint's screw is part of a fixed link
    from ikgen.codegen.latex_backend import compile_pdf

    path = tmp_path / f"{plan.robot.name}_ik.tex"
    path.write_text(tex, encoding="utf-8")
    pdf = compile_pdf(str(path))
    assert pdf is not None and os.path.getsize(pdf) > 10_000


def test_a_closed_form_search_that_runs_out_of_time_falls_back_to_the_general_path(monkeypatch):
    """When the time limit ends the closed-form search of the choices of free joints early (a long chain without
    structure: a random 7R's first choices take the whole limit), every choice goes to the general path's
    numeric trial instead of an error, and the note says how far the search got."""
    import time as real_time

    import ikgen.derive as D

    class Clock:  # the derivation's clock, which jumps past every deadline after the first choice
        skew = 0.0

        @classmethod
        def monotonic(cls):
            return real_time.monotonic() + cls.skew

    searched = []
    plain = D.Deriver.derive

    def derive_once(self):
        searched.append(self.robot.free)
        try:
            return plain(self)
        finally:
            Clock.skew = 1e6

    monkeypatch.setattr(D, "time", Clock)
    monkeypatch.setattr(D.Deriver, "derive", derive_once)
    messages = []
    plan = D.choose_free(load_robot(RIZON), 6, 600.0, messages.append)
    assert len(searched) == 1 and plan.general and len(plan.robot.free) == 1
    assert any("ran out of time after 1 of the 7 choices" in m for m in messages), messages
    assert "None of the 1 of 7 choices the closed-form search reached within the time limit" in plan.free_note
    assert "84 arrangements" in plan.free_note


def test_more_pose_quantities_than_the_first_ring_holds(monkeypatch):
    """A free joint's link and the pose's on one side can need more named pose quantities than the ring was
    made with (a calibrated xArm7 URDF needed 127 of 126 and crashed with a KeyError): the sides are built
    again in a ring twice the size, with the same result."""
    from ikgen import elimination as E

    plan = _plan(KASSOW)
    robot = _robot(KASSOW)
    arr = next(st.elimination for st in plan.steps if st.method == "elimination").arrangement
    want = E.coefficient_matrices(robot, arr)
    monkeypatch.setattr(E, "MAX_POSE_QUANTITIES", 4)
    got = E.coefficient_matrices(robot, arr)
    assert len(got[2]) > 4 and got == want
