"""What is solved for: the task of a robot file (IKFast's IK types), checked against the arm.

A task names the entries of the target that the solver reads. Every task is a set of entries of one
3x4 matrix in the arm's DH base frame:

    pose, rotation               T_dh = base^-1 T tool^-1 (all 12 entries, or the 9 rotation entries);
                                 the equations are the entries of the forms A_k^-1..A_1^-1 T_dh A_n^-1..
                                 A_{m+1}^-1 = A_{k+1}..A_m
    position                     column 4 of M = base^-1 T, the tool origin, which is A_1..A_n tool e4
    position+direction           columns 4 and 3 of M: the tool origin and the tool z axis
    planar                       column 1 (the tool x axis, at angle phi about the base z axis) and rows
                                 1, 2 of column 4 (x, y) of M; the height of the tool is not a target

For the vector tasks the equations are A_k^-1..A_1^-1 m = A_{k+1}..A_n tool e_c for each target column
m = M e_c, and combinations of the point with a direction where they cancel a joint (the wrist-centre
trick of the seed's section 3.4, found by the derivation).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import RobotFileError
from .kinematics import NumericFK
from .robot import Robot

POSE_NAMES = ("r11", "r12", "r13", "px", "r21", "r22", "r23", "py", "r31", "r32", "r33", "pz")
VECTOR_TASKS = ("position", "position+direction", "planar")


def entry_name(row: int, col: int) -> str:
    """The target symbol of entry (row, col), 1-based: (1, 4) -> px, (2, 3) -> r23."""
    return POSE_NAMES[4 * (row - 1) + (col - 1)]


@dataclass(frozen=True)
class Task:
    """The task of one arm.

    Attributes:
        kind: one of robot.TASKS.
        dims: the dimension of the target (6 for a pose, 2 for the position of a planar arm, ...).
        entries: the (row, col) entries (1-based) of the target matrix that the solver reads.
        columns: for vector tasks, the target columns used (4 = the tool origin, 3 = the tool z axis,
            1 = the tool x axis); () for pose and rotation.
        plane_z: for an arm whose tool origin stays at one height (a planar arm), that height in the
            frame of T [m]; a position target may then be (x, y). None otherwise.
    """

    kind: str
    dims: int
    entries: tuple[tuple[int, int], ...]
    columns: tuple[int, ...] = ()
    plane_z: float | None = None

    @property
    def matrix(self) -> bool:
        """Pose and rotation read T_dh = base^-1 T tool^-1; the vector tasks read base^-1 T."""
        return self.kind in ("pose", "rotation")

    @property
    def given(self) -> frozenset[str]:
        return frozenset(entry_name(r, c) for r, c in self.entries)

    @property
    def vector_size(self) -> int:
        """Length of the vector form of a target: (x, y, z), (x, y, z, ux, uy, uz), (x, y, phi)."""
        return {"position": 2 if self.plane_z is not None else 3, "position+direction": 6, "planar": 3}.get(self.kind, 0)


ENTRIES = {
    "pose": tuple((r, c) for r in (1, 2, 3) for c in (1, 2, 3, 4)),
    "rotation": tuple((r, c) for r in (1, 2, 3) for c in (1, 2, 3)),
    "position": ((1, 4), (2, 4), (3, 4)),
    "position+direction": ((1, 3), (2, 3), (3, 3), (1, 4), (2, 4), (3, 4)),
    "planar": ((1, 1), (2, 1), (3, 1), (1, 4), (2, 4)),
}
POSE_TASK = Task("pose", 6, ENTRIES["pose"])


def _parallel(u: np.ndarray, v: np.ndarray, tol: float = 1e-9) -> bool:
    return abs(abs(float(u @ v)) - 1.0) < tol


def _samples(robot: Robot, values: dict, n: int = 6, seed: int = 3):
    fk = NumericFK(robot, values)
    rng = np.random.default_rng(seed)
    scale = max([abs(v) for v in values.values()] + [1.0])
    qs = [np.array([rng.uniform(-math.pi, math.pi) if j.revolute else rng.uniform(0.1, 1.0) * scale
                    for j in robot.joints]) for _ in range(n)]
    return fk, qs


def _axes_world(robot: Robot, fk: NumericFK, q) -> list[tuple[np.ndarray, np.ndarray]]:
    frames = fk.frames(q)
    out = []
    for i in range(robot.n):
        F = frames[i] if robot.convention == "standard" else frames[i + 1]
        out.append((F[:3, 3].copy(), F[:3, 2].copy()))
    return out


def _task_values(task: Task, M: np.ndarray, scale: float) -> np.ndarray:
    """The quantities of the tool frame M that a task other than a pose reads (positions over the length scale;
    rotations and directions by their entries, whose derivatives span the same motions; a pose's rank is
    structure.Structure.rank)."""
    if task.kind == "rotation":
        return M[:3, :3].ravel()
    if task.kind == "position":
        return M[:task.dims, 3] / scale
    if task.kind == "position+direction":
        return np.concatenate((M[:3, 3] / scale, M[:3, 2]))
    return np.concatenate((M[:2, 3] / scale, M[:2, 0]))  # planar: x, y and the tool x axis in the plane


def _values(robot: Robot, params: dict[str, float]) -> dict[str, float]:
    """The arm's parameter values: the file's, then params."""
    values = {p.name: float(p.value) for p in robot.parameters if p.value is not None}
    values.update(params)
    return values


def task_rank(robot: Robot, task: Task, params: dict[str, float], samples: int = 4, seed: int = 3
              ) -> tuple[int, tuple[int, ...]]:
    """The rank of the Jacobian of a task other than a pose (the largest over sampled configurations, by central
    differences of the task's quantities) and the joints that move none of them at any sampled configuration (as
    a revolute joint whose axis passes through the tool point of a position task)."""
    values = _values(robot, params)
    fk, qs = _samples(robot, values, samples, seed)
    scale = max([abs(v) for v in values.values()] + [1.0])
    rank, still = 0, set(range(1, robot.n + 1))
    h = 1e-6
    for q in qs:
        cols = []
        for j in range(robot.n):
            dq = np.zeros(robot.n)
            dq[j] = h * (1.0 if robot.joints[j].revolute else scale)
            cols.append((_task_values(task, fk(q + dq), scale) - _task_values(task, fk(q - dq), scale)) / (2 * h))
        J = np.array(cols).T
        sv = np.linalg.svd(J, compute_uv=False)
        rank = max(rank, int(np.sum(sv > 1e-7 * max(sv[0], 1e-300))))
        still &= {j + 1 for j in range(robot.n) if np.abs(J[:, j]).max() <= 1e-7 * max(sv[0], 1e-300)}
    return rank, tuple(sorted(still))


def analyse_task(robot: Robot, params: dict[str, float], redundant: bool = False) -> Task:
    """The task of `robot`, checked against its geometry.

    Args:
        robot: the arm; robot.task names the task.
        params: values of the runtime parameters (generic sample values).
        redundant: accept more joints than the task has dimensions (a numeric solver picks one of the
            continuum of solutions).

    Raises:
        RobotFileError: the arm cannot have the task (planar on a non-planar arm), or it has more
            joints than the task has dimensions (redundant: free joints are not supported yet).
    """
    kind = robot.task
    fk, qs = _samples(robot, _values(robot, params))
    ez = np.array([0.0, 0.0, 1.0])
    plane_z = None
    axes = [_axes_world(robot, fk, q) for q in qs]
    # revolute axes along z, prismatic ones in the plane or along z (which moves the height only)
    planar_axes = all(_parallel(d, ez) if j.revolute else abs(float(d @ ez)) < 1e-9 or _parallel(d, ez)
                      for ax in axes for (p, d), j in zip(ax, robot.joints))
    if kind in ("position", "planar") and planar_axes:
        heights = [float(fk(q)[2, 3]) for q in qs]
        if max(heights) - min(heights) <= 1e-9 * max(1.0, *map(abs, heights)):
            plane_z = heights[0]
    if kind == "pose":
        task = POSE_TASK
    elif kind == "rotation":
        task = Task(kind, 3, ENTRIES[kind])
    elif kind == "position":
        # a planar arm's height is not a target: (x, y) only
        entries = ENTRIES[kind] if plane_z is None else ENTRIES[kind][:2]
        task = Task(kind, 2 if plane_z is not None else 3, entries, (4,), plane_z)
    elif kind == "position+direction":
        task = Task(kind, 5, ENTRIES[kind], (3, 4))
    else:  # planar
        if not planar_axes:
            bad = next(j.index for ax in axes for (p, d), j in zip(ax, robot.joints)
                       if not (_parallel(d, ez) if j.revolute else abs(float(d @ ez)) < 1e-9 or _parallel(d, ez)))
            raise RobotFileError(robot.source, "task", f"planar needs every joint axis parallel to the z axis of the "
                                 f"base (prismatic joints moving in the plane); joint {bad} is not: use task pose or position")
        base_z = np.array(robot.base)[:3, 2] if robot.base is not None else ez
        if not _parallel(base_z, ez, 1e-12) or base_z[2] < 0:
            raise RobotFileError(robot.source, "task", "planar needs a base frame that turns about z only")
        tilt = max(abs(float(fk(q)[2, 0])) for q in qs)
        if tilt > 1e-9:
            raise RobotFileError(robot.source, "task", "planar: the tool x axis leaves the plane (phi is its angle "
                                 "about the base z axis); turn the tool frame so that its x axis lies in the plane")
        task = Task(kind, 3, ENTRIES[kind], (1, 4), plane_z)
    if robot.n - len(robot.free) > task.dims and not redundant:
        raise RobotFileError(robot.source, "task", f"{kind} has {task.dims} dimensions but {robot.name} has {robot.n} "
                             f"joints: the arm is redundant for it and its solutions form a continuum (free joints "
                             f"are not supported yet); use a task with {robot.n} dimensions"
                             + (" (pose)" if robot.n == 6 else ""))
    return task
