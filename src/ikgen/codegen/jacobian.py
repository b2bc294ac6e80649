"""The geometric Jacobian of an arm as CSE'd SymPy assignments, for the numeric (Newton) solvers.

Everything here is a function of the robot model alone (not of a plan), so that it can be printed
for any model of the same arm, e.g. an exact twin of a snapped one.

The frames are those of the forward kinematics T = base * A1(q1) ... An(qn) * tool, in the base
frame (the frame T is given in). Joint i moves about (revolute) or along (prismatic) the axis z_i
through the point o_i: for standard DH these are the z axis and the origin of base * A1 ... A_{i-1},
for modified DH those of base * A1 ... A_i. With p the origin of the tool frame, column i of the
6 x n geometric Jacobian is

    revolute:   [z_i x (p - o_i); z_i]        prismatic:   [z_i; 0]

(linear velocity of the tool point over angular velocity of the tool, per unit joint rate).

The expressions are in the joint quantities c<j>, s<j> (cos/sin of the DH angle theta_j + q_j of a
revolute joint) and q<j> (the value of a prismatic joint), with known parameter values folded in;
runtime parameters stay as symbols named as in the robot file.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from ..kinematics import link_matrix, matmul4
from ..robot import Robot
from ..symbolic import as_expr
from .printing import Temps, cse_assign


def _sym(name: str) -> sp.Symbol:
    return sp.Symbol(name, real=True)


@dataclass(frozen=True)
class Frames:
    """The FK frames as (uncollected) SymPy expressions.

    axes[i], origins[i]: z_i and o_i of joint i + 1 (3 expressions each) [-] / [m].
    pose: the 3 x 4 top of base * A1 ... An * tool, rows of (R | p) [-] / [m].
    """

    axes: tuple[tuple[sp.Expr, ...], ...]
    origins: tuple[tuple[sp.Expr, ...], ...]
    pose: tuple[tuple[sp.Expr, ...], ...]


@dataclass(frozen=True)
class JacobianCode:
    """CSE'd straight-line code of the tool pose and the geometric Jacobian.

    assignments: (name, expression) in evaluation order; temporaries are named <prefix>w<k>.
    pose: 3 x 4 names of the rows of base * A1 ... An * tool.
    jacobian: 6 x n names, row-major: rows 0-2 the linear velocity of the tool point [m/rad] or
        [m/m], rows 3-5 the angular velocity [rad/rad] (zero for a prismatic joint).
    """

    assignments: tuple[tuple[str, sp.Expr], ...]
    pose: tuple[tuple[str, ...], ...]
    jacobian: tuple[tuple[str, ...], ...]


def _fold(robot: Robot):
    values = robot.values

    def fold(expr) -> sp.Expr:
        return as_expr(expr).xreplace(values) if values else as_expr(expr)

    return fold


def joint_angle_assignments(robot: Robot) -> list[tuple[str, sp.Expr]]:
    """c<j> = cos(q<j> + theta_j), s<j> = sin(q<j> + theta_j) for every revolute joint, folded.

    Returns:
        (name, expression) pairs in joint order; the expressions are in q<j> [rad].
    """
    fold = _fold(robot)
    out = []
    for j in robot.joints:
        if j.revolute:
            th = fold(_sym(f"q{j.index}") + j.theta)
            out += [(f"c{j.index}", sp.cos(th)), (f"s{j.index}", sp.sin(th))]
    return out


def _link(robot: Robot, joint, fold) -> list[list]:
    alpha = fold(joint.alpha)
    ca, sa = sp.cos(alpha), sp.sin(alpha)
    if joint.revolute:
        ct, st = _sym(f"c{joint.index}"), _sym(f"s{joint.index}")
        d = fold(joint.d)
    else:
        theta = fold(joint.theta)
        ct, st = sp.cos(theta), sp.sin(theta)
        d = fold(joint.d) + _sym(f"q{joint.index}")
    return link_matrix(robot.convention, ct, st, ca, sa, fold(joint.a), d)


def _matrix(rows) -> list[list]:
    return [[sp.Float(float(v)) if v not in (0.0, 1.0, -1.0) else sp.Integer(int(v)) for v in row] for row in rows]


def frames(robot: Robot) -> Frames:
    """The joint axes and origins and the tool pose of `robot` in the base frame (see the module doc)."""
    fold = _fold(robot)
    return frames_of_links([_link(robot, j, fold) for j in robot.joints], robot.convention, robot.base, robot.tool)


def frames_of_links(links: list, convention: str, base=None, tool=None) -> Frames:
    """`frames` from given link transforms A_i (4x4 nested lists of SymPy expressions).

    Args:
        links: A_1 ... A_n in any symbols (the document passes its own notation).
        convention: "standard" or "modified" (which frame carries joint i's axis).
        base, tool: optional 4x4 rigid transforms (numbers), as in the robot file.
    """
    one, zero = sp.Integer(1), sp.Integer(0)
    F = _matrix(base) if base is not None else [[one if i == k else zero for k in range(4)] for i in range(4)]
    axes, origins = [], []
    for A in links:
        if convention == "standard":
            axes.append(tuple(F[r][2] for r in range(3)))
            origins.append(tuple(F[r][3] for r in range(3)))
            F = matmul4(F, A)
        else:
            F = matmul4(F, A)
            axes.append(tuple(F[r][2] for r in range(3)))
            origins.append(tuple(F[r][3] for r in range(3)))
    if tool is not None:
        F = matmul4(F, _matrix(tool))
    return Frames(tuple(axes), tuple(origins), tuple(tuple(F[r][c] for c in range(4)) for r in range(3)))


def _cross(a, b) -> tuple:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def jacobian_exprs(robot: Robot) -> list[list[sp.Expr]]:
    """The 6 x n geometric Jacobian of the tool point as (uncollected) SymPy expressions."""
    return jacobian_of_frames(frames(robot), [j.revolute for j in robot.joints])


def jacobian_of_frames(fr: Frames, revolute: list[bool]) -> list[list[sp.Expr]]:
    """The 6 x n geometric Jacobian from frames: column i is [z_i x (p - o_i); z_i] for a revolute
    joint and [z_i; 0] for a prismatic one."""
    p = [fr.pose[r][3] for r in range(3)]
    cols = []
    for rev, z, o in zip(revolute, fr.axes, fr.origins):
        if rev:
            v = _cross(z, [p[k] - o[k] for k in range(3)])
            cols.append(list(v) + list(z))
        else:
            cols.append(list(z) + [sp.Integer(0)] * 3)
    return [[cols[c][r] for c in range(len(cols))] for r in range(6)]


def fk_frame_assignments(robot: Robot, prefix: str) -> JacobianCode:
    """CSE'd code of the tool pose alone (no Jacobian), named like `jacobian_assignments`."""
    return _code(robot, prefix, with_jacobian=False)


def jacobian_assignments(robot: Robot, prefix: str) -> JacobianCode:
    """CSE'd code of the tool pose and the geometric Jacobian of `robot`.

    Args:
        robot: the arm (any number of joints, either convention, base/tool frames, prismatic joints,
            runtime parameters).
        prefix: start of every assigned name (e.g. "_n"): the pose is <prefix>T<r><c>, the Jacobian
            <prefix>J<r>_<c> (0-based row r, column c), temporaries <prefix>w<k>.

    Returns:
        The assignments and the names of the outputs.
    """
    return _code(robot, prefix, with_jacobian=True)


def _code(robot: Robot, prefix: str, with_jacobian: bool) -> JacobianCode:
    fr = frames(robot)
    pose = [[f"{prefix}T{r}{c}" for c in range(4)] for r in range(3)]
    names = [n for row in pose for n in row]
    exprs = [fr.pose[r][c] for r in range(3) for c in range(4)]
    jac: list[list[str]] = []
    if with_jacobian:
        J = jacobian_exprs(robot)
        jac = [[f"{prefix}J{r}_{c}" for c in range(robot.n)] for r in range(6)]
        names += [n for row in jac for n in row]
        exprs += [J[r][c] for r in range(6) for c in range(robot.n)]
    out = cse_assign(names, exprs, Temps(f"{prefix}w"))
    return JacobianCode(tuple(out), tuple(tuple(r) for r in pose), tuple(tuple(r) for r in jac))
