"""Numeric verification of a generated solver against an independent numpy FK.

Samples joint vectors within the limits, builds the pose with `NumericFK`, solves, and reports
recall (the sampled q is among the solutions, or a member of its reported free family), wrong
solutions (FK misses the pose), errors, solution counts and the time per solve.
"""

from __future__ import annotations

import importlib.util
import math
import sys
import time
from dataclasses import dataclass, field

import numpy as np

from .kinematics import NumericFK
from .robot import Robot

POSE_TOL = 1e-6  # max |rotation entry error| and |position error| / length scale
RECALL_TOL = 1e-5  # [rad] / relative [m]


@dataclass
class Report:
    """What `verify` measured."""

    samples: int = 0
    recalled: int = 0
    wrong: int = 0
    total_solutions: int = 0
    max_pos_err: float = 0.0
    max_rot_err: float = 0.0
    us_per_solve: float = 0.0
    special_samples: int = 0
    special_recalled: int = 0
    special_wrong: int = 0
    failures: list = field(default_factory=list)

    @property
    def recall(self) -> float:
        return self.recalled / self.samples if self.samples else 1.0

    @property
    def mean_solutions(self) -> float:
        return self.total_solutions / self.samples if self.samples else 0.0

    @property
    def ok_general(self) -> bool:
        """The acceptance of the general 6R path: no wrong solution anywhere and recall >= 0.99 on
        random configurations. Round-angle poses are often exactly singular (solutions of high
        multiplicity or free families, which this path does not report); they are counted, not required."""
        return self.wrong == 0 and self.special_wrong == 0 and self.recalled >= math.ceil(0.99 * self.samples)

    @property
    def ok(self) -> bool:
        return self.wrong == 0 and self.recalled == self.samples and self.special_wrong == 0 and \
            self.special_recalled == self.special_samples

    def lines(self) -> list[str]:
        return [
            f"samples            {self.samples} random + {self.special_samples} round-angle/singular",
            f"recall             {self.recall:.6f}  ({self.recalled}/{self.samples});"
            f" special {self.special_recalled}/{self.special_samples}",
            f"wrong solutions    {self.wrong} (special: {self.special_wrong})",
            f"max position error {self.max_pos_err:.3e}",
            f"max rotation error {self.max_rot_err:.3e}",
            f"mean solutions     {self.mean_solutions:.3f}",
            f"time per solve     {self.us_per_solve:.2f} us (median over batches)",
        ]


def load_module(path: str, name: str = "ikgen_generated"):
    """Import a generated Python solver by path."""
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def sample_q(robot: Robot, rng: np.random.Generator, scale: float) -> np.ndarray:
    q = []
    for j in robot.joints:
        if j.limits is not None:
            lo, hi = j.limits
            if j.revolute:
                lo, hi = max(lo, -math.pi), min(hi, math.pi)
            q.append(rng.uniform(lo, hi))
        elif j.revolute:
            q.append(rng.uniform(-math.pi, math.pi))
        else:
            q.append(rng.uniform(0.05, 1.0) * scale)
    return np.array(q)


def special_q(robot: Robot, rng: np.random.Generator, scale: float) -> np.ndarray:
    """Joints at multiples of pi/2 (revolute), round values (prismatic), within limits."""
    q = []
    for j in robot.joints:
        if j.revolute:
            choices = [k * math.pi / 2 for k in (-1, 0, 1, 2)]
            if j.limits is not None:
                choices = [c for c in choices if j.limits[0] <= c <= j.limits[1]] or [0.5 * sum(j.limits)]
        else:
            choices = [0.0, 0.5 * scale, scale]
            if j.limits is not None:
                choices = [c for c in choices if j.limits[0] <= c <= j.limits[1]] or [0.5 * sum(j.limits)]
        q.append(choices[rng.integers(len(choices))])
    return np.array(q)


def angle_diff(robot: Robot, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    rev = np.array([j.revolute for j in robot.joints])
    d[..., rev] = (d[..., rev] + math.pi) % (2 * math.pi) - math.pi
    return d


def pose_errors(T1: np.ndarray, T2: np.ndarray, scale: float) -> tuple[float, float]:
    return float(np.abs(T1[:3, 3] - T2[:3, 3]).max() / scale), float(np.abs(T1[:3, :3] - T2[:3, :3]).max())


def _check_one(robot, module, fk, q, scale, report, special, params, check):
    T = fk(q)
    t0 = time.perf_counter()
    Q, fams = module.solve_ex(T, check=check, **params)
    dt = time.perf_counter() - t0
    found = False
    for sol, fam in zip(Q, fams):
        pe, re = pose_errors(fk(sol), T, scale)
        report.max_pos_err = max(report.max_pos_err, pe * scale)
        report.max_rot_err = max(report.max_rot_err, re)
        if pe > POSE_TOL or re > POSE_TOL:
            if special:
                report.special_wrong += 1
            else:
                report.wrong += 1
            if len(report.failures) < 5:
                report.failures.append(("wrong", q.tolist(), sol.tolist()))
            continue
        d = np.abs(angle_diff(robot, sol, q))
        d[[not j.revolute for j in robot.joints]] /= scale
        if fam:
            d[[j - 1 for j in fam]] = 0.0  # a member of the free family stands for the whole family
        if d.max() < RECALL_TOL:
            found = True
    if special:
        report.special_samples += 1
        report.special_recalled += found
    else:
        report.samples += 1
        report.recalled += found
        report.total_solutions += len(Q)
    if not found and len(report.failures) < 5:
        report.failures.append(("missed", q.tolist(), [s.tolist() for s in Q]))
    return dt


def verify(robot: Robot, module, n: int = 10000, seed: int = 0, params: dict | None = None,
           n_special: int | None = None, check=None) -> Report:
    """Round-trip check of `module` (a generated solver) on n random and n_special special q."""
    params = dict(params or {})
    values = {p.name: float(p.value) for p in robot.parameters if p.value is not None}
    values.update(params)
    fk = NumericFK(robot, values)
    scale = max(module._LENGTH_SCALE, 1e-9)
    rng = np.random.default_rng(seed)
    report = Report()
    times = []
    for _ in range(n):
        times.append(_check_one(robot, module, fk, sample_q(robot, rng, scale), scale, report, False, params, check))
    for _ in range(n // 10 if n_special is None else n_special):
        _check_one(robot, module, fk, special_q(robot, rng, scale), scale, report, True, params, check)
    if times:
        batch = max(1, len(times) // 20)
        medians = [float(np.mean(times[i:i + batch])) for i in range(0, len(times), batch)]
        report.us_per_solve = float(np.median(medians)) * 1e6
    return report


def random_pose(rng: np.random.Generator, reach: float) -> np.ndarray:
    """A random rigid transform with position inside a ball of radius `reach`."""
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    R = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = rng.uniform(-reach, reach, size=3)
    return T


def plan_is_exact(robot: Robot, module, params: dict, n: int = 300, seed: int = 1) -> bool:
    """True when, with the runtime check off, no candidate ever misses the pose.

    Tried on poses from the arm's own FK and on random rigid poses near its workspace.
    """
    values = {p.name: float(p.value) for p in robot.parameters if p.value is not None}
    values.update(params)
    fk = NumericFK(robot, values)
    scale = max(module._LENGTH_SCALE, 1e-9)
    rng = np.random.default_rng(seed)
    reach = scale * max(1, robot.n)
    for i in range(n):
        if i % 2:
            T = fk(special_q(robot, rng, scale) if i % 6 == 1 else sample_q(robot, rng, scale))
        else:
            T = random_pose(rng, reach)
        for sol in module.solve(T, check=False, limits=False, **params):
            pe, re = pose_errors(fk(sol), T, scale)
            if pe > POSE_TOL or re > POSE_TOL:
                return False
    return True
