"""The general 6R path: the Raghavan-Roth equations, the kernel, the plan, the solver and its document."""

from __future__ import annotations

import dataclasses
import math
import os

import numpy as np
import pytest
import sympy as sp

from conftest import ARMS, ROOT, TEST_TIME_LIMIT, cached_plan
from ikgen import elimkernel as K
from ikgen.algebra import POSE_NAMES, Algebra
from ikgen.codegen.c_backend import emit_c
from ikgen.codegen.latex_backend import emit_markdown
from ikgen.codegen.python_backend import emit_python
from ikgen.elimination import (ARRANGEMENTS, _fk, _move, coefficient_matrices, numeric_rows, numeric_system,
                               solve_numeric)
from ikgen.kinematics import NumericFK
from ikgen.plan import Arrangement
from ikgen.robot import Joint, Robot, load_robot
from ikgen.symbolic import as_expr
from ikgen.verify import angle_diff, load_module, pose_errors, verify



def _plan_fk(robot) -> NumericFK:
    """The numeric FK of a robot whose lengths may be named parameters (a plan's robot)."""
    return NumericFK(robot, {p.name: float(p.value) for p in robot.parameters if p.value is not None})

def _path(name):
    return [p for p in ARMS if os.path.splitext(os.path.basename(p))[0] == name][0]


def _numeric(robot):
    rows, offsets = numeric_rows(robot, {p.name: float(p.value) for p in robot.parameters if p.value is not None})
    return rows, offsets


# ------------------------------------------------------------------------------------ the equations
def test_line_quantities_move_linearly():
    """_move (the 14 quantities after a rigid motion, without R^T R) equals the raw formulas."""
    rng = np.random.default_rng(4)
    q = rng.normal(size=4)
    w, x, y, z = q / np.linalg.norm(q)
    R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    t = rng.normal(size=3)
    p, l = rng.normal(size=3), rng.normal(size=3)

    def raw(p, l):
        pp, pl = p @ p, p @ l
        return np.concatenate([p, l, [pp, pl], np.cross(p, l), pp * l - 2 * pl * p])

    state = (list(p), list(l), p @ p, p @ l, list(np.cross(p, l)), list((p @ p) * l - 2 * (p @ l) * p))
    moved = _move(state, R.tolist(), list(t), list(R.T @ t), t @ t)
    flat = np.array(list(moved[0]) + list(moved[1]) + [moved[2], moved[3]] + list(moved[4]) + list(moved[5]), dtype=float)
    assert np.allclose(flat, raw(R @ p + t, R @ l), atol=1e-12)


@pytest.mark.parametrize("name", ["jaco", "random6r_mod", "armrobo"])
def test_symbolic_coefficients_equal_numeric_ones(name):
    """The SymPy coefficient matrices (linear in the pose quantities) equal a numeric fit of the loop, and the
    sampled configuration satisfies the 14 equations; for two arrangements (forward and reversed)."""
    robot = load_robot(_path(name))
    revolute = [j.revolute for j in robot.joints]
    valid = [a for a in ARRANGEMENTS if revolute[a.eliminated - 1] and revolute[a.univariate - 1]]
    arrangements = [next(a for a in valid if not a.reverse), next(a for a in valid if a.reverse)]
    rows, offsets = _numeric(robot)
    alg = Algebra(robot)
    rng = np.random.default_rng(9)
    q = rng.uniform(-2.0, 2.0, 6)
    T = _fk(robot, rows, offsets, q)
    for arr in arrangements:
        lhs, rhs, quantities = coefficient_matrices(robot, arr)
        subs = {sp.Symbol(n, real=True): float(T[i // 4, i % 4]) for i, n in enumerate(POSE_NAMES)}
        for cname, expr in alg.constants.items():
            subs[sp.Symbol(cname, real=True)] = float(sp.N(expr, 17))
        for qname, expr in quantities:
            subs[sp.Symbol(qname, real=True)] = float(expr.xreplace(subs))
        P, Q = numeric_system(robot, rows, offsets, T, arr)
        got_P = np.array([[float(as_expr(e).xreplace(subs)) for e in row] for row in lhs])
        got_Q = np.array([[float(as_expr(e).xreplace(subs)) for e in row] for row in rhs])
        assert np.allclose(got_P, P, atol=1e-10) and np.allclose(got_Q, Q, atol=1e-10)

        def mono(j):
            v = q[j - 1] + offsets[j - 1] if revolute[j - 1] else q[j - 1]
            return (1.0, math.cos(v), math.sin(v)) if revolute[j - 1] else (1.0, v, v * v)

        m3 = np.einsum("i,j,k->ijk", *(mono(j) for j in (arr.univariate,) + arr.others)).ravel()
        m2 = np.einsum("i,j->ij", *(mono(j) for j in arr.pair)).ravel()
        assert np.allclose(P @ m3, Q @ m2, atol=1e-10)


def test_kernel_finds_the_configuration():
    """A random 6R: every sampled configuration is among the kernel's solutions, at most 16 of them."""
    robot = load_robot(_path("random6r_std"))
    rows, offsets = _numeric(robot)
    arr = cached_plan(_path("random6r_std")).steps[0].elimination.arrangement
    rng = np.random.default_rng(2)
    counts = []
    for _ in range(60):
        q = rng.uniform(-math.pi, math.pi, 6)
        T = _fk(robot, rows, offsets, q)
        sols, _ = solve_numeric(robot, rows, offsets, T, arr)
        assert any(np.abs(angle_diff(robot, s, q)).max() < 1e-7 for s in sols)
        counts.append(len(sols))
    assert max(counts) <= 16


def test_sixteen_real_solutions(solver):
    """A pose of the CRX-like arm with 16 real solutions (found by sampling): the generated solver returns all
    16 distinct ones, and each reproduces the pose."""
    plan, module, params = solver(_path("crx10ia"))
    fk = _plan_fk(plan.robot)
    T = fk(np.array([0.16, -0.21, -1.66, 1.54, -2.3, -1.52]))
    Q = module.solve(T)
    assert len(Q) == 16
    assert all(max(pose_errors(fk(s), T, 1.0)) < 1e-9 for s in Q)
    gaps = [np.abs(angle_diff(plan.robot, Q[i], Q[k])).max() for i in range(16) for k in range(i)]
    assert min(gaps) > 1e-4


def test_multiple_root_gives_every_solution():
    """Round-angle configurations of Jaco have solutions that share the univariate angle (a double root of the
    determinant): the null space there gives one vector of monomial form per solution."""
    robot = load_robot(_path("jaco"))
    rows, offsets = _numeric(robot)
    arr = Arrangement(2, True)
    q = np.array([1.0, 0.0, 2.0, -1.0, 0.0, 0.0]) * math.pi / 2
    T = _fk(robot, rows, offsets, q)
    sols, _ = solve_numeric(robot, rows, offsets, T, arr)
    assert any(np.abs(angle_diff(robot, s, q)).max() < 1e-7 for s in sols)
    u = arr.univariate - 1
    shared = [s for s in sols if abs(math.remainder(s[u] - q[u], 2 * math.pi)) < 1e-7]
    assert len(shared) >= 2


# ------------------------------------------------------------------------------------ the plan
def test_jaco_plan_is_the_general_path():
    plan = cached_plan(_path("jaco"))
    assert plan.general and plan.max_solutions == 16
    first = plan.steps[0]
    assert first.method == "elimination" and first.elimination.degree == 8
    arr = first.elimination.arrangement
    assert set(first.joints) | {arr.eliminated} == set(range(1, 7))
    assert [st.joints for st in plan.steps[1:]] == [(arr.eliminated,)]  # the closing joint: a pattern step
    assert "closes the loop" in first.note and "degree 16" in first.note
    assert any("recovered" in verdict for _, verdict in first.elimination.trials)


def test_pieper_arms_keep_their_plans():
    plan = cached_plan([p for p in ARMS if p.endswith("irb140.yaml")][0])
    assert not plan.general and all(st.method != "elimination" for st in plan.steps)


@pytest.mark.parametrize("name", ["jaco", "random6r_std", "armrobo"])
def test_generated_solver_api(name, solver):
    plan, module, params = solver(_path(name))
    robot = plan.robot
    assert module.MAX_SOLUTIONS == plan.max_solutions == (8 if name == "armrobo" else 16)  # 5R1P: degree 8
    fk = _plan_fk(robot)
    rng = np.random.default_rng(5)
    Ts, qs = [], []
    for _ in range(6):
        q = np.array([rng.uniform(-3, 3) if j.revolute else rng.uniform(0.1, 0.5) for j in robot.joints])
        qs.append(q)
        Ts.append(fk(q))
    for q, T in zip(qs, Ts):
        Q, free = module.solve_ex(T, q_seed=q)[:2]
        assert len(Q) >= 1 and np.abs(angle_diff(robot, Q[0], q)).max() < 1e-7  # seed-nearest first
        assert free == [()] * len(Q)
        for s in Q:
            assert max(pose_errors(fk(s), T, module._LENGTH_SCALE)) < 1e-9
    Qb, counts = module.solve_batch(np.stack(Ts))
    for i, T in enumerate(Ts):
        assert np.allclose(Qb[i, :counts[i]], module.solve(T), atol=1e-12)
    assert module.solve(np.full((4, 4), np.nan)).shape == (0, 6)
    far = np.eye(4)
    far[0, 3] = 50.0
    assert module.solve(far).shape == (0, 6)


def test_joint_limits_apply_after_polishing(tmp_path):
    robot = cached_plan(_path("jaco")).robot  # (its lengths named, as the plan's constants expect)
    limited = dataclasses.replace(robot, joints=tuple(dataclasses.replace(j, limits=(-1.0, 1.0)) if j.index == 1 else j
                                                      for j in robot.joints))
    plan = dataclasses.replace(cached_plan(_path("jaco")), robot=limited)
    path = tmp_path / "jaco_limited_ik.py"
    path.write_text(emit_python(plan))
    module = load_module(str(path), "jaco_limited_ik")
    fk = _plan_fk(robot)
    T = fk(np.array([0.3, 0.5, 2.0, -1.0, 0.7, 0.2]))
    everything = module.solve(T, limits=False)
    within = module.solve(T)
    assert len(within) < len(everything)
    assert all(-1.0 - 1e-9 <= s[0] <= 1.0 + 1e-9 for s in within)


def test_cuspidal_near_double_root_keeps_both():
    """CRX-like (cuspidal) arm: next to a fold of the IK map two solutions lie close together; both are returned."""
    robot = load_robot(_path("crx10ia"))
    plan = cached_plan(_path("crx10ia"))
    rows, offsets = _numeric(robot)
    arr = plan.steps[0].elimination.arrangement
    fk = _plan_fk(robot)
    rng = np.random.default_rng(1)
    for _ in range(40):  # a singular configuration on a line through a random one
        q0 = rng.uniform(-3, 3, 6)
        v = rng.normal(size=6)
        dets = [np.linalg.det(_jacobian(fk, q0 + t * v)) for t in np.linspace(-0.5, 0.5, 41)]
        k = next((i for i in range(40) if dets[i] * dets[i + 1] < 0), None)
        if k is not None:
            break
    lo, hi = -0.5 + k * 0.025, -0.5 + (k + 1) * 0.025
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if np.linalg.det(_jacobian(fk, q0 + lo * v)) * np.linalg.det(_jacobian(fk, q0 + mid * v)) <= 0:
            hi = mid
        else:
            lo = mid
    qs = q0 + 0.5 * (lo + hi) * v
    _, _, Vt = np.linalg.svd(_jacobian(fk, qs))
    q1 = qs + 2e-3 * Vt[-1]  # just off the fold, along its null direction: a near-double root
    T = fk.dh(q1)
    sols, _ = solve_numeric(robot, rows, offsets, T, arr)
    near = [s for s in sols if np.abs(angle_diff(robot, s, q1)).max() < 0.05]
    assert any(np.abs(angle_diff(robot, s, q1)).max() < 1e-7 for s in near)
    assert len(near) == 2  # the sampled one and its neighbour across the fold


def _jacobian(fk, q, h=1e-6):
    J = np.zeros((6, 6))
    T0 = fk.dh(q)
    for i in range(6):
        dq = np.zeros(6)
        dq[i] = h
        T1 = fk.dh(q + dq)
        J[:3, i] = (T1[:3, 3] - T0[:3, 3]) / h
        W = (T1[:3, :3] @ T0[:3, :3].T - np.eye(3)) / h
        J[3:, i] = [W[2, 1], W[0, 2], W[1, 0]]
    return J


# ------------------------------------------------------------------------------------ other backends
def test_c_backend_prints_the_general_path():
    """(The generated C against the Python module: tests/test_c_general.py.)"""
    files = emit_c(cached_plan(_path("jaco")))
    assert "ikgen_rr_solve_(&jaco_ik_rr_plan_" in files["jaco_ik.c"]


def test_document_describes_the_elimination():
    text = emit_markdown(cached_plan(_path("jaco")))
    for words in ("general 6R elimination", "Why degree 16", "closes the loop", r"\pi_{0}", "Numeric check"):
        assert words in text


def test_generation_is_deterministic():
    path = _path("kawasaki_rs05l")
    from ikgen.pipeline import build_plan

    first = emit_python(cached_plan(path))
    second = emit_python(build_plan(load_robot(path)))
    assert first == second


def test_random_six_joint_tables_are_solved(tmp_path):
    """Random tables in both conventions (arbitrary twists, offsets): solved, recall >= 0.999, nothing wrong."""
    from ikgen.pipeline import build_plan, sample_params

    rng = np.random.default_rng(23)
    tmp_dir = str(tmp_path)
    for k, convention in enumerate(("standard", "modified")):
        joints = tuple(Joint(i + 1, "revolute", sp.Rational(round(rng.uniform(-0.5, 0.5), 3)),
                             sp.Rational(round(rng.uniform(-3.1, 3.1), 3)), sp.Rational(round(rng.uniform(-0.5, 0.5), 3)),
                             sp.Rational(round(rng.uniform(-3.1, 3.1), 3)), None) for i in range(6))
        robot = Robot(f"rand{k}", convention, (), joints, None, None, f"rand{k}.yaml")
        plan = build_plan(robot, time_limit=TEST_TIME_LIMIT)  # (the CLI's 120 s assumes a quiet core)
        assert plan.general
        path = os.path.join(tmp_dir, f"rand{k}_ik.py")
        with open(path, "w") as fh:
            fh.write(emit_python(plan))
        module = load_module(path, f"rand{k}_ik")
        report = verify(robot, module, n=1000, seed=k, params=sample_params(plan), n_special=100)
        assert report.wrong == 0 and report.special_wrong == 0, report.failures
        assert report.recalled >= 999, report.failures
        assert report.max_pos_err < 1e-8


def test_kernel_text_is_self_contained():
    text = K.source_text()
    assert text.startswith("# ----- ikgen general 6R kernel") and "def source_text" not in text
    namespace = {"np": np, "math": math, "_PI": math.pi, "_TWO_PI": 2 * math.pi}
    exec(compile(text, "kernel", "exec"), namespace)  # the copy in a generated module runs on its own
    assert callable(namespace["_rr_solve"]) and callable(namespace["_rr_finish"])


# ------------------------------------------------------------------------------------ the quartic
def test_general_positioning_arm_with_spherical_wrist_is_a_quartic(solver):
    """A general 3-axis arm with a spherical wrist: the quartic pattern, not the degree-16 path; 8 solutions."""
    plan, module, params = solver(_path("general3r_wrist"))
    assert not plan.general and plan.max_solutions == 8
    methods = [st.method for st in plan.steps]
    assert methods[0] == "quartic" and plan.steps[0].branches == 4
    assert any(eq.kind == "pair_squares" for eq in plan.steps[0].equations)
    fk = _plan_fk(plan.robot)
    rng = np.random.default_rng(8)
    counts = [len(module.solve(fk(rng.uniform(-3, 3, 6)))) for _ in range(60)]
    assert max(counts) == 8
    assert "ikgen_trig_roots2_(" in emit_c(plan)["general3r_wrist_ik.c"]
    assert "quartic in the tangent" in emit_markdown(plan)


# ------------------------------------------------------------------------------------ structure shortcuts
def test_an_arm_without_special_axis_pairs_goes_straight_to_the_general_path():
    """No two consecutive axes of a random 6R meet or are parallel: no pattern can decouple a joint, so the
    deriver skips the closed-form search (minutes on such tables) and derives the general path, which still
    recovers random configurations; an arm with such a pair (PUMA 560) is searched as before."""
    from ikgen.derive import Deriver

    robot = load_robot(_path("random6r_std"))
    messages = []
    plan = Deriver(robot, TEST_TIME_LIMIT, messages.append).derive()
    assert plan.steps[0].method == "elimination"
    assert any("no two consecutive axes meet or are parallel" in m for m in messages)
    assert not any("quartic" in m for m in messages)
    puma = Deriver(load_robot(os.path.join(ROOT, "examples", "puma560.yaml")), 5.0)
    assert puma.structure.special and puma.structure.rank == 6


def test_a_rank_deficient_arm_is_refused_in_one_line(tmp_path):
    """Axes 1-3 parallel and a spherical wrist: the wrist centre stays in a plane, the Jacobian has rank 5 at every
    configuration and every reachable pose has a self-motion. ikgen says so instead of blaming its elimination."""
    from ikgen.derive import derive
    from ikgen.errors import DerivationError

    path = tmp_path / "par3.yaml"
    path.write_text("name: par3wrist\nconvention: standard\njoints:\n"
                    "  - {type: revolute, a: 0.4, alpha: 0.0, d: 0.1, theta: 0.0}\n"
                    "  - {type: revolute, a: 0.3, alpha: 0.0, d: 0.0, theta: 0.0}\n"
                    "  - {type: revolute, a: 0.1, alpha: 1.5707963267948966, d: 0.0, theta: 0.0}\n"
                    "  - {type: revolute, a: 0.0, alpha: -1.5707963267948966, d: 0.35, theta: 0.0}\n"
                    "  - {type: revolute, a: 0.0, alpha: 1.5707963267948966, d: 0.0, theta: 0.0}\n"
                    "  - {type: revolute, a: 0.0, alpha: 0.0, d: 0.08, theta: 0.0}\n")
    with pytest.raises(DerivationError) as err:
        derive(load_robot(str(path)), TEST_TIME_LIMIT)
    text = str(err.value)
    assert "rank 5 < 6" in text and "q1/q2/q3" in text and "\n" not in text


LWA4P_MISSED = (-0.8975185929392122, -0.5842898381788184, -0.40428748398151715, 1.312162036885506, -3.1412171176648385,
                0.5512263812751286)


def test_a_determinant_with_clusters_of_roots_takes_them_as_eigenvalues():
    """Schunk LWA 4P (tests/data; its wrist is offset 5.263 mm along axis 5, so no closed form): det M of its best
    arrangement has clusters of roots at every pose, and with q5 4e-4 rad from pi the roots from the determinant's
    polynomial miss the configuration (its double root near pi comes out 0.04-0.4 rad off). The eigenvalues of M's
    linearization recover it, and every random configuration. `choose` takes them: no arrangement recovers every
    sampled configuration by the determinant (the arm was refused before)."""
    from ikgen.elimination import choose, numeric_values
    from ikgen.urdf import load_urdf

    robot = load_urdf(os.path.join(ROOT, "tests", "data", "schunk_lwa4p.urdf"))
    rows, offsets = numeric_rows(robot, numeric_values(Algebra(robot)))
    arr = [a for a in ARRANGEMENTS if a.eliminated == 2 and a.reverse][0]
    assert arr.univariate == 5

    def recalled(q, eig):
        sols, _ = solve_numeric(robot, rows, offsets, _fk(robot, rows, offsets, q), arr, eig=eig)
        return any(np.abs(angle_diff(robot, s[None], np.array(q)[None])).max() < 1e-6 for s in sols)

    assert not recalled(LWA4P_MISSED, False) and recalled(LWA4P_MISSED, True)
    rng = np.random.default_rng(5)
    assert all(recalled(rng.uniform(-math.pi, math.pi, 6), True) for _ in range(40))
    best = choose(robot, rows, offsets)[0]
    assert best.eig and best.recalled == best.samples and not best.fragile
    # the pencil's roots alone: the configuration's theta_5 (a double root: two solutions share it), where the
    # determinant's nearest root is 0.43 rad off
    P, Q = numeric_system(robot, rows, offsets, _fk(robot, rows, offsets, LWA4P_MISSED), arr)
    A = P.copy()
    A[:, 0] -= Q[:, 0]
    N = np.linalg.qr(Q[:, 1:], mode="complete")[0][:, 8:].T
    F = np.einsum("kuc,cd->ukd", (N @ A).reshape(6, 3, 9), K._RR_H)
    z = K._rr_pencil_roots(F)
    th5 = LWA4P_MISSED[4] + offsets[4]
    assert np.abs(np.angle(z * np.exp(-1j * th5))).min() < 1e-9
