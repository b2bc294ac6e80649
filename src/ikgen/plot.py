"""Pictures of the generated solver at work: every IK branch of one pose (PNG), and the tool moving
along a path (GIF). Used by `ikgen plot` and `ikgen animate`; drawn with matplotlib (Agg backend).

The arm is drawn as a stick figure through the DH frame origins. Each link goes from frame i-1 to
frame i along its two DH lengths (d along z, then a along x for standard DH; a along x, then d along
z for modified DH), so offsets such as the PUMA's shoulder offset show as right angles.

Branch labels: every plan step with two roots (acos_bsin, cos, sin, quadratic) solves
a*cos(theta) + b*sin(theta) = e, or a*q^2 + b*q + e = 0, and the generated solver walks its roots
with k = +1, then k = -1. A solution is labelled with that k for each such step, e.g. "q1+ q3- q5+"
(for the PUMA these are shoulder, elbow and wrist flip); "=" marks a double root (both coincide).
k is read back from the solution: k = sign(a*sin(theta) - b*cos(theta)), or sign(2*a*q + b).

Poses: --pose x y z [roll pitch yaw] in [m] and [rad], R = Rz(yaw) Ry(pitch) Rx(roll). Without the
angles the orientation is that of the default configuration (`default_configuration`).
"""

from __future__ import annotations

import math
import os
import sys
import tempfile
from dataclasses import dataclass

import numpy as np

from .errors import IkgenError, UsageError
from .kinematics import NumericFK, parameter_values
from .plan import Plan
from .robot import Robot

POSE_TOL = 1e-6  # a drawn solution whose FK misses the pose by more than this is reported
MATCH_TOL = 1e-5  # [rad] / relative [m]: a solution "is" the given --q
JUMP_WARN = math.radians(30)  # a joint moving more than this between animation frames is reported
LINK_COLOR = "#1f5f9e"
HIGHLIGHT_COLOR = "#c0392b"
OUTSIDE_COLOR = "#9a9a9a"  # solutions outside the joint limits
AXIS_COLORS = ("#d62728", "#2ca02c", "#1f77b4")  # tool x, y, z


# ---------------------------------------------------------------------------------------- setup
def _pyplot():
    """matplotlib.pyplot on the Agg backend, or a one-line error."""
    try:
        import matplotlib
    except ImportError:
        raise IkgenError("plotting needs matplotlib: pip install ikgen[plot]") from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


@dataclass(frozen=True)
class Session:
    """A robot with its plan, its imported Python solver and numeric FK at fixed parameter values."""

    robot: Robot
    plan: Plan
    module: object
    fk: NumericFK
    params: dict  # every parameter value
    runtime: dict  # keyword arguments of module.solve
    scale: float  # [m] length scale of the arm

    def solve(self, T, q_seed=None, limits=True, free=None):
        """(Q, free families); a redundant arm at the given free values, else its sweep."""
        kw = {"free": free} if self.plan.robot.n_free else {}
        return self.module.solve_ex(T, q_seed=q_seed, limits=limits, **kw, **self.runtime)[:2]


def _check_params(robot: Robot, given: dict[str, float]) -> None:
    known = {p.name: p for p in robot.parameters}
    for name in sorted(given):
        if name not in known:
            names = ", ".join(sorted(known)) or "none"
            raise UsageError(f"--param {name}: {robot.name} has no parameter {name!r} (parameters: {names})")
        if known[name].value is not None:
            free = ", ".join(p.name for p in robot.free_parameters) or "none"
            raise UsageError(f"--param {name}: {name} is fixed to {float(known[name].value):g} in {robot.source}; "
                             f"only runtime parameters can be set (here: {free})")


def _joint_values(robot: Robot, values, option: str = "--q") -> np.ndarray:
    if len(values) != robot.n:
        raise UsageError(f"{option}: {robot.name} has {robot.n} joints, {len(values)} values given")
    q = np.array(values, dtype=float)
    if not np.all(np.isfinite(q)):
        raise UsageError(f"{option}: joint values must be finite numbers")
    return q


def make_session(plan: Plan, given: dict[str, float] | None = None) -> Session:
    """Import the Python solver of `plan`, with runtime parameters from `given` or else the plan's samples."""
    from .pipeline import outputs, sample_params, write_outputs
    from .verify import load_module

    robot = plan.robot
    values = sample_params(plan)
    values.update(given or {})
    values = parameter_values(robot, values)
    with tempfile.TemporaryDirectory(prefix="ikgen_plot_") as tmp:
        write_outputs(outputs(plan, ("python",)), tmp)
        module = load_module(os.path.join(tmp, f"{robot.name}_ik.py"), f"_ikgen_plot_{robot.name}")
    runtime = {name: values[name] for name in getattr(module, "RUNTIME_PARAMETERS", ())}
    return Session(robot, plan, module, NumericFK(robot, values), values, runtime,
                   float(max(getattr(module, "_LENGTH_SCALE", 1.0), 1e-9)))


def _session(args, robot: Robot, progress, given: dict[str, float]) -> Session:
    from .pipeline import build_plan

    _check_params(robot, given)
    return make_session(build_plan(robot, args.time_limit, progress), given)


# ---------------------------------------------------------------------------------------- poses
def pose_matrix(values, R_default: np.ndarray) -> np.ndarray:
    """4x4 pose from x y z [m] and optional roll pitch yaw [rad] (R = Rz(yaw) Ry(pitch) Rx(roll))."""
    if len(values) not in (3, 6):
        raise UsageError(f"--pose: give x y z [roll pitch yaw], found {len(values)} values")
    T = np.eye(4)
    T[:3, 3] = values[:3]
    if len(values) == 6:
        r, p, y = values[3:]
        cr, sr, cp, sp_, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
        T[:3, :3] = [[cy * cp, cy * sp_ * sr - sy * cr, cy * sp_ * cr + sy * sr],
                     [sy * cp, sy * sp_ * sr + cy * cr, sy * sp_ * cr - cy * sr],
                     [-sp_, cp * sr, cp * cr]]
    else:
        T[:3, :3] = R_default
    return T


def rpy(R: np.ndarray) -> tuple[float, float, float]:
    """roll, pitch, yaw [rad] of R = Rz(yaw) Ry(pitch) Rx(roll)."""
    return (math.atan2(R[2, 1], R[2, 2]), math.atan2(-R[2, 0], math.hypot(R[0, 0], R[1, 0])),
            math.atan2(R[1, 0], R[0, 0]))


def _wrap(robot: Robot, d: np.ndarray) -> np.ndarray:
    d = np.array(d, dtype=float)
    rev = np.array([j.revolute for j in robot.joints])
    d[..., rev] = (d[..., rev] + math.pi) % (2 * math.pi) - math.pi
    return d


def _jacobian(fk: NumericFK, q: np.ndarray, scale: float, h: float = 1e-6) -> np.ndarray:
    """6 x n: position rows / scale, then the small rotation, per unit joint motion."""
    T0 = fk(q)
    cols = []
    for j in range(len(q)):
        dq = np.array(q, dtype=float)
        dq[j] += h
        T = fk(dq)
        W = T[:3, :3] @ T0[:3, :3].T
        cols.append(np.concatenate([(T[:3, 3] - T0[:3, 3]) / scale,
                                    0.5 * np.array([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]])]) / h)
    return np.array(cols).T


def default_configuration(robot: Robot, fk: NumericFK, scale: float) -> np.ndarray:
    """A well-conditioned configuration near mid-range, the start when no --q is given.

    Mid-range itself is often singular (a planar arm at q = 0 is stretched out), so among the
    mid-range point and 200 deterministic samples around it (within 60% of the half-range, at most
    90 degrees away) this keeps the one whose Jacobian has the largest smallest singular value.
    """
    center, half = [], []
    for j in robot.joints:
        if j.limits is not None:
            lo, hi = j.limits
            center.append(0.5 * (lo + hi))
            half.append(min(0.5 * (hi - lo), math.pi / 2) if j.revolute else 0.5 * (hi - lo))
        elif j.revolute:
            center.append(0.0)
            half.append(math.pi / 2)
        else:
            center.append(0.5 * scale)
            half.append(0.4 * scale)
    center, half = np.array(center), np.array(half)
    rng = np.random.default_rng(0)
    candidates = [center] + [center + half * rng.uniform(-0.6, 0.6, size=robot.n) for _ in range(200)]
    scores = [np.linalg.svd(_jacobian(fk, q, scale), compute_uv=False)[min(6, robot.n) - 1] for q in candidates]
    return candidates[int(np.argmax(scores))]


def reaching_orientation(session: Session, p: np.ndarray, q0: np.ndarray) -> np.ndarray | None:
    """Tool orientation of some configuration that puts the tool at p [m], or None.

    For `--pose x y z` on arms that cannot hold an arbitrary orientation there. Damped least squares
    on the position only, from q0 and then from a few deterministic samples.
    """
    fk, scale = session.fk, session.scale
    damping = (0.01 * scale) ** 2
    for q in [np.array(q0, dtype=float)] + _sample_configurations(session.robot, scale, 8):
        for _ in range(200):
            e = p - fk(q)[:3, 3]
            if np.linalg.norm(e) < 1e-12 * scale:
                break
            J = _jacobian(fk, q, scale)[:3] * scale
            q = q + J.T @ np.linalg.solve(J @ J.T + damping * np.eye(3), e)
        if np.linalg.norm(p - fk(q)[:3, 3]) < 1e-9 * scale:
            return fk(q)[:3, :3]
    return None


# ---------------------------------------------------------------------------------------- branches
def branch_label(session: Session, q: np.ndarray) -> str:
    """The name of the branch of solution q, as the generated solver names it (e.g. "shoulder right,
    elbow up, wrist no-flip", or "q4+" for a step without a geometric name)."""
    return session.module.branch_label(q, **session.runtime)


# ---------------------------------------------------------------------------------------- drawing
@dataclass(frozen=True)
class ArmGeometry:
    """World points of one configuration, ready to draw."""

    chain: np.ndarray  # (m, 3) polyline base -> tool
    revolute_joints: np.ndarray  # (r, 3) joint positions on their axes
    revolute_axes: np.ndarray  # (r, 3) unit axes
    prismatic_joints: np.ndarray  # (p, 3)
    tool: np.ndarray  # 4x4 tool frame


def arm_geometry(session: Session, q) -> ArmGeometry:
    fk, robot = session.fk, session.robot
    F = fk.frames(q)
    chain = [F[0][:3, 3]]
    rj, ra, pj = [], [], []
    for i, joint in enumerate(robot.joints):
        revolute, a, _alpha, d, _theta = fk.rows[i]
        length = d if revolute else d + q[i]
        prev, cur = F[i], F[i + 1]
        if fk.convention == "standard":
            knee = prev[:3, 3] + length * prev[:3, 2]
            axis_frame = prev
        else:
            knee = prev[:3, 3] + a * prev[:3, 0]
            axis_frame = cur
        chain += [knee, cur[:3, 3]]
        if revolute:
            rj.append(axis_frame[:3, 3])
            ra.append(axis_frame[:3, 2])
        else:  # at the end of the sliding segment
            pj.append(knee if fk.convention == "standard" else cur[:3, 3])
    chain.append(F[-1][:3, 3])
    empty = np.zeros((0, 3))
    return ArmGeometry(np.array(chain), np.array(rj) if rj else empty, np.array(ra) if ra else empty,
                       np.array(pj) if pj else empty, F[-1])


def is_planar(session: Session, qs) -> bool:
    """All joint axes parallel to the base z axis and every frame origin at one height, at every q."""
    fk = session.fk
    tol = 1e-9 * session.scale
    for q in qs:
        F = fk.frames(q)
        joint_frames = F[:-2] if fk.convention == "standard" else F[1:-1]
        if any(abs(abs(f[2, 2]) - 1.0) > 1e-9 for f in joint_frames):
            return False
        heights = [f[2, 3] for f in F]
        if max(heights) - min(heights) > tol:
            return False
    return True


def _sample_configurations(robot: Robot, scale: float, n: int = 4) -> list[np.ndarray]:
    from .verify import sample_q

    rng = np.random.default_rng(1)
    return [sample_q(robot, rng, scale) for _ in range(n)]


def _bounds(geoms: list[ArmGeometry], extra=(), margin: float = 0.08):
    pts = np.concatenate([g.chain for g in geoms] + [np.atleast_2d(e) for e in extra])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    center = 0.5 * (lo + hi)
    half = 0.5 * float((hi - lo).max()) * (1 + margin) or 1.0
    return center, half


def _reach(geoms: list[ArmGeometry]) -> float:
    return max(float(np.linalg.norm(g.chain - g.chain[0], axis=1).max()) for g in geoms) or 1.0


class ArmArtists:
    """The matplotlib lines of one drawn arm; `update` moves them to another configuration."""

    def __init__(self, ax, g: ArmGeometry, planar: bool, reach: float, color: str, axes=(0, 1, 2)):
        self.planar = planar
        self.axes = [k for k in axes if not (planar and k == 2)]  # z points out of a planar view
        self.axis_len = 0.18 * reach
        empty = [[]] * (2 if planar else 3)
        self.chain = ax.plot(*empty, "-", color=color, lw=3, solid_capstyle="round", zorder=2)[0]
        self.base = ax.plot(*empty, "s", color="k", ms=8, zorder=3)[0]
        marker = dict(mfc="white", mec="k", ms=6, mew=1.5, ls="none", zorder=4)
        self.revolute = ax.plot(*empty, "o", **marker)[0]
        self.prismatic = ax.plot(*empty, "D", **marker)[0]
        self.joint_axes = [] if planar else [ax.plot(*empty, "-", color="0.35", lw=1.2)[0]
                                             for _ in range(len(g.revolute_joints))]
        self.tool_axes = [ax.plot(*empty, "-", color=AXIS_COLORS[k], lw=2, zorder=5)[0] for k in self.axes]
        self.update(g)

    def _set(self, line, points) -> None:
        points = np.asarray(points, dtype=float).reshape(-1, 3)
        if self.planar:
            line.set_data(points[:, 0], points[:, 1])
        else:
            line.set_data_3d(points[:, 0], points[:, 1], points[:, 2])

    def update(self, g: ArmGeometry) -> None:
        self._set(self.chain, g.chain)
        self._set(self.base, g.chain[:1])
        self._set(self.revolute, g.revolute_joints)
        self._set(self.prismatic, g.prismatic_joints)
        half = 0.35 * self.axis_len
        for line, p, z in zip(self.joint_axes, g.revolute_joints, g.revolute_axes):
            self._set(line, [p - half * z, p + half * z])
        o = g.tool[:3, 3]
        for k, line in zip(self.axes, self.tool_axes):
            self._set(line, [o, o + self.axis_len * g.tool[:3, k]])


def _setup_axes(ax, planar: bool, center, half) -> None:
    from matplotlib.ticker import MaxNLocator

    ax.set_xlim(center[0] - half, center[0] + half)
    ax.set_ylim(center[1] - half, center[1] + half)
    ax.tick_params(labelsize=6, pad=0)
    if planar:
        ax.set_aspect("equal")
        ax.grid(True, lw=0.4, alpha=0.5)
        ax.set_xlabel("x [m]", fontsize=7)
        ax.set_ylabel("y [m]", fontsize=7)
    else:
        ax.set_zlim(center[2] - half, center[2] + half)
        ax.set_box_aspect((1, 1, 1), zoom=1.1)
        ax.tick_params(pad=-2)
        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
            axis.set_major_locator(MaxNLocator(4))
        for setter, name in ((ax.set_xlabel, "x [m]"), (ax.set_ylabel, "y [m]"), (ax.set_zlabel, "z [m]")):
            setter(name, fontsize=7, labelpad=-6)
        ax.view_init(elev=22, azim=-58)


def _deg(v: float) -> str:
    return f"{round(math.degrees(v), 1) + 0.0:.1f}"  # + 0.0: no "-0.0"


def format_q(robot: Robot, q) -> str:
    if all(j.revolute for j in robot.joints):
        return "q = (" + ", ".join(_deg(v) for v in q) + ") deg"
    parts = [_deg(v) + "°" if j.revolute else f"{round(v, 3) + 0.0:.3f} m" for v, j in zip(q, robot.joints)]
    return "q = (" + ", ".join(parts) + ")"


def _save_dir(path: str) -> None:
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)


def _warn(msg: str) -> None:
    print(f"ikgen: warning: {msg}", file=sys.stderr)


# ---------------------------------------------------------------------------------------- plot
def _pose_error(session: Session, q, T) -> float:
    """The error of solution q in the parts of the target its task reads (positions / length scale)."""
    from .verify import pose_errors

    return max(pose_errors(session.fk(q), T, session.scale, session.plan.task.kind))


# the tool axes drawn for each task: its target directions (a position task draws none)
TASK_AXES = {"pose": (0, 1, 2), "rotation": (0, 1, 2), "position": (), "position+direction": (2,), "planar": (0,)}


def _target_text(task: str, T) -> str:
    p, (r, pitch, y) = T[:3, 3], rpy(T[:3, :3])
    if task == "position":
        return f"p = ({p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}) m"
    if task == "position+direction":
        u = T[:3, 2]
        return f"p = ({p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}) m, z axis ({u[0]:.3f}, {u[1]:.3f}, {u[2]:.3f})"
    if task == "planar":
        return f"(x, y, phi) = ({p[0]:.3f} m, {p[1]:.3f} m, {_deg(math.atan2(T[1, 0], T[0, 0]))} deg)"
    if task == "rotation":
        return f"rpy = ({_deg(r)}, {_deg(pitch)}, {_deg(y)}) deg"
    return f"p = ({p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}) m, rpy = ({_deg(r)}, {_deg(pitch)}, {_deg(y)}) deg"


def _distinct(session: Session, Q, fams):
    keep_q, keep_f = [], []
    for q, fam in zip(Q, fams):
        if any(np.abs(_wrap(session.robot, q - k)).max() < 1e-9 for k in keep_q):
            continue
        keep_q.append(q)
        keep_f.append(fam)
    if len(keep_q) < len(Q):
        _warn(f"the solver returned {len(Q) - len(keep_q)} duplicate solution(s); each is drawn once")
    return keep_q, keep_f


def _matches(session: Session, sol, fam, q) -> bool:
    d = np.abs(_wrap(session.robot, sol - q))
    d[[not j.revolute for j in session.robot.joints]] /= session.scale
    if fam:
        d[[j - 1 for j in fam]] = 0.0  # a member of the free family stands for the whole family
    return bool(d.max() < MATCH_TOL)


def _solutions_figure(plt, session: Session, T, Q, fams, outside, errors, highlight):
    """One subplot per solution, on common axes limits; sizes in inches."""
    robot = session.robot
    geoms = [arm_geometry(session, q) for q in Q]
    planar = is_planar(session, list(Q) + _sample_configurations(robot, session.scale))
    reach = _reach(geoms)
    center, half = _bounds(geoms, [g.tool[:3, 3] + 0.18 * reach * g.tool[:3, k] for g in geoms for k in range(3)])
    k = len(Q)
    rows = math.ceil(k / 4)
    cols = math.ceil(k / rows)
    wide = cols > 2  # room for one-line header and footer
    header, footer = (0.75 if wide else 1.0), 0.45 + 0.2 * planar + 0.15 * (not wide)
    width, height = max(3.6 * cols, 5.5), (3.2 if planar else 3.7) * rows + header + footer
    fig = plt.figure(figsize=(width, height), dpi=110)
    task = session.plan.task.kind
    inside = sum(not o for o in outside)
    head = f"{robot.name}: {k} IK solution{'s' if k > 1 else ''}" + (
        f" ({inside} within the joint limits)" if inside < k else "")
    where = _target_text(task, T)
    fig.suptitle(head + (" of " if wide else "\n") + where, fontsize=11)
    for i, (q, fam, g) in enumerate(zip(Q, fams, geoms)):
        ax = fig.add_subplot(rows, cols, i + 1, **({} if planar else {"projection": "3d"}))
        ax.set_facecolor((1, 1, 1, 0))  # a 3D neighbour's z label may reach into this subplot
        mine = i == highlight
        ArmArtists(ax, g, planar, reach, HIGHLIGHT_COLOR if mine else OUTSIDE_COLOR if outside[i] else LINK_COLOR,
                   TASK_AXES[task])
        if task in ("position", "position+direction", "planar"):  # the target point itself
            ax.plot(*[[v] for v in T[:2 if planar else 3, 3]], "x", color="#c0392b", ms=9, mew=2, zorder=6)
        _setup_axes(ax, planar, center, half)
        label = branch_label(session, q)
        title = f"solution {i + 1}" + (f": {label}" if label else "")
        if robot.n_free:
            names = session.module.FREE_NAMES
            title = f"self-motion {i + 1}: " + ", ".join(f"{'psi' if n == 'swivel' else n} = {_deg(v)} deg" for n, v in
                                                         zip(names, session.module.free_values(q)))
        if fam:
            title += "  (free: " + ", ".join(f"q{j}" for j in fam) + ")"
        if outside[i]:
            title += "  outside limits: " + ", ".join(f"q{j}" for j in outside[i])
        if mine:
            title += "  = given q"
            ax.set_facecolor("#fdf1e6")
        if errors[i] > POSE_TOL:
            title += "  MISSES POSE"
        ax.set_title(title + "\n" + format_q(robot, q), fontsize=8,
                     color=HIGHLIGHT_COLOR if mine else "black", fontweight="bold" if mine else "normal")
    fig.text(0.5, 0.005, "labels: the branch names of the solver (shoulder, elbow, wrist; q3+/q3-: the root of a step)"
             + (";  " if wide else "\n") + "tool axes: x red, y green, z blue", ha="center", va="bottom",
             fontsize=7, color="0.3")
    fig.subplots_adjust(left=0.75 / width if planar else 0.0, right=0.98 if planar else 0.97,
                        bottom=footer / height, top=1 - header / height,
                        wspace=0.25 if planar else 0.05, hspace=0.3 if planar else 0.18)
    return fig


def plot_command(args, robot: Robot, progress, given: dict[str, float]) -> int:
    """`ikgen plot`: every IK solution of one pose, one 3D (or, for planar arms, 2D) subplot each.

    Args:
        args: the parsed command line (pose or q, output, time_limit).
        robot: the robot (with the task of the command line).
        progress: a callable taking one message line.
        given: values of runtime parameters (--param).
    """
    plt = _pyplot()
    if (args.pose is None) == (args.q is None):
        raise UsageError("plot: give the pose either as --pose x y z [roll pitch yaw] or as --q q1 ... qn")
    q_given = _joint_values(robot, args.q) if args.q is not None else None
    if args.pose is not None and len(args.pose) not in (3, 6):
        raise UsageError(f"--pose: give x y z [roll pitch yaw], found {len(args.pose)} values")
    session = _session(args, robot, progress, given)
    if q_given is not None:
        T = session.fk(q_given)
    else:
        q0 = default_configuration(robot, session.fk, session.scale)
        T = pose_matrix(args.pose, session.fk(q0)[:3, :3])
        if len(args.pose) == 3 and not len(session.solve(T, limits=False)[0]):
            R = reaching_orientation(session, T[:3, 3], q0)
            if R is not None:
                progress("the default orientation cannot reach p; using that of a configuration reaching p")
                T[:3, :3] = R

    Q, fams, outside = _solutions(session, T)
    if not Q:
        raise IkgenError("pose unreachable: no IK solution")
    if all(outside):
        _warn("no solution is within the joint limits; all are drawn in grey")
    errors = [_pose_error(session, q, T) for q in Q]
    for i, e in enumerate(errors):
        if e > POSE_TOL:
            _warn(f"solution {i + 1} misses the pose by {e:.2e} (FK of the solution differs from the target)")
    highlight = None
    if q_given is not None:
        hits = [i for i, (q, f) in enumerate(zip(Q, fams)) if _matches(session, q, f, q_given)]
        highlight = hits[0] if hits else None
        if highlight is None and not robot.n_free:  # a redundant arm draws its self-motion at sampled values
            _warn("the given --q is not among the solutions")

    fig = _solutions_figure(plt, session, T, Q, fams, outside, errors, highlight)
    _save_dir(args.output)
    fig.savefig(args.output)
    plt.close(fig)
    progress(f"wrote {len(Q)} solution{'s' if len(Q) > 1 else ''} to {args.output}")
    print(args.output)
    return 0


def _limit_violations(robot: Robot, q) -> tuple[int, ...]:
    """Joints (1-based) outside their limits, also after a shift by one turn."""
    bad = []
    for v, j in zip(q, robot.joints):
        if j.limits is None:
            continue
        shifts = (0.0, 2 * math.pi, -2 * math.pi) if j.revolute else (0.0,)
        if not any(j.limits[0] - 1e-12 <= v + s <= j.limits[1] + 1e-12 for s in shifts):
            bad.append(j.index)
    return tuple(bad)


def _solutions(session: Session, T):
    """Every solution of T, joint limits ignored, in the solver's order: (Q, free families, joints
    outside their limits per solution). Solutions within the limits carry the solver's values for
    them (revolute angles may be shifted by a turn)."""
    robot = session.robot
    if robot.n_free:
        return _self_motion(session, T)
    Q_all, f_all = session.solve(T, limits=False)
    Q_in, _ = session.solve(T, limits=True)
    Q, fams = _distinct(session, Q_all, f_all)
    outside = []
    for i, q in enumerate(Q):
        same = [p for p in Q_in if np.abs(_wrap(robot, p - q)).max() < 1e-9]
        if same:
            Q[i] = same[0]
            outside.append(())
        else:
            outside.append(_limit_violations(robot, q))
            if not outside[-1]:
                _warn(f"solution {i + 1} is within the joint limits, but solve(limits=True) dropped it")
    return Q, fams, outside


SELF_MOTION_VALUES = 8  # free values a redundant arm's plot shows


def _self_motion(session: Session, T, seed=None):
    """A redundant arm's self-motion at T: for SELF_MOTION_VALUES values of its first free joint over its
    range (the others as in the solver's sweep), the solution nearest the previous one (limits ignored)."""
    robot, module = session.robot, session.module
    lo, hi = module.FREE_RANGES[0]
    values = np.linspace(lo, hi, SELF_MOTION_VALUES, endpoint=not module._FREE_PERIODIC[0])
    Q, fams, outside = [], [], []
    prev = seed
    for v in values:
        rest = [0.5 * (a + b) for a, b in module.FREE_RANGES[1:]]
        sols, fam = session.solve(T, prev, limits=False, free=[float(v)] + rest)
        if len(sols):
            Q.append(sols[0])
            fams.append(fam[0])
            outside.append(_limit_violations(robot, sols[0]))
            prev = sols[0]
    return Q, fams, outside


# ---------------------------------------------------------------------------------------- animate
def _numbers(text: str, what: str, count: int | None = 3) -> np.ndarray:
    try:
        vals = [float(v) for v in text.split(",")]
    except ValueError:
        raise UsageError(f"--path: {what} {text!r} must be comma-separated numbers") from None
    if count is not None and len(vals) != count:
        raise UsageError(f"--path: {what} {text!r} needs {count} numbers, found {len(vals)}")
    return np.array(vals)


def path_points(spec: str | None, start: np.ndarray, frames: int, reach: float) -> np.ndarray:
    """(frames, 3) tool positions [m] of a --path spec.

    line:x0,y0,z0:x1,y1,z1   straight line, both ends included
    line:x1,y1,z1            straight line from the start position
    circle:cx,cy,cz:r[:axis] full turn (axis x, y, z or ax,ay,az; default z), from the point of the
                             circle nearest the start position, the last frame one step before it
    no spec                  a circle about z through the start position, of radius a quarter of
                             its distance from the z axis (0.2 * reach when that is tiny)
    """
    if spec is None:
        rho = float(np.hypot(start[0], start[1]))
        r = 0.25 * rho if rho > 0.05 * reach else 0.2 * reach
        toward = -start[:2] / rho if rho > 1e-12 else np.array([1.0, 0.0])
        return _circle(start + r * np.array([toward[0], toward[1], 0.0]), r, np.array([0.0, 0.0, 1.0]), start, frames)
    kind, _, rest = spec.partition(":")
    parts = rest.split(":") if rest else []
    if kind == "line" and len(parts) in (1, 2):
        p0 = _numbers(parts[0], "start point") if len(parts) == 2 else np.array(start, dtype=float)
        p1 = _numbers(parts[-1], "end point")
        return p0 + np.linspace(0.0, 1.0, frames)[:, None] * (p1 - p0)
    if kind == "circle" and len(parts) in (2, 3):
        center = _numbers(parts[0], "center")
        radius = _numbers(parts[1], "radius", 1)[0]
        if not radius > 0:
            raise UsageError(f"--path: circle radius must be positive, found {parts[1]!r}")
        axis_text = parts[2] if len(parts) == 3 else "z"
        named = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}
        axis = np.array(named[axis_text.lower()]) if axis_text.lower() in named else _numbers(axis_text, "axis")
        if np.linalg.norm(axis) < 1e-12:
            raise UsageError("--path: circle axis must not be zero")
        return _circle(center, radius, axis / np.linalg.norm(axis), start, frames)
    raise UsageError(f"--path {spec!r}: write line:x0,y0,z0:x1,y1,z1 or circle:cx,cy,cz:radius[:axis]")


def _circle(center, radius, axis, start, frames) -> np.ndarray:
    u = np.asarray(start, dtype=float) - center
    u -= axis * (u @ axis)
    if np.linalg.norm(u) < 1e-9:
        u = np.cross(axis, [1.0, 0.0, 0.0] if abs(axis[0]) < 0.9 else [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(axis, u)
    t = 2 * math.pi * np.arange(frames) / frames
    return center + radius * (np.cos(t)[:, None] * u + np.sin(t)[:, None] * v)


def follow_path(session: Session, R: np.ndarray, points: np.ndarray, q_start: np.ndarray) -> list[np.ndarray]:
    """One IK solution per path point at tool orientation R: the one nearest the previous solution
    (the first: nearest q_start). A point without solution raises IkgenError naming its frame."""
    robot = session.robot
    T = np.eye(4)
    T[:3, :3] = R
    qs, prev = [], np.asarray(q_start, dtype=float)
    for k, p in enumerate(points):
        T[:3, 3] = p
        if robot.n_free:  # a redundant arm: the nearest solution, free joints refined continuously
            near = session.module.solve_nearest(T, prev, **session.runtime)
            Q = np.empty((0, robot.n)) if near is None else near[None]
        else:
            Q, _fams = session.solve(T, prev)
        if len(Q) == 0:
            raise IkgenError(f"frame {k + 1}/{len(points)}: pose unreachable: no IK solution at p = "
                             f"({p[0]:.4f}, {p[1]:.4f}, {p[2]:.4f}) m with the start orientation"
                             + (f" ({robot.name} has {robot.n} joints: it can hold an orientation along some "
                                "paths only)" if robot.n < 6 else ""))
        q = Q[0]
        step = np.abs(_wrap(robot, q - prev))
        if k and step.max() > JUMP_WARN:
            j = int(np.argmax(step))
            _warn(f"frame {k + 1}: q{j + 1} jumps by {math.degrees(step[j]):.1f} deg (branch change or singularity)")
        qs.append(q)
        prev = q
    return qs


def animate_command(args, robot: Robot, progress, given: dict[str, float]) -> int:
    """`ikgen animate`: the tool follows a line or circle at fixed orientation; one IK solution per
    frame, the one nearest the previous frame's (the first frame: nearest the start configuration)."""
    plt = _pyplot()
    try:
        from matplotlib.animation import PillowWriter
        import PIL  # noqa: F401  (PillowWriter needs it)
    except ImportError:
        raise IkgenError("animating needs pillow: pip install ikgen[plot]") from None
    if not args.output.lower().endswith(".gif"):
        raise UsageError(f"-o {args.output}: the animation is a GIF; name the file *.gif")
    if args.frames < 2:
        raise UsageError(f"--frames: need at least 2, found {args.frames}")
    q_start = _joint_values(robot, args.q) if args.q is not None else None
    session = _session(args, robot, progress, given)
    if q_start is None:
        q_start = default_configuration(robot, session.fk, session.scale)
        progress("start configuration (no --q given): " + format_q(robot, q_start))
    T0 = session.fk(q_start)
    reach = _reach([arm_geometry(session, q_start)])
    points = path_points(args.path, T0[:3, 3], args.frames, reach)

    qs = follow_path(session, T0[:3, :3], points, q_start)
    progress(f"solved {len(qs)} frames")

    geoms = [arm_geometry(session, q) for q in qs]
    planar = is_planar(session, qs + _sample_configurations(robot, session.scale))
    reach = _reach(geoms)
    center, half = _bounds(geoms, [points] + [g.tool[:3, 3] + 0.18 * reach * g.tool[:3, i] for g in geoms
                                              for i in range(3)])
    fig = plt.figure(figsize=(5, 5), dpi=80)
    ax = fig.add_subplot(1, 1, 1, **({} if planar else {"projection": "3d"}))
    _setup_axes(ax, planar, center, half)
    dims = 2 if planar else 3
    closed = args.path is None or args.path.startswith("circle")
    trace = np.vstack([points, points[:1]]) if closed else points
    ax.plot(*[trace[:, i] for i in range(dims)], "--", color="0.6", lw=1)
    done = ax.plot(*[points[:1, i] for i in range(dims)], "-", color="#e67e22", lw=2)[0]
    arm = ArmArtists(ax, geoms[0], planar, reach, LINK_COLOR)
    title = ax.set_title("", fontsize=9)
    _save_dir(args.output)
    writer = PillowWriter(fps=12)
    with writer.saving(fig, args.output, dpi=80):
        for k, g in enumerate(geoms):
            arm.update(g)
            if planar:
                done.set_data(points[:k + 1, 0], points[:k + 1, 1])
            else:
                done.set_data_3d(points[:k + 1, 0], points[:k + 1, 1], points[:k + 1, 2])
            title.set_text(f"{robot.name}  frame {k + 1}/{len(qs)}\n{format_q(robot, qs[k])}")
            writer.grab_frame()
    plt.close(fig)
    progress(f"wrote {len(qs)} frames to {args.output}")
    print(args.output)
    return 0
