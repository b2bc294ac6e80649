"""Geometric structure of an arm, found numerically: joint axes, spherical wrists, parallel axes.

Used to decouple spherical wrists (wrist centre -> the first joints, then R36 -> the wrist) and to
describe the arm in the documents.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .kinematics import NumericFK
from .robot import Robot


@dataclass(frozen=True)
class Structure:
    """What the numbers say about the arm's axes.

    wrist: joint numbers of a spherical wrist (three consecutive revolute axes through one point),
        () if none. arm: the joints before it.
    parallel: groups of consecutive joints whose axes stay parallel.
    """

    wrist: tuple[int, ...]
    arm: tuple[int, ...]
    parallel: tuple[tuple[int, ...], ...]
    redundant: tuple[tuple[int, int], ...] = ()  # coaxial revolute pairs, parallel prismatic pairs
    special: tuple[tuple[int, int], ...] = ()  # consecutive joints whose axes meet or are parallel (or one is prismatic)
    rank: int = 6  # the joints' twists span this many independent motions of the tool (the Jacobian's rank)

    def describe(self) -> str:
        if not self.wrist:
            return ""
        w = ", ".join(f"q{j}" for j in self.wrist)
        a = ", ".join(f"q{j}" for j in self.arm)
        k = self.arm[-1] if self.arm else 0
        return (f"the axes of {w} meet in one point (the wrist centre); {a} place the wrist centre, "
                f"then {w} solve the wrist rotation R{k}{self.wrist[-1]} = transpose(R0{k}) R")


def joint_axes(robot: Robot, fk: NumericFK, q) -> list[tuple[np.ndarray, np.ndarray]]:
    """(point, unit direction) of every joint axis in the base frame."""
    frames = fk.frames(q)  # base, base*A1, ..., base*A1..An, tool
    axes = []
    for i in range(robot.n):
        if robot.convention == "standard":
            F = frames[i]  # joint i+1 turns about z of frame i
        else:
            F = frames[i + 1]  # modified DH: about z of its own frame
        axes.append((F[:3, 3].copy(), F[:3, 2].copy()))
    return axes


def _meet(lines, tol) -> bool:
    """Do the lines pass through one point?"""
    A = np.zeros((3, 3))
    b = np.zeros(3)
    for p, d in lines:
        P = np.eye(3) - np.outer(d, d)
        A += P
        b += P @ p
    if np.linalg.cond(A) > 1e8:
        return False  # (nearly) parallel lines
    x = np.linalg.solve(A, b)
    return all(np.linalg.norm((np.eye(3) - np.outer(d, d)) @ (x - p)) < tol for p, d in lines)


def analyse(robot: Robot, params: dict[str, float], samples: int = 4, seed: int = 5) -> Structure:
    values = {p.name: float(p.value) for p in robot.parameters if p.value is not None}
    values.update(params)
    fk = NumericFK(robot, values)
    rng = np.random.default_rng(seed)
    scale = max([abs(v) for v in values.values()] + [1.0])
    qs = [np.array([rng.uniform(-np.pi, np.pi) if j.revolute else rng.uniform(0.1, 1.0) * scale
                    for j in robot.joints]) for _ in range(samples)]
    axes = [joint_axes(robot, fk, q) for q in qs]
    wrist: tuple[int, ...] = ()
    if robot.n >= 4 and all(j.revolute for j in robot.joints[-3:]):
        idx = range(robot.n - 3, robot.n)
        if all(_meet([ax[i] for i in idx], 1e-9 * scale) for ax in axes):
            wrist = tuple(i + 1 for i in idx)
    parallel = []
    group = [1]
    for i in range(1, robot.n):
        par = all(abs(abs(float(ax[i][1] @ ax[i - 1][1])) - 1.0) < 1e-12 for ax in axes)
        if par:
            group.append(i + 1)
        else:
            if len(group) > 1:
                parallel.append(tuple(group))
            group = [i + 1]
    if len(group) > 1:
        parallel.append(tuple(group))
    arm = tuple(j.index for j in robot.joints if j.index not in wrist) if wrist else ()
    redundant = []
    for i in range(robot.n):
        for k in range(i + 1, robot.n):
            ji, jk = robot.joints[i], robot.joints[k]
            if ji.revolute != jk.revolute:
                continue
            same = True
            for ax in axes:
                (p1, d1), (p2, d2) = ax[i], ax[k]
                if abs(abs(float(d1 @ d2)) - 1.0) > 1e-12:
                    same = False
                    break
                if ji.revolute and np.linalg.norm(np.cross(p2 - p1, d1)) > 1e-9 * scale:
                    same = False  # parallel but not on one line
                    break
            if same:
                redundant.append((ji.index, jk.index))
    special = tuple((i + 1, i + 2) for i in range(robot.n - 1)
                    if not (robot.joints[i].revolute and robot.joints[i + 1].revolute)
                    or all(_special_pair(ax[i], ax[i + 1], 1e-9 * scale) for ax in axes))
    rank = max(_twist_rank(robot, ax, scale) for ax in axes)
    return Structure(wrist, arm, tuple(parallel), tuple(redundant), special, rank)


def _twist_rank(robot: Robot, axes, scale: float) -> int:
    """Rank of the joints' unit twists (the Jacobian's columns, positions over the length scale)."""
    cols = [np.concatenate([d, np.cross(p, d) / scale]) if j.revolute else np.concatenate([np.zeros(3), d])
            for j, (p, d) in zip(robot.joints, axes)]
    sv = np.linalg.svd(np.array(cols).T, compute_uv=False)
    return int(np.sum(sv > 1e-9 * sv[0]))


def _special_pair(a, b, tol) -> bool:
    """Do two axes (point, unit direction) meet or lie parallel?"""
    (p1, d1), (p2, d2) = a, b
    n = np.cross(d1, d2)
    size = np.linalg.norm(n)
    return size < 1e-12 or abs(float((p2 - p1) @ n)) / size < tol
