"""Write a robot model as a robot file in ikgen's documented YAML format (the `ikgen dh` output).

The text loads back with `robot.load_robot` to the same exact numbers: rationals with a power-of-ten
denominator are written as decimals, rational multiples of pi as `k*pi/m`, other exact numbers in the
robot-file expression grammar; floats (limits, base and tool entries) as their shortest repr.
"""

from __future__ import annotations

from decimal import Decimal, localcontext

import sympy as sp

from . import __version__
from .robot import Robot


def exact_text(expr: sp.Expr) -> str:
    """An exact number in the robot-file grammar: 0.089159, -pi/2, 5*pi/12, 1/3, sqrt(2)/2."""
    if expr == 0:
        return "0"
    if expr.is_Rational:
        return _rational_text(expr)
    k = expr / sp.pi
    if k.is_Rational:
        num, den = abs(k.p), k.q
        text = ("pi" if num == 1 else f"{num}*pi") + ("" if den == 1 else f"/{den}")
        return ("-" if k < 0 else "") + text
    return sp.sstr(expr)


def _rational_text(r: sp.Rational) -> str:
    q = r.q
    for f in (2, 5):
        while q % f == 0:
            q //= f
    if q != 1:
        return sp.sstr(r)  # e.g. 1/3: the grammar reads it exactly
    with localcontext() as ctx:
        ctx.prec = 200
        text = format(Decimal(r.p) / Decimal(r.q), "f")
    return text.rstrip("0").rstrip(".") if "." in text else text


def _float_text(x: float) -> str:
    x = x + 0.0  # no negative zero
    return str(int(x)) if x == int(x) and abs(x) < 1e15 else repr(x)


def _one_line(text: str) -> str:
    return "".join(ch if ch.isprintable() else repr(ch)[1:-1] for ch in text)


def _matrix_text(M) -> str:
    return "[" + ", ".join("[" + ", ".join(_float_text(v) for v in row) + "]" for row in M) + "]"


def dump_yaml(robot: Robot) -> str:
    """The robot as a YAML robot file, with comments naming the URDF joints.

    Args:
        robot: any robot; one read from a URDF gets its chain, joint names and snap report in comments.

    Returns:
        The file text (deterministic: the same robot gives the same bytes).
    """
    lines = []
    if robot.joint_names:
        lines.append(f"# {robot.name}: {robot.convention} DH table of the URDF chain {_one_line(robot.base_link)} -> "
                     f"{_one_line(robot.tip_link)} in {_one_line(robot.source)}, written by ikgen {__version__}.")
        lines.append("# Joint q_i is the position of the URDF joint named on row i (same value and sign); the pose is")
        lines.append(f"# T = base * A1(q1) ... A{robot.n}(q{robot.n}) * tool, the tip link in the base link [m].")
    else:
        lines.append(f"# {robot.name}: {robot.convention} DH table written by ikgen {__version__}.")
    if robot.convention == "modified":
        lines.append("# Modified (Craig) DH: row i holds alpha_{i-1}, a_{i-1}, d_i, theta_i.")
    if robot.snap is not None:
        lines.append("# " + robot.snap.summary() + ".")
        for entry in robot.snap.entries:
            lines.append("#   " + _one_line(entry))
    lines.append(f"name: {robot.name}")
    lines.append(f"convention: {robot.convention}")
    if robot.task != "pose":
        lines.append(f"task: {robot.task}")
    if robot.parameters:
        lines.append("parameters:")
        for p in robot.parameters:
            lines.append(f"  {p.name}: {'null' if p.value is None else exact_text(p.value)}")
    lines.append("joints:")
    for i, j in enumerate(robot.joints):
        fields = [f"type: {j.type}", f"a: {exact_text(j.a)}", f"alpha: {exact_text(j.alpha)}",
                  f"d: {exact_text(j.d)}", f"theta: {exact_text(j.theta)}"]
        if j.limits is not None:
            fields.append(f"limits: [{_float_text(j.limits[0])}, {_float_text(j.limits[1])}]")
        row = "  - {" + ", ".join(fields) + "}"
        if robot.joint_names:
            row += f"  # q{j.index}: {_one_line(robot.joint_names[i])}"
        lines.append(row)
    if robot.base is not None:
        lines.append(f"base: {_matrix_text(robot.base)}")
    if robot.tool is not None:
        lines.append(f"tool: {_matrix_text(robot.tool)}")
    return "\n".join(lines) + "\n"
