"""Forward kinematics: the DH link transforms, symbolic (SymPy) and numeric (numpy).

Standard DH:  A = Rz(theta) Tz(d) Tx(a) Rx(alpha)
Modified DH:  A = Rx(alpha) Tx(a) Rz(theta) Tz(d)
"""

from __future__ import annotations

import math

import numpy as np
import sympy as sp

from .robot import Robot


def link_matrix(convention: str, ct, st, ca, sa, a, d) -> list[list]:
    """The 4x4 link transform from cos/sin of the DH angle and twist, written generically.

    Works for any element type with + - * (SymPy expressions, ring elements, floats).
    """
    zero, one = ct * 0, ct * 0 + 1
    if convention == "standard":
        return [
            [ct, -st * ca, st * sa, a * ct],
            [st, ct * ca, -ct * sa, a * st],
            [zero, sa + zero, ca + zero, d + zero],
            [zero, zero, zero, one],
        ]
    return [
        [ct, -st, zero, a + zero],
        [st * ca, ct * ca, -sa + zero, -sa * d],
        [st * sa, ct * sa, ca + zero, ca * d],
        [zero, zero, zero, one],
    ]


def matmul4(A: list[list], B: list[list]) -> list[list]:
    """Product of two homogeneous 4x4 matrices stored as nested lists (last row 0 0 0 1)."""
    out = [[None] * 4 for _ in range(4)]
    for i in range(3):
        for j in range(4):
            acc = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j]
            if j == 3:
                acc = acc + A[i][3]
            out[i][j] = acc
    out[3] = list(A[3])
    return out


def inverse4(A: list[list]) -> list[list]:
    """Inverse of a rigid transform: [R^T, -R^T p]."""
    out = [[None] * 4 for _ in range(4)]
    for i in range(3):
        for j in range(3):
            out[i][j] = A[j][i]
        out[i][3] = -(A[0][i] * A[0][3] + A[1][i] * A[1][3] + A[2][i] * A[2][3])
    out[3] = list(A[3])
    return out


def joint_symbols(robot: Robot) -> list[sp.Symbol]:
    return [sp.Symbol(f"q{j.index}", real=True) for j in robot.joints]


def symbolic_links(robot: Robot) -> list[sp.Matrix]:
    """A_i(q_i) as SymPy matrices in q_i and the parameter symbols (for documents)."""
    mats = []
    for joint, q in zip(robot.joints, joint_symbols(robot)):
        theta = joint.theta + q if joint.revolute else joint.theta
        d = joint.d if joint.revolute else joint.d + q
        m = link_matrix(robot.convention, sp.cos(theta), sp.sin(theta), sp.cos(joint.alpha), sp.sin(joint.alpha), joint.a, d)
        mats.append(sp.Matrix(m))
    return mats


def parameter_values(robot: Robot, overrides: dict[str, float] | None = None) -> dict[str, float]:
    """Numeric values of all parameters; parameters without a value must be in `overrides`."""
    values = {p.name: float(p.value) for p in robot.parameters if p.value is not None}
    values.update(overrides or {})
    return values


class NumericFK:
    """Fast numeric FK of a robot, independent of the generated code (used to verify it)."""

    def __init__(self, robot: Robot, params: dict[str, float]):
        missing = [p.name for p in robot.free_parameters if p.name not in params]
        if missing:
            raise ValueError(f"values needed for parameters: {', '.join(missing)}")
        subs = {sp.Symbol(k, real=True): v for k, v in params.items()}
        self.convention = robot.convention
        self.rows = []
        for j in robot.joints:
            vals = [float(sp.N(e.subs(subs), 17)) for e in (j.a, j.alpha, j.d, j.theta)]
            self.rows.append((j.revolute, *vals))
        eye = np.eye(4)
        self.base = np.array(robot.base) if robot.base is not None else eye
        self.tool = np.array(robot.tool) if robot.tool is not None else eye
        self.n = robot.n

    def link(self, i: int, q: float) -> np.ndarray:
        revolute, a, alpha, d, theta = self.rows[i]
        th = theta + q if revolute else theta
        dd = d if revolute else d + q
        m = link_matrix(self.convention, math.cos(th), math.sin(th), math.cos(alpha), math.sin(alpha), a, dd)
        return np.array(m, dtype=float)

    def dh(self, q) -> np.ndarray:
        """A1...An without base and tool."""
        T = np.eye(4)
        for i in range(self.n):
            T = T @ self.link(i, q[i])
        return T

    def __call__(self, q) -> np.ndarray:
        return self.base @ self.dh(q) @ self.tool

    def frames(self, q) -> list[np.ndarray]:
        """base, base*A1, ..., base*A1...An, and the tool frame (for drawing)."""
        T = self.base.copy()
        out = [T.copy()]
        for i in range(self.n):
            T = T @ self.link(i, q[i])
            out.append(T.copy())
        out.append(T @ self.tool)
        return out
