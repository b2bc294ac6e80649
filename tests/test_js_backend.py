"""The JavaScript backend: `<name>_ik.js` run by node against the Python module and an outside FK.

- every example and every solvable test arm (all task types, prismatic joints, base/tool frames,
  modified DH, runtime parameters): on random, round-angle/singular and random rigid poses, solveEx gives
  the Python module's solutions in the same order (to 1e-9), the same free families and the same branch
  labels (a part of a label may differ only where the branch criterion is numerically undecided: its
  sign flips under 1e-9 perturbations of the solution), with and without joint limits, sorted by a seed,
  filtered by a configuration, from 4x4 poses, flat poses and the task's vector form;
- 0 wrong solutions and recall 1.0 through the independent `kinematics.NumericFK`;
- a URDF arm whose closed form is polished on the exact chain; a numeric (--numeric) plan; the Newton
  solver (solveNumericEx) of a closed-form module, step for step;
- the module loads as a browser script (globalThis.<name>_ik), passes `node --check`, and a code-tree
  node it does not know, or a runtime parameter named like a JavaScript reserved word, is a one-line error.
"""

from __future__ import annotations

import dataclasses
import math
import os
import re
import subprocess

import numpy as np
import pytest

import jsnode
from conftest import ARMS, EXAMPLES, ROOT, UNSOLVABLE, cached_plan
from ikgen.cli import main
from ikgen.codegen.js_backend import JSBackendError, emit_js
from ikgen.codegen.js_backend import unsupported as js_unsupported
from ikgen.codegen.python_backend import emit_python
from ikgen.kinematics import NumericFK
from ikgen.numeric import numeric_plan
from ikgen.pipeline import build_plan, outputs, sample_params
from ikgen.robot import load_robot
from ikgen.verify import RECALL_TOL, angle_diff, load_module, pose_errors, random_pose, sample_q, special_q, task_target

SOLVABLE = [p for p in EXAMPLES + ARMS if os.path.splitext(os.path.basename(p))[0] not in UNSOLVABLE]
MATCH_TOL = 1e-9  # JavaScript vs Python: the same solutions to this [rad] / [m]
N_RANDOM, N_ROUND, N_RIGID = 120, 60, 20


def _path(name: str) -> str:
    return next(p for p in EXAMPLES + ARMS if os.path.splitext(os.path.basename(p))[0] == name)


def _write(plan, out_dir: str, tag: str):
    """(Python module, path of the JS module) of a plan, written under out_dir/tag."""
    folder = os.path.join(out_dir, tag)
    os.makedirs(folder, exist_ok=True)
    for fname, text in outputs(plan, langs=("python", "js")).items():
        with open(os.path.join(folder, fname), "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
    name = plan.robot.name
    return load_module(os.path.join(folder, f"{name}_ik.py"), f"_js_{tag}_ik"), os.path.join(folder, f"{name}_ik.js")


@pytest.fixture(scope="module")
def out_dir(tmp_path_factory):
    return str(tmp_path_factory.mktemp("js"))


def _vector(task: str, T: np.ndarray):
    """The task's vector form of a pose (a 3x3 for rotation)."""
    if task == "position":
        return T[:3, 3].copy()
    if task == "position+direction":
        return np.r_[T[:3, 3], T[:3, 2]]
    if task == "planar":
        return np.array([T[0, 3], T[1, 3], math.atan2(T[1, 0], T[0, 0])])
    return T[:3, :3].copy()


def _undecided(module, q, part: int, params) -> set[str]:
    """The values part `part` of the Python label takes at q perturbed by 1e-9 (several: undecided)."""
    out = set()
    for seed in range(16):
        dq = np.random.default_rng(seed).normal(size=len(q)) * 1e-9
        out.add(module.branch_label(q + dq, **params).split(", ")[part])
    return out


def compare(robot, module, Q, free, labels, res, params, where, tol=MATCH_TOL) -> int:
    """Assert that node's solveEx result equals Python's (Q, free, labels); returns the label parts that
    differed where the branch criterion is undecided."""
    assert "error" not in res, (where, res)
    QJ = np.array(res["Q"], dtype=float).reshape(-1, robot.n)
    assert QJ.shape == Q.shape, (where, Q, QJ)
    if len(Q):
        assert np.abs(angle_diff(robot, QJ, Q)).max() <= tol, (where, Q, QJ)
    assert [tuple(f) for f in res["free"]] == [tuple(f) for f in free], where
    undecided = 0
    for q, a, b in zip(Q, labels, res["labels"]):
        pa, pb = a.split(", "), b.split(", ")
        assert len(pa) == len(pb), (where, a, b)
        for k, (x, y) in enumerate(zip(pa, pb)):
            if x != y:
                alternatives = _undecided(module, q, k, params)
                assert len(alternatives) > 1 or y in alternatives, (where, q, a, b)
                undecided += 1
    return undecided


def _configs(module) -> list[str]:
    letters = [(plus, minus) for _, _, plus, minus in module.BRANCHES if plus]
    return ["".join(p[0] for p in letters[:2]), "".join(p[1] for p in letters[:1])] if letters else []


def check_against_python(plan, module, js_path, seed: int = 5, n_random=N_RANDOM, n_round=N_ROUND, n_rigid=N_RIGID):
    """Run solveEx in node on random, round-angle and random rigid poses in several forms and compare
    each with the Python module; check every JS solution with NumericFK. Returns (label parts that differ
    where the criterion is undecided, which happens at round-angle poses only; recalled; random samples)."""
    robot, task = plan.robot, plan.task.kind
    params = sample_params(plan)
    values = {p.name: float(p.value) for p in robot.parameters if p.value is not None}
    fk = NumericFK(robot.exact or robot, {**values, **params})  # an FK outside the generated code
    scale = max(module._LENGTH_SCALE, 1e-9)
    rng = np.random.default_rng(seed)
    configs = _configs(module)
    cases = []  # (where, kind, q or None, T, variant, python (Q, free, labels), js call)
    for i in range(n_random + n_round + n_rigid):
        kind = "random" if i < n_random else "round" if i < n_random + n_round else "rigid"
        q = sample_q(robot, rng, scale) if kind == "random" else special_q(robot, rng, scale) if kind == "round" else None
        T = fk(q) if q is not None else task_target(plan.task, random_pose(rng, scale * robot.n))
        free = {}  # a redundant arm: its free joints at q's values (a rigid pose: at values in their ranges)
        if robot.n_free:
            free = dict(free=list(module.free_values(q)) if q is not None else
                        [float(rng.uniform(lo, hi)) for lo, hi in module.FREE_RANGES])
        variants = [("pose", T, dict(limits=False)), ("flat", T, dict(limits=False)), ("limits", T, {})]
        if i % 3 == 0:
            variants.append(("seed", T, dict(q_seed=sample_q(robot, rng, scale))))
        if configs and i % 5 == 0:
            variants.append(("config", T, dict(config=configs[i // 5 % len(configs)], limits=False)))
        if task != "pose":
            variants.append(("vector", _vector(task, T), dict(limits=False)))
        for tag, target, opts in variants:
            opts = {**opts, **free}
            py = module.solve_ex(target, **opts, **params)
            js_opts = {("qSeed" if k == "q_seed" else k): v for k, v in opts.items()}
            js_target = target.ravel() if tag == "flat" else target  # 16 numbers, row-major
            cases.append((f"{robot.name} #{i} {tag}", kind, q, T, tag, py, ("solveEx", [js_target, {**js_opts, **params}])))
    results = jsnode.run(js_path, [c[-1] for c in cases])
    # a URDF arm's solutions are Newton-polished to 1e-10 on the exact chain; at a singular configuration
    # Newton converges only linearly, and a solution is fixed only to about the square root of that along
    # the near-null direction (see verify._recall_tol): there both languages stop at different points
    gap = 0.0 if robot.snap is None else max(robot.snap.fk_position / max(robot.snap.length_scale, 1e-9),
                                              robot.snap.fk_rotation)
    singular_tol = max(MATCH_TOL, 10.0 * math.sqrt(gap))
    pose_tol = 1e-9 if robot.exact is not None else 1e-6
    undecided, recalled, samples, wrong = 0, 0, 0, []
    for (where, kind, q, T, tag, py, _), res in zip(cases, results):
        tol = singular_tol if kind != "random" and robot.exact is not None else MATCH_TOL
        differ = compare(robot, module, *py, res, params, where, tol)
        assert not differ or kind == "round", where  # undecided only at singular configurations
        undecided += differ
        if tag != "pose":
            continue
        QJ = np.array(res["Q"], dtype=float).reshape(-1, robot.n)
        for s in QJ:
            pe, re_ = pose_errors(fk(s), T, scale, task)
            if pe > pose_tol or re_ > pose_tol:
                wrong.append((where, s))
        if kind == "random":
            samples += 1
            free = res["free"]
            hit = False
            for s, fam in zip(QJ, free):
                d = np.abs(angle_diff(robot, s, q))
                d[[not j.revolute for j in robot.joints]] /= scale
                d[[j - 1 for j in fam]] = 0.0
                hit = hit or d.max() < RECALL_TOL
            recalled += hit
    assert not wrong, wrong[:3]
    return undecided, recalled, samples


def _certified(robot, module, fk, scale, s, B, T) -> bool:
    """Whether the solution s of target T is among the solutions B as far as certification fixes it: a polish
    that stops at residual r (<= 1e-9) fixes a solution only to about r / sigma_min(J) in the joints."""
    if not len(B):
        return False
    d = np.array([np.abs(angle_diff(robot, s, t)).max() for t in B])
    k = int(np.argmin(d))
    J = module.jacobian(s)
    J[:3] /= scale
    r = max(pose_errors(fk(s), T, scale)) + max(pose_errors(fk(B[k]), T, scale))
    return d[k] <= max(MATCH_TOL, 10.0 * r / max(np.linalg.svd(J)[1][-1], 1e-300))


def check_general_against_python(plan, module, js_path, seed: int = 5, n_random: int = 30, n_round: int = 15):
    """The general 6R path in node against the Python module; returns how the poses compared (a Counter).

    Random configurations (4x4, flat, with limits, with a seed): the same solutions in the same order to 1e-9,
    except where two solutions share the univariate angle (a double root of the determinant, structural on
    arms like the CRX): there the null space is 2-dimensional and the vector each implementation's SVD picks
    in it (rounding) decides the order, so the solutions are compared as sets, as far as certification fixes
    them (a polish stopped at residual 1e-9 by its 10-step limit, in either language). 0 wrong, recall >= 0.999.
    Round-angle configurations: often exactly singular (a free family, or an 8-fold root at Jaco's q5 = pi),
    where which points of the family either kernel returns is rounding: 0 wrong, and the generating
    configuration recovered as often as by Python.
    """
    from collections import Counter

    robot = plan.robot
    fk = NumericFK(robot, {p.name: float(p.value) for p in robot.parameters if p.value is not None})
    scale = module._LENGTH_SCALE
    u = plan.steps[0].elimination.arrangement.univariate - 1
    rng = np.random.default_rng(seed)
    cases = []
    for i in range(n_random + n_round):
        kind = "random" if i < n_random else "round"
        q = sample_q(robot, rng, scale) if kind == "random" else special_q(robot, rng, scale)
        T = fk(q)
        variants = [("pose", T, dict(limits=False))]
        if kind == "random":
            variants += [("flat", T, dict(limits=False)), ("limits", T, {})]
            if i % 3 == 0:
                variants.append(("seed", T, dict(q_seed=sample_q(robot, rng, scale))))
        for tag, target, opts in variants:
            py = module.solve_ex(target, **opts)
            js_opts = {("qSeed" if k == "q_seed" else k): v for k, v in opts.items()}
            cases.append((f"{robot.name} #{i} {tag}", kind, q, T, tag, py, ("solveEx", [target.ravel() if tag == "flat" else target, js_opts])))
    stats, recall, wrong = Counter(), Counter(), []
    for (where, kind, q, T, tag, (Q, free, labels), _), res in zip(cases, jsnode.run(js_path, [c[-1] for c in cases])):
        assert "error" not in res, (where, res)
        QJ = np.array(res["Q"], dtype=float).reshape(-1, robot.n)
        wrong += [(where, s) for s in QJ if max(pose_errors(fk(s), T, scale)) > 1e-8]  # certified to 1e-9
        assert res["free"] == [[]] * len(QJ)  # this path reports no free families
        if tag == "pose":
            for who, S in (("python", Q), ("js", QJ)):
                recall[kind, who] += any(np.abs(angle_diff(robot, s, q)).max() < RECALL_TOL for s in S)
        if QJ.shape == Q.shape and (not len(Q) or np.abs(angle_diff(robot, QJ, Q)).max() <= MATCH_TOL):
            assert res["labels"] == labels, where
            stats[kind, "same order"] += 1
            continue
        if kind == "round":
            stats[kind, "differ"] += 1
            continue
        both = list(Q) + list(QJ)
        double = any(abs(math.remainder(both[i][u] - both[k][u], 2 * math.pi)) < 2e-3 for i in range(len(both))
                     for k in range(i) if np.abs(angle_diff(robot, both[i], both[k])).max() > 1e-6)
        assert all(_certified(robot, module, fk, scale, s, QJ, T) for s in Q), (where, Q, QJ)
        assert all(_certified(robot, module, fk, scale, s, Q, T) for s in QJ), (where, Q, QJ)
        assert double or len(Q) != len(QJ), (where, Q, QJ)  # (a repeated solution: Python's polish left one twice)
        stats[kind, "same set"] += 1
    assert not wrong, wrong[:3]
    assert recall["random", "js"] >= 0.999 * n_random and recall["random", "js"] >= recall["random", "python"]
    assert recall["round", "js"] >= recall["round", "python"] - max(1, n_round // 10), recall
    return stats


def _write_js(plan, out_dir: str, tag: str) -> str:
    path = os.path.join(out_dir, f"{tag}_ik.js")
    with open(path, "w", encoding="utf-8", newline="\n") as fh:
        fh.write(emit_js(plan))
    return path


@pytest.mark.parametrize("path", SOLVABLE, ids=lambda p: os.path.basename(p))
def test_js_gives_the_python_solutions(path, out_dir, solver):
    plan = cached_plan(path)
    why = js_unsupported(plan)
    if why:  # (the general path with free joints): refused in one line, nothing half-written
        with pytest.raises(JSBackendError, match="^" + re.escape(f"{plan.robot.name}: {why}; generate it with --lang python,c") + "$"):
            emit_js(plan)
        return
    if plan.general:  # ~1 ms per pose and slow to print: the session's Python module, a few poses (many more
        # in test_js_general_path_on_many_poses)
        check_general_against_python(plan, solver(path)[1], _write_js(plan, out_dir, plan.robot.name), n_random=10, n_round=5)
        return
    module, js = _write(plan, out_dir, plan.robot.name)
    undecided, recalled, samples = check_against_python(plan, module, js)
    assert recalled == samples  # recall 1.0 on random configurations (>= 0.999)


# the sweep's paths each redundant arm's poses below take in the Python module (iiwa 14's free q5 is a
# wrist joint: without limits every value has solutions, so its sweep never needs Newton-Raphson)
FREE_PATHS = {"iiwa14": {"edge", "repair"}, "panda": {"edge", "repair", "newton"},
              "p8_gantry": {"edge", "repair", "newton"}}
NEAREST_TOL = 1e-7  # solveNearest vs solve_nearest [rad] / [m]; see the test


@pytest.mark.parametrize("name", sorted(FREE_PATHS))
def test_js_sweeps_and_tracks_free_joints_like_python(name, out_dir):
    """A redundant arm without free values: the sweep (default and coarse grids, with and without
    limits, whose coarse grids need the edge bisection, the limits repair and the Newton fallback) gives
    Python's solutions in the same order to 1e-9, with the same families and labels; solveNearest gives
    Python's solve_nearest. The nearest point of the self-motion is a minimum of the distance to the
    seed, flat to second order, so its free values are fixed only to about the square root of rounding:
    both pattern searches stop within NEAREST_TOL of each other, at distances equal to 1e-12."""
    plan = cached_plan(_path(name))
    module, js = _write(plan, out_dir, "free_" + name)
    robot = plan.robot
    paths = set()
    for fn, tag in (("_edge", "edge"), ("_repair", "repair"), ("solve_numeric", "newton")):
        def traced(*args, _fn=getattr(module, fn), _tag=tag, **kw):
            out = _fn(*args, **kw)
            if out is not None and len(out):  # a path taken that found solutions
                paths.add(_tag)
            return out
        setattr(module, fn, traced)
    rng = np.random.default_rng(3)
    calls, expected = [], []
    for i in range(60):
        q = sample_q(robot, rng, module._LENGTH_SCALE)
        T = module.fk(q)
        variants = [dict(samples=3), dict(samples=2, limits=False), dict(samples=2, q_seed=q + 0.1)]
        if i < 8:
            variants += [{}] + [dict(limits=False, config=c) for c in _configs(module)[i % 2:][:1]]
        for opts in variants:
            calls.append(("solveEx", [T, {("qSeed" if k == "q_seed" else k): v for k, v in opts.items()}]))
            expected.append(module.solve_ex(T, **opts))
        if i < 10:
            seed = q + rng.uniform(-0.2, 0.2, robot.n)
            for limits in (True, False):
                calls.append(("solveNearest", [T, seed, {"limits": limits}]))
                expected.append((module.solve_nearest(T, seed, limits=limits), seed))
    assert paths == FREE_PATHS[name]
    results = jsnode.run(js, calls)
    for (fn, args), want, got in zip(calls, expected, results):
        assert "error" not in got, (fn, got)
        if fn == "solveEx":
            compare(robot, module, *want, got, {}, f"{name} sweep {args[1]}")
            continue
        s, seed = want
        assert (got is None) == (s is None), args
        if s is not None:
            got = np.array(got)
            assert np.abs(angle_diff(robot, got, s)).max() <= NEAREST_TOL
            distance = [float(np.sum(angle_diff(robot, x, seed) ** 2)) for x in (got, s)]
            assert abs(distance[0] - distance[1]) <= 1e-12


def test_js_free_joint_api(out_dir):
    """FREE_JOINTS, N_FREE, FREE_RANGES, FREE_SAMPLES as in Python; wrong free values are one-line errors;
    an arm without free joints exports FREE_JOINTS = [] and refuses free values, as Python does."""
    plan = cached_plan(_path("panda"))
    module, js = _write(plan, out_dir, "api_panda")
    T = module.fk([0.2, -0.4, 0.3, -2.0, 0.4, 1.8, 0.5])
    script = ("const m = require(process.argv[1]); process.stdout.write(JSON.stringify([m.FREE_JOINTS, m.N_FREE, "
              "m.FREE_RANGES, m.FREE_SAMPLES, typeof m.solveNearest]))")
    out = subprocess.run([jsnode.node(), "-e", script, js], capture_output=True, text=True, check=True).stdout
    import json

    assert json.loads(out) == [[7], 1, [list(r) for r in module.FREE_RANGES], module.FREE_SAMPLES, "function"]
    got = jsnode.run(js, [("solve", [T, {"free": [0.1, 0.2]}]), ("solve", [T, {"free": 0.5}]),
                          ("solve", [T, {"free": [0.5]}]), ("solveNearest", [T, [0.0] * 3])])
    with pytest.raises(ValueError) as exc:
        module.solve(T, free=[0.1, 0.2])
    assert got[0] == {"error": "RangeError: free must hold 1 value(s), one per free input [q7]"}
    assert "free must hold 1 value(s), one per free input [q7]" in str(exc.value)
    assert got[1]["error"].startswith("TypeError: panda_ik: free must be an array")
    assert np.abs(np.array(got[2]) - module.solve(T, free=[0.5])).max() <= MATCH_TOL and len(got[2]) >= 1
    assert got[3] == {"error": "TypeError: panda_ik: q must hold 7 joint values"}
    plain = cached_plan(_path("puma560"))
    module, js = _write(plain, out_dir, "api_nofree_puma560")
    T = module.fk([0.1, -0.5, 0.9, 0.2, 0.7, -0.3])
    script = ("const m = require(process.argv[1]); process.stdout.write(JSON.stringify([m.FREE_JOINTS, m.N_FREE, "
              "'FREE_RANGES' in m, typeof m.solveNearest]))")
    out = subprocess.run([jsnode.node(), "-e", script, js], capture_output=True, text=True, check=True).stdout
    assert json.loads(out) == [[], 0, False, "undefined"] and module.FREE_JOINTS == ()
    got = jsnode.run(js, [("solve", [T, {"free": [0.1]}]), ("solve", [T, {"free": []}])])
    with pytest.raises(ValueError, match="this arm has no free joints"):
        module.solve(T, free=[0.1])
    assert got[0] == {"error": "RangeError: this arm has no free joints (N_FREE is 0)"}
    assert len(got[1]) == len(module.solve(T, free=[]))


@pytest.mark.parametrize("name,n_random,n_round", [("jaco", 200, 60), ("random6r_mod", 120, 40)])
def test_js_general_path_on_many_poses(name, n_random, n_round, out_dir, solver):
    """Jaco (special geometry: multiple roots at round angles) and a random modified-DH 6R: the general path's
    solutions, as in check_general_against_python, on a few hundred poses; on random configurations of these
    arms nearly always in the same order."""
    plan, module, _ = solver(_path(name))
    js = _write_js(plan, out_dir, "many_" + name)
    stats = check_general_against_python(plan, module, js, seed=11, n_random=n_random, n_round=n_round)
    assert stats["random", "same order"] >= 0.99 * (stats["random", "same order"] + stats["random", "same set"])


def test_js_on_a_urdf_arm_polishes_on_the_exact_chain(out_dir, tmp_path):
    """A UR5 URDF with every rpy rounded to 1.5708: the snapped closed form, then Newton on the exact chain."""
    from ikgen.urdf import load_urdf

    text = open(os.path.join(ROOT, "tests", "data", "ur5_ros_industrial.urdf"), encoding="utf-8").read()
    text = re.sub(r"1\.57079632[0-9]*", "1.5708", text)
    path = tmp_path / "ur5_rounded.urdf"
    path.write_text(text, encoding="utf-8")
    robot = load_urdf(str(path), base="base_link", tip="tool0", name="ur5_rounded")
    assert robot.exact is not None and robot.snap.max_angle > 1e-6
    plan = build_plan(robot)
    module, js = _write(plan, out_dir, "ur5_rounded")
    source = open(js, encoding="utf-8").read()
    assert "raw = _polish(raw, T, limits, null, _POLISH_TOL);" in source and '"shoulder_pan_joint"' in source
    undecided, recalled, samples = check_against_python(plan, module, js, seed=9, n_random=60, n_round=30, n_rigid=5)
    assert recalled == samples


def test_js_numeric_plan_and_newton_solver(out_dir):
    """jaco has no closed form: its numeric plan's multi-start solve(), and solveNumericEx from near
    guesses and from restarts, equal Python's (same q, same Newton steps, same starts)."""
    for name, plan in (("jaco", numeric_plan(load_robot(_path("jaco")))), ("puma560", cached_plan(_path("puma560"))),
                       ("stanford", cached_plan(_path("stanford")))):
        module, js = _write(plan, out_dir, "numeric_" + name)
        robot = plan.robot
        L = module._LENGTH_SCALE
        rng = np.random.default_rng(17)
        calls, expected = [], []
        for i in range(25):
            q = sample_q(robot, rng, L)
            T = module.fk(q)
            q0 = q + rng.uniform(-0.05, 0.05, robot.n)
            for opts in (dict(q0=q0, restarts=0), dict(seed=i), dict(q0=q0, limits=False, tol=1e-10)):
                calls.append(("solveNumericEx", [T, opts]))
                expected.append(module.solve_numeric_ex(T, **opts))
            if plan.numeric and i < 5:
                calls.append(("solve", [T, {}]))
                expected.append(module.solve(T))
        results = jsnode.run(js, calls)
        for (fn, args), want, got in zip(calls, expected, results):
            assert "error" not in got, got
            if fn == "solve":
                QJ = np.array(got, dtype=float).reshape(-1, robot.n)
                assert QJ.shape == want.shape and (not len(want) or np.abs(QJ - want).max() <= MATCH_TOL)
                continue
            q, steps, starts = want
            assert (got["q"] is None) == (q is None), (name, args)
            assert (got["steps"], got["starts"]) == (steps, starts), (name, args)
            if q is not None:
                assert np.abs(np.array(got["q"]) - q).max() <= MATCH_TOL


TASK_ARMS = [("position", "elbow3r"), ("position", "planar_2r_num"), ("position+direction", "lynx5"),
             ("planar", "planar_3r"), ("rotation", "wrist5")]


@pytest.mark.parametrize("task,name", TASK_ARMS, ids=[f"{t}-{n}" for t, n in TASK_ARMS])
def test_js_newton_reads_every_task_target(task, name, out_dir):
    """solveNumericEx from the task's vector forms (through _as_pose) equals Python's."""
    plan = numeric_plan(dataclasses.replace(load_robot(_path(name)), task=task))
    module, js = _write(plan, out_dir, f"task_{name}_{task.replace('+', '_')}")
    rng = np.random.default_rng(23)
    calls, expected = [], []
    for i in range(20):
        q = sample_q(plan.robot, rng, module._LENGTH_SCALE)
        T = module.fk(q)
        target = _vector(task, T) if i % 2 else T
        if task == "position" and plan.task.plane_z is not None and i % 4 == 1:
            target = target[:2]  # (x, y) of a planar arm
        calls.append(("solveNumericEx", [target, {"seed": i}]))
        expected.append(module.solve_numeric_ex(target, seed=i))
    for (fn, args), (q, steps, starts), got in zip(calls, expected, jsnode.run(js, calls)):
        assert "error" not in got, got
        assert (got["q"] is None) == (q is None) and (got["steps"], got["starts"]) == (steps, starts), args
        if q is not None:
            assert np.abs(np.array(got["q"]) - q).max() <= MATCH_TOL


def test_js_fk_jacobian_constants_and_labels(out_dir):
    plan = cached_plan(_path("puma560"))
    module, js = _write(plan, out_dir, "api_puma560")
    q = [0.1, -0.5, 0.9, 0.2, 0.7, -0.3]
    T = module.fk(q)
    got = jsnode.run(js, [("fk", [q]), ("jacobian", [q]), ("branchLabel", [q]), ("solve", [T, {"config": "rx"}]),
                          ("solve", [T, {"config": "ud"}]), ("solve", [[1, 2, 3], {}]), ("solve", [np.full(16, np.nan), {}]),
                          ("fk", [[0, 0]])])
    assert np.abs(np.array(got[0]) - T).max() <= 1e-15
    assert np.abs(np.array(got[1]) - module.jacobian(q)).max() <= 1e-15
    assert got[2] == module.branch_label(q) == "shoulder right, elbow down, wrist flip"
    with pytest.raises(ValueError) as exc:
        module.solve(T, config="rx")
    assert got[3] == {"error": f"RangeError: {exc.value}"}
    assert got[4] == {"error": "RangeError: config 'ud' asks for both branches of the elbow"}
    assert got[5]["error"].startswith("TypeError: puma560_ik: T must be a 4x4 pose")
    assert got[6] == []  # NaN: no solution, never an exception
    assert got[7]["error"] == "TypeError: puma560_ik: q must hold 6 joint values"
    consts = jsnode.run(js, [])  # a module that loads
    assert consts == []
    script = ("const m = require(process.argv[1]); process.stdout.write(JSON.stringify([m.N_JOINTS, m.MAX_SOLUTIONS, "
              "m.TASK, m.REVOLUTE, m.LIMITS, m.BRANCHES, m.CHECK_DEFAULT, m.JOINT_NAMES, m.NUMERIC]))")
    out = subprocess.run([jsnode.node(), "-e", script, js], capture_output=True, text=True, check=True).stdout
    import json

    n, k, task, rev, lim, branches, check, names, numeric = json.loads(out)
    assert (n, k, task, rev, check, names, numeric) == (6, 8, "pose", [True] * 6, module.CHECK_DEFAULT, [], False)
    assert lim == [list(l) if l else None for l in module.LIMITS]
    assert [tuple(b) for b in branches] == list(module.BRANCHES)


def test_js_runtime_parameters_are_options(out_dir):
    plan = cached_plan(_path("planar_2r"))
    module, js = _write(plan, out_dir, "params_planar_2r")
    assert module.RUNTIME_PARAMETERS == ("a1", "a2")
    q = [0.4, 0.9]
    T = module.fk(q, a1=0.7, a2=0.3)
    got = jsnode.run(js, [("solve", [T, {"a1": 0.7, "a2": 0.3}]), ("solve", [T, {"a1": 0.7}]),
                          ("fk", [q, {"a1": 0.7, "a2": 0.3}])])
    assert np.abs(np.array(got[0]) - module.solve(T, a1=0.7, a2=0.3)).max() <= MATCH_TOL
    assert got[1]["error"] == ("TypeError: planar_2r_ik: the runtime parameter a2 must be given as a finite number "
                               "(options.a2)")
    assert np.abs(np.array(got[2]) - T).max() <= 1e-15


def test_js_loads_as_a_browser_script_and_passes_node_check(out_dir):
    plan = cached_plan(_path("ur5"))
    _, js = _write(plan, out_dir, "browser_ur5")
    subprocess.run([jsnode.node(), "--check", js], check=True)
    script = ("const vm = require('vm'); const fs = require('fs'); const ctx = {}; vm.createContext(ctx);"
              "vm.runInContext(fs.readFileSync(process.argv[1], 'utf8'), ctx);"
              "const m = ctx.ur5_ik; const T = m.fk([0.1, -1, 1.2, 0.3, 0.5, 0.2]);"
              "process.stdout.write(String(typeof module) + ' ' + m.solve(T, {limits: false}).length + ' ' + Object.keys(ctx))")
    out = subprocess.run([jsnode.node(), "-e", script, js], capture_output=True, text=True, check=True).stdout
    assert out == "object 8 ur5_ik"


def test_js_output_is_deterministic():
    plan = cached_plan(_path("puma560"))
    first = emit_js(plan)
    assert first == emit_js(plan) == emit_js(build_plan(load_robot(_path("puma560"))))
    assert "/work" not in first and "\r" not in first


def test_an_unknown_code_tree_node_is_a_one_line_error(monkeypatch, tmp_path, capsys):
    """A code-tree node the JavaScript printer does not know fails loudly, in one line."""
    from ikgen.codegen import js_backend, tree

    class Builder(tree.TreeBuilder):
        def build(self):
            return [("mystery", [])] + super().build()

    monkeypatch.setattr(js_backend, "TreeBuilder", Builder)
    with pytest.raises(JSBackendError, match="code-tree node 'mystery' is not supported"):
        emit_js(cached_plan(_path("planar_2r")))
    code = main(["generate", _path("planar_3r"), "-o", str(tmp_path), "--lang", "js", "--no-verify", "-q"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 1 and len(err) == 1 and "code-tree node 'mystery' is not supported" in err[0]
    assert emit_python(cached_plan(_path("planar_2r")))  # the other backends are untouched


def test_a_parameter_named_like_a_javascript_word_is_refused(tmp_path, capsys):
    text = open(_path("planar_2r"), encoding="utf-8").read()
    assert "a1" in text
    path = tmp_path / "arm.yaml"
    path.write_text(re.sub(r"\ba1\b", "var", text), encoding="utf-8")
    code = main(["generate", str(path), "-o", str(tmp_path / "out"), "--lang", "js", "--no-verify", "-q"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 1 and len(err) == 1 and "parameters.var" in err[0] and "JavaScript" in err[0]


def test_generate_lang_js_writes_the_module(tmp_path, capsys):
    assert main(["generate", _path("planar_3r"), "-o", str(tmp_path), "--lang", "js", "-q", "--verify-n", "20"]) == 0
    assert sorted(os.listdir(tmp_path)) == ["planar_3r_ik.js"]
    assert main(["generate", _path("planar_3r"), "-o", str(tmp_path / "b"), "--lang", "js,rust", "-q"]) == 2
    assert "unknown language 'rust' (choose from python, c, js)" in capsys.readouterr().err


# ------------------------------------------------------------------ the numeric kernels (templates/js/elim.js.j2)
KERNEL_EXPORTS = ("_la_roots", "_la_eig", "_la_svd", "_la_qr", "_la_det", "_la_small_singular", "_la_null_space",
                  "_rr_solve", "_trig_roots2")


@pytest.fixture(scope="module")
def kernel_js(tmp_path_factory):
    """The kernel include rendered on its own, with its functions exported (it uses nothing else of a module)."""
    from ikgen.codegen.render import render

    path = tmp_path_factory.mktemp("kernel") / "elim.js"
    text = render("js/elim.js.j2", dict(polish=True, trig_roots=True))
    path.write_text(text + "\nmodule.exports = {" + ", ".join(KERNEL_EXPORTS) + "};\n", encoding="utf-8")
    return str(path)


def _flat(M):
    return np.asarray(M, dtype=float).ravel()


def test_js_polynomial_roots_and_eigenvalues_equal_numpy(kernel_js):
    """Roots of complex polynomials (numpy's roots: the companion matrix's eigenvalues) and eigenvalues of real
    matrices (numpy's eig): the same values in the same order, also with leading and trailing zero coefficients."""
    rng = np.random.default_rng(8)
    polys = [rng.normal(size=d + 1) + 1j * rng.normal(size=d + 1) for d in (1, 2, 3, 4, 4, 8, 12, 16) for _ in range(12)]
    for _ in range(12):  # like det M(theta): conjugate-symmetric coefficients, roots on and near the unit circle
        k = rng.normal(size=9) + 1j * rng.normal(size=9)
        k[0] = k[0].real
        polys.append(np.concatenate((np.conj(k[:0:-1]), k)))
    polys += [np.array([0, 0, 1 + 2j, 3, -1j, 0, 0]), np.array([0, 2.0, 0]), np.array([1.5 + 0j])]
    mats = [rng.normal(size=(n, n)) for n in (2, 3, 4, 4, 12) for _ in range(40)]
    mats += [np.diag([3.0, -1.0, 2.0]), np.array([[0.0, 1.0], [-1.0, 0.0]]), np.array([[2.0, 1e-9], [0.0, 2.0]])]
    calls = [("_la_roots", [p.real, p.imag]) for p in polys] + [("_la_eig", [_flat(M), len(M)]) for M in mats]
    out = jsnode.run(kernel_js, calls)
    for p, (re_, im_) in zip(polys, out[:len(polys)]):
        want = np.roots(p)
        got = np.array(re_, dtype=float) + 1j * np.array(im_, dtype=float)
        assert got.shape == want.shape and (not len(want) or np.abs(got - want).max() <= 1e-10 * max(1.0, np.abs(want).max())), (p, got, want)
    for M, res in zip(mats, out[len(polys):]):
        want = np.linalg.eig(M)[0]
        got = np.array(res[0], dtype=float) + 1j * np.array(res[1], dtype=float)
        assert np.abs(got - want).max() <= 1e-10 * max(1.0, np.abs(want).max()), (M, got, want)


def test_js_svd_qr_det_and_null_vectors_equal_numpy(kernel_js):
    rng = np.random.default_rng(9)
    square = [rng.normal(size=(12, 12)) for _ in range(10)]
    for rank in (11, 10, 9):  # rank-deficient ones: the null space the general path reads
        U, _ = np.linalg.qr(rng.normal(size=(12, 12)))
        V, _ = np.linalg.qr(rng.normal(size=(12, 12)))
        s = np.r_[np.sort(rng.uniform(0.5, 2.0, rank))[::-1], np.zeros(12 - rank)]
        square.append(U @ np.diag(s) @ V.T)
    near = []  # singular values on either side of the multiple-root threshold (1e-6 of the largest)
    for small in ((1e-13,), (1e-13, 3e-5), (1e-13, 3e-8), (1e-14, 1e-12, 1e-8), (1e-3,), (1e-13, 1.5e-6)):
        U, _ = np.linalg.qr(rng.normal(size=(12, 12)))
        V, _ = np.linalg.qr(rng.normal(size=(12, 12)))
        s = np.r_[np.sort(rng.uniform(0.5, 2.0, 12 - len(small)))[::-1], small]
        near.append(U @ np.diag(s) @ V.T)
    tall = rng.normal(size=(14, 8))
    calls = [("_la_svd", [_flat(M), 12, 12]) for M in square] + [("_la_det", [_flat(M), 12]) for M in square[:10]]
    calls += [("_la_small_singular", [_flat(M), 12, 1e-6]) for M in near]
    calls += [("_la_null_space", [_flat(M), 12, 1]) for M in near[:4] + square[10:]]
    calls += [("_la_null_space", [_flat(M), 12, 12 - rank]) for M, rank in zip(square[11:], (10, 9))]
    calls += [("_la_qr", [_flat(tall), 14, 8])]
    out = iter(jsnode.run(kernel_js, calls))
    for M in square:
        s, Vt = (np.array(x, dtype=float) for x in next(out)[:2])
        ws, wVt = np.linalg.svd(M)[1:]
        assert np.abs(s - ws).max() <= 1e-13 * ws[0]
        Vt = Vt.reshape(12, 12)
        assert np.abs(Vt @ Vt.T - np.eye(12)).max() <= 1e-13
        distinct = [k for k in range(12) if min(abs(ws[k] - ws[j]) for j in range(12) if j != k) > 1e-6]
        for k in distinct:  # a singular vector of a simple singular value is unique up to its sign
            assert min(np.abs(Vt[k] - wVt[k]).max(), np.abs(Vt[k] + wVt[k]).max()) <= 1e-9
        null = ws < 1e-12 * ws[0]
        assert np.abs(M @ Vt[null].T).max(initial=0.0) <= 1e-13  # the null space, whatever its basis
    for M in square[:10]:
        assert abs(next(out) - np.linalg.det(M)) <= 1e-12 * abs(np.linalg.det(M))
    undecided = 0
    for M in near:
        ws = np.linalg.svd(M)[1]
        close = np.any((ws > 0.5e-6 * ws[0]) & (ws < 2e-6 * ws[0]))  # then only an SVD decides: -1
        assert next(out) == (-1 if close else int(np.count_nonzero(ws < 1e-6 * ws[0])))
        undecided += close
    assert undecided == 1
    for M in near[:4] + square[10:]:
        v = next(out)
        ws, want = np.linalg.svd(M)[1:]
        if v is None:  # inverse iteration does not settle in a null space of several dimensions: an SVD decides
            assert ws[-2] < 1e-6 * ws[0]
            continue
        v = np.array(v[0], dtype=float)
        assert abs(np.linalg.norm(v) - 1.0) <= 1e-14 and np.linalg.norm(M @ v) <= 1e-13 * ws[0]
        if ws[-2] > 1e-6 * ws[0]:  # where the general path takes it (a simple root): the vector itself
            assert min(np.abs(v - want[-1]).max(), np.abs(v + want[-1]).max()) <= 1e-9
    for M, d in zip(square[11:], (2, 3)):  # block inverse iteration: a basis of numpy's null space
        B = np.array(next(out), dtype=float)
        N = np.linalg.svd(M)[2][12 - d:]
        assert B.shape == (d, 12) and np.abs(B @ B.T - np.eye(d)).max() <= 1e-14
        assert np.abs(B - (B @ N.T) @ N).max() <= 1e-12 and np.abs(M @ B.T).max() <= 1e-13
    Q, R = (np.array(x, dtype=float) for x in next(out))
    Q, R = Q.reshape(14, 14), R.reshape(8, 8)
    assert np.abs(Q @ Q.T - np.eye(14)).max() <= 1e-14 and np.abs(np.triu(R) - R).max() == 0.0
    assert np.abs(Q[:, :8] @ R - tall).max() <= 1e-14
    assert np.abs(Q[:, 8:].T @ tall).max() <= 1e-14  # the left null space the elimination uses
    assert np.allclose(np.abs(R), np.abs(np.linalg.qr(tall)[1]), atol=1e-13)


def test_js_kernel_equals_the_python_kernel(kernel_js):
    """_rr_solve on the Raghavan-Roth systems of random poses of a random 6R (two arrangements) and of a 5R1P
    arm gives the Python kernel's candidates, in its order: before polishing, to 1e-5 (a root near a double one
    is fixed only to about the square root of the rounding error) and most to 1e-9."""
    from ikgen import elimkernel as K
    from ikgen.elimination import _fk as elim_fk
    from ikgen.elimination import numeric_rows, numeric_system
    from ikgen.plan import Arrangement

    calls, want = [], []
    # (arm, arrangement, degree, samples): the degree its plan finds (8: a general 6R; 4: this 5R1P)
    for name, arr, degree, samples in (("random6r_std", Arrangement(1, False), 8, 17),
                                       ("random6r_std", Arrangement(2, True), 8, 17), ("armrobo", Arrangement(5, False), 4, 9)):
        robot = load_robot(_path(name))
        rows, offsets = numeric_rows(robot, {p.name: float(p.value) for p in robot.parameters if p.value is not None})
        joints = (arr.univariate,) + arr.others + arr.pair
        prismatic = [not robot.joints[j - 1].revolute for j in joints[1:]]
        rng = np.random.default_rng(4)
        for _ in range(25):
            q = np.array([rng.uniform(-3, 3) if j.revolute else rng.uniform(0.1, 0.5) for j in robot.joints])
            P, Q = numeric_system(robot, rows, offsets, elim_fk(robot, rows, offsets, q), arr)
            calls.append(("_rr_solve", [P.ravel(), Q.ravel(), degree, samples, prismatic]))
            want.append(K._rr_solve(P, Q, degree, samples, tuple(prismatic)))
    errors = []
    for got, w in zip(jsnode.run(kernel_js, calls), want):
        got = np.array(got, dtype=float).reshape(-1, 10)
        assert got.shape == w.shape and len(w) > 0
        errors += np.abs(got - w).max(axis=1).tolist()
    assert max(errors) <= 1e-5 and np.quantile(errors, 0.95) <= 1e-9
