"""URDF input (ikgen.urdf, `ikgen dh`, and every command with a .urdf file).

The oracle is yourdfpy's own forward kinematics (its scene graph), which shares nothing with ikgen's
chain walk or DH construction; the tables written by `ikgen dh` are checked through a small DH FK
written here. Real URDFs come from tests/data/ (sources and licences in tests/data/README.md);
synthetic ones are written by the tests.
"""

from __future__ import annotations

import math
import os
import re
import subprocess
import sys
from xml.sax.saxutils import quoteattr

import numpy as np
import pytest
import sympy as sp
import yourdfpy

from conftest import ROOT
from ikgen.cli import main
from ikgen.errors import RobotFileError, UsageError
from ikgen.kinematics import NumericFK
from ikgen.robot import load_any, load_robot
from ikgen.robotfile import dump_yaml
from ikgen.urdf import DEFAULT_SNAP, EXACT_SNAP, identifier, load_urdf, read_chain
from ikgen.verify import RECALL_TOL, load_module

DATA = os.path.join(ROOT, "tests", "data")
# file, base, tip: 6R arms (UR-type and spherical wrist) and 7R arms, each a real URDF
REAL = {
    "ur5_ros_industrial": ("base_link", "tool0"),
    "ur10_ros_industrial": ("world", "ee_link"),
    "ur5e_ros_industrial": ("base_link", "tool0"),
    "ur10e_ros_industrial": ("base_link_inertia", "flange"),
    "abb_irb2400": (None, None),
    "fanuc_lrmate200id": (None, None),
    "kuka_kr16": (None, None),
    "kuka_kr210l150": (None, None),
    "xarm6_pybullet": (None, None),
    "franka_panda_pybullet": ("panda_link0", "panda_hand"),
    "kuka_iiwa_pybullet": (None, None),
    "kinova_gen3_7dof": (None, None),
    "doosan_e0509": (None, None),
    "ufactory_lite6": (None, None),
    "ufactory_xarm7": (None, None),
    "schunk_lwa4p": (None, None),
    "realman_gen72": (None, None),
    "techman_tm5_900": (None, None),
    "galaxea_r1": ("left_arm_base_link", "left_arm_link6"),
}
EXACT_TOL = 1e-10  # exact model vs the URDF: rotation entries and positions [m]
TABLE_TOL = 1e-9  # the `ikgen dh` table vs the URDF


def _file(name: str) -> str:
    return os.path.join(DATA, name + ".urdf")


class Oracle:
    """yourdfpy's FK of one URDF: the pose of `tip` in `base` at the named joint positions."""

    def __init__(self, path: str):
        self.urdf = yourdfpy.URDF.load(path, build_scene_graph=True, load_meshes=False)

    def __call__(self, names, q, base: str, tip: str) -> np.ndarray:
        # trimesh's scene graph ignores an update within 1e-8 of the stored transform (a stale pose off
        # by up to ~1e-8): move every joint by 1 first, so the real update always lands.
        self.urdf.update_cfg({n: float(v) + 1.0 for n, v in zip(names, q)})
        self.urdf.update_cfg({n: float(v) for n, v in zip(names, q)})
        return self.urdf.get_transform(tip, base).copy()

    def frame(self, link: str, base: str) -> np.ndarray:
        return self.urdf.get_transform(link, base)


def _random_q(robot, rng) -> np.ndarray:
    return np.array([rng.uniform(*j.limits) if j.limits else rng.uniform(-math.pi, math.pi) if j.revolute
                     else rng.uniform(-0.5, 0.5) for j in robot.joints])


def dh_fk(rows, convention: str, base, tool, q) -> np.ndarray:
    """An independent DH FK: rows of (revolute, a, alpha, d, theta) floats."""
    T = np.array(base, dtype=float) if base is not None else np.eye(4)
    for (revolute, a, alpha, d, theta), v in zip(rows, q):
        th, dd = (theta + v, d) if revolute else (theta, d + v)
        ct, st, ca, sa = math.cos(th), math.sin(th), math.cos(alpha), math.sin(alpha)
        if convention == "standard":
            A = [[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, dd], [0, 0, 0, 1]]
        else:
            A = [[ct, -st, 0, a], [st * ca, ct * ca, -sa, -sa * dd], [st * sa, ct * sa, ca, ca * dd], [0, 0, 0, 1]]
        T = T @ np.array(A, dtype=float)
    return T @ (np.array(tool, dtype=float) if tool is not None else np.eye(4))


def _rows(robot):
    return [(j.revolute, float(j.a), float(j.alpha), float(j.d), float(j.theta)) for j in robot.joints]


def _worst(robot, oracle, rng, n=60, model=None) -> float:
    model = model or robot
    fk = NumericFK(model, {})
    worst = 0.0
    for _ in range(n):
        q = _random_q(robot, rng)
        worst = max(worst, float(np.abs(fk(q) - oracle(robot.joint_names, q, robot.base_link, robot.tip_link)).max()))
    return worst


# ------------------------------------------------------------------------------ real URDFs
@pytest.mark.parametrize("convention", ["standard", "modified"])
@pytest.mark.parametrize("name", sorted(REAL))
def test_exact_model_reproduces_the_urdf(name, convention):
    base, tip = REAL[name]
    robot = load_urdf(_file(name), base=base, tip=tip, convention=convention)
    oracle = Oracle(_file(name))
    exact = robot.exact or robot
    assert _worst(robot, oracle, np.random.default_rng(1), model=exact) < EXACT_TOL
    # the snapped model moves the pose by about what the report says, never more than the tolerance allows
    L = robot.snap.length_scale
    measured = _worst(robot, oracle, np.random.default_rng(2))
    assert measured <= 4 * max(robot.snap.fk_position, robot.snap.fk_rotation * L) + EXACT_TOL
    assert measured <= 100 * DEFAULT_SNAP * max(1.0, L)


@pytest.mark.parametrize("name", sorted(REAL))
def test_joint_values_are_urdf_positions_and_z_follows_the_urdf_axis(name):
    """z_i of the DH frame of joint i lies along the URDF axis (same sign) through the URDF joint, at any q."""
    base, tip = REAL[name]
    robot = load_urdf(_file(name), base=base, tip=tip)
    exact = robot.exact or robot
    urdf = yourdfpy.URDF.load(_file(name), build_scene_graph=True, load_meshes=False)
    fk = NumericFK(exact, {})
    rng = np.random.default_rng(3)
    for _ in range(5):
        q = _random_q(robot, rng)
        urdf.update_cfg({n: v + 1.0 for n, v in zip(robot.joint_names, q)})  # see Oracle.__call__
        urdf.update_cfg(dict(zip(robot.joint_names, q)))
        frames = fk.frames(q)
        for i, jname in enumerate(robot.joint_names):
            joint = urdf.joint_map[jname]
            T = urdf.get_transform(joint.child, robot.base_link)  # the child frame turns about the axis
            axis = T[:3, :3] @ (np.array(joint.axis) / np.linalg.norm(joint.axis))
            F = frames[i]  # standard DH: joint i+1 turns about z of frame i
            assert np.dot(F[:3, 2], axis) == pytest.approx(1.0, abs=1e-9)
            gap = T[:3, 3] - F[:3, 3]  # the URDF joint origin lies on the DH axis line
            assert np.linalg.norm(gap - np.dot(gap, axis) * axis) < 1e-9


@pytest.mark.parametrize("snap", [None, 1e-4])
@pytest.mark.parametrize("convention", ["standard", "modified"])
@pytest.mark.parametrize("name", sorted(REAL))
def test_dh_table_reproduces_the_urdf_through_an_independent_dh_fk(name, convention, snap, tmp_path, capsys):
    base, tip = REAL[name]
    out = tmp_path / "table.yaml"
    argv = ["dh", _file(name), "-o", str(out), "--convention", convention]
    argv += ["--base", base] if base else []
    argv += ["--tip", tip] if tip else []
    argv += ["--snap", str(snap)] if snap else []
    assert main(argv) == 0
    assert capsys.readouterr().out.strip() == str(out)
    text = out.read_text()
    table = load_robot(str(out))  # the documented format, read back by the YAML loader
    assert table.convention == convention
    ref = load_urdf(_file(name), base=base, tip=tip, convention=convention, snap=snap or 0.0)
    for jname in ref.joint_names:  # every row names its URDF joint
        assert f"# q{ref.joint_names.index(jname) + 1}: {jname}\n" in text
    oracle = Oracle(_file(name))
    rng = np.random.default_rng(4)
    tol = TABLE_TOL if snap is None else 4 * max(ref.snap.fk_position, ref.snap.fk_rotation * ref.snap.length_scale) + TABLE_TOL
    for _ in range(40):
        q = _random_q(table, rng)
        T = dh_fk(_rows(table), convention, table.base, table.tool, q)
        assert np.abs(T - oracle(ref.joint_names, q, ref.base_link, ref.tip_link)).max() < tol


def test_dh_output_is_deterministic_and_exact_where_exact(capsys):
    assert main(["dh", _file("abb_irb2400")]) == 0
    first = capsys.readouterr().out
    assert main(["dh", _file("abb_irb2400")]) == 0
    assert capsys.readouterr().out == first
    # the ABB's textbook table: a1 = 0.1, d1 = 0.615, a2 = 0.705, a3 = 0.135, d4 = 0.755, d6 = 0.085
    assert "{type: revolute, a: 0.1, alpha: -pi/2, d: 0.615, theta: 0, limits: [-3.1416, 3.1416]}  # q1: joint_1" in first
    assert "a: 0.705, alpha: 0, d: 0, theta: -pi/2" in first
    assert "a: 0, alpha: pi/2, d: 0.755" in first


def test_ur5_table_is_the_textbook_one():
    """Three parallel axes: a2, a3 along the normals, the shoulder/elbow offsets summed into d4."""
    robot = load_urdf(_file("ur5_ros_industrial"), tip="tool0")
    assert robot.snap.relations == ("intersecting", "parallel", "parallel", "intersecting", "intersecting")
    got = [(j.a, j.d) for j in robot.joints]
    expected = [("0", "0.089159"), ("0.425", "0"), ("0.39225", "0"), ("0", "0.10915"), ("0", "0.09465"), ("0", "0.0823")]
    assert got == [(sp.Rational(a), sp.Rational(d)) for a, d in expected]
    assert [j.alpha for j in robot.joints][1:3] == [0, 0]


def test_snapping_reports_what_it_changed():
    robot = load_urdf(_file("xarm6_pybullet"))  # rpy="-1.5708 0 0": 3.7e-6 rad from -pi/2
    report = robot.snap
    assert report.tolerance == DEFAULT_SNAP and robot.exact is not None
    assert 3e-6 < report.max_angle < 4e-6
    assert any("joint2 origin rpy -1.5708 0 0 -> -pi/2 0 0" in e for e in report.entries)
    assert 1e-7 < report.fk_position < 1e-4
    assert robot.joints[0].alpha == -sp.pi / 2 and robot.exact.joints[0].alpha == sp.Rational("-1.5708")
    unsnapped = load_urdf(_file("xarm6_pybullet"), snap=0)
    assert unsnapped.exact is None and unsnapped.joints == robot.exact.joints


def test_names_and_defaults():
    robot = load_urdf(_file("kinova_gen3_7dof"))
    assert robot.name == "GEN3_URDF_V12" and robot.base_link == "base_link" and robot.tip_link == "EndEffector_Link"
    assert robot.joint_names == tuple(f"Actuator{i}" for i in range(1, 8))
    assert robot.joints[0].limits is None and robot.joints[1].limits == (-2.41, 2.41)  # continuous: no limits
    assert load_urdf(_file("kinova_gen3_7dof"), name="gen3").name == "gen3"
    assert identifier("ur5e") == "ur5e" and identifier("my-robot 2") == "my_robot_2"
    assert identifier("3d arm") == "robot_3d_arm" and identifier("class") == "class_" and identifier("__") == "robot"


def test_yaml_files_refuse_urdf_options(capsys):
    yaml_file = os.path.join(ROOT, "examples", "puma560.yaml")
    with pytest.raises(UsageError, match="--tip applies to URDF files only"):
        load_any(yaml_file, tip="x")
    assert main(["fk", yaml_file, "0", "0", "0", "0", "0", "0", "--base", "b"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--base applies to URDF files only" in err[0]
    assert main(["dh", yaml_file]) == 2
    assert "not a .urdf file" in capsys.readouterr().err


def test_fk_command_prints_the_urdf_pose(capsys):
    q = [0.1, -0.4, 0.3, 0.2, -0.6, 0.5]
    assert main(["fk", _file("ur10_ros_industrial"), *map(str, q), "--base", "world", "--tip", "ee_link"]) == 0
    printed = np.array([[float(v) for v in line.strip(" []").split()] for line in capsys.readouterr().out.splitlines()])
    names = load_urdf(_file("ur10_ros_industrial"), tip="ee_link").joint_names
    expected = Oracle(_file("ur10_ros_industrial"))(names, q, "world", "ee_link")
    assert np.abs(printed - expected).max() < 1e-6  # printed with 6 decimals


def test_a_seven_joint_urdf_holds_a_free_joint_and_solves_urdf_joint_values(tmp_path):
    """The Panda URDF (7 joints for a pose): ikgen chooses the free joint, the closed form at the
    generating value of it recalls the configuration, and the sweep (free=None) solves every pose; all
    through yourdfpy's FK of the URDF itself."""
    path, base, tip = _file("franka_panda_pybullet"), "panda_link0", "panda_link8"
    out = tmp_path / "out"
    res = subprocess.run([sys.executable, "-m", "ikgen", "generate", path, "--tip", tip, "--lang", "python",
                          "-o", str(out), "--verify-n", "50"], capture_output=True, text=True, cwd=str(tmp_path))
    assert res.returncode == 0, res.stderr
    assert "free joints chosen: q7" in res.stderr
    module = load_module(str(out / "panda_ik.py"), "e2e_panda7_ik")
    robot = load_urdf(path, base=base, tip=tip)
    assert module.FREE_JOINTS == (7,) and module.JOINT_NAMES == robot.joint_names
    oracle = Oracle(path)
    rng = np.random.default_rng(8)
    n, recalled, wrong, swept = 300, 0, 0, 0
    for i in range(n):
        q = _random_q(robot, rng)
        T = oracle(robot.joint_names, q, base, tip)
        Q = module.solve(T, [q[6]])
        for s in Q:
            wrong += np.abs(oracle(robot.joint_names, s, base, tip) - T).max() > 1e-9
        recalled += any(np.abs(np.angle(np.exp(1j * (s - q)))).max() < RECALL_TOL for s in Q)
        if i < 20:
            S = module.solve(T)
            swept += len(S) > 0 and all(np.abs(oracle(robot.joint_names, s, base, tip) - T).max() < 1e-9 for s in S)
    assert wrong == 0 and recalled >= 0.999 * n and swept == 20


def test_robot_stays_plain_data():
    import dataclasses

    robot = load_urdf(_file("xarm6_pybullet"))
    renamed = dataclasses.replace(robot, name="other")
    assert renamed.exact == robot.exact and renamed.joint_names == robot.joint_names
    assert hash(dataclasses.replace(robot)) == hash(robot) and {robot: 1}[dataclasses.replace(robot)] == 1
    with pytest.raises(dataclasses.FrozenInstanceError):
        robot.name = "x"  # type: ignore[misc]
    with pytest.raises(ValueError, match="joint names"):
        dataclasses.replace(robot, joint_names=("a",))


# ---------------------------------------------------------------------------------- synthetic
def _origin(xyz, rpy) -> str:
    return f'<origin xyz="{" ".join(repr(float(v)) for v in xyz)}" rpy="{" ".join(repr(float(v)) for v in rpy)}"/>'


def write_chain(path, joints, name="synthetic", extra="") -> None:
    """joints: (name, type, xyz, rpy, axis, limits) from link0 on; the last child is `tip`."""
    links = [f'<link name="link{i}"/>' for i in range(len(joints))] + ['<link name="tip"/>']
    body = []
    for i, (jname, kind, xyz, rpy, axis, limits) in enumerate(joints):
        child = "tip" if i == len(joints) - 1 else f"link{i + 1}"
        parts = [f'<joint name={quoteattr(jname)} type="{kind}">', _origin(xyz, rpy),
                 f'<parent link="link{i}"/>', f'<child link="{child}"/>']
        if axis is not None:
            parts.append(f'<axis xyz="{" ".join(repr(float(v)) for v in axis)}"/>')
        if limits is not None:
            parts.append(f'<limit lower="{limits[0]}" upper="{limits[1]}" effort="1" velocity="1"/>')
        body.append("".join(parts) + "</joint>")
    path.write_text(f'<?xml version="1.0"?>\n<robot name="{name}">\n' + "\n".join(links + body) + extra + "\n</robot>\n")


def _random_chain(rng, n_actuated: int, prismatic: bool, fixed_between: bool):
    joints = [("mount", "fixed", rng.uniform(-0.3, 0.3, 3), rng.uniform(-3, 3, 3), None, None)]
    for k in range(n_actuated):
        kind = "prismatic" if prismatic and k in (1, 3) else ("continuous" if k == 2 else "revolute")
        axis = rng.normal(size=3) * rng.uniform(0.3, 3.0)  # unnormalised, any signs
        limits = None if kind == "continuous" else ((-0.4, 0.6) if kind == "prismatic" else (-2.5, 2.0))
        joints.append((f"j{k + 1}", kind, rng.uniform(-0.4, 0.4, 3), rng.uniform(-3, 3, 3), axis, limits))
        if fixed_between and k % 2 == 0:
            joints.append((f"fixed{k}", "fixed", rng.uniform(-0.2, 0.2, 3), rng.uniform(-3, 3, 3), None, None))
    joints.append(("tool", "fixed", rng.uniform(-0.2, 0.2, 3), rng.uniform(-3, 3, 3), None, None))
    return joints


def _normalised(joints):
    """The same chain with unit axes: the oracle's prismatic motion is q * axis, unnormalised."""
    return [(n, k, x, r, None if a is None else np.array(a) / np.linalg.norm(a), l) for n, k, x, r, a, l in joints]


@pytest.mark.parametrize("convention", ["standard", "modified"])
@pytest.mark.parametrize("seed", range(8))
def test_random_synthetic_chains(seed, convention, tmp_path):
    rng = np.random.default_rng(100 + seed)
    joints = _random_chain(rng, n_actuated=int(rng.integers(2, 8)), prismatic=seed % 2 == 1, fixed_between=seed % 3 != 0)
    path, oracle_path = tmp_path / "arm.urdf", tmp_path / "oracle.urdf"
    write_chain(path, joints)
    write_chain(oracle_path, _normalised(joints))
    robot = load_urdf(str(path), convention=convention, snap=0)
    assert robot.base_link == "link0" and robot.tip_link == "tip"
    assert robot.joint_names == tuple(j[0] for j in joints if j[1] != "fixed")
    assert [j.type for j in robot.joints] == ["prismatic" if j[1] == "prismatic" else "revolute"
                                               for j in joints if j[1] != "fixed"]
    assert _worst(robot, Oracle(str(oracle_path)), rng) < EXACT_TOL
    table = load_robot_text(dump_yaml(robot), tmp_path)
    oracle = Oracle(str(oracle_path))
    for _ in range(20):
        q = _random_q(robot, rng)
        T = dh_fk(_rows(table), convention, table.base, table.tool, q)
        assert np.abs(T - oracle(robot.joint_names, q, "link0", "tip")).max() < TABLE_TOL


def load_robot_text(text: str, tmp_path):
    f = tmp_path / "table.yaml"
    f.write_text(text)
    return load_robot(str(f))


Y, Z, X = (0, 1, 0), (0, 0, 1), (1, 0, 0)
SPECIAL = {
    # name: joints (xyz, rpy, axis, type), expected relations of consecutive axes
    "parallel_with_offset_along_axis": ([((0, 0, 0.3), (0, 0, 0), Z, "revolute"), ((0.1, 0.2, 0.05), (0, 0, 0), Y, "revolute"),
                                         ((0.4, 0.15, -0.1), (0, 0, 0), Y, "revolute")], ("skew", "parallel")),
    "antiparallel": ([((0, 0, 0.3), (0, 0, 0), Y, "revolute"), ((0.3, 0.1, 0), (0, 0, 0), (0, -2, 0), "revolute")], ("parallel",)),
    "coincident_cylindrical": ([((0, 0, 0.2), (0, 0, 0), Z, "revolute"), ((0, 0, 0.3), (0, 0, 0), Z, "prismatic"),
                                ((0, 0, 0.1), (0, 0, 0), X, "prismatic")], ("coincident", "intersecting")),
    "intersecting": ([((0, 0, 0.2), (0, 0, 0), Z, "revolute"), ((0, 0, 0.3), (0.3, 0, 0), X, "revolute"),
                      ((0.2, 0, 0), (0, 0, 0), (0, 1, 1), "revolute")], ("intersecting", "intersecting")),
    "skew_negative_axis": ([((0, 0, 0.2), (0, 0, 0), (0, 0, -1), "revolute"), ((0.1, 0.2, 0.3), (0, 0, 0), (-3, 0, 0), "revolute")],
                           ("skew",)),
}


@pytest.mark.parametrize("convention", ["standard", "modified"])
@pytest.mark.parametrize("case", sorted(SPECIAL))
def test_every_axis_relation(case, convention, tmp_path):
    spec, relations = SPECIAL[case]
    joints = [(f"j{i + 1}", kind, xyz, rpy, axis, (-1.0, 1.0)) for i, (xyz, rpy, axis, kind) in enumerate(spec)]
    joints.append(("flange", "fixed", (0.05, 0, 0.1), (0, 0.3, 0), None, None))
    write_chain(tmp_path / "arm.urdf", joints)
    write_chain(tmp_path / "oracle.urdf", _normalised(joints))
    robot = load_urdf(str(tmp_path / "arm.urdf"), convention=convention)
    assert robot.snap.relations == relations
    assert _worst(robot, Oracle(str(tmp_path / "oracle.urdf")), np.random.default_rng(5)) < EXACT_TOL
    std = load_urdf(str(tmp_path / "arm.urdf"))
    for i, rel in enumerate(relations):
        row = std.joints[i]
        if rel in ("parallel", "coincident"):
            assert row.d == 0 and row.alpha in (0, sp.pi)
        if rel in ("intersecting", "coincident"):
            assert row.a == 0
        if rel in ("skew", "parallel"):
            assert row.a > 0


def test_snapping_restores_exact_structure(tmp_path):
    """A UR-type chain rounded like real URDFs: the snapped table equals the unrounded one exactly."""
    h = 1.5708  # pi/2 rounded to 4 decimals
    def chain(r):
        return [("j1", "revolute", (0, 0, 0.089), (0, 0, 0), Z, (-3, 3)),
                ("j2", "revolute", (0, 0.135, 0), (0, r, 0), Y, (-3, 3)),
                ("j3", "revolute", (0, -0.12, 0.425), (0, 0, 0), (0, 0.99999, 0.00001), (-3, 3)),
                ("j4", "revolute", (0, 0, 0.392), (0, r, 0), Y, (-3, 3)),
                ("j5", "revolute", (0.00002, 0.093, 0), (0, 0, 0), Z, (-3, 3)),
                ("j6", "revolute", (0, 0, 0.0946), (0, 0, 0), Y, (-3, 3)),
                ("flange", "fixed", (0, 0.0823, 0), (0, 0, r), None, None)]
    write_chain(tmp_path / "rounded.urdf", chain(h))
    write_chain(tmp_path / "exact.urdf", [(n, k, x, r, a, l) if n not in ("j3", "j5") else
                                          (n, k, x, r, Y, l) if n == "j3" else (n, k, (0, 0.093, 0), r, a, l)
                                          for n, k, x, r, a, l in chain(math.pi / 2)])
    rounded = load_urdf(str(tmp_path / "rounded.urdf"))
    exact = load_urdf(str(tmp_path / "exact.urdf"))
    assert rounded.snap.relations == ("intersecting", "parallel", "parallel", "intersecting", "intersecting")
    assert [(j.a, j.alpha, j.d, j.theta) for j in rounded.joints] == [(j.a, j.alpha, j.d, j.theta) for j in exact.joints]
    assert rounded.exact is not None and rounded.snap.max_angle == pytest.approx(1e-5, rel=1e-3)  # the j3 axis
    assert any("j2 origin rpy 0 1.5708 0 -> 0 pi/2 0" in e for e in rounded.snap.entries)
    assert any("made intersecting" in e for e in rounded.snap.entries)  # the 2e-5 m offset of j5
    tight = load_urdf(str(tmp_path / "rounded.urdf"), snap=1e-6)  # too tight: the rounding stays
    assert [j.alpha for j in tight.joints] != [j.alpha for j in exact.joints]


def test_a_common_normal_far_away_keeps_every_digit_of_the_urdf():
    """The Lite 6 URDF writes joint 2 as rpy="1.5708 -1.5708 3.1416" and joint 3 as rpy="-3.1416 0 1.5708": axes
    7e-6 rad from parallel, 0.2 m apart, whose common normal lies 27 km away. Rounded to 1e-12, its twist moved
    the pose by 1e-8 m and every load failed the conversion check ("a bug in ikgen"); with every digit of
    the floats the exact model reproduces the URDF, and the snapped model makes the axes parallel."""
    robot = load_urdf(_file("ufactory_lite6"))
    assert robot.exact.joints[1].d > 1e4  # the far common normal, kept in the exact model
    assert _worst(robot, Oracle(_file("ufactory_lite6")), np.random.default_rng(5), model=robot.exact) < EXACT_TOL
    assert robot.snap.relations[1] == "parallel" and robot.joints[1].d == 0


def test_an_exact_model_within_the_check_but_not_at_noise_level_keeps_every_digit(tmp_path):
    """The UFACTORY 850 URDF writes joint 3 as rpy="-3.1416 0 -1.5708": axes 2 and 3 are 7e-6 rad from parallel.
    Rounded to 1e-12 its exact model missed the URDF by 1e-9 m, inside the conversion check (CHECK_TOL), so it was
    kept; the solvers polish onto that model, and their solutions missed the URDF's pose by 1.2e-9..2e-9 of the
    arm's length scale (every solution of 194 of 300 random poses). An exact model farther than EXACT_GAP from the
    URDF is rebuilt with every digit of the floats (2.5e-11 m here)."""
    from ikgen.pipeline import build_plan, outputs, write_outputs

    oracle = Oracle(_file("ufactory_850"))
    robot = load_urdf(_file("ufactory_850"))
    assert robot.exact is not None
    assert _worst(robot, oracle, np.random.default_rng(5), model=robot.exact) < 1e-10
    plan = build_plan(robot, time_limit=900.0)
    write_outputs(outputs(plan, ("python",)), str(tmp_path))
    module = load_module(str(tmp_path / "UF_ROBOT_ik.py"), "every_digit_uf850_ik")
    rng = np.random.default_rng(3)
    for _ in range(20):
        q = _random_q(robot, rng)
        T = oracle(robot.joint_names, q, robot.base_link, robot.tip_link)
        Q = module.solve(T)
        assert len(Q) and np.abs(np.remainder(Q - q + math.pi, 2 * math.pi) - math.pi).max(axis=1).min() < RECALL_TOL
        for s in Q:
            E = oracle(robot.joint_names, s, robot.base_link, robot.tip_link) - T
            assert max(np.abs(E[:3, :3]).max(), np.abs(E[:3, 3]).max() / module._LENGTH_SCALE) < 1e-9, (q, s)


@pytest.mark.parametrize("angle", [1e-9, 1e-7, 1e-5])
def test_nearly_parallel_axes(angle, tmp_path):
    """Without snapping the common normal lies far away, and the table still reproduces the URDF;
    with snapping the axes are made parallel (no single rpy is near the grid: the relation is snapped)."""
    joints = [("j1", "revolute", (0, 0, 0.3), (0, 0, 0), Z, (-3, 3)),
              ("j2", "revolute", (0, 0.1, 0.2), (math.pi / 2, 0, 0), Z, (-3, 3)),
              ("bracket", "fixed", (0.4, 0, 0), (0.3 + angle, 0, 0), None, None),  # off the pi/12 grid,
              ("j3", "revolute", (0, 0, 0.05), (-0.3, 0, 0), Z, (-3, 3)),  # so only the sum is nearly 0
              ("j4", "revolute", (0.3, 0, 0), (0, 0, 0), X, (-3, 3)),
              ("tool", "fixed", (0.1, 0, 0), (0, 0, 0), None, None)]
    write_chain(tmp_path / "arm.urdf", joints)
    oracle = Oracle(str(tmp_path / "arm.urdf"))
    exact = load_urdf(str(tmp_path / "arm.urdf"), snap=0)
    assert _worst(exact, oracle, np.random.default_rng(7)) < TABLE_TOL
    if angle > 1e-9:
        assert exact.snap.relations[1] == "skew" and not exact.snap.entries
    else:  # a common normal 1e9 arm lengths away loses the digits in doubles: parallel is nearer the URDF
        assert exact.snap.relations[1] == "parallel" and "nearly parallel" in exact.snap.summary()
    snapped = load_urdf(str(tmp_path / "arm.urdf"))
    assert snapped.snap.relations[1] == "parallel" and snapped.joints[1].d == 0  # row 2: axes 2 and 3
    assert snapped.snap.max_angle == pytest.approx(angle, rel=1e-3)
    assert any("made parallel" in e for e in snapped.snap.entries)


# ------------------------------------------------------------------------------------ bad input
BAD = {
    "malformed": ('<robot name="r"><link name="a"></robot>', [], "line"),
    "not-a-robot": ('<model name="r"/>', [], "starts with <robot>"),
    "missing-parent-link": ('<robot name="r"><link name="a"/><joint name="j" type="revolute"><parent link="zz"/>'
                            '<child link="a"/><axis xyz="0 0 1"/></joint></robot>', [], "joint j: its parent link 'zz' is not defined"),
    "joint-without-child": ('<robot name="r"><link name="a"/><joint name="j" type="revolute"><parent link="a"/></joint></robot>',
                            [], "joint j: needs <child"),
    "zero-axis": ('<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/>'
                  '<child link="b"/><axis xyz="0 0 0"/><limit lower="-1" upper="1"/></joint></robot>', [], "joint j.axis"),
    "limits-reversed": ('<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/>'
                        '<child link="b"/><axis xyz="0 0 1"/><limit lower="1" upper="-1"/></joint></robot>', [], "joint j.limit"),
    "floating": ('<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="floating"><parent link="a"/>'
                 '<child link="b"/></joint></robot>', [], "floating joint"),
    "planar": ('<robot name="r"><link name="a"/><link name="b"/><link name="c"/><joint name="p" type="planar"><parent link="a"/>'
               '<child link="b"/></joint><joint name="j" type="revolute"><parent link="b"/><child link="c"/>'
               '<axis xyz="0 0 1"/></joint></robot>', [], "planar joint"),
    "no-movable-joint": ('<robot name="r"><link name="a"/><link name="b"/><joint name="f" type="fixed"><parent link="a"/>'
                         '<child link="b"/></joint></robot>', [], "no movable joint"),
    "two-roots": ('<robot name="r"><link name="a"/><link name="b"/></robot>', [], "several root links: a, b"),
}


def _two_branches() -> str:
    return ('<robot name="r"><link name="a"/><link name="b"/><link name="c"/><link name="d"/>'
            '<joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>'
            '<joint name="j2" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 1 0"/></joint>'
            '<joint name="j3" type="prismatic"><parent link="b"/><child link="d"/><axis xyz="1 0 0"/>'
            '<mimic joint="j2"/><limit lower="0" upper="1"/></joint></robot>')


def _tool_frames(*frames: str) -> str:
    """A 2R arm whose last link carries the fixed frames `frames` (ROS-Industrial's flange and tool0 layout)."""
    fixed = "".join(f'<link name="{f}"/><joint name="to_{f}" type="fixed"><parent link="c"/><child link="{f}"/>'
                    f'<origin xyz="0.1 0 0" rpy="0 {0.5 * k} 0"/></joint>' for k, f in enumerate(frames))
    return ('<robot name="r"><link name="a"/><link name="b"/><link name="c"/>'
            '<joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>'
            '<limit lower="-3" upper="3"/></joint>'
            '<joint name="j2" type="revolute"><parent link="b"/><child link="c"/><origin xyz="0.4 0 0"/>'
            '<axis xyz="0 0 1"/><limit lower="-3" upper="3"/></joint>' + fixed + '</robot>')


def test_frames_fixed_to_the_last_link_take_tool0_by_default(tmp_path):
    path = tmp_path / "arm.urdf"
    path.write_text(_tool_frames("flange", "tool0"))
    assert read_chain(str(path)).tip_link == "tool0"
    assert read_chain(str(path), tip="flange").tip_link == "flange"
    assert [j.name for j in read_chain(str(path)).joints] == ["j1", "j2", "to_tool0"]
    path.write_text(_tool_frames("flange", "camera"))  # no tool0: the last moving link, where the frames part
    assert read_chain(str(path)).tip_link == "c"


def test_a_grippers_fingers_are_left_out_of_the_default_chain():
    chain = read_chain(_file("franka_panda_pybullet"))  # two coupled finger joints branch off panda_hand ...
    assert chain.tip_link == "panda_grasptarget"  # ... beside one fixed frame, the grasp target
    assert [j.name for j in chain.joints if j.type != "fixed"] == [f"panda_joint{k}" for k in range(1, 8)]
    chain = read_chain(_file("kinova_j2s6s300"))  # three fingers of two joints each, beside the end-effector frame
    assert chain.tip_link == "j2s6s300_end_effector"
    assert [j.name for j in chain.joints if j.type != "fixed"] == [f"j2s6s300_joint_{k}" for k in range(1, 7)]


BAD.update({
    "ambiguous-tip": (_two_branches().replace('<mimic joint="j2"/>', ''), [],
                      "several leaves end a chain of 2 movable joints: c, d; choose one with --tip"),
    "mimic-in-chain": (_two_branches(), ["--tip", "d"], "joint j3: mimics joint 'j2'"),
    "unknown-tip": (_two_branches(), ["--tip", "nowhere"], "--tip: no link named 'nowhere'"),
    "unknown-base": (_two_branches(), ["--base", "nowhere", "--tip", "c"], "--base: no link named 'nowhere'"),
    "no-chain": (_two_branches(), ["--base", "c", "--tip", "d"], "link 'd' is not below link 'c'"),
    "bad-name": (_two_branches(), ["--tip", "c", "--name", "9lives"], "--name: '9lives' is not an identifier"),
})


@pytest.mark.parametrize("case", sorted(BAD))
@pytest.mark.parametrize("command", ["dh", "generate"])
def test_bad_input_is_one_line_and_exit_2(case, command, tmp_path, capsys):
    text, options, needle = BAD[case]
    path = tmp_path / f"{case}.urdf"
    path.write_text(text)
    argv = [command, str(path), *options] + (["-o", str(tmp_path / "out"), "-q"] if command == "generate" else [])
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert err[0].startswith(f"ikgen: error: {path}: ") and needle in err[0], err[0]
    assert not (tmp_path / "out").exists()


def test_missing_file_and_bad_tolerance(tmp_path, capsys):
    assert main(["dh", str(tmp_path / "none.urdf")]) == 2
    assert "cannot read the file" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:
        main(["dh", _file("abb_irb2400"), "--snap", "0.5"])
    assert exc.value.code == 2
    with pytest.raises(RobotFileError, match="--snap"):
        load_urdf(_file("abb_irb2400"), snap=-1)


def test_without_the_extra_the_error_names_the_install_command(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "yourdfpy", None)  # import yourdfpy now raises ImportError
    assert main(["dh", _file("abb_irb2400")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "pip install 'ikgen[urdf]'" in err[0]


# ------------------------------------------------------------------------------ end to end
# The closed form is derived on the snapped model and every solution is polished on the exact chain,
# so solutions reproduce the URDF pose to 1e-9 whatever the rounding of the file. The last case rounds a
# UR5's rpy to 4 decimals (1.5708, 3.7e-6 rad from pi/2, as xArm and Kinova files do).
E2E = {  # name: (base, tip, robot name)
    "ur5_ros_industrial": ("base_link", "tool0", "ur5_urdf"),
    "ur5e_ros_industrial": ("base_link", "tool0", "ur5e"),
    "fanuc_lrmate200id": ("base_link", "tool0", "lrmate"),
    "kuka_kr210l150": ("base_link", "tool0", "kr210"),
    "ur5_rounded": ("base_link", "tool0", "ur5_rounded"),
    "doosan_e0509": ("base", "link6", "e0509"),
}


def _e2e_file(name: str, tmp_path) -> str:
    if name != "ur5_rounded":
        return _file(name)
    text = open(_file("ur5_ros_industrial"), encoding="utf-8").read()
    text = re.sub(r"1\.57079632[0-9]*", "1.5708", text)
    assert "1.5708" in text
    path = tmp_path / "ur5_rounded.urdf"
    path.write_text(text, encoding="utf-8")
    return str(path)


@pytest.mark.parametrize("name", sorted(E2E))
def test_generate_from_a_urdf_solves_urdf_joint_values(name, tmp_path):
    base, tip, rname = E2E[name]
    path = _e2e_file(name, tmp_path)
    out = tmp_path / "out"
    res = subprocess.run([sys.executable, "-m", "ikgen", "generate", path, "--base", base, "--tip", tip,
                          "--name", rname, "-o", str(out), "--verify-n", "50"],
                         capture_output=True, text=True, env=dict(os.environ), cwd=str(tmp_path))
    assert res.returncode == 0, res.stderr
    assert "URDF chain" in res.stderr
    module = load_module(str(out / f"{rname}_ik.py"), f"e2e_{rname}_ik")
    robot = load_urdf(path, base=base, tip=tip, name=rname)
    assert module.JOINT_NAMES == robot.joint_names and module.BASE_LINK == base and module.TIP_LINK == tip
    assert f"q1 = {robot.joint_names[0]}, q2 = {robot.joint_names[1]}" in module.__doc__
    if name == "ur5_rounded":
        assert robot.snap.max_angle > 1e-6  # the case polish is for
    oracle = Oracle(path)
    rng = np.random.default_rng(6)
    n, recalled, wrong = 1000, 0, 0
    for _ in range(n):
        q = _random_q(robot, rng)
        T = oracle(robot.joint_names, q, base, tip)
        Q = module.solve(T)
        for s in Q:
            wrong += np.abs(oracle(robot.joint_names, s, base, tip) - T).max() > 1e-9
        recalled += any(np.abs(np.angle(np.exp(1j * (s - q)))).max() < RECALL_TOL for s in Q)
    assert wrong == 0 and recalled >= 0.999 * n


def test_generated_c_names_the_urdf_joints(tmp_path):
    import shutil

    out = tmp_path / "out"
    assert main(["generate", _file("abb_irb2400"), "--name", "irb", "-o", str(out), "--no-verify", "-q",
                 "--lang", "c"]) == 0
    driver = tmp_path / "main.c"
    driver.write_text('#include <stdio.h>\n#include "irb_ik.h"\nint main(void) { int i;\n'
                      '    printf("%s %s\\n", IRB_IK_BASE_LINK, IRB_IK_TIP_LINK);\n'
                      '    for (i = 0; i <= IRB_IK_N_JOINTS; ++i) printf("%s\\n", irb_ik_joint_name(i) ? irb_ik_joint_name(i) : "(null)");\n'
                      '    return 0; }\n')
    cc = shutil.which("cc") or shutil.which("gcc")
    assert cc, "a C compiler is needed"
    exe = tmp_path / "names"
    subprocess.run([cc, "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-I", str(out), str(driver),
                    str(out / "irb_ik.c"), "-lm", "-o", str(exe)], check=True, capture_output=True)
    lines = subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout.splitlines()
    assert lines == ["base_link tool0", *(f"joint_{i}" for i in range(1, 7)), "(null)"]


def test_any_joint_name_is_safe_in_the_generated_code(tmp_path):
    """URDF names flow into Python, C and comments: quotes, backslashes, comment ends, trigraphs, UTF-8."""
    import shutil

    names = ['j"1', "j\\2 */ x", "j??=3 é"]
    joints = [(names[0], "revolute", (0, 0, 0.1), (0, 0, 0), Z, (-3, 3)),
              (names[1], "revolute", (0.4, 0, 0), (0, 0, 0), Z, (-3, 3)),
              (names[2], "revolute", (0.3, 0, 0), (0, 0, 0), Z, (-3, 3)),
              ("tool", "fixed", (0.2, 0, 0), (0, 0, 0), None, None)]
    write_chain(tmp_path / "planar.urdf", joints, name="planar arm")
    out = tmp_path / "out"
    assert main(["generate", str(tmp_path / "planar.urdf"), "-o", str(out), "-q", "--verify-n", "20"]) == 0
    module = load_module(str(out / "planar_arm_ik.py"), "names_planar_arm_ik")
    assert module.JOINT_NAMES == tuple(names) and module.BASE_LINK == "link0" and module.TIP_LINK == "tip"
    assert "q1 = j?1" in module.__doc__
    q = np.array([0.3, -0.7, 1.1])
    assert any(np.allclose(s, q) for s in module.solve(module.fk(q)))
    driver = tmp_path / "main.c"
    driver.write_text('#include <stdio.h>\n#include "planar_arm_ik.h"\nint main(void) { int i;\n'
                      '    for (i = 0; i < PLANAR_ARM_IK_N_JOINTS; ++i) printf("%s\\n", planar_arm_ik_joint_name(i));\n'
                      '    return 0; }\n')
    cc = shutil.which("cc") or shutil.which("gcc")
    exe = tmp_path / "names"
    subprocess.run([cc, "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-I", str(out), str(driver),
                    str(out / "planar_arm_ik.c"), "-lm", "-o", str(exe)], check=True, capture_output=True)
    printed = subprocess.run([str(exe)], check=True, capture_output=True).stdout.decode("utf-8").splitlines()
    assert printed == names


def test_exact_snap_constant_is_documented():
    text = open(os.path.join(ROOT, "README.md"), encoding="utf-8").read()
    assert DEFAULT_SNAP == 1e-4 and "(default **1e-4**" in text
    assert "## URDF input" in text and "ikgen dh" in text and "JOINT_NAMES" in text
    assert EXACT_SNAP < DEFAULT_SNAP


def test_a_snapped_seven_joint_urdf_polishes_with_the_free_joint_held(tmp_path):
    """A calibrated iiwa: joint 4's twist 4e-5 rad off (snapped to the iiwa's structure, with its closed form).
    The polish onto the exact chain must keep the free joint at the value asked for: with every joint moving,
    Newton moved it by ~1e-4 and the generating configuration was recalled for few poses. Recall >= 0.999 and
    0 wrong through yourdfpy's FK of the calibrated URDF, in Python and C."""
    import ikgen
    from ikgen.pipeline import build_plan, outputs, write_outputs

    text = open(_file("kuka_iiwa_pybullet"), encoding="utf-8").read()
    assert text.count('<origin rpy="1.57079632679 0 0" xyz="0 0 0.2155"/>') == 2
    text = text.replace('<origin rpy="1.57079632679 0 0" xyz="0 0 0.2155"/>',
                        '<origin rpy="1.57083632679 0 0" xyz="0 0 0.2155"/>', 1)
    path = tmp_path / "iiwa_calibrated.urdf"
    path.write_text(text, encoding="utf-8")
    robot = load_urdf(str(path))
    assert robot.snap.changed and robot.n == 7
    plan = build_plan(robot, time_limit=900.0)
    assert plan.robot.free and not plan.general
    out = tmp_path / "out"
    write_outputs(outputs(plan, ("python", "c")), str(out))
    module = load_module(str(out / f"{robot.name}_ik.py"), "calibrated_iiwa_ik")
    native = ikgen.load(str(out))
    oracle = Oracle(str(path))
    base, tip = robot.base_link, robot.tip_link
    k = np.array(plan.robot.free) - 1
    rng = np.random.default_rng(3)
    n, recalled, wrong = 200, {"python": 0, "c": 0}, 0
    for _ in range(n):
        q = _random_q(robot, rng)
        T = oracle(robot.joint_names, q, base, tip)
        for lang, solver in (("python", module), ("c", native)):
            Q = solver.solve(T, list(q[k]))
            wrong += sum(np.abs(oracle(robot.joint_names, s, base, tip) - T).max() > 1e-9 for s in Q)
            recalled[lang] += any(np.abs(np.angle(np.exp(1j * (s - q)))).max() < RECALL_TOL for s in Q)
            assert all(np.allclose(s[k], q[k], atol=1e-12) for s in Q)  # held where asked
    assert wrong == 0 and min(recalled.values()) >= 0.999 * n, recalled


def test_a_general_arm_is_derived_on_its_unsnapped_model(tmp_path):
    """xArm6's URDF snaps (1.5708 -> pi/2) but has no closed form either way: the general path is derived on the
    unsnapped model, whose FK is the URDF's, so its solutions need no polish (and none is printed), and only on it."""
    from ikgen.codegen.python_backend import emit_python
    from ikgen.pipeline import build_plan

    robot = load_urdf(_file("xarm6_pybullet"))
    assert robot.snap.changed and robot.exact is not None
    messages = []
    plan = build_plan(robot, time_limit=900.0, progress=messages.append)
    assert plan.general and plan.robot.exact is None and plan.robot.snap is None
    assert plan.robot.joint_names == robot.joint_names
    assert any("the general path on the URDF's unsnapped model" in m for m in messages)
    # derived once, on the unsnapped model (not first on the snapped one as well)
    assert sum("deriving the general 6R elimination" in m for m in messages) == 1
    source = emit_python(plan)
    assert "raw = _polish(raw, T, limits, None, _POLISH_TOL" not in source
    path = tmp_path / "unsnapped_xarm6_ik.py"
    path.write_text(source, encoding="utf-8")
    module = load_module(str(path), "unsnapped_xarm6_ik")
    oracle = Oracle(_file("xarm6_pybullet"))
    rng = np.random.default_rng(4)
    recalled, n = 0, 100
    for _ in range(n):
        q = _random_q(robot, rng)
        T = oracle(robot.joint_names, q, robot.base_link, robot.tip_link)
        Q = module.solve(T)
        assert all(np.abs(oracle(robot.joint_names, s, robot.base_link, robot.tip_link) - T).max() < 1e-9 for s in Q)
        recalled += any(np.abs(np.angle(np.exp(1j * (s - q)))).max() < RECALL_TOL for s in Q)
    assert recalled == n


def test_a_snapped_singular_case_holds_every_tried_value(tmp_path):
    """Doosan's E0509 URDF writes its twists as rpy combinations of 1.5708: the snapped model's wrist is exactly
    singular at q5 = 0, the URDF's only nearly so. There the exact chain's solution lies somewhere along the
    snapped model's free family, and the polish reaches it only from a held value near it: the singular case
    holds its free joint at each of its first values (0, ±π/2, π; not only the first that gives a candidate). Before, 5 % of the
    round-angle configurations were lost and `ikgen generate` refused the arm."""
    from ikgen.pipeline import build_plan, outputs, write_outputs
    from ikgen.verify import verify

    import ikgen

    robot = load_urdf(_file("doosan_e0509"))
    assert robot.snap.changed
    plan = build_plan(robot, time_limit=900.0)
    assert not plan.general and plan.robot.exact is not None
    write_outputs(outputs(plan, ("python", "c")), str(tmp_path))
    module = load_module(str(tmp_path / "e0509_ik.py"), "snapped_e0509_ik")
    report = verify(plan.robot, module, n=300, seed=2, n_special=300)
    assert report.wrong == 0 and report.special_wrong == 0 and report.recalled == report.samples, report.failures
    assert report.special_recalled == report.special_samples, report.failures

    class Native:  # the generated C through ikgen.load, as verify() reads a module
        _LENGTH_SCALE, FREE_JOINTS, TASK = module._LENGTH_SCALE, (), "pose"
        solve_ex = staticmethod(ikgen.load(str(tmp_path)).solve_ex)

    # The C returns at most MAX_SOLUTIONS (8): where Newton stops anywhere along a nearly free family, its
    # near-duplicates (1e-5 to 1e-2 apart) filled them and the C recovered 88 % of these configurations
    # (Python, without a cap, 100 % among 13 solutions per pose). Polished solutions whose midpoint reproduces
    # the pose too are one (the closer kept): 8 per pose in both.
    report = verify(plan.robot, Native, n=300, seed=2, n_special=300)
    assert report.wrong == 0 and report.special_wrong == 0 and report.recalled == report.samples, report.failures
    assert report.special_recalled >= 0.99 * report.special_samples, report.failures


def test_a_polished_plan_judges_the_joint_limits_after_the_polish(tmp_path):
    """The xArm 7 URDF limits q6 to [-1.69297, pi] exactly, and writes its twists as 1.5708. At the round-angle
    configuration below (q2 = 0 puts axes 1 and 3 in line: a singular pose) the snapped model's candidate had
    q6 = -pi - 1e-7, one turn past the limit, and was dropped before Newton brought it to pi - 7e-7 on the
    exact chain: solve() returned nothing for a pose of a configuration within the limits, in Python and C."""
    from ikgen.pipeline import build_plan, outputs, write_outputs

    import ikgen

    robot = load_urdf(_file("ufactory_xarm7"))
    plan = build_plan(robot, time_limit=900.0)
    assert plan.robot.exact is not None and plan.robot.free == (7,)
    write_outputs(outputs(plan, ("python", "c")), str(tmp_path))
    module = load_module(str(tmp_path / "UF_ROBOT_ik.py"), "limits_after_polish_xarm7_ik")
    native = ikgen.load(str(tmp_path))
    oracle = Oracle(_file("ufactory_xarm7"))
    q = np.array([-math.pi / 2, 0.0, math.pi / 2, 0.0, -math.pi / 2, math.pi, math.pi / 2])
    T = oracle(robot.joint_names, q, robot.base_link, robot.tip_link)
    for solver in (module, native):
        Q, fams = solver.solve_ex(T, free=[q[6]])[:2]
        assert len(Q), solver
        for sol, fam in zip(Q, fams):
            assert np.abs(oracle(robot.joint_names, sol, robot.base_link, robot.tip_link) - T).max() < 1e-9
            assert all(lo - 1e-12 <= v <= hi + 1e-12 for v, (lo, hi) in zip(sol, (j.limits for j in robot.joints)))
        gaps = []
        for sol, fam in zip(Q, fams):
            d = np.abs((np.asarray(sol) - q + math.pi) % (2 * math.pi) - math.pi)
            d[[j - 1 for j in fam]] = 0.0
            gaps.append(d.max())
        assert min(gaps) < RECALL_TOL, (solver, Q, fams)


def test_a_polished_plan_is_accepted_by_the_round_angle_rule_of_a_closed_form():
    """generate's check of a URDF plan polished on its exact chain asks recall >= 0.999 on random configurations and,
    as for a closed form, every round-angle pose answered and >= 95 % of those configurations recalled (it asked
    99 %). Han's Elfin 10L misses one round-angle configuration of 50 (straight up, elbow straight, wrist singular:
    valid solutions 4e-6 rad from it) and was refused: nothing was written."""
    from ikgen.codegen.python_backend import emit_python
    from ikgen.pipeline import build_plan, quick_verify
    from ikgen.verify import Report

    full = dict(samples=200, recalled=200, special_samples=50)
    assert Report(**full, special_recalled=48).ok_polished
    assert not Report(**full, special_recalled=47).ok_polished  # below 95 %
    assert not Report(**full, special_recalled=49, special_empty=1).ok_polished  # a pose without a valid solution
    assert not Report(**{**full, "recalled": 199}, special_recalled=50).ok_polished  # random recall below 0.999
    assert not Report(**full, special_recalled=50, special_wrong=1).ok_polished
    robot = load_urdf(_file("hans_elfin10_l"))
    plan = build_plan(robot, time_limit=900.0)
    assert plan.robot.exact is not None and not plan.general
    warnings = []
    quick_verify(plan, emit_python(plan), 200, warn=warnings.append)  # raised VerificationError before
    assert all("round-angle configurations not among the solutions" in w for w in warnings)


def test_a_closed_form_value_within_1e9_past_a_limit_lies_on_it(tmp_path):
    """The Unitree Z1 limits q2 to [0, 2.967] and q3 to [-2.880, 0], so round-angle configurations lie on its
    limits; its URDF is exact (no snapping, no polish). At a singular wrist (q5 = 0) the closed form gave q2 =
    -1.4e-12, and the limit test (1e-12) dropped the only solution within the limits: 34 of 100 round-angle poses
    got none. A value within CLIP_ON (1e-9) past a limit is put on it, in Python, its numpy batch, C and
    JavaScript."""
    import jsnode
    from ikgen.pipeline import build_plan, outputs, write_outputs

    import ikgen

    robot = load_urdf(_file("unitree_z1"))
    assert robot.exact is None
    plan = build_plan(robot, time_limit=900.0)
    write_outputs(outputs(plan, ("python", "c", "js")), str(tmp_path))
    module = load_module(str(tmp_path / "z1_description_ik.py"), "on_limit_z1_ik")
    oracle = Oracle(_file("unitree_z1"))
    limits = [j.limits for j in robot.joints]
    configs = [[0.0, 0.0, -math.pi / 2, 0.0, 0.0, -math.pi / 2], [math.pi / 2, 0.0, -math.pi / 2, 0.0, 0.0, math.pi / 2],
               [0.0, math.pi / 2, 0.0, 0.0, 0.0, 0.0]]
    Ts = [oracle(robot.joint_names, np.array(q), robot.base_link, robot.tip_link) for q in configs]
    js = jsnode.run(str(tmp_path / "z1_description_ik.js"), [("solve", [T]) for T in Ts])
    Qb, counts = module.solve_batch(np.array(Ts))
    for i, (q, T) in enumerate(zip(configs, Ts)):
        answers = [module.solve(T), ikgen.load(str(tmp_path)).solve(T), np.array(js[i]).reshape(-1, robot.n),
                   Qb[i, :counts[i]]]
        for Q in answers:
            assert len(Q), (q, Q)
            for sol in Q:
                E = oracle(robot.joint_names, sol, robot.base_link, robot.tip_link) - T
                assert np.abs(E).max() < 1e-9, (q, sol)
                assert all(lo <= v <= hi for v, (lo, hi) in zip(sol, limits)), (q, sol)
            assert np.abs((np.asarray(Q) - q + math.pi) % (2 * math.pi) - math.pi).max(axis=1).min() < RECALL_TOL, (q, Q)


def test_a_polished_solution_within_1e9_past_a_limit_lies_on_it(tmp_path):
    """The Galaxea R1's left arm limits q2 to [0, 3.2289] and q3 to [-3.3161, 0], so round-angle configurations lie
    on its limits. Newton polishes to 1e-10 and left q2 a few 1e-11 below 0; the limit test (1e-12) dropped the
    only solution and the pose got none (`ikgen generate` refused the arm: round-angle 40/50). A converged value
    within 1e-9 past a limit is put on it, in Python and C."""
    from ikgen.pipeline import build_plan, outputs, write_outputs

    import ikgen

    base, tip = REAL["galaxea_r1"]
    robot = load_urdf(_file("galaxea_r1"), base=base, tip=tip)
    plan = build_plan(robot, time_limit=900.0)
    assert plan.robot.exact is not None and not plan.general
    write_outputs(outputs(plan, ("python", "c")), str(tmp_path))
    module = load_module(str(tmp_path / "r1_v2_1_0_ik.py"), "limit_clamp_r1_ik")
    oracle = Oracle(_file("galaxea_r1"))
    q = np.array([0.0, 0.0, -math.pi / 2, 0.0, -math.pi / 2, math.pi / 2])
    T = oracle(robot.joint_names, q, robot.base_link, robot.tip_link)
    for solver in (module, ikgen.load(str(tmp_path))):
        Q = solver.solve(T)
        assert len(Q), solver
        for sol in Q:
            assert np.abs(oracle(robot.joint_names, sol, robot.base_link, robot.tip_link) - T).max() < 1e-9
            assert all(lo <= v <= hi for v, (lo, hi) in zip(sol, (j.limits for j in robot.joints)))
        assert min(np.abs((np.asarray(Q) - q + math.pi) % (2 * math.pi) - math.pi).max(axis=1)) < RECALL_TOL, (solver, Q)


def test_a_configuration_on_a_limit_at_a_singular_pose_keeps_its_solution(tmp_path):
    """The I2RT YAM limits q2 to [-8.9e-16, 3.665] and q3 to [0, 3.1416], so round-angle configurations lie on
    those limits, and q5 = +-pi/2 puts the wrist on a free family (q2, q3, q4, q6). There Newton stops anywhere
    along the family, and the polished solution came back 1e-9..1e-6 below the limit: with limits on, 17 of 300
    round-angle poses got no solution at all, and `ikgen generate` refused the arm (round-angle 47/50). A solution
    that close past a limit is put on it, the joint held there and the others polished again: in Python, C and
    JavaScript every such pose gets solutions within the limits that reproduce it (yourdfpy) and recall it."""
    from ikgen.pipeline import build_plan, outputs, write_outputs

    import ikgen
    from jsnode import run as run_js

    robot = load_urdf(_file("i2rt_yam"))
    plan = build_plan(robot, time_limit=900.0)
    assert plan.robot.exact is not None and not plan.general
    write_outputs(outputs(plan, ("python", "c", "js")), str(tmp_path))
    module = load_module(str(tmp_path / "yam_ik.py"), "limit_family_yam_ik")
    oracle = Oracle(_file("i2rt_yam"))
    h = math.pi / 2
    qs = np.array([[0, 0, 0, 0, -h, -h], [-h, h, 0, 0, h, h], [0, 0, h, h, h, -h], [-h, 0, h, h, -h, -h],
                   [0, h, 0, 0, -h, -h], [-h, math.pi, 0, h, h, h]])
    Ts = [oracle(robot.joint_names, q, robot.base_link, robot.tip_link) for q in qs]
    js = run_js(str(tmp_path / "yam_ik.js"), [("solveEx", [T.tolist()]) for T in Ts])
    limits = [j.limits for j in robot.joints]
    for q, T, (Q_js, fam_js) in zip(qs, Ts, [(r["Q"], r["free"]) for r in js]):
        for name, (Q, fams) in (("py", module.solve_ex(T)[:2]), ("c", ikgen.load(str(tmp_path)).solve_ex(T)[:2]),
                                ("js", (np.array(Q_js).reshape(-1, 6), fam_js))):
            assert len(Q), (name, q)
            gaps = []
            for sol, fam in zip(Q, fams):
                assert np.abs(oracle(robot.joint_names, sol, robot.base_link, robot.tip_link) - T).max() < 1e-9
                assert all(lo <= v <= hi for v, (lo, hi) in zip(sol, limits)), (name, q, sol)
                d = np.abs((np.asarray(sol) - q + math.pi) % (2 * math.pi) - math.pi)
                d[[j - 1 for j in fam]] = 0.0
                gaps.append(d.max())
            assert min(gaps) < 1e-3, (name, q, Q, fams)


def test_both_elbows_near_a_reach_boundary_of_a_snapped_urdf(tmp_path):
    """The TM5-900 URDF writes its twists rounded (snapped: the FK moves by 4e-7). 1.2 mrad from the straight
    elbow the exact pose lies inside the elbow's reach where the snapped one lies just outside, within the guard's
    slack: the clamped discriminant gave one double root, which Newton polished onto one elbow only. A polished
    plan takes sqrt(|disc|) there: both seeds, both elbows (the generating configuration was missed)."""
    from ikgen.pipeline import build_plan, outputs, write_outputs

    robot = load_urdf(_file("techman_tm5_900"))
    assert robot.snap.changed
    plan = build_plan(robot, time_limit=900.0)
    assert plan.robot.exact is not None
    write_outputs(outputs(plan, ("python",)), str(tmp_path))
    module = load_module(str(tmp_path / f"{robot.name}_ik.py"), "tm5_both_elbows_ik")
    oracle = Oracle(_file("techman_tm5_900"))
    q = np.array([0.9403328399962128, -1.268056231287028, -0.0012017645413018307, -0.4783519824382325,
                  0.05265376273003186, -0.15931418686483045])
    T = oracle(robot.joint_names, q, robot.base_link, robot.tip_link)
    Q = module.solve(T, limits=False)
    assert all(np.abs(oracle(robot.joint_names, s, robot.base_link, robot.tip_link) - T).max() < 1e-9 for s in Q)
    assert any(np.abs(np.angle(np.exp(1j * (s - q)))).max() < RECALL_TOL for s in Q), Q
    near = [s for s in Q if abs(s[0] - q[0]) < 1e-3 and abs(s[2]) < 0.01]  # this shoulder, the two elbows
    assert len(near) >= 2 and min(s[2] for s in near) < 0 < max(s[2] for s in near), Q


def test_verify_accepts_a_polished_urdf_plan_as_generate_does(capsys):
    """`ikgen verify` judges a URDF arm polished onto its exact chain as `ikgen generate` does (recall >= 0.999
    random, >= 0.99 round-angle, 0 wrong), and says so; before, it required every configuration and failed
    arms that generate had accepted."""
    from ikgen.cli import main

    assert main(["verify", _file("doosan_e0509"), "--n", "200", "-q"]) == 0
    out = capsys.readouterr().out
    assert "OK (polished onto the URDF's exact chain: no wrong solution, recall >= 0.999 random" in out


def _solved_everywhere(plan, out, qs, free=(), md=False):
    """Write the plan's Python, C and JavaScript solvers into out (a new directory named after the URDF of
    tests/data) and solve the URDF pose of every configuration in qs with each (the free joints, 1-based, at the
    configuration's values): ({language: [solutions per pose]}, the poses by yourdfpy's FK)."""
    import ikgen
    import jsnode
    from ikgen.pipeline import outputs

    robot = plan.robot
    out.mkdir()
    for fname, text in outputs(plan, langs=("python", "c", "js"), md=md).items():
        (out / fname).write_text(text, encoding="utf-8")
    name = robot.name
    module = load_module(str(out / f"{name}_ik.py"), f"everywhere_{out.name}_ik")
    native = ikgen.load(str(out))
    oracle = Oracle(_file(out.name))
    poses = [oracle(robot.joint_names, q, robot.base_link, robot.tip_link) for q in qs]
    held = [tuple(float(q[j - 1]) for j in free) for q in qs]
    kw = [dict(free=f) if free else {} for f in held]
    calls = [("solve", [T, {"free": list(f)}] if free else [T]) for T, f in zip(poses, held)]
    found = {"python": [module.solve(T, **k) for T, k in zip(poses, kw)],
             "c": [native.solve(T, **k) for T, k in zip(poses, kw)],
             "js": [np.array(Q, dtype=float).reshape(-1, robot.n) for Q in jsnode.run(str(out / f"{name}_ik.js"), calls)]}
    return found, poses


def _recalled(q, Q) -> bool:
    return any(np.abs(np.angle(np.exp(1j * (np.asarray(s) - np.asarray(q))))).max() < RECALL_TOL for s in Q)


@pytest.mark.parametrize("name,tip", [("schunk_lwa4p", None), ("galaxea_a1", "arm_seg6")])
def test_a_general_arm_whose_determinant_fails_takes_its_roots_as_eigenvalues(name, tip, tmp_path):
    """Two real arms whose determinant's roots lose configurations: the Schunk LWA 4P (wrist offset 5.263 mm along
    axis 5: no arrangement recovered every sampled configuration, and `ikgen generate` refused the arm) and the
    Galaxea A1 (wrist 0.23 mm from spherical: the determinant recovered the sampled ones only from up to 0.24 rad
    off before polishing, and its solver recalled 0.994-0.995 of random configurations). Both take the roots as
    eigenvalues of M's linearization; Python, C and JavaScript then recall every random configuration within the
    limits, and nothing they return misses the URDF's pose (yourdfpy's FK)."""
    from ikgen.pipeline import build_plan

    robot = load_urdf(_file(name), tip=tip)
    plan = build_plan(robot, time_limit=900.0)
    elim = [s.elimination for s in plan.steps if s.elimination is not None]
    assert plan.general and len(elim) == 1 and elim[0].eig
    rng = np.random.default_rng(8)
    qs = [_random_q(robot, rng) for _ in range(150)]
    found, poses = _solved_everywhere(plan, tmp_path / name, qs, md=True)
    assert "companion matrix" in (tmp_path / name / f"{plan.robot.name}_ik.md").read_text(encoding="utf-8")
    fk = NumericFK(robot.exact, {})
    for lang, sols in found.items():
        wrong = sum(np.abs(fk(s) - T).max() > 1e-9 for T, Q in zip(poses, sols) for s in Q)
        recalled = sum(_recalled(q, Q) for q, Q in zip(qs, sols))
        assert wrong == 0 and recalled == len(qs), (lang, wrong, recalled)


GEN72_NEAR_SINGULAR = (
    # q4 2.7e-3 rad from the elbow angle where q5 is free (-0.0747): nothing within the limits was returned
    (-2.3162202309310587, 0.23288826003912932, 1.5994343173328622, -0.07197242801488501, -1.4587954439351147,
     1.7546131150343152, 1.3202206974417385),
    # three solutions were returned, none of them this configuration
    (0.8181910640716881, -1.148593740679135, -2.3625811230626947, -0.20297521190229872, 1.5393900389385933,
     -0.6726875357502762, 0.8166279764069744),
)


def test_a_snapped_urdf_near_a_singular_configuration_keeps_the_regular_branch(tmp_path):
    """RealMan GEN72 (7R, q7 free; rpy written 1.5708): the closed form solves the snapped model, whose error
    (FK gap ~1e-5) it amplifies near a singular configuration, and a regular branch failed a reach guard there
    (docs/findings/urdf_sweep.md F4; 2 of 1000 random configurations lost). A candidate the polish moves by more
    than 1e-3 marks such a pose, and the relaxed retry's candidates join those found: Python, C and JavaScript
    return both configurations. The C compiles strictly (the snapped base and tool frames, which the exact
    chain's FK does not read, are not written)."""
    from ikgen.pipeline import build_plan

    robot = load_urdf(_file("realman_gen72"))
    assert robot.exact is not None
    plan = build_plan(robot, time_limit=900.0)
    assert plan.robot.free == (7,)
    found, poses = _solved_everywhere(plan, tmp_path / "realman_gen72", GEN72_NEAR_SINGULAR, free=(7,))
    subprocess.run(["cc", "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic", "-c",
                    str(tmp_path / "realman_gen72" / f"{plan.robot.name}_ik.c"), "-o", str(tmp_path / "gen72.o")],
                   check=True)
    oracle = Oracle(_file("realman_gen72"))
    for lang, sols in found.items():
        for q, T, Q in zip(GEN72_NEAR_SINGULAR, poses, sols):
            assert all(np.abs(oracle(robot.joint_names, s, robot.base_link, robot.tip_link) - T).max() < 1e-9 for s in Q)
            assert _recalled(q, Q), (lang, q)


def test_a_snapped_urdf_at_a_double_singularity_answers_in_every_language(tmp_path):
    """Techman TM12 (UR-like, rpy rounded) with the arm straight up, the elbow straight and the wrist at its
    singularity: the snapped model's two candidates polish on the exact chain only slowly (the error stays level
    for a dozen Newton steps, then falls), and C gave up on both where Python kept one: no solution at all. The
    polish no longer stops on a stall (Python, C and JavaScript)."""
    from ikgen.pipeline import build_plan

    robot = load_urdf(_file("techman_tm12"))
    assert robot.exact is not None
    plan = build_plan(robot, time_limit=900.0)
    h = math.pi / 2
    qs = [(2 * h, h, 0.0, 0.0, 2 * h, h), (0.0, h, 0.0, 0.0, 2 * h, 0.0), (h, h, 0.0, 0.0, 2 * h, -h), (2 * h, h, 0.0, 0.0, 0.0, h)]
    found, poses = _solved_everywhere(plan, tmp_path / "techman_tm12", qs)
    oracle = Oracle(_file("techman_tm12"))
    for lang, sols in found.items():
        for q, T, Q in zip(qs, poses, sols):
            good = [s for s in Q if np.abs(oracle(robot.joint_names, s, robot.base_link, robot.tip_link) - T).max() < 1e-9]
            assert len(good) == len(Q) and good, (lang, q, len(Q))


SAWYER_TWIN = (1.8156037572828438, -0.749364319928469, -0.8949489912257285, 0.03497406950395199, -1.8218941714715238,
               -1.1489985892575034, -1.2228573959382854)


def test_two_solutions_three_milliradians_apart_are_both_returned(tmp_path):
    """Rethink Sawyer (7R, no closed form: the general path with q6 free): at this configuration a second solution
    lies 3.1e-3 rad away, the determinant's roots of the two crowd into one cluster, and the candidates taken at
    its mean (1.6e-3 from each) all polished to the other solution: the configuration was missed, in Python and
    C alike. The mirror image of such a candidate through the solution it polished to is polished too."""
    from ikgen.pipeline import build_plan

    robot = load_urdf(_file("rethink_sawyer"))
    plan = build_plan(robot, time_limit=900.0)
    assert plan.general and plan.robot.free == (6,)
    found, (T,) = _solved_everywhere(plan, tmp_path / "rethink_sawyer", [SAWYER_TWIN], free=(6,))
    oracle = Oracle(_file("rethink_sawyer"))
    q = np.array(SAWYER_TWIN)
    for lang, (Q,) in found.items():
        d = sorted(np.abs(np.angle(np.exp(1j * (s - q)))).max() for s in Q)
        assert d[0] < RECALL_TOL and 2e-3 < d[1] < 5e-3, (lang, d[:3])
        assert all(np.abs(oracle(robot.joint_names, s, robot.base_link, robot.tip_link) - T).max() < 1e-9 for s in Q)


BAXTER_FOLD = (0.9894230137472633, -1.6987507839980123, 0.4881419662715265, 1.1044789504247319, -1.2958917964252301,
               1.4406045889547068, 1.5076083179122515)


def test_a_configuration_at_a_fold_and_its_twin_are_both_returned(tmp_path):
    """Rethink Baxter's left arm (7R, the general path with q7 free): this configuration and its twin lie 7.5e-3 rad
    apart in q3 near a fold, and rounding moved their double root of det M off the circle (a complex pair at
    |z| = 1 +- 1.5e-3, taken at its mean); from there the polish stopped at a residual of 6e-8, where the error's
    gradient vanishes between the two, and neither was returned (2 of 1500 random configurations missed). Such a
    candidate is polished again from 1e-2 along J's null direction, each way: both, in Python, C and JavaScript."""
    from ikgen.pipeline import build_plan

    robot = load_urdf(_file("rethink_baxter"), tip="left_hand")
    plan = build_plan(robot, time_limit=900.0)
    assert plan.general and plan.robot.free == (7,)
    found, (T,) = _solved_everywhere(plan, tmp_path / "rethink_baxter", [BAXTER_FOLD], free=(7,))
    oracle = Oracle(_file("rethink_baxter"))
    q = np.array(BAXTER_FOLD)
    for lang, (Q,) in found.items():
        d = sorted(np.abs(np.angle(np.exp(1j * (s - q)))).max() for s in Q)
        assert d[0] < RECALL_TOL and 5e-3 < d[1] < 1e-2, (lang, d[:3])
        assert all(np.abs(oracle(robot.joint_names, s, robot.base_link, robot.tip_link) - T).max() < 1e-9 for s in Q)


J2N7_NEAR_SINGULAR = (1.459682539795839, 1.8150174697989447, 2.5651880084849683, 2.8143032547397953, -2.849433042327851,
                      -0.011628127742482341, -1.6206382643286974)


def test_the_free_joints_shift_does_not_lose_a_configuration_near_a_singular_loop(tmp_path):
    """Kinova j2n7s300 (7R, q1 free, the general path): the elimination runs its free joint FREE_SHIFT past the
    value (a round free value makes two loop axes parallel). Here the six-joint loop is nearly singular, and a
    shift of 3.1e-7 rad put the candidates 2.4e-3 away, where the polish went to other solutions (4 of 6 returned,
    not this one: 999 of 1000 random configurations). With 1.1e-7 all 6, in Python, C and JavaScript."""
    from ikgen.pipeline import build_plan

    robot = load_urdf(_file("kinova_j2n7s300"), tip="j2n7s300_end_effector")
    plan = build_plan(robot, time_limit=900.0)
    assert plan.general and plan.robot.free == (1,)
    found, (T,) = _solved_everywhere(plan, tmp_path / "kinova_j2n7s300", [J2N7_NEAR_SINGULAR], free=(1,))
    oracle = Oracle(_file("kinova_j2n7s300"))
    for lang, (Q,) in found.items():
        assert _recalled(J2N7_NEAR_SINGULAR, Q), (lang, len(Q))
        assert all(np.abs(oracle(robot.joint_names, s, robot.base_link, robot.tip_link) - T).max() < 1e-9 for s in Q)


def test_an_unattached_link_does_not_hide_the_arm(tmp_path):
    path = tmp_path / "arm.urdf"
    path.write_text(_tool_frames("tool0").replace('<link name="a"/>', '<link name="camera"/><link name="a"/>'))
    chain = read_chain(str(path))
    assert (chain.base_link, chain.tip_link) == ("a", "tool0")


def test_a_coupled_gripper_is_left_out_of_the_default_chain(tmp_path):
    """A Robotiq-like gripper: one driven finger joint, the other fingers mimic it (the longest chain runs through
    the driven joint and a mimic joint); the default chain ends at the gripper's base."""
    arm = _tool_frames("grip").replace("</robot>", "")
    gripper = "".join(f'<link name="{n}"/>' for n in ("k1", "k2", "k3")) + (
        '<joint name="finger" type="revolute"><parent link="grip"/><child link="k1"/><axis xyz="1 0 0"/>'
        '<limit lower="0" upper="0.8"/></joint>'
        '<joint name="inner" type="revolute"><parent link="k1"/><child link="k2"/><axis xyz="1 0 0"/>'
        '<mimic joint="finger" multiplier="-1"/><limit lower="-0.8" upper="0"/></joint>'
        '<joint name="other" type="revolute"><parent link="grip"/><child link="k3"/><axis xyz="1 0 0"/>'
        '<mimic joint="finger"/><limit lower="0" upper="0.8"/></joint></robot>')
    path = tmp_path / "arm.urdf"
    path.write_text(arm + gripper)
    chain = read_chain(str(path))
    assert chain.tip_link == "grip"
    assert [j.name for j in chain.joints if j.type != "fixed"] == ["j1", "j2"]


def test_a_mimic_joint_beside_the_chain_leaves_the_default_tip(tmp_path):
    """An industrial arm's counterbalance cylinder mimics joint 2 on a side branch: the chain is the arm's."""
    side = ('<link name="cyl"/><joint name="cyl_joint" type="revolute"><parent link="b"/><child link="cyl"/>'
            '<axis xyz="0 1 0"/><mimic joint="j2" multiplier="-0.25"/><limit lower="-1" upper="1"/></joint></robot>')
    path = tmp_path / "arm.urdf"
    path.write_text(_tool_frames("flange", "tool0").replace("</robot>", side))
    assert read_chain(str(path)).tip_link == "tool0"


def _dual_arm() -> str:
    """Two 2R arms on one torso, each ending in a two-finger gripper (prismatic fingers)."""
    links, joints = ['<link name="torso"/>'], []
    for side in ("l", "r"):
        chain = [("torso", f"{side}1"), (f"{side}1", f"{side}2"), (f"{side}2", f"{side}_hand")]
        for k, (parent, child) in enumerate(chain):
            links.append(f'<link name="{child}"/>')
            kind = "fixed" if child.endswith("hand") else "revolute"
            joints.append(f'<joint name="{side}_j{k}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
                          f'<origin xyz="0.3 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3"/></joint>')
        for f in ("a", "b"):
            links.append(f'<link name="{side}_finger_{f}"/>')
            joints.append(f'<joint name="{side}_f{f}" type="prismatic"><parent link="{side}_hand"/>'
                          f'<child link="{side}_finger_{f}"/><axis xyz="0 1 0"/><limit lower="0" upper="0.04"/></joint>')
    return '<robot name="dual">' + "".join(links + joints) + "</robot>"


def test_a_dual_arm_robot_asks_for_the_tip_naming_each_arms_end(tmp_path, capsys):
    path = tmp_path / "dual.urdf"
    path.write_text(_dual_arm())
    assert main(["dh", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "choose one with --tip (the end of each branch: l_hand, r_hand)" in err[0], err
    assert read_chain(str(path), tip="l_hand").tip_link == "l_hand"
