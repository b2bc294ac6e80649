"""Robot files: what a valid file turns into, and the one-line error every bad file gets.

Every bad file is checked twice: through `load_robot` (the RobotFileError names the file, the field
and the problem) and through the CLI (exit code 2, one line on stderr, no traceback).
"""

from __future__ import annotations

import dataclasses
import glob
import math
import os
import re

import numpy as np
import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ikgen.cli import main
from ikgen.derive import derive
from ikgen.errors import DerivationError, IkgenError, RobotFileError
from ikgen.robot import Joint, Parameter, Robot, load_robot

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXAMPLES = os.path.join(ROOT, "examples")
PI = sp.pi


def write(tmp_path, text: str | bytes, name: str = "arm.yaml") -> str:
    path = tmp_path / name
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text, encoding="utf-8")
    return str(path)


def one_joint(**fields) -> str:
    """A one-joint YAML file whose joint row has the given fields (values written verbatim)."""
    row = ", ".join(f"{k}: {v}" for k, v in fields.items())
    return f"name: arm\nparameters: {{a2: 0.4, d4: 0.1}}\njoints:\n  - {{{row}}}\n"


def sym(name: str) -> sp.Symbol:
    return sp.Symbol(name, real=True)


# ------------------------------------------------------------------------------------------ valid files
CONTRACT_SAMPLE = """\
name: puma560            # identifier
convention: standard
angle_unit: rad
parameters:
  a2: 0.4318
joints:
  - {type: revolute,  a: 0,  alpha: pi/2, d: 0,  theta: 0, limits: [-2.79, 2.79]}
  - {type: prismatic, a: 0,  alpha: 0,    d: 0.1, theta: -pi/2, limits: [0.3, 1.27]}
base: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]
tool: [[1,0,0,0],[0,1,0,0],[0,0,1,0.1],[0,0,0,1]]
"""


def test_contract_sample(tmp_path):
    robot = load_robot(write(tmp_path, CONTRACT_SAMPLE))
    assert isinstance(robot, Robot)
    assert (robot.name, robot.convention, robot.n, robot.source) == ("puma560", "standard", 2, "arm.yaml")
    assert robot.parameters == (Parameter("a2", sp.Rational(2159, 5000)),)
    j1, j2 = robot.joints
    assert isinstance(j1, Joint)
    assert (j1.index, j1.type, j1.revolute) == (1, "revolute", True)
    assert (j2.index, j2.type, j2.revolute) == (2, "prismatic", False)
    assert j1.alpha == PI / 2 and j1.a == 0 and j1.d == 0 and j1.theta == 0
    assert j2.d == sp.Rational(1, 10) and j2.theta == -PI / 2
    assert j1.limits == (-2.79, 2.79) and j2.limits == (0.3, 1.27)
    assert robot.base is None  # identity
    assert robot.tool == ((1.0, 0.0, 0.0, 0.0), (0.0, 1.0, 0.0, 0.0), (0.0, 0.0, 1.0, 0.1), (0.0, 0.0, 0.0, 1.0))


def test_puma560_example_is_exact():
    robot = load_robot(os.path.join(EXAMPLES, "puma560.yaml"))
    values = {p.name: p.value for p in robot.parameters}
    assert values == {"a2": sp.Rational(2159, 5000), "a3": sp.Rational(203, 10000),
                      "d3": sp.Rational(15005, 100000), "d4": sp.Rational(2159, 5000)}
    assert all(isinstance(v, sp.Rational) for v in values.values())
    assert robot.values == {sym(k): v for k, v in values.items()}
    assert [j.alpha for j in robot.joints] == [PI / 2, 0, -PI / 2, PI / 2, -PI / 2, 0]
    assert robot.joints[1].a == sym("a2")  # parameters stay symbols
    assert robot.joints[2].d == sym("d3")
    assert robot.base is None and robot.tool is None
    assert robot.free_parameters == ()
    assert robot.joints[0].limits == (-2.7925, 2.7925)


def test_numbers_become_exact_rationals(tmp_path):
    robot = load_robot(write(tmp_path, one_joint(a=0.4318, d="'0.1 + 0.2'", theta="1e-3")))
    j = robot.joints[0]
    assert j.a == sp.Rational(2159, 5000)
    assert j.d == sp.Rational(3, 10)
    assert j.theta == sp.Rational(1, 1000)  # PyYAML reads 1e-3 as a string: the parser takes it
    assert not any(e.atoms(sp.Float) for e in (j.a, j.alpha, j.d, j.theta))


def test_degrees_become_exact_pi_multiples(tmp_path):
    text = """\
name: arm
angle_unit: deg
parameters: {t0: 30}
joints:
  - {type: revolute, alpha: 90, theta: -45, limits: [-90, 180]}
  - {type: revolute, alpha: 0.5, theta: t0, limits: [-170.5, 170.5]}
  - {type: prismatic, alpha: -90, theta: 60, d: 0.1, limits: [0.1, 0.5]}
"""
    robot = load_robot(write(tmp_path, text))
    j1, j2, j3 = robot.joints
    assert (j1.alpha, j1.theta) == (PI / 2, -PI / 4)
    assert j2.alpha == PI / 360
    assert j2.theta == sym("t0") * PI / 180  # the unit applies to the field, parameter or not
    assert (j3.alpha, j3.theta) == (-PI / 2, PI / 3)
    assert j1.limits == pytest.approx((-math.pi / 2, math.pi))
    assert j2.limits == pytest.approx((math.radians(-170.5), math.radians(170.5)))
    assert j3.limits == (0.1, 0.5)  # prismatic limits are lengths, not angles
    assert j3.d == sp.Rational(1, 10)  # lengths are not scaled


def test_radians_are_the_default(tmp_path):
    robot = load_robot(write(tmp_path, one_joint(alpha=1.5, theta="pi/2")))
    assert robot.joints[0].alpha == sp.Rational(3, 2) and robot.joints[0].theta == PI / 2


def test_null_parameters_are_runtime_parameters(tmp_path):
    text = "name: arm\nparameters: {a1: null, a2: 0.5}\njoints:\n  - {a: a1}\n  - {a: a2 + a1/2}\n"
    robot = load_robot(write(tmp_path, text))
    assert robot.parameters == (Parameter("a1", None), Parameter("a2", sp.Rational(1, 2)))
    assert robot.free_parameters == (Parameter("a1", None),)
    assert robot.values == {sym("a2"): sp.Rational(1, 2)}
    assert robot.joints[0].a == sym("a1")
    assert robot.joints[1].a == sym("a2") + sym("a1") / 2
    assert robot.symbols == {"a1": sym("a1"), "a2": sym("a2")}


def test_parameter_values_may_be_exact_expressions(tmp_path):
    text = "name: arm\nparameters: {h: sqrt(2)/2, t: pi/4, n: -3}\njoints:\n  - {a: h, theta: t, d: n}\n"
    robot = load_robot(write(tmp_path, text))
    assert {p.name: p.value for p in robot.parameters} == {"h": sp.sqrt(2) / 2, "t": PI / 4, "n": -3}


def test_defaults_and_aliases(tmp_path):
    text = "joints:\n  - {type: R}\n  - {type: P, limits: [0, 1]}\n  - {}\n"
    robot = load_robot(write(tmp_path, text, "my-arm.v2.yaml"))
    assert robot.name == "my_arm_v2"  # from the file name
    assert robot.convention == "standard"
    assert [j.type for j in robot.joints] == ["revolute", "prismatic", "revolute"]
    assert all(j.a == 0 and j.alpha == 0 and j.d == 0 and j.theta == 0 for j in robot.joints)
    assert robot.parameters == () and robot.joints[0].limits is None
    assert load_robot(write(tmp_path, text, "2link.yaml")).name == "robot_2link"


def test_modified_convention_and_description(tmp_path):
    text = "name: arm\nconvention: modified\ndescription: a test arm\njoints:\n  - {a: 1}\n"
    assert load_robot(write(tmp_path, text)).convention == "modified"


def test_lengths_may_contain_pi(tmp_path):
    assert load_robot(write(tmp_path, one_joint(a="pi/10"))).joints[0].a == PI / 10


def test_rigid_base_and_tool(tmp_path):
    text = """\
name: arm
parameters: {h: 0.3}
joints:
  - {a: 1}
base: [[sqrt(2)/2, -sqrt(2)/2, 0, 0.1], [sqrt(2)/2, sqrt(2)/2, 0, 0], [0, 0, 1, h], [0, 0, 0, 1]]
tool: [[1, 0, 0, 0], [0, -1, 0, 0], [0, 0, -1, 0], [0, 0, 0, 1]]
"""
    robot = load_robot(write(tmp_path, text))
    r = math.sqrt(0.5)
    assert np.allclose(robot.base, [[r, -r, 0, 0.1], [r, r, 0, 0], [0, 0, 1, 0.3], [0, 0, 0, 1]], atol=1e-15)
    assert robot.tool == ((1.0, 0.0, 0.0, 0.0), (0.0, -1.0, 0.0, 0.0), (0.0, 0.0, -1.0, 0.0), (0.0, 0.0, 0.0, 1.0))
    ident = "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]"
    robot = load_robot(write(tmp_path, f"name: arm\njoints: [{{a: 1}}]\nbase: {ident}\ntool: {ident}\n"))
    assert robot.base is None and robot.tool is None


def test_known_parameter_may_reuse_a_solver_local_name(tmp_path):
    # Known values are folded into the generated code, so only runtime parameters must avoid `d`, `q`, ...
    robot = load_robot(write(tmp_path, "name: arm\nparameters: {d: 0.15}\njoints:\n  - {d: d}\n"))
    assert robot.joints[0].d == sym("d")


def test_dataclasses_are_frozen():
    robot = load_robot(os.path.join(EXAMPLES, "puma560.yaml"))
    with pytest.raises(dataclasses.FrozenInstanceError):
        robot.name = "x"
    with pytest.raises(dataclasses.FrozenInstanceError):
        robot.joints[0].a = 1


CSV_WITH_LIMITS = """\
# name: kr
# convention: modified
# angle_unit: deg
# parameters: a1=0.025, a2=0.315, d1=
# Source: coursework sheet (a plain comment, even with a colon)
# A plain comment without one
type,a,alpha,d,theta,lo,hi
revolute,0,0,d1,0,-170,170
revolute, a1 , -90 ,0,-90,,
prismatic,a2,0,0.1,0,0,0.4

"""


def test_csv_with_limits(tmp_path):
    robot = load_robot(write(tmp_path, CSV_WITH_LIMITS, "kr.csv"))
    assert (robot.name, robot.convention, robot.n) == ("kr", "modified", 3)
    assert robot.parameters == (Parameter("a1", sp.Rational(1, 40)), Parameter("a2", sp.Rational(63, 200)),
                                Parameter("d1", None))
    j1, j2, j3 = robot.joints
    assert j1.d == sym("d1") and j1.limits == pytest.approx((math.radians(-170), math.radians(170)))
    assert j2.a == sym("a1") and j2.alpha == -PI / 2 and j2.theta == -PI / 2 and j2.limits is None
    assert j3.type == "prismatic" and j3.d == sp.Rational(1, 10) and j3.limits == (0.0, 0.4)


def test_csv_without_limits(tmp_path):
    text = "# parameters: a1=0.35, a2 = null\ntype,a,alpha,d,theta\nrevolute,a1,0,0,0\nrevolute,a2,pi,0,0\n"
    robot = load_robot(write(tmp_path, text, "scara_2.csv"))
    assert (robot.name, robot.convention) == ("scara_2", "standard")
    assert robot.parameters == (Parameter("a1", sp.Rational(7, 20)), Parameter("a2", None))
    assert [j.limits for j in robot.joints] == [None, None]
    assert robot.joints[1].alpha == PI


def test_csv_with_byte_order_mark_and_crlf(tmp_path):
    text = "# name: bom\r\nTYPE, a, alpha, d, theta\r\nrevolute,1,0,0,0\r\n"
    robot = load_robot(write(tmp_path, b"\xef\xbb\xbf" + text.encode(), "bom.csv"))
    assert robot.name == "bom" and robot.joints[0].a == 1


@pytest.mark.parametrize("path", sorted(glob.glob(os.path.join(EXAMPLES, "*.yaml")) + glob.glob(os.path.join(EXAMPLES, "*.csv"))))
def test_every_example_loads(path):
    robot = load_robot(path)
    assert 1 <= robot.n <= 8 and robot.source == os.path.basename(path)


# ------------------------------------------------------------------------------------------ bad files
MIN = "name: arm\njoints:\n  - {type: revolute, a: 1}\n"
SEVEN = "name: arm\njoints:\n" + "  - {a: 1}\n" * 7
IDENT4 = "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]"
CSV_HEAD = "type,a,alpha,d,theta\n"

# (id, file name, content, field, problem substring)
BAD = [
    # unknown keys
    ("unknown-top-key", "arm.yaml", MIN + "nmae: x\n", "nmae", "unknown key"),
    ("unknown-joint-key", "arm.yaml", one_joint(alpah=0), "joints[1].alpah", "unknown key"),
    # wrong types
    ("name-int", "arm.yaml", "name: 123\njoints: [{a: 1}]\n", "name", "must be a string, found an integer"),
    ("name-null", "arm.yaml", "name: null\njoints: [{a: 1}]\n", "name", "found null"),
    ("convention-list", "arm.yaml", "convention: [standard]\n" + MIN, "convention", "found a list"),
    ("joints-mapping", "arm.yaml", "name: arm\njoints: {a: 1}\n", "joints", "found a mapping"),
    ("joint-row-list", "arm.yaml", "name: arm\njoints:\n  - [revolute, 0, 0, 0, 0]\n", "joints[1]", "must be a mapping"),
    ("parameters-list", "arm.yaml", "name: arm\nparameters: [a2, 0.4]\njoints: [{a: 1}]\n", "parameters", "must be a mapping"),
    ("parameters-empty-list", "arm.yaml", "name: arm\nparameters: []\njoints: [{a: 1}]\n", "parameters", "must be a mapping"),
    ("field-list", "arm.yaml", one_joint(a="[1]"), "joints[1].a", "found a list"),
    ("field-bool", "arm.yaml", one_joint(a="true"), "joints[1].a", "boolean"),
    ("field-null", "arm.yaml", one_joint(theta="null"), "joints[1].theta", "found null"),
    ("field-date", "arm.yaml", one_joint(d="2024-01-01"), "joints[1].d", "found date"),
    ("description-int", "arm.yaml", "description: 5\n" + MIN, "description", "must be a string"),
    ("top-level-list", "arm.yaml", "- a\n- b\n", "", "must be a mapping"),
    ("empty-file", "arm.yaml", "", "", "found null"),
    # names
    ("name-digit-first", "arm.yaml", "name: 2link\njoints: [{a: 1}]\n", "name", "not an identifier"),
    ("name-dash", "arm.yaml", "name: puma-560\njoints: [{a: 1}]\n", "name", "not an identifier"),
    ("name-space", "arm.yaml", "name: 'puma 560'\njoints: [{a: 1}]\n", "name", "not an identifier"),
    ("name-underscore-first", "arm.yaml", "name: _arm\njoints: [{a: 1}]\n", "name", "not an identifier"),
    ("name-trailing-newline", "arm.yaml", 'name: "arm\\n"\njoints: [{a: 1}]\n', "name", "not an identifier"),
    ("name-unicode", "arm.yaml", "name: armé\njoints: [{a: 1}]\n", "name", "not an identifier"),
    ("name-keyword", "arm.yaml", "name: lambda\njoints: [{a: 1}]\n", "name", "keyword"),
    ("param-name-dash", "arm.yaml", "name: arm\nparameters: {a-2: 1}\njoints: [{a: 1}]\n", "parameters.a-2", "not an identifier"),
    ("param-name-int", "arm.yaml", "name: arm\nparameters: {1: 1}\njoints: [{a: 1}]\n", "parameters.1", "must be a string"),
    # parameters used but not defined
    ("undefined-parameter", "arm.yaml", one_joint(a="L1"), "joints[1].a", "unknown name 'L1'"),
    ("undefined-in-limits", "arm.yaml", one_joint(limits="[0, qmax]"), "joints[1].limits", "unknown name 'qmax'"),
    ("parameter-uses-parameter", "arm.yaml", "name: arm\nparameters: {a: 1, b: 2*a}\njoints: [{a: b}]\n",
     "parameters.b", "not over other parameters"),
    ("parameter-value-word", "arm.yaml", "name: arm\nparameters: {a: abc}\njoints: [{a: a}]\n", "parameters.a", "unknown name 'abc'"),
    ("parameter-value-bool", "arm.yaml", "name: arm\nparameters: {a: yes}\njoints: [{a: a}]\n", "parameters.a", "boolean"),
    # parameter names that clash with names the generated code uses
    *[(f"clash-{n}", "arm.yaml", f"name: arm\nparameters: {{'{n}': 1}}\njoints: [{{a: 1}}]\n", f"parameters.{n}", "clashes")
      for n in ("q1", "c1", "s2", "r11", "r33", "px", "pz", "pi", "sqrt", "cos", "atan2", "math", "np",
                "lambda", "class", "None", "True", "int", "double", "struct", "return", "static", "Q1", "PX",
                "ikgen_x")],
    *[(f"clash-runtime-{n}", "arm.yaml", f"name: arm\nparameters: {{{n}: null}}\njoints: [{{a: {n}}}]\n",
       f"parameters.{n}", "runtime parameter") for n in ("q", "d", "T", "limits", "check", "q_seed", "rows")],
    ("clash-robot-name", "arm.yaml", "name: arm\nparameters: {arm: 1}\njoints: [{a: 1}]\n", "parameters.arm", "robot name"),
    ("clash-robot-prefix", "arm.yaml", "name: arm\nparameters: {arm_ik: null}\njoints: [{a: arm_ik}]\n",
     "parameters.arm_ik", "robot name"),
    # base / tool
    ("base-scaled", "arm.yaml", MIN + "base: [[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\n", "base", "not orthonormal"),
    ("base-sheared", "arm.yaml", MIN + "base: [[1,0.1,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\n", "base", "not a rigid transform"),
    ("base-rounded", "arm.yaml", MIN + "base: [[0.7071,-0.7071,0,0],[0.7071,0.7071,0,0],[0,0,1,0],[0,0,0,1]]\n",
     "base", "sqrt(2)/2"),
    ("tool-reflection", "arm.yaml", MIN + "tool: [[1,0,0,0],[0,1,0,0],[0,0,-1,0],[0,0,0,1]]\n", "tool", "reflection"),
    ("tool-last-row", "arm.yaml", MIN + "tool: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,1,1]]\n", "tool", "last row"),
    ("tool-3x3", "arm.yaml", MIN + "tool: [[1,0,0],[0,1,0],[0,0,1]]\n", "tool", "4x4"),
    ("tool-scalar", "arm.yaml", MIN + "tool: 1\n", "tool", "4x4"),
    ("base-entry-word", "arm.yaml", MIN + "base: [[1,0,0,x],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\n", "base[0][3]", "unknown name 'x'"),
    ("base-runtime-parameter", "arm.yaml", "name: arm\nparameters: {h: null}\njoints: [{a: 1}]\n"
     "base: [[1,0,0,0],[0,1,0,0],[0,0,1,h],[0,0,0,1]]\n", "base[2][3]", "no value"),
    # YAML syntax
    ("yaml-unclosed", "arm.yaml", "name: arm\njoints:\n  - {type: revolute, a: 1\n", "line 4", "YAML syntax error"),
    ("yaml-bad-indent", "arm.yaml", "name: arm\n  convention: standard\njoints: []\n", "line 2", "YAML syntax error"),
    ("yaml-tab", "arm.yaml", "name: arm\njoints:\n\t- {a: 1}\n", "line 3", "YAML syntax error"),
    ("yaml-duplicate-key", "arm.yaml", "name: arm\nparameters: {a2: 1, a2: 2}\njoints: [{a: a2}]\n", "line 2", "duplicate key 'a2'"),
    ("yaml-duplicate-top", "arm.yaml", MIN + "name: other\n", "line 4", "duplicate key 'name'"),
    ("yaml-python-tag", "arm.yaml", "name: !!python/object/apply:os.system ['echo x']\njoints: [{a: 1}]\n", "line 1", "YAML syntax error"),
    ("yaml-two-documents", "arm.yaml", MIN + "---\n" + MIN, "line 4", "YAML syntax error"),
    ("yaml-deep", "arm.yaml", "name: arm\njoints: " + "[" * 100000 + "]" * 100000 + "\n", "line 2", "nested too deeply"),
    ("yaml-deep-block", "arm.yaml", "name: arm\njoints:\n" + "".join(" " * i + "- \n" for i in range(0, 400, 2)), "line 19",
     "nested too deeply"),
    ("yaml-huge-int", "arm.yaml", one_joint(a="9" * 5000), "YAML", "cannot be read"),
    # limits
    ("limits-reversed", "arm.yaml", one_joint(limits="[1, -1]"), "joints[1].limits", "must be below"),
    ("limits-equal", "arm.yaml", one_joint(limits="[0.5, 0.5]"), "joints[1].limits", "must be below"),
    ("limits-reversed-deg", "arm.yaml", "angle_unit: deg\n" + one_joint(limits="[90, -90]"), "joints[1].limits", "must be below"),
    ("limits-short", "arm.yaml", one_joint(limits="[1]"), "joints[1].limits", "found 1 entries"),
    ("limits-long", "arm.yaml", one_joint(limits="[0, 1, 2]"), "joints[1].limits", "found 3 entries"),
    ("limits-scalar", "arm.yaml", one_joint(limits=5), "joints[1].limits", "found an integer"),
    ("limits-mapping", "arm.yaml", one_joint(limits="{lo: 0, hi: 1}"), "joints[1].limits", "found a mapping"),
    ("limits-word", "arm.yaml", one_joint(limits="[low, 1]"), "joints[1].limits", "unknown name 'low'"),
    ("limits-null-entry", "arm.yaml", one_joint(limits="[null, 1]"), "joints[1].limits", "found null"),
    # joint type
    ("type-unknown", "arm.yaml", one_joint(type="spherical"), "joints[1].type", "found 'spherical'"),
    ("type-capital", "arm.yaml", one_joint(type="Revolute"), "joints[1].type", "must be 'revolute' or 'prismatic'"),
    ("type-list", "arm.yaml", one_joint(type="[revolute]"), "joints[1].type", "found a list"),
    ("type-int", "arm.yaml", one_joint(type=1), "joints[1].type", "found an integer"),
    # joint count
    ("empty-joints", "arm.yaml", "name: arm\njoints: []\n", "joints", "non-empty"),
    ("missing-joints", "arm.yaml", "name: arm\n", "joints", "is missing"),
    ("null-joints", "arm.yaml", "name: arm\njoints:\n", "joints", "is missing"),
    # non-numeric values
    ("value-word", "arm.yaml", one_joint(a="abc"), "joints[1].a", "unknown name 'abc'"),
    ("value-unit", "arm.yaml", one_joint(a="0.5m"), "joints[1].a", "unexpected 'm'"),
    ("value-two-dots", "arm.yaml", one_joint(d="1.2.3"), "joints[1].d", "unexpected"),
    ("value-empty-string", "arm.yaml", one_joint(a="''"), "joints[1].a", "empty expression"),
    ("value-inf", "arm.yaml", one_joint(a=".inf"), "joints[1].a", "finite"),
    ("value-nan", "arm.yaml", one_joint(a=".nan"), "joints[1].a", "finite"),
    ("value-1e400", "arm.yaml", one_joint(a="1e400"), "joints[1].a", "out of range"),
    ("value-1.0e+400", "arm.yaml", one_joint(a="1.0e+400"), "joints[1].a", "finite"),  # YAML float inf
    ("value-huge-exponent", "arm.yaml", one_joint(a="1e999999999"), "joints[1].a", "out of range"),
    ("value-long", "arm.yaml", one_joint(a="'" + "1+" * 200 + "1'"), "joints[1].a", "too long"),
    ("value-pi-letter", "arm.yaml", one_joint(alpha="π/2"), "joints[1].alpha", "write pi"),
    ("convention-craig", "arm.yaml", "convention: craig\n" + MIN, "convention", "found 'craig'"),
    ("convention-capital", "arm.yaml", "convention: Standard\n" + MIN, "convention", "must be 'standard' or 'modified'"),
    ("angle-unit-degrees", "arm.yaml", "angle_unit: degrees\n" + MIN, "angle_unit", "must be 'rad' or 'deg'"),
    # division by zero, square roots of negatives
    ("div-zero", "arm.yaml", one_joint(a="1/0"), "joints[1].a", "division by zero"),
    ("div-zero-symbolic", "arm.yaml", one_joint(a="a2/(d4 - d4)"), "joints[1].a", "division by zero"),
    ("div-zero-by-values", "arm.yaml", one_joint(a="1/(a2 - 0.4)"), "joints[1].a", "divides by zero"),
    ("div-zero-in-limits", "arm.yaml", one_joint(limits="[0, 1/(a2 - 0.4)]"), "joints[1].limits", "divides by zero"),
    ("div-zero-in-parameter", "arm.yaml", "name: arm\nparameters: {a: 1/(2-2)}\njoints: [{a: a}]\n", "parameters.a", "division by zero"),
    ("sqrt-negative", "arm.yaml", one_joint(a="sqrt(-2)"), "joints[1].a", "square root of a negative"),
    ("sqrt-negative-by-values", "arm.yaml", one_joint(d="sqrt(d4 - a2)"), "joints[1].d", "not a real number"),
    # hostile expressions
    ("hostile-import", "arm.yaml", one_joint(a="\"__import__('os').system('x')\""), "joints[1].a", "unexpected character"),
    ("hostile-import-name", "arm.yaml", one_joint(a="__import__"), "joints[1].a", "unknown name '__import__'"),
    ("hostile-dunder", "arm.yaml", one_joint(a="a2.__class__"), "joints[1].a", "unexpected character '.'"),
    ("hostile-power", "arm.yaml", one_joint(a="pi**2"), "joints[1].a", "powers"),
    ("hostile-caret", "arm.yaml", one_joint(a="2^10"), "joints[1].a", "powers"),
    ("hostile-lambda", "arm.yaml", one_joint(a="'lambda: 1'"), "joints[1].a", "unexpected character ':'"),
    ("hostile-nesting", "arm.yaml", one_joint(a="'" + "(" * 100 + "1" + ")" * 100 + "'"), "joints[1].a", "nested too deeply"),
    ("unknown-function-cos", "arm.yaml", one_joint(alpha="cos(1)"), "joints[1].alpha", "unknown function 'cos'"),
    ("unknown-function-eval", "arm.yaml", one_joint(alpha="eval(1)"), "joints[1].alpha", "unknown function 'eval'"),
    # control characters from the file stay on one line
    ("newline-in-key", "arm.yaml", MIN + '"bad\\nkey": 1\n', "bad\\nkey", "unknown key"),
    ("newline-in-value", "arm.yaml", one_joint(a='"1\\n+\\n"'), "joints[1].a", "ends too early"),
    # CSV
    ("csv-bad-header", "arm.csv", "type,a,d,alpha,theta\nrevolute,0,0,0,0\n", "header", "columns must be"),
    ("csv-header-lo-only", "arm.csv", "type,a,alpha,d,theta,lo\nrevolute,0,0,0,0,0\n", "header", "columns must be"),
    ("csv-short-row", "arm.csv", CSV_HEAD + "revolute,0,0,0\n", "joints[1]", "has 4 columns, expected 5"),
    ("csv-long-row", "arm.csv", CSV_HEAD + "revolute,0,0,0,0\nrevolute,0,0,0,0,1\n", "joints[2]", "has 6 columns"),
    ("csv-no-rows", "arm.csv", "# name: arm\n", "joints", "no header row"),
    ("csv-header-only", "arm.csv", CSV_HEAD, "joints", "non-empty"),
    ("csv-bad-type", "arm.csv", CSV_HEAD + "spherical,0,0,0,0\n", "joints[1].type", "found 'spherical'"),
    ("csv-empty-type", "arm.csv", CSV_HEAD + ",0,0,0,0\n", "joints[1].type", "found ''"),
    ("csv-bad-value", "arm.csv", CSV_HEAD + "revolute,abc,0,0,0\n", "joints[1].a", "unknown name 'abc'"),
    ("csv-empty-value", "arm.csv", CSV_HEAD + "revolute,,0,0,0\n", "joints[1].a", "empty expression"),
    ("csv-one-limit", "arm.csv", "type,a,alpha,d,theta,lo,hi\nrevolute,0,0,0,0,-1,\n", "joints[1].limits", "empty expression"),
    ("csv-limits-reversed", "arm.csv", "type,a,alpha,d,theta,lo,hi\nrevolute,0,0,0,0,1,-1\n", "joints[1].limits", "must be below"),
    ("csv-param-no-equals", "arm.csv", "# parameters: a1 0.5\n" + CSV_HEAD + "revolute,a1,0,0,0\n", "line 1", "name=value"),
    ("csv-param-twice", "arm.csv", "# parameters: a1=0.5, a1=0.6\n" + CSV_HEAD + "revolute,a1,0,0,0\n", "parameters.a1", "twice"),
    ("csv-param-clash", "arm.csv", "# parameters: q1=0.5\n" + CSV_HEAD + "revolute,q1,0,0,0\n", "parameters.q1", "clashes"),
    ("csv-param-bad-name", "arm.csv", "# parameters: 1a=0.5\n" + CSV_HEAD + "revolute,0,0,0,0\n", "parameters.1a", "not an identifier"),
    ("csv-header-twice", "arm.csv", "# name: a\n# name: b\n" + CSV_HEAD + "revolute,0,0,0,0\n", "line 2", "given twice"),
    ("csv-bad-name", "arm.csv", "# name: my arm\n" + CSV_HEAD + "revolute,0,0,0,0\n", "name", "not an identifier"),
    ("csv-bad-convention", "arm.csv", "# convention: dh\n" + CSV_HEAD + "revolute,0,0,0,0\n", "convention", "found 'dh'"),
    ("csv-bad-unit", "arm.csv", "# angle_unit: grad\n" + CSV_HEAD + "revolute,0,0,0,0\n", "angle_unit", "found 'grad'"),
    ("csv-hostile", "arm.csv", CSV_HEAD + "revolute,__import__('os'),0,0,0\n", "joints[1].a", "unexpected character"),
    ("csv-huge-field", "arm.csv", CSV_HEAD + 'revolute,"' + "1" * 200000 + '",0,0,0\n', "CSV", "cannot be read"),
    # a table in degrees without angle_unit: deg (with angle_unit: rad given, 90 rad is taken as written)
    ("degrees-as-radians", "arm.yaml", one_joint(alpha=90), "joints[1].alpha", "more than a full turn"),
    ("degrees-as-radians-csv", "arm.csv", CSV_HEAD + "revolute,0,0,0,-180\n", "joints[1].theta", "angle_unit: deg"),
    # files that cannot be read
    ("not-utf8", "arm.yaml", b"name: arm\xff\njoints: [{a: 1}]\n", "", "not UTF-8"),
    ("not-utf8-csv", "arm.csv", b"# name: \xe9\n" + CSV_HEAD.encode() + b"revolute,0,0,0,0\n", "", "not UTF-8"),
    ("nul-byte", "arm.yaml", "name: arm\x00\njoints: [{a: 1}]\n", "YAML", "YAML syntax error"),
]


@pytest.mark.parametrize(("fname", "content", "field", "problem"), [case[1:] for case in BAD], ids=[case[0] for case in BAD])
def test_bad_file_load_robot(tmp_path, fname, content, field, problem):
    path = write(tmp_path, content, fname)
    with pytest.raises(RobotFileError) as info:
        load_robot(path)
    err = info.value
    assert isinstance(err, IkgenError) and err.exit_code == 2
    assert err.path == path
    assert err.field == field
    assert problem in err.problem
    assert str(err) == (f"{path}: {field}: {err.problem}" if field else f"{path}: {err.problem}")
    assert "\n" not in str(err) and "\r" not in str(err)


@pytest.mark.parametrize(("fname", "content", "field", "problem"), [case[1:] for case in BAD], ids=[case[0] for case in BAD])
def test_bad_file_cli(tmp_path, capsys, fname, content, field, problem):
    path = write(tmp_path, content, fname)
    assert main(["fk", path, "0"]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert err.endswith("\n") and err.count("\n") == 1, err
    assert err.startswith("ikgen: error: ")
    assert fname in err and field in err and problem in err
    assert "Traceback" not in err


@pytest.mark.parametrize(("fname", "content"), [("arm.yaml", SEVEN), ("arm.csv", CSV_HEAD + "revolute,1,0,0,0\n" * 7)])
def test_seven_joints_are_read_and_solved_with_free_joints(tmp_path, capsys, fname, content):
    """Reading and FK work for any number of joints; a planar task of seven joints holds four free."""
    path = write(tmp_path, content, fname)
    robot = load_robot(path)
    assert robot.n == 7 and robot.free == ()
    assert main(["fk", path, *["0"] * 7]) == 0
    assert "7." in capsys.readouterr().out  # seven unit links along x
    plan = derive(dataclasses.replace(robot, task="planar", free=(4, 5, 6, 7)))
    assert plan.max_solutions == 2 and [st.method for st in plan.steps[:4]] == ["free"] * 4


def test_missing_file(tmp_path, capsys):
    path = str(tmp_path / "nope.yaml")
    with pytest.raises(RobotFileError) as info:
        load_robot(path)
    assert (info.value.path, info.value.field) == (path, "")
    assert "cannot read the file" in info.value.problem and "No such file" in info.value.problem
    assert main(["fk", path, "0"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("ikgen: error: ") and "nope.yaml" in err and err.count("\n") == 1


def test_directory_is_not_a_robot_file(tmp_path):
    with pytest.raises(RobotFileError, match="cannot read the file"):
        load_robot(tmp_path)


def test_huge_file_is_refused(tmp_path):
    path = write(tmp_path, "# " + "x" * (1 << 20) + "\n" + MIN)
    with pytest.raises(RobotFileError, match="larger than"):
        load_robot(path)


_yaml_scalar = st.one_of(
    st.none(), st.booleans(), st.integers(-10**6, 10**6), st.floats(allow_nan=True, allow_infinity=True),
    st.text(alphabet="0123456789.eE+-*/()^_ apisqrtxyz,:[]{}'\"#\\\n\t\u03c0", max_size=30),
)
_yaml_value = st.recursive(_yaml_scalar, lambda inner: st.one_of(
    st.lists(inner, max_size=4), st.dictionaries(st.sampled_from(["a", "d", "type", "limits", "x"]), inner, max_size=3)),
    max_leaves=8)


@settings(max_examples=100, deadline=None, database=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(a=_yaml_value, limits=_yaml_value, type_=_yaml_value, param=_yaml_value)
def test_random_entries_never_crash(tmp_path, a, limits, type_, param):
    import yaml

    doc = {"name": "arm", "parameters": {"p": param},
           "joints": [{"type": type_, "a": a, "limits": limits}, {"a": "p"}]}
    path = write(tmp_path, yaml.safe_dump(doc, allow_unicode=True))
    try:
        load_robot(path)
    except RobotFileError as err:
        assert "\n" not in str(err)


@settings(max_examples=100, deadline=None, database=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(text=st.text(max_size=200))
def test_random_text_never_crashes(tmp_path, text):
    for name in ("arm.yaml", "arm.csv"):
        path = write(tmp_path, text, name)
        try:
            load_robot(path)
        except RobotFileError as err:
            assert "\n" not in str(err)


# ------------------------------------------------------------------------------------------ fk via the CLI
def _dh_standard(a, alpha, d, theta):
    """A = Rz(theta) Tz(d) Tx(a) Rx(alpha), from the elementary transforms."""
    return _rz(theta) @ _trans(0, 0, d) @ _trans(a, 0, 0) @ _rx(alpha)


def _dh_modified(a, alpha, d, theta):
    """A = Rx(alpha) Tx(a) Rz(theta) Tz(d)."""
    return _rx(alpha) @ _trans(a, 0, 0) @ _rz(theta) @ _trans(0, 0, d)


def _rz(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])


def _rx(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]])


def _trans(x, y, z):
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


def _printed_matrix(text: str) -> np.ndarray:
    numbers = re.findall(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?", text)
    assert len(numbers) == 16, text
    return np.array([float(v) for v in numbers]).reshape(4, 4)


# PUMA 560 (standard DH, Corke), written out here independently of examples/puma560.yaml:
# rows (a, alpha, d, theta offset) per joint.
PUMA = [(0.0, math.pi / 2, 0.0, 0.0), (0.4318, 0.0, 0.0, 0.0), (0.0203, -math.pi / 2, 0.15005, 0.0),
        (0.0, math.pi / 2, 0.4318, 0.0), (0.0, -math.pi / 2, 0.0, 0.0), (0.0, 0.0, 0.0, 0.0)]


@pytest.mark.parametrize("q", [[0.0] * 6, [0.3, -0.7, 1.1, 0.4, -1.2, 2.5]])
def test_cli_fk_puma560(capsys, q):
    assert main(["fk", os.path.join(EXAMPLES, "puma560.yaml"), *map(str, q)]) == 0
    out, err = capsys.readouterr()
    assert err == ""
    expected = np.eye(4)
    for (a, alpha, d, theta), qi in zip(PUMA, q):
        expected = expected @ _dh_standard(a, alpha, d, theta + qi)
    if q == [0.0] * 6:  # the well-known zero pose (Corke's qz): x = a2 + a3, y = -d3, z = d4
        assert np.allclose(expected, [[1, 0, 0, 0.4521], [0, 1, 0, -0.15005], [0, 0, 1, 0.4318], [0, 0, 0, 1]])
    assert np.allclose(_printed_matrix(out), expected, atol=2e-6)


def test_cli_fk_modified_degrees_csv(capsys):
    """kuka_kr6.csv: modified DH, degrees, CSV; joint values given with --deg."""
    rows = [(0, 0, 0.4, 0), (0.025, -90, 0, -90), (0.315, 0, 0, 0), (0.035, -90, 0.365, 0), (0, 90, 0, 0), (0, -90, 0.08, 0)]
    q_deg = [10, -20, 30, 40, -50, 60]
    assert main(["fk", os.path.join(EXAMPLES, "kuka_kr6.csv"), "--deg", *map(str, q_deg)]) == 0
    expected = np.eye(4)
    for (a, alpha, d, theta), qi in zip(rows, q_deg):
        expected = expected @ _dh_modified(a, math.radians(alpha), d, math.radians(theta + qi))
    assert np.allclose(_printed_matrix(capsys.readouterr().out), expected, atol=2e-6)


def test_cli_fk_prismatic_base_tool_runtime_parameter(tmp_path, capsys):
    text = """\
name: arm
parameters: {L: null}
joints:
  - {type: revolute, a: L, alpha: pi/2}
  - {type: prismatic, theta: -pi/2, d: 0.1, limits: [0, 1]}
base: [[0,-1,0,0.5],[1,0,0,0],[0,0,1,0.2],[0,0,0,1]]
tool: [[1,0,0,0],[0,1,0,0],[0,0,1,0.1],[0,0,0,1]]
"""
    path = write(tmp_path, text)
    assert main(["fk", path, "0.4", "0.3", "--param", "L=0.25"]) == 0
    base = np.array([[0, -1, 0, 0.5], [1, 0, 0, 0], [0, 0, 1, 0.2], [0, 0, 0, 1]])
    expected = base @ _dh_standard(0.25, math.pi / 2, 0, 0.4) @ _dh_standard(0, 0, 0.1 + 0.3, -math.pi / 2) @ _trans(0, 0, 0.1)
    assert np.allclose(_printed_matrix(capsys.readouterr().out), expected, atol=2e-6)


def test_an_angle_beyond_a_turn_is_taken_as_written_when_the_unit_is_given(tmp_path):
    robot = load_robot(write(tmp_path, "angle_unit: rad\n" + one_joint(alpha=90), "arm.yaml"))
    assert robot.joints[0].alpha == 90
    assert load_robot(write(tmp_path, "angle_unit: deg\n" + one_joint(alpha=90), "deg.yaml")).joints[0].alpha == sp.pi / 2
