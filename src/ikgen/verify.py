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
from .task import ENTRIES, POSE_TASK, Task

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
    sweep_samples: int = 0  # a redundant arm: poses solved without free values (the sweep)
    sweep_found: int = 0  # ... that got at least one valid solution
    sweep_wrong: int = 0
    special_wrong: int = 0
    special_empty: int = 0  # round-angle configurations whose pose got no valid solution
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
        multiplicity or free families, which this path does not report); they are counted, not required.
        A redundant arm's sweep must still give every pose a valid solution."""
        return self.wrong == 0 and self.special_wrong == 0 and self.recalled >= math.ceil(0.99 * self.samples) and \
            self.sweep_found == self.sweep_samples and self.sweep_wrong == 0

    @property
    def ok_polished(self) -> bool:
        """The acceptance of a URDF arm polished onto its exact chain: no wrong solution anywhere, recall >=
        0.999 on random configurations (within the snapping of a singular or boundary configuration of the snapped
        model, two candidates can polish to one exact solution), and the round-angle rule of a closed form (every
        pose given a valid solution, >= 95 % of the configurations recalled): at a configuration singular three times
        over (Han's Elfin 10L straight up, elbow straight, wrist singular) the polish stops at valid solutions a few
        1e-6 rad from the configuration's family, a miss to report, not a broken solver to refuse."""
        return self._closed_form_rule(math.ceil(0.999 * self.samples))

    @property
    def ok_closed(self) -> bool:
        """The acceptance of a closed-form plan: no wrong solution anywhere, every random configuration recalled,
        every round-angle pose given a valid solution and >= 95 % of the round-angle configurations recalled. At an
        exactly singular configuration (two singularities at once: a double root upstream of a singular case) rounding
        can leave the solver on valid solutions next to the configuration's own free family: a recall miss to report
        (`special_missed`), not a broken solver to refuse."""
        return self._closed_form_rule(self.samples)

    def _closed_form_rule(self, least_recalled: int) -> bool:
        """No wrong solution anywhere, at least `least_recalled` random configurations recalled, every round-angle
        pose given a valid solution, >= 95 % of the round-angle configurations recalled, every swept pose solved."""
        return self.wrong == 0 and self.special_wrong == 0 and self.recalled >= least_recalled and \
            self.special_empty == 0 and self.special_recalled >= math.ceil(0.95 * self.special_samples) and \
            self.sweep_found == self.sweep_samples and self.sweep_wrong == 0

    @property
    def special_missed(self) -> str:
        """A line on the round-angle configurations not recalled ("" when there are none)."""
        missed = self.special_samples - self.special_recalled
        if not missed:
            return ""
        first = next((q for kind, q, _ in self.failures if kind == "missed"), None)
        return (f"{missed} of {self.special_samples} round-angle configurations not among the solutions (their poses "
                f"got valid solutions){f'; first: q = {first}' if first is not None else ''}")

    def accepted(self, general: bool, polished: bool) -> bool:
        """Whether the solver passes the acceptance of its kind of plan: the general 6R path (ok_general), a URDF
        plan polished onto its exact chain (ok_polished) or a closed form (ok_closed); generate and verify use it."""
        return self.ok_general if general else self.ok_polished if polished else self.ok_closed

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
        ] + ([f"free joints swept  {self.sweep_found}/{self.sweep_samples} poses with a valid solution; "
              f"{self.sweep_wrong} wrong"] if self.sweep_samples else [])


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


def pose_errors(T1: np.ndarray, T2: np.ndarray, scale: float, task: str = "pose") -> tuple[float, float]:
    """(position error / scale, max direction-entry error) between two poses, in the entries `task` reads."""
    pos = [(r - 1, c - 1) for r, c in ENTRIES[task] if c == 4]
    rot = [(r - 1, c - 1) for r, c in ENTRIES[task] if c != 4]
    pe = max((abs(T1[i, k] - T2[i, k]) for i, k in pos), default=0.0) / scale
    re = max((abs(T1[i, k] - T2[i, k]) for i, k in rot), default=0.0)
    return float(pe), float(re)


def free_of(module, q) -> dict:
    """free=... for a redundant arm's solver: the free joints at their values in q (else nothing)."""
    if getattr(module, "N_FREE", len(getattr(module, "FREE_JOINTS", ()))) == 0:
        return {}
    if hasattr(module, "free_values"):  # the free joints' values, or the arm angle of q
        return {"free": [float(v) for v in module.free_values(q)]}
    return {"free": [float(q[j - 1]) for j in module.FREE_JOINTS]}


def _recall_tol(robot: Robot, special: bool) -> float:
    """How close a solution must be to the sampled q. A URDF arm's snapped model moves an exactly
    singular configuration of the exact chain to a nearly singular one, where the polished solution
    lies up to about the square root of the snapping away along the near-null direction."""
    if special and robot.snap is not None and robot.snap.changed:
        return max(RECALL_TOL, 10.0 * math.sqrt(robot.snap.gap))
    return RECALL_TOL


def _check_one(robot, module, fk, q, scale, report, special, params, check):
    T = fk(q)
    task = getattr(module, "TASK", "pose")
    t0 = time.perf_counter()
    Q, fams = module.solve_ex(T, check=check, **free_of(module, q), **params)[:2]
    dt = time.perf_counter() - t0
    found = False
    valid = 0
    for sol, fam in zip(Q, fams):
        pe, re = pose_errors(fk(sol), T, scale, task)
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
        valid += 1
        d = np.abs(angle_diff(robot, sol, q))
        d[[not j.revolute for j in robot.joints]] /= scale
        if fam:
            d[[j - 1 for j in fam]] = 0.0  # a member of the free family stands for the whole family
        if d.max() < _recall_tol(robot, special):
            found = True
    if special:
        report.special_samples += 1
        report.special_recalled += found
        report.special_empty += valid == 0
    else:
        report.samples += 1
        report.recalled += found
        report.total_solutions += len(Q)
    if not found and len(report.failures) < 5:
        report.failures.append(("missed", q.tolist(), [s.tolist() for s in Q]))
    return dt


def verify(robot: Robot, module, n: int = 10000, seed: int = 0, params: dict | None = None,
           n_special: int | None = None, check=None, n_sweep: int | None = None) -> Report:
    """Round-trip check of `module` (a generated solver) on n random and n_special special q; a
    redundant arm's sweep (solve without free values) on n_sweep more poses (default n / 10, at most 200)."""
    params = dict(params or {})
    values = {p.name: float(p.value) for p in robot.parameters if p.value is not None}
    values.update(params)
    fk = NumericFK(robot.exact or robot, values)  # a URDF arm: its exact chain
    scale = max(module._LENGTH_SCALE, 1e-9)
    rng = np.random.default_rng(seed)
    report = Report()
    times = []
    for _ in range(n):
        times.append(_check_one(robot, module, fk, sample_q(robot, rng, scale), scale, report, False, params, check))
    for _ in range(n // 10 if n_special is None else n_special):
        _check_one(robot, module, fk, special_q(robot, rng, scale), scale, report, True, params, check)
    if getattr(module, "N_FREE", len(getattr(module, "FREE_JOINTS", ()))):  # the sweep: every reachable pose gets a valid solution
        task = getattr(module, "TASK", "pose")
        for _ in range(max(1, min(n // 10, 200)) if n_sweep is None else n_sweep):
            T = fk(sample_q(robot, rng, scale))
            Q = module.solve(T, check=check, **params)
            bad = sum(max(pose_errors(fk(sol), T, scale, task)) > POSE_TOL for sol in Q)
            report.sweep_samples += 1
            report.sweep_found += len(Q) - bad > 0
            report.sweep_wrong += bad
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


def task_target(task: Task, T: np.ndarray) -> np.ndarray:
    """The pose T made a valid target of the task: a planar target keeps (x, y) and the angle of the
    x axis about z; the position of a planar arm keeps its height."""
    T = np.array(T, dtype=float)
    if task.kind == "planar":
        phi = math.atan2(T[1, 0], T[0, 0])
        T[:3, :3] = [[math.cos(phi), -math.sin(phi), 0.0], [math.sin(phi), math.cos(phi), 0.0], [0.0, 0.0, 1.0]]
    if task.plane_z is not None:
        T[2, 3] = task.plane_z
    return T


def plan_is_exact(robot: Robot, module, params: dict, n: int = 300, seed: int = 1, task: Task = POSE_TASK) -> bool:
    """True when, with the runtime check off, no candidate ever misses the target.

    Tried on targets from the arm's own FK and on random rigid poses near its workspace (made targets
    of the task).
    """
    values = {p.name: float(p.value) for p in robot.parameters if p.value is not None}
    values.update(params)
    fk = NumericFK(robot.exact or robot, values)  # a URDF arm: its exact chain
    scale = max(module._LENGTH_SCALE, 1e-9)
    rng = np.random.default_rng(seed)
    reach = scale * max(1, robot.n)
    for i in range(n):
        q = special_q(robot, rng, scale) if i % 6 == 1 else sample_q(robot, rng, scale)
        if i % 2:
            T = fk(q)
        else:
            T = task_target(task, random_pose(rng, reach))
        for sol in module.solve(T, check=False, limits=False, **free_of(module, q), **params):
            pe, re = pose_errors(fk(sol), T, scale, getattr(module, "TASK", "pose"))
            if pe > POSE_TOL or re > POSE_TOL:
                return False
    return True


NUMERIC_MIN_FOUND = 0.99  # a numeric plan's solve() must find some solution of this share of reachable poses


@dataclass
class NumericReport:
    """What `verify_numeric` measured on poses of sampled configurations."""

    samples: int = 0
    found_any: int = 0  # poses with at least one solution
    recalled: int = 0  # poses whose sampled configuration is among the solutions
    wrong: int = 0
    total_solutions: int = 0
    failures: list = field(default_factory=list)

    @property
    def mean_solutions(self) -> float:
        return self.total_solutions / self.samples if self.samples else 0.0

    @property
    def ok(self) -> bool:
        return self.samples > 0 and self.wrong == 0 and self.found_any >= NUMERIC_MIN_FOUND * self.samples


def verify_numeric(robot: Robot, module, n: int = 200, seed: int = 0, params: dict | None = None) -> NumericReport:
    """Check the solve() of a numeric plan (which may miss solutions) on n poses of sampled q."""
    params = dict(params or {})
    values = {p.name: float(p.value) for p in robot.parameters if p.value is not None}
    values.update(params)
    fk = NumericFK(robot.exact or robot, values)  # a URDF arm: its exact chain
    scale = max(module._LENGTH_SCALE, 1e-9)
    task = getattr(module, "TASK", "pose")  # (a position task's solutions may turn the tool any way)
    rng = np.random.default_rng(seed)
    report = NumericReport()
    for _ in range(n):
        q = sample_q(robot, rng, scale)
        T = fk(q)
        Q = module.solve(T, **params)
        report.samples += 1
        report.total_solutions += len(Q)
        good = 0
        for sol in Q:
            pe, re = pose_errors(fk(sol), T, scale, task)
            if pe > POSE_TOL or re > POSE_TOL:
                report.wrong += 1
                if len(report.failures) < 5:
                    report.failures.append(("wrong", q.tolist(), sol.tolist()))
            else:
                good += 1
        report.found_any += good > 0
        if len(Q):
            d = np.abs(angle_diff(robot, Q, q[None, :]))
            d[:, [not j.revolute for j in robot.joints]] /= scale
            report.recalled += bool((d.max(axis=1) < RECALL_TOL).any())
        elif len(report.failures) < 5:
            report.failures.append(("none", q.tolist(), []))
    return report
