"""Robot model: read a robot file (YAML or CSV), validate it, and return plain frozen data.

The YAML format is a contract documented in the README. Every problem raises `RobotFileError`
naming the file, the field and what is wrong.
"""

from __future__ import annotations

import csv
import io
import keyword
import math
import os
import re
from dataclasses import dataclass

import sympy as sp
import yaml

from .errors import RobotFileError
from .exprparse import ExprSyntaxError, parse_expr_safe

IDENT = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")
# Names the generated code and the derivation use for themselves.
_RESERVED = re.compile(r"^(q\d+|c\d+|s\d+|d\d+q|r[1-3][1-3]|p[xyz]|T|pi|sqrt|cos|sin|tan|atan2|acos|asin|hypot|math|np|numpy|fabs|inf|nan|none|true|false|self|limits|q_seed|main|int|double|float|void|char|long|short|unsigned|signed|const|static|struct|return|if|else|for|while|do|switch|case|break|continue|goto|sizeof|typedef|enum|union|extern|register|volatile|auto|default|inline|restrict|bool|max|min|abs|len)$", re.IGNORECASE)

TOP_KEYS = {"name", "convention", "angle_unit", "parameters", "joints", "base", "tool", "description"}
JOINT_KEYS = {"type", "a", "alpha", "d", "theta", "limits"}
MAX_JOINTS = 6


@dataclass(frozen=True)
class Parameter:
    """A named constant of the robot file. It stays a symbol in the derivation.

    Attributes:
        name: identifier used in the file, the derivation and the generated code.
        value: exact value, or None when the user left it open (then it is a runtime argument).
    """

    name: str
    value: sp.Rational | None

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
class Robot:
    """A validated robot: name, DH convention, parameters, joints and fixed base/tool frames."""

    name: str
    convention: str
    parameters: tuple[Parameter, ...]
    joints: tuple[Joint, ...]
    base: tuple[tuple[float, ...], ...] | None
    tool: tuple[tuple[float, ...], ...] | None
    source: str

    def __post_init__(self) -> None:
        if self.convention not in ("standard", "modified"):
            raise ValueError(f"convention {self.convention!r}")
        if not IDENT.match(self.name):
            raise ValueError(f"robot name {self.name!r}")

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
    def free_parameters(self) -> tuple[Parameter, ...]:
        """Parameters without a value: runtime arguments of the generated solvers."""
        return tuple(p for p in self.parameters if p.value is None)


def _fail(path: str, field: str, problem: str) -> RobotFileError:
    return RobotFileError(path, field, problem)


def _expr(path: str, field: str, value: object, symbols: dict[str, sp.Symbol]) -> sp.Expr:
    try:
        return parse_expr_safe(value, symbols)
    except ExprSyntaxError as exc:
        raise _fail(path, field, str(exc)) from None


def _number(path: str, field: str, value: object, symbols: dict[str, sp.Symbol], values: dict) -> float:
    expr = _expr(path, field, value, symbols).subs(values)
    if expr.free_symbols:
        names = ", ".join(sorted(str(s) for s in expr.free_symbols))
        raise _fail(path, field, f"must be numeric, but parameter(s) {names} have no value")
    result = float(expr)
    if not math.isfinite(result):
        raise _fail(path, field, "must be a finite number")
    return result


def _matrix(path: str, field: str, value: object, symbols, values) -> tuple[tuple[float, ...], ...]:
    if not (isinstance(value, list) and len(value) == 4 and all(isinstance(r, list) and len(r) == 4 for r in value)):
        raise _fail(path, field, "must be a 4x4 list of rows, e.g. [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]")
    rows = tuple(
        tuple(_number(path, f"{field}[{i}][{j}]", v, symbols, values) for j, v in enumerate(row))
        for i, row in enumerate(value)
    )
    rot = [[rows[i][j] for j in range(3)] for i in range(3)]
    for i in range(3):
        for j in range(3):
            dot = sum(rot[k][i] * rot[k][j] for k in range(3))
            if abs(dot - (1.0 if i == j else 0.0)) > 1e-9:
                raise _fail(path, field, "is not a rigid transform: its 3x3 rotation block is not orthonormal")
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
        raise _fail(path, field, f"{what} must be a string, found {type(name).__name__}")
    if not IDENT.match(name):
        raise _fail(path, field, f"{what} {name!r} is not an identifier: use letters, digits and '_', starting with a letter")
    return name


def _build(path: str, data: dict, default_name: str) -> Robot:
    if not isinstance(data, dict):
        raise _fail(path, "", "the file must be a mapping with keys name, convention, joints, ...")
    unknown = sorted(set(map(str, data)) - TOP_KEYS)
    if unknown:
        raise _fail(path, unknown[0], f"unknown key (allowed: {', '.join(sorted(TOP_KEYS))})")
    name = _check_name(path, "name", data.get("name", default_name), "robot name")
    if keyword.iskeyword(name):
        raise _fail(path, "name", f"robot name {name!r} is a Python keyword")
    convention = data.get("convention", "standard")
    if convention not in ("standard", "modified"):
        raise _fail(path, "convention", f"must be 'standard' or 'modified', found {convention!r}")
    unit = data.get("angle_unit", "rad")
    if unit not in ("rad", "deg"):
        raise _fail(path, "angle_unit", f"must be 'rad' or 'deg', found {unit!r}")
    scale = sp.pi / 180 if unit == "deg" else sp.Integer(1)

    raw_params = data.get("parameters") or {}
    if not isinstance(raw_params, dict):
        raise _fail(path, "parameters", "must be a mapping of name: value (use null for a runtime parameter)")
    params: list[Parameter] = []
    for pname, pvalue in raw_params.items():
        field = f"parameters.{pname}"
        _check_name(path, field, pname, "parameter name")
        if _RESERVED.match(pname) or keyword.iskeyword(pname):
            raise _fail(path, field, f"parameter name {pname!r} clashes with a name ikgen uses itself; rename it")
        if pname.lower() in (name.lower(), name.upper().lower()):
            raise _fail(path, field, "parameter name must differ from the robot name")
        if pvalue is None:
            params.append(Parameter(pname, None))
            continue
        value = _expr(path, field, pvalue, {})
        if not value.is_number or not value.is_real:
            raise _fail(path, field, "must be a number")
        params.append(Parameter(pname, sp.nsimplify(value) if not value.is_Rational else value))
    symbols = {p.name: p.symbol for p in params}
    values = {p.symbol: p.value for p in params if p.value is not None}

    raw_joints = data.get("joints")
    if not isinstance(raw_joints, list) or not raw_joints:
        raise _fail(path, "joints", "must be a non-empty list of joint rows")
    if len(raw_joints) > MAX_JOINTS:
        raise _fail(path, "joints", f"has {len(raw_joints)} rows; ikgen derives closed forms for at most {MAX_JOINTS} joints")
    joints = []
    used: set[str] = set()
    for idx, row in enumerate(raw_joints, start=1):
        where = f"joints[{idx}]"
        if not isinstance(row, dict):
            raise _fail(path, where, "must be a mapping like {type: revolute, a: 0, alpha: 0, d: 0, theta: 0}")
        extra = sorted(set(map(str, row)) - JOINT_KEYS)
        if extra:
            raise _fail(path, f"{where}.{extra[0]}", f"unknown key (allowed: {', '.join(sorted(JOINT_KEYS))})")
        jtype = row.get("type", "revolute")
        jtype = {"R": "revolute", "P": "prismatic", "r": "revolute", "p": "prismatic"}.get(jtype, jtype)
        if jtype not in ("revolute", "prismatic"):
            raise _fail(path, f"{where}.type", f"must be 'revolute' or 'prismatic', found {jtype!r}")
        fields = {}
        for key in ("a", "alpha", "d", "theta"):
            parser = _Tracked(symbols)
            fields[key] = _expr(path, f"{where}.{key}", row.get(key, 0), parser)
            used |= parser.used
        for key in ("alpha", "theta"):
            fields[key] = sp.nsimplify(fields[key] * scale) if unit == "deg" else fields[key]
        for key in ("a", "d"):
            if fields[key].has(sp.pi):
                raise _fail(path, f"{where}.{key}", "a length cannot contain pi")
        limits = row.get("limits")
        if limits is not None:
            if not (isinstance(limits, list) and len(limits) == 2):
                raise _fail(path, f"{where}.limits", "must be a list [lo, hi]")
            lo, hi = (_number(path, f"{where}.limits", v, symbols, values) for v in limits)
            if jtype == "revolute" and unit == "deg":
                lo, hi = math.radians(lo), math.radians(hi)
            if not lo < hi:
                raise _fail(path, f"{where}.limits", f"lower limit {lo:g} must be below upper limit {hi:g}")
            limits = (lo, hi)
        joints.append(Joint(idx, jtype, fields["a"], fields["alpha"], fields["d"], fields["theta"], limits))
    unused = [p.name for p in params if p.name not in used]
    del unused  # unused parameters are allowed (they may document the arm)
    base = _matrix(path, "base", data["base"], symbols, values) if data.get("base") is not None else None
    tool = _matrix(path, "tool", data["tool"], symbols, values) if data.get("tool") is not None else None
    return Robot(name, convention, tuple(params), tuple(joints), base, tool, os.path.basename(path))


class _Tracked(dict):
    """A symbol table that remembers which names an expression used."""

    def __init__(self, symbols):
        super().__init__(symbols)
        self.used: set[str] = set()

    def __getitem__(self, key):
        self.used.add(key)
        return super().__getitem__(key)


def _yaml_data(path: str, text: str) -> object:
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = f"line {mark.line + 1}" if mark is not None else "YAML"
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise _fail(path, line, f"YAML syntax error: {problem}") from None


def _csv_data(path: str, text: str) -> dict:
    """CSV: header comments `# key: value`, then a header row `type,a,alpha,d,theta[,lo,hi]`."""
    meta: dict = {}
    body = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if stripped.startswith("#"):
            key, sep, value = stripped[1:].partition(":")
            key, value = key.strip(), value.strip()
            if not sep or not IDENT.match(key):
                continue  # a plain comment
            if key == "parameters":
                params = {}
                for item in filter(None, (v.strip() for v in value.split(","))):
                    pname, eq, pval = item.partition("=")
                    if not eq:
                        raise _fail(path, f"line {lineno}", f"parameter {item!r} must be written name=value")
                    pval = pval.strip()
                    params[pname.strip()] = None if pval in ("", "null") else pval
                meta["parameters"] = params
            elif key in ("name", "convention", "angle_unit"):
                meta[key] = value
            else:
                raise _fail(path, f"line {lineno}", f"unknown header key {key!r} (allowed: name, convention, angle_unit, parameters)")
        elif stripped:
            body.append(line)
    reader = csv.reader(io.StringIO("\n".join(body)))
    rows = [[c.strip() for c in r] for r in reader if any(c.strip() for c in r)]
    if not rows:
        raise _fail(path, "joints", "the CSV has no header row and no joints")
    header = [h.lower() for h in rows[0]]
    required = ["type", "a", "alpha", "d", "theta"]
    if header[:5] != required or header[5:] not in ([], ["lo", "hi"]):
        raise _fail(path, "header", "columns must be type,a,alpha,d,theta or type,a,alpha,d,theta,lo,hi")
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

    Raises:
        RobotFileError: with the file, the field and the problem.
    """
    path = os.fspath(path)
    try:
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
    except OSError as exc:
        raise _fail(path, "", f"cannot read the file ({exc.strerror})") from None
    stem = re.sub(r"[^A-Za-z0-9_]", "_", os.path.splitext(os.path.basename(path))[0])
    if not stem or not stem[0].isalpha():
        stem = "robot_" + stem
    data = _csv_data(path, text) if path.lower().endswith(".csv") else _yaml_data(path, text)
    return _build(path, data, stem)
