"""Robot model: read a robot file (YAML or CSV), validate it, and return plain frozen data.

The YAML format is a contract documented in the README. Every problem raises `RobotFileError`
naming the file, the field and what is wrong.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import keyword
import math
import os
import re
from dataclasses import dataclass

import sympy as sp
import yaml

from .errors import RobotFileError, UsageError
from .exprparse import ExprSyntaxError, parse_expr_safe

IDENT = re.compile(r"[A-Za-z][A-Za-z0-9_]*\Z", re.ASCII)  # \Z: "$" would accept a trailing newline

# Names the derivation and the generated Python, C and LaTeX use for themselves; no parameter may
# take them. Compared case-insensitively: Px next to px only confuses.
_RESERVED_PATTERN = re.compile(r"(q\d+|c\d+|s\d+|d\d+q|r[1-3][1-3]|p[xyz]|ikgen_\w*)\Z", re.IGNORECASE | re.ASCII)
_RESERVED_NAMES = frozenset(
    name.lower()
    for name in """
    pi sqrt cos sin tan atan atan2 acos asin cosh sinh tanh exp log log10 pow fabs fmod fmax fmin floor ceil
    round hypot copysign isnan isfinite isinf nan inf infinity huge_val null m_pi size_t math np numpy
    abs min max len float int bool range tuple list dict zip enumerate hasattr print sum any all map
    none true false self main
    auto break case char const continue default do double else enum extern for goto if inline long
    register restrict return short signed sizeof static struct switch typedef union unsigned void
    volatile while
    new delete this template typename namespace operator private public protected virtual friend catch
    throw explicit mutable nullptr export decltype alignas alignof constexpr noexcept static_assert
    thread_local wchar_t char16_t char32_t reinterpret_cast static_cast const_cast dynamic_cast typeid
    bitand bitor compl xor xor_eq and_eq or_eq not_eq
    """.split()
) | frozenset(k.lower() for k in keyword.kwlist + keyword.softkwlist)
# Arguments, locals and globals of the generated solvers. Only a runtime (null) parameter appears in
# the generated code under its own name; known values are folded in.
_SOLVER_NAMES = frozenset(
    name.lower()
    for name in """
    fk solve solve_ex solve_batch q q_seed q_out limits check free_mask opt one T Ts rows row trow err
    sol sols tgt counts raw masks col keep lim lo hi shift move diff order dist acc cur dc seed seeds total
    qi d f i j k m n_joints max_solutions revolute parameters runtime_parameters check_default
    """.split()
)


def _reserved(name: str, runtime: bool) -> bool:
    lowered = name.lower()
    return (lowered in _RESERVED_NAMES or bool(_RESERVED_PATTERN.match(name))
            or (runtime and lowered in _SOLVER_NAMES))


TOP_KEYS = {"name", "convention", "angle_unit", "parameters", "joints", "base", "tool", "description", "task", "free"}
# What is solved for (IKFast's IK types): the full pose, the tool origin, the tool origin and its z axis,
# a planar (x, y, phi) target, or the tool orientation.
TASKS = ("pose", "position", "position+direction", "planar", "rotation")
JOINT_KEYS = {"type", "a", "alpha", "d", "theta", "limits"}
FULL_TURN = 2.0 * math.pi + 1e-9  # |alpha|, |theta| above this without an angle_unit: a table in degrees
MAX_JOINTS = 6  # closed forms without free joints; derive.py refuses more (files may hold any number)


@dataclass(frozen=True)
class Parameter:
    """A named constant of the robot file. It stays a symbol in the derivation.

    Attributes:
        name: identifier used in the file, the derivation and the generated code.
        value: exact number (a rational, or e.g. sqrt(2)/2), or None when the user left it open
            (then it is a runtime argument).
    """

    name: str
    value: sp.Expr | None

    @property
    def symbol(self) -> sp.Symbol:
        return sp.Symbol(self.name, real=True)


@dataclass(frozen=True)
class Joint:
    """One DH row. Angles are in radians, lengths in the file's length unit.

    Attributes:
        index: 1-based position from the base.
        type: "revolute" (DH angle = theta + q) or "prismatic" (DH length = d + q).
        a, alpha, d, theta: exact SymPy expressions over the parameter symbols.
        limits: (lo, hi) in [rad] or [m], or None.
    """

    index: int
    type: str
    a: sp.Expr
    alpha: sp.Expr
    d: sp.Expr
    theta: sp.Expr
    limits: tuple[float, float] | None

    @property
    def revolute(self) -> bool:
        return self.type == "revolute"

    def __post_init__(self) -> None:
        if self.type not in ("revolute", "prismatic"):
            raise ValueError(f"joint type {self.type!r}")
        if self.limits is not None and not self.limits[0] < self.limits[1]:
            raise ValueError("limits must satisfy lo < hi")


@dataclass(frozen=True)
class SnapReport:
    """What snapping a URDF chain to exact structure changed (see `ikgen.urdf`).

    Attributes:
        tolerance: the snap tolerance [rad]; lengths use tolerance * length_scale [m].
        length_scale: L, the sum of the lengths of the chain's joint offsets [m].
        max_angle: largest change of an angle (rpy, axis direction, twist, offset, axis pair) [rad].
        max_length: largest change of a length (xyz, a, d, axis distance) [m].
        fk_position, fk_rotation: largest difference between the snapped model's FK and the URDF's,
            over q = 0 and random joint vectors within the limits [m], [rad].
        entries: one line per snapped number, e.g. "joint j2 origin rpy -1.5708 0 0 -> -pi/2 0 0 (3.7e-06 rad)".
        relations: the relation of each pair of consecutive axes: skew, intersecting, parallel, coincident.
    """

    tolerance: float
    length_scale: float
    max_angle: float
    max_length: float
    fk_position: float
    fk_rotation: float
    entries: tuple[str, ...] = ()
    relations: tuple[str, ...] = ()

    @property
    def changed(self) -> bool:
        return self.fk_position > 0.0 or self.fk_rotation > 0.0

    @property
    def gap(self) -> float:
        """How far snapping moved the FK: the larger of the position (relative to L) and the rotation."""
        return max(self.fk_position / max(self.length_scale, 1e-9), self.fk_rotation)

    def summary(self) -> str:
        """One line for progress messages and file headers."""
        if self.tolerance <= 1e-12 and not self.entries:
            return ("not snapped: the table reproduces the URDF's FK to about 1e-12 "
                    "(--snap TOL snaps rounded numbers to exact structure)")
        if self.tolerance <= 1e-12:
            return (f"not snapped, except {len(self.entries)} nearly parallel axis pair(s) made parallel, whose common "
                    f"normal lies too far away for doubles: FK within {self.fk_position:.1e} m / "
                    f"{self.fk_rotation:.1e} rad of the URDF")
        if not self.changed:
            return f"nothing to snap with tolerance {self.tolerance:g}: the DH model reproduces the URDF exactly"
        count = f"{len(self.entries)} number{'' if len(self.entries) == 1 else 's'}"
        return (f"snapped with tolerance {self.tolerance:g}: {count}, max change "
                f"{self.max_angle:.1e} rad / {self.max_length:.1e} m; FK moves by at most "
                f"{self.fk_position:.1e} m / {self.fk_rotation:.1e} rad")


@dataclass(frozen=True)
class Robot:
    """A validated robot: name, DH convention, parameters, joints and fixed base/tool frames.

    A robot read from a URDF also carries the URDF names of its joints (joint i of the solver is the
    URDF joint `joint_names[i-1]`, with the same value), the chain's links, the snap report, and the
    exact (unsnapped) model when snapping changed the table.
    """

    name: str
    convention: str
    parameters: tuple[Parameter, ...]
    joints: tuple[Joint, ...]
    base: tuple[tuple[float, ...], ...] | None
    tool: tuple[tuple[float, ...], ...] | None
    source: str
    task: str = "pose"
    joint_names: tuple[str, ...] = ()
    base_link: str = ""
    tip_link: str = ""
    exact: Robot | None = None  # FK equal to the URDF's to ~1e-12; None when snapping changed nothing
    snap: SnapReport | None = None
    free: tuple[int, ...] = ()  # free joints (1-based): runtime inputs of the solver, in this order
    swivel: bool = False  # the arm angle of an SRS arm is the solver's one free input (free: swivel)

    def __post_init__(self) -> None:
        if self.convention not in ("standard", "modified"):
            raise ValueError(f"convention {self.convention!r}")
        if self.task not in TASKS:
            raise ValueError(f"task {self.task!r}")
        if not IDENT.match(self.name):
            raise ValueError(f"robot name {self.name!r}")
        if self.joint_names and len(self.joint_names) != len(self.joints):
            raise ValueError(f"{len(self.joint_names)} joint names for {len(self.joints)} joints")
        if self.exact is not None and self.exact.n != len(self.joints):
            raise ValueError("the exact model has another number of joints")
        if len(set(self.free)) != len(self.free) or not all(1 <= j <= len(self.joints) for j in self.free):
            raise ValueError(f"free joints {self.free!r}")

    @property
    def n(self) -> int:
        return len(self.joints)

    @property
    def symbols(self) -> dict[str, sp.Symbol]:
        return {p.name: p.symbol for p in self.parameters}

    @property
    def values(self) -> dict[sp.Symbol, sp.Rational]:
        """Known parameter values, by symbol."""
        return {p.symbol: p.value for p in self.parameters if p.value is not None}

    @property
    def n_free(self) -> int:
        """The solver's free inputs: the free joints, or the arm angle."""
        return len(self.free) + int(self.swivel)

    @property
    def free_parameters(self) -> tuple[Parameter, ...]:
        """Parameters without a value: runtime arguments of the generated solvers."""
        return tuple(p for p in self.parameters if p.value is None)


_MAX_FILE_BYTES = 1 << 20  # robot files are a few hundred bytes; this bounds what a bad file costs
_HINT_PARAM_VALUE = "a parameter value is a number or an expression over pi and sqrt, not over other parameters"


def _clean(text: str, limit: int | None = None) -> str:
    """Keep messages on one line: escape control characters and shorten what came from the file."""
    text = "".join(ch if ch.isprintable() else repr(ch)[1:-1] for ch in text)
    return text if limit is None or len(text) <= limit else text[: limit - 3] + "..."


def _fail(path: str, field: str, problem: str) -> RobotFileError:
    return RobotFileError(_clean(path), _clean(field, 80), _clean(problem, 300))


def _kind(value: object) -> str:
    """The YAML word for the type of a value, for messages."""
    if value is None:
        return "null"
    return {bool: "a boolean", str: "a string", int: "an integer", float: "a number", list: "a list",
            dict: "a mapping"}.get(type(value), type(value).__name__)


def _expr(path: str, field: str, value: object, symbols: dict[str, sp.Symbol], values: dict,
          hint: str = "define it under 'parameters'") -> sp.Expr:
    """Parse an entry, then check it is a finite real number once the known parameter values are in."""
    try:
        expr = parse_expr_safe(value, symbols, hint=hint)
    except ExprSyntaxError as exc:
        raise _fail(path, field, str(exc)) from None
    sub = expr.xreplace(values) if values else expr
    if sub.free_symbols:
        return expr  # depends on a runtime parameter: checked when its value is known
    if sub.has(sp.zoo, sp.oo, -sp.oo, sp.nan):
        raise _fail(path, field, "divides by zero with the parameter values given")
    try:
        z = complex(sp.N(sub, 20))
    except (TypeError, ValueError, OverflowError):
        raise _fail(path, field, "is not a finite real number with the parameter values given") from None
    if abs(z.imag) > 1e-12 * max(1.0, abs(z.real)):
        raise _fail(path, field, "is not a real number with the parameter values given (square root of a negative?)")
    if not math.isfinite(z.real) or abs(z.real) > 1.79e308:
        raise _fail(path, field, "is out of range with the parameter values given")
    return expr


def _number(path: str, field: str, value: object, symbols: dict[str, sp.Symbol], values: dict) -> sp.Expr:
    """An entry that must have a value now (limits, base, tool): exact, without free symbols."""
    expr = _expr(path, field, value, symbols, values).xreplace(values)
    if expr.free_symbols:
        names = ", ".join(sorted(str(s) for s in expr.free_symbols))
        raise _fail(path, field, f"must be numeric, but parameter(s) {names} have no value (null)")
    return expr


def _matrix(path: str, field: str, value: object, symbols, values) -> tuple[tuple[float, ...], ...] | None:
    if not (isinstance(value, list) and len(value) == 4 and all(isinstance(r, list) and len(r) == 4 for r in value)):
        raise _fail(path, field, f"must be a 4x4 list of rows, e.g. [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]], found {_kind(value)}")
    rows = tuple(
        tuple(float(_number(path, f"{field}[{i}][{j}]", v, symbols, values)) for j, v in enumerate(row))
        for i, row in enumerate(value)
    )
    hint = "; write exact entries such as sqrt(2)/2 rather than rounded decimals"
    rot = [[rows[i][j] for j in range(3)] for i in range(3)]
    for i in range(3):
        for j in range(3):
            dot = sum(rot[k][i] * rot[k][j] for k in range(3))
            if abs(dot - (1.0 if i == j else 0.0)) > 1e-9:
                raise _fail(path, field, "is not a rigid transform: its 3x3 rotation block is not orthonormal" + hint)
    det = (
        rot[0][0] * (rot[1][1] * rot[2][2] - rot[1][2] * rot[2][1])
        - rot[0][1] * (rot[1][0] * rot[2][2] - rot[1][2] * rot[2][0])
        + rot[0][2] * (rot[1][0] * rot[2][1] - rot[1][1] * rot[2][0])
    )
    if det < 0:
        raise _fail(path, field, "is not a rigid transform: its rotation block is a reflection (det = -1)")
    if rows[3] != (0.0, 0.0, 0.0, 1.0):
        raise _fail(path, field, "is not a rigid transform: the last row must be [0, 0, 0, 1]")
    identity = tuple(tuple(1.0 if i == j else 0.0 for j in range(4)) for i in range(4))
    return None if rows == identity else rows


def _check_name(path: str, field: str, name: object, what: str) -> str:
    if not isinstance(name, str):
        raise _fail(path, field, f"{what} must be a string, found {_kind(name)}")
    if not IDENT.match(name):
        raise _fail(path, field, f"{what} {name!r} is not an identifier: use letters, digits and '_', starting with a letter")
    return name


def _choice(path: str, field: str, value: object, allowed: tuple[str, ...]) -> str:
    if not (isinstance(value, str) and value in allowed):
        shown = repr(value) if isinstance(value, str) else _kind(value)
        raise _fail(path, field, f"must be {' or '.join(repr(a) for a in allowed)}, found {shown}")
    return value


def _parameters(path: str, raw: object, robot_name: str) -> list[Parameter]:
    if raw is None:
        return []
    if not isinstance(raw, dict):
        raise _fail(path, "parameters", f"must be a mapping of name: value (null for a runtime parameter), found {_kind(raw)}")
    params = []
    for pname, pvalue in raw.items():
        field = f"parameters.{pname}"
        _check_name(path, field, pname, "parameter name")
        if _reserved(pname, runtime=pvalue is None):
            what = "runtime parameter" if pvalue is None and pname.lower() in _SOLVER_NAMES else "parameter name"
            raise _fail(path, field, f"{what} {pname!r} clashes with a name the generated code uses "
                                     f"(q1, c1, s1, r11, px, pi, sqrt, keywords, solver locals, ...); "
                                     f"rename it, e.g. to 'k_{pname}'")
        if pname.lower() == robot_name.lower() or pname.lower().startswith(robot_name.lower() + "_"):
            raise _fail(path, field, f"parameter name {pname!r} clashes with the robot name {robot_name!r}, "
                                     f"which prefixes the generated functions; rename it")
        if pvalue is None:
            params.append(Parameter(pname, None))
            continue
        params.append(Parameter(pname, _expr(path, field, pvalue, {}, {}, hint=_HINT_PARAM_VALUE)))
    return params


SNAP_ANGLE = 1e-12  # [rad]: a number this close to k*pi/12 is that multiple of pi


def snap_angle(angle: sp.Expr) -> sp.Expr:
    """k*pi/12 exactly when a numeric angle is within SNAP_ANGLE of it (1.5707963267948966 -> pi/2)."""
    if angle.free_symbols:
        return angle
    value = float(angle)
    k = round(value / (math.pi / 12))
    exact = sp.pi * sp.Rational(k, 12)
    if abs(value - k * math.pi / 12) <= SNAP_ANGLE and angle != exact:
        return exact
    return angle


def name_lengths(robot: "Robot") -> "Robot":
    """The robot with every numeric DH length named as the textbook names it: a_i, d_i (standard DH) or
    a_{i-1}, d_i (modified DH), a parameter with that value, so that a derivation reads
    c3 = (x^2 + y^2 - a2^2 - a3^2) / (2 a2 a3). Zero lengths, prismatic offsets and lengths that already
    use parameters stay as they are; a name the file already uses is left alone."""
    taken = {p.name.lower() for p in robot.parameters} | {robot.name.lower()}
    params = list(robot.parameters)
    joints = []
    for j in robot.joints:
        fields = {}
        for key in ("a", "d"):
            value = getattr(j, key)
            index = j.index - 1 if key == "a" and robot.convention == "modified" else j.index
            name = f"{key}{index}"
            if (value.free_symbols or value == 0 or (key == "d" and not j.revolute) or name.lower() in taken
                    or name.lower().startswith(robot.name.lower() + "_")):
                continue
            taken.add(name.lower())
            params.append(Parameter(name, value))
            fields[key] = sp.Symbol(name, real=True)
        joints.append(dataclasses.replace(j, **fields) if fields else j)
    if len(params) == len(robot.parameters):
        return robot
    return dataclasses.replace(robot, parameters=tuple(params), joints=tuple(joints))


def _joint(path: str, idx: int, row: object, unit: str, symbols: dict, values: dict, unit_given: bool = True) -> Joint:
    where = f"joints[{idx}]"
    if not isinstance(row, dict):
        raise _fail(path, where, f"must be a mapping like {{type: revolute, a: 0, alpha: 0, d: 0, theta: 0}}, found {_kind(row)}")
    extra = sorted(set(map(str, row)) - JOINT_KEYS)
    if extra:
        raise _fail(path, f"{where}.{extra[0]}", f"unknown key (allowed: {', '.join(sorted(JOINT_KEYS))})")
    jtype = row.get("type", "revolute")
    if isinstance(jtype, str):
        jtype = {"R": "revolute", "P": "prismatic", "r": "revolute", "p": "prismatic"}.get(jtype, jtype)
    jtype = _choice(path, f"{where}.type", jtype, ("revolute", "prismatic"))
    scale = sp.pi / 180 if unit == "deg" else sp.Integer(1)
    fields = {}
    for key in ("a", "alpha", "d", "theta"):
        fields[key] = _expr(path, f"{where}.{key}", row.get(key, 0), symbols, values)
    for key in ("alpha", "theta"):
        value = fields[key]
        if not unit_given and not value.free_symbols and abs(float(value)) > FULL_TURN:
            # a textbook table in degrees read as radians: 90 rad is no one's twist
            raise _fail(path, f"{where}.{key}", f"{float(value):g} rad is more than a full turn; for a table in degrees "
                                                f"write angle_unit: deg (or give the angle in rad, e.g. pi/2)")
        fields[key] = snap_angle(value * scale)
    limits = row.get("limits")
    if limits is not None:
        if not (isinstance(limits, list) and len(limits) == 2):
            n = f"{len(limits)} entries" if isinstance(limits, list) else _kind(limits)
            raise _fail(path, f"{where}.limits", f"must be a list [lo, hi], found {n}")
        lo, hi = (_number(path, f"{where}.limits", v, symbols, values) for v in limits)
        if jtype == "revolute":
            lo, hi = lo * scale, hi * scale
        lo, hi = float(lo), float(hi)
        if not lo < hi:
            raise _fail(path, f"{where}.limits", f"lower limit {lo:g} must be below upper limit {hi:g}")
        limits = (lo, hi)
    return Joint(idx, jtype, fields["a"], fields["alpha"], fields["d"], fields["theta"], limits)


def with_free(source: str, field: str, spec: object, robot: "Robot") -> "Robot":
    """robot with the free inputs of `spec`: the word swivel (the arm angle of an SRS arm), or free joints
    (see free_joints)."""
    if isinstance(spec, str) and spec.strip() == "swivel":
        return dataclasses.replace(robot, free=(), swivel=True)
    return dataclasses.replace(robot, free=free_joints(source, field, spec, robot), swivel=False)


def free_joints(source: str, field: str, spec: object, robot: "Robot") -> tuple[int, ...]:
    """Free joints from a list (or comma-separated text) of 1-based indices, q<j>, or URDF joint names.

    Raises:
        RobotFileError: naming the file (or option) and the item that is not a joint of the robot.
    """
    if isinstance(spec, str):
        items = [t.strip() for t in spec.split(",") if t.strip()]
    elif isinstance(spec, (list, tuple)):
        items = list(spec)
    elif isinstance(spec, int) and not isinstance(spec, bool):
        items = [spec]
    else:
        raise _fail(source, field, f"must be a list of joints (1-based numbers or joint names), found {_kind(spec)}")
    out = []
    names = {name: i + 1 for i, name in enumerate(robot.joint_names)}
    for item in items:
        if isinstance(item, bool):
            j = None
        elif isinstance(item, int):
            j = item
        elif isinstance(item, str) and item.isdigit():
            j = int(item)
        elif isinstance(item, str) and re.fullmatch(r"q\d+", item):
            j = int(item[1:])
        elif isinstance(item, str) and item in names:
            j = names[item]
        else:
            j = None
        if j is None or not 1 <= j <= robot.n:
            known = f"1..{robot.n}" + (", " + ", ".join(robot.joint_names) if robot.joint_names else "")
            raise _fail(source, field, f"{_clean(str(item), 40)!r} is not a joint of {robot.name} (joints: {known})")
        if j in out:
            raise _fail(source, field, f"joint {j} is given twice")
        out.append(j)
    return tuple(out)


def _build(path: str, data: object, default_name: str) -> Robot:
    if not isinstance(data, dict):
        raise _fail(path, "", f"the file must be a mapping with keys name, convention, joints, ..., found {_kind(data)}")
    unknown = sorted(set(map(str, data)) - TOP_KEYS)
    if unknown:
        raise _fail(path, unknown[0], f"unknown key (allowed: {', '.join(sorted(TOP_KEYS))})")
    name = _check_name(path, "name", data.get("name", default_name), "robot name")
    if keyword.iskeyword(name):
        raise _fail(path, "name", f"robot name {name!r} is a Python keyword")
    if data.get("description") is not None and not isinstance(data["description"], str):
        raise _fail(path, "description", f"must be a string, found {_kind(data['description'])}")
    convention = _choice(path, "convention", data.get("convention", "standard"), ("standard", "modified"))
    unit = _choice(path, "angle_unit", data.get("angle_unit", "rad"), ("rad", "deg"))
    task = _choice(path, "task", data.get("task", "pose"), TASKS)

    params = _parameters(path, data.get("parameters"), name)
    symbols = {p.name: p.symbol for p in params}
    values = {p.symbol: p.value for p in params if p.value is not None}

    raw_joints = data.get("joints")
    if raw_joints is None:
        raise _fail(path, "joints", "is missing: give a list of joint rows, base to tip")
    if not isinstance(raw_joints, list) or not raw_joints:
        found = "an empty list" if raw_joints == [] else _kind(raw_joints)
        raise _fail(path, "joints", f"must be a non-empty list of joint rows, found {found}")
    joints = tuple(_joint(path, idx, row, unit, symbols, values, "angle_unit" in data)
                   for idx, row in enumerate(raw_joints, start=1))
    base = _matrix(path, "base", data["base"], symbols, values) if data.get("base") is not None else None
    tool = _matrix(path, "tool", data["tool"], symbols, values) if data.get("tool") is not None else None
    robot = Robot(name, convention, tuple(params), joints, base, tool, os.path.basename(path), task)
    if data.get("free") is not None:
        robot = with_free(path, "free", data["free"], robot)
    return robot


_MAX_YAML_DEPTH = 16  # robot files nest 4 deep; PyYAML's scanner is quadratic in the depth


class _Loader(yaml.SafeLoader):
    """safe_load, except that a key given twice is an error instead of a silent overwrite, and deep
    nesting stops early."""

    def _depth_guard(self, depth: int) -> None:
        if depth >= _MAX_YAML_DEPTH:
            raise yaml.scanner.ScannerError(None, None, f"nested too deeply (at most {_MAX_YAML_DEPTH} levels)",
                                            self.get_mark())

    def fetch_flow_collection_start(self, TokenClass) -> None:
        self._depth_guard(self.flow_level)
        super().fetch_flow_collection_start(TokenClass)

    def add_indent(self, column: int) -> bool:
        self._depth_guard(len(self.indents))
        return super().add_indent(column)


def _mapping_without_duplicates(loader: _Loader, node: yaml.MappingNode, deep: bool = False) -> dict:
    seen = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=True)
        try:
            duplicate = key in seen
        except TypeError:
            continue  # unhashable: construct_mapping reports it
        if duplicate:
            raise yaml.constructor.ConstructorError(
                "while constructing a mapping", node.start_mark, f"duplicate key {key!r}", key_node.start_mark)
        seen.add(key)
    return loader.construct_mapping(node, deep=deep)


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _mapping_without_duplicates)


def _yaml_data(path: str, text: str) -> object:
    try:
        return yaml.load(text, Loader=_Loader)  # noqa: S506 - a SafeLoader subclass
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = f"line {mark.line + 1}" if mark is not None else "YAML"
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise _fail(path, line, f"YAML syntax error: {problem}") from None
    except RecursionError:
        raise _fail(path, "YAML", "nested too deeply") from None
    except ValueError as exc:  # e.g. an integer with more than 4300 digits
        raise _fail(path, "YAML", f"cannot be read: {exc}") from None


def _csv_data(path: str, text: str) -> dict:
    """CSV: header comments `# key: value`, then a header row `type,a,alpha,d,theta[,lo,hi]`."""
    meta: dict = {}
    body = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if stripped.startswith("#"):
            key, sep, value = stripped[1:].partition(":")
            key, value = key.strip(), value.strip()
            if not sep or key not in ("name", "convention", "angle_unit", "parameters", "task", "free"):
                continue  # a plain comment
            if key in meta:
                raise _fail(path, f"line {lineno}", f"header key {key!r} is given twice")
            if key == "parameters":
                params = {}
                for item in filter(None, (v.strip() for v in value.split(","))):
                    pname, eq, pval = item.partition("=")
                    pname, pval = pname.strip(), pval.strip()
                    if not eq:
                        raise _fail(path, f"line {lineno}", f"parameter {item!r} must be written name=value")
                    if pname in params:
                        raise _fail(path, f"parameters.{pname}", "is defined twice")
                    params[pname] = None if pval in ("", "null") else pval
                meta["parameters"] = params
            else:
                meta[key] = value
        elif stripped:
            body.append(line)
    try:
        rows = [[c.strip() for c in r] for r in csv.reader(io.StringIO("\n".join(body))) if any(c.strip() for c in r)]
    except csv.Error as exc:
        raise _fail(path, "CSV", f"cannot be read: {exc}") from None
    if not rows:
        raise _fail(path, "joints", "the CSV has no header row and no joints")
    header = [h.lower() for h in rows[0]]
    required = ["type", "a", "alpha", "d", "theta"]
    if header[:5] != required or header[5:] not in ([], ["lo", "hi"]):
        raise _fail(path, "header", f"columns must be type,a,alpha,d,theta or type,a,alpha,d,theta,lo,hi, found {','.join(rows[0])}")
    joints = []
    for i, row in enumerate(rows[1:], start=1):
        if len(row) != len(header):
            raise _fail(path, f"joints[{i}]", f"has {len(row)} columns, expected {len(header)}")
        joint = dict(zip(required, row[:5]))
        if len(header) == 7 and (row[5] or row[6]):
            joint["limits"] = [row[5], row[6]]
        joints.append(joint)
    meta["joints"] = joints
    return meta


def load_robot(path: str | os.PathLike) -> Robot:
    """Read and validate a robot file (.yaml/.yml or .csv).

    Args:
        path: the robot file; names ending in .csv are read as CSV, all others as YAML.

    Returns:
        The validated robot.

    Raises:
        RobotFileError: with the file, the field and the problem.
    """
    path = os.fspath(path)
    try:
        with open(path, "rb") as fh:
            raw = fh.read(_MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise _fail(path, "", f"cannot read the file ({exc.strerror or exc})") from None
    if len(raw) > _MAX_FILE_BYTES:
        raise _fail(path, "", f"is larger than {_MAX_FILE_BYTES // 1024} KiB; this is not a robot file")
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise _fail(path, "", f"is not UTF-8 text (byte 0x{raw[exc.start]:02x} at offset {exc.start})") from None
    stem = re.sub(r"[^A-Za-z0-9_]", "_", os.path.splitext(os.path.basename(path))[0])
    if not stem or not stem[0].isalpha():
        stem = "robot_" + stem
    data = _csv_data(path, text) if path.lower().endswith(".csv") else _yaml_data(path, text)
    return _build(path, data, stem)


URDF_OPTIONS = ("base", "tip", "name", "convention", "snap")  # the keyword options of load_any


def load_any(path: str | os.PathLike, base: str | None = None, tip: str | None = None, name: str | None = None,
             convention: str | None = None, snap: float | None = None) -> Robot:
    """Read a robot file of any supported kind: .urdf through `ikgen.urdf`, others with `load_robot`.

    Args:
        path: the robot file.
        base, tip, name, convention, snap: URDF options (see `ikgen.urdf.load_urdf`); None for the defaults.

    Returns:
        The robot (for a URDF: the snapped model, with its exact model, joint names and links).

    Raises:
        RobotFileError: a bad file.
        UsageError: a URDF option given with a DH file.
    """
    path = os.fspath(path)
    if path.lower().endswith(".urdf"):
        from . import urdf

        return urdf.load_urdf(path, base=base, tip=tip, name=name, convention=convention or "standard",
                              snap=urdf.DEFAULT_SNAP if snap is None else snap)
    given = [opt for opt, v in (("--base", base), ("--tip", tip), ("--name", name), ("--convention", convention),
                                ("--snap", snap)) if v is not None]
    if given:
        raise UsageError(f"{_clean(path, 200)}: {given[0]} applies to URDF files only (this is a DH table)")
    return load_robot(path)
