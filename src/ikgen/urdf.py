"""URDF input: the kinematic chain between two links of a URDF file -> a DH robot model.

The stage reads the file with yourdfpy (the `urdf` extra), extracts the chain from the base link to
the tip link, and builds DH frames from the joint axes at q = 0 by the common-normal construction:

- z_i lies along the URDF axis direction (never flipped), and every revolute joint gets a θ offset and
  every prismatic joint a d offset such that the DH joint value q_i IS the URDF joint position.
- Fixed joints are merged: those before the first actuated joint go into `base`, those after the last
  into `tool`, the others into the frame construction.
- Axis relations: skew axes get their unique common normal (a > 0). Intersecting axes get a = 0 and
  x = ±(z_prev × z_next), with the sign that keeps |θ offset| <= π/2. Parallel axes take the common
  normal through the previous frame's origin, so d = 0 (the smallest |d|); coincident axes get
  a = 0, d = 0 and x unchanged. Frame 0 lies on the first axis at the foot of the perpendicular from
  the base link's origin, with x_0 along the base link's x (or y) axis projected; the last frame lies
  on the last axis at the foot of the perpendicular from the tip link's origin, with x_n along the tip
  link's x (or y) axis projected, so the flange distance appears as d_n.
- Standard and modified DH use the same frames: the modified row i holds (α_{i-1}, a_{i-1}, d_i, θ_i) of
  the standard rows (the standard construction ends with a_n = α_n = 0).

Snapping. URDFs are rounded (rpy="1.5708", axes like "0 0.9999 0.0001"), so the derivation works on a
snapped model: with a tolerance `snap` [rad] and `snap * L` [m], where L is the sum of the lengths of
the chain's joint offsets,
1. origin rpy angles within tolerance of a multiple of π/12 become that multiple, and axis components
   below tolerance become 0 (axes are renormalised);
2. axes closer than the tolerance to parallel, intersecting or coincident are made so;
3. DH twists within tolerance of k·π/12 become exact, lengths below tolerance become 0. Joint offsets
   (θ of a revolute joint, d of a prismatic one) never change the structure: they keep their value.
Other numbers become exact rationals of their value rounded to 1e-12 (a short decimal stays short). The exact model is built the
same way with the noise tolerance `EXACT_SNAP`; its FK is checked against the URDF's own chain FK at
random joint values on every load (a mismatch is a bug: `ConversionError`).
"""

from __future__ import annotations

import dataclasses
import io
import keyword
import math
import os
import re
from dataclasses import dataclass

import numpy as np
import sympy as sp

from .errors import ConversionError, RobotFileError
from .robot import Joint, Robot, SnapReport

DEFAULT_SNAP = 1e-4  # [rad], and relative to the arm's length: real URDFs round to 4-6 digits
EXACT_SNAP = 1e-12  # noise level: the exact model reproduces the URDF's FK to about 1e-12
MAX_SNAP = 0.1  # [rad]: far below π/24, the half spacing of the π/12 grid
NEAR_PARALLEL = 1e-6  # [rad]: below this, a common normal lies more than 1e6 arm lengths away
CHECK_SAMPLES = 24  # random joint vectors of the conversion check
CHECK_TOL = 1e-9  # exact model vs URDF chain: rotation entries and position / L
EXACT_GAP = 1e-11  # an exact model farther than this from the URDF chain (the same measure) is rebuilt with more digits
# (or nearly parallel axes made parallel) where that reproduces it better: the generated solvers polish onto it
_ROUND = 12  # decimals kept of numbers that are not snapped
_INSTALL = "reading a URDF needs the urdf extra: pip install 'ikgen[urdf]'"
_MAX_FILE_BYTES = 16 << 20  # URDFs with inline comments and many links stay far below this


# ------------------------------------------------------------------------------------ the chain
@dataclass(frozen=True)
class ChainJoint:
    """One URDF joint of the chain, base to tip.

    Attributes:
        name: the URDF joint name.
        type: "revolute", "prismatic" or "fixed" (continuous is revolute without limits).
        origin: 4x4 transform parent link -> joint frame, as nested tuples [m].
        axis: unit axis in the joint frame (URDF axes are normalised, as MoveIt and KDL do).
        limits: (lower, upper) [rad] / [m], or None.
    """

    name: str
    type: str
    origin: tuple[tuple[float, ...], ...]
    axis: tuple[float, float, float]
    limits: tuple[float, float] | None

    @property
    def actuated(self) -> bool:
        return self.type != "fixed"


@dataclass(frozen=True)
class Chain:
    """The joints from `base_link` to `tip_link` of a URDF, and the robot's name."""

    robot_name: str
    base_link: str
    tip_link: str
    joints: tuple[ChainJoint, ...]

    @property
    def actuated(self) -> tuple[ChainJoint, ...]:
        return tuple(j for j in self.joints if j.actuated)

    @property
    def length(self) -> float:
        """L: the sum of the lengths of the joint offsets [m] (at least 1e-3, for an all-zero chain)."""
        return max(1e-3, sum(float(np.linalg.norm(np.array(j.origin)[:3, 3])) for j in self.joints))

    def fk(self, q) -> np.ndarray:
        """The URDF's own forward kinematics: the pose of the tip link in the base link [m]."""
        T = np.eye(4)
        it = iter(q)
        for j in self.joints:
            T = T @ np.array(j.origin)
            if j.actuated:
                T = T @ _motion(j.type, np.array(j.axis), float(next(it)))
        return T


def _motion(kind: str, axis: np.ndarray, q: float) -> np.ndarray:
    M = np.eye(4)
    if kind == "prismatic":
        M[:3, 3] = q * axis
    else:
        M[:3, :3] = _rotation(axis, q)
    return M


def _rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rodrigues: rotation by angle [rad] about a unit axis."""
    x, y, z = axis
    c, s = math.cos(angle), math.sin(angle)
    C = 1.0 - c
    return np.array([[c + x * x * C, x * y * C - z * s, x * z * C + y * s],
                     [y * x * C + z * s, c + y * y * C, y * z * C - x * s],
                     [z * x * C - y * s, z * y * C + x * s, c + z * z * C]])


def _fail(path: str, field: str, problem: str) -> RobotFileError:
    def clean(text: str, limit: int) -> str:
        text = "".join(ch if ch.isprintable() else repr(ch)[1:-1] for ch in text)
        return text if len(text) <= limit else text[: limit - 3] + "..."

    return RobotFileError(clean(path, 300), clean(field, 80), clean(problem, 400))


def _names(items, limit: int = 8) -> str:
    items = list(items)
    shown = ", ".join(items[:limit])
    return shown + (f", ... ({len(items)} in all)" if len(items) > limit else "")


def _parse(path: str):
    """The file as a yourdfpy.URDF; a malformed file is one RobotFileError."""
    try:
        from lxml import etree
        import yourdfpy
    except ImportError:
        raise _fail(path, "", _INSTALL) from None
    try:
        with open(path, "rb") as fh:
            raw = fh.read(_MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise _fail(path, "", f"cannot read the file ({exc.strerror or exc})") from None
    if len(raw) > _MAX_FILE_BYTES:
        raise _fail(path, "", f"is larger than {_MAX_FILE_BYTES >> 20} MiB; this is not a URDF")
    # Strict XML first: yourdfpy falls back to a recovering parser that would accept a broken file.
    try:
        root = etree.fromstring(raw, etree.XMLParser(resolve_entities=False, no_network=True, huge_tree=False))
    except etree.XMLSyntaxError as exc:
        line = getattr(exc, "lineno", None)
        msg = str(exc.msg if hasattr(exc, "msg") else exc).split(", line ")[0]
        raise _fail(path, f"line {line}" if line else "XML", f"malformed XML: {msg}") from None
    if etree.QName(root).localname != "robot":
        raise _fail(path, "", f"the root element is <{etree.QName(root).localname}>, a URDF starts with <robot>")
    for element in root.iter("joint", "link"):
        if element.getparent() is root and not element.get("name"):
            raise _fail(path, element.tag, f"a <{element.tag}> on line {element.sourceline} has no name attribute")
    for element in root.iter("joint"):
        if element.getparent() is not root:
            continue
        for tag in ("parent", "child"):
            sub = element.find(tag)
            if sub is None or not sub.get("link"):
                raise _fail(path, f"joint {element.get('name')}", f"needs <{tag} link=\"...\"/>")
    try:
        return yourdfpy.URDF.load(io.BytesIO(raw), build_scene_graph=False, build_collision_scene_graph=False,
                                  load_meshes=False, load_collision_meshes=False)
    except Exception as exc:  # noqa: BLE001 - any failure of the library on a bad file is one line
        raise _fail(path, "", f"cannot be read as URDF: {type(exc).__name__}: {exc}") from None


def _limits(path: str, joint, kind: str) -> tuple[float, float] | None:
    if kind == "continuous" or joint.limit is None:
        return None
    lo, hi = joint.limit.lower, joint.limit.upper
    if lo is None and hi is None:
        return None
    if lo is None or hi is None:
        raise _fail(path, f"joint {joint.name}.limit", "gives only one of lower and upper")
    lo, hi = float(lo), float(hi)
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise _fail(path, f"joint {joint.name}.limit", "lower and upper must be finite numbers")
    if not lo < hi:
        raise _fail(path, f"joint {joint.name}.limit", f"lower {lo:g} must be below upper {hi:g}")
    return (lo, hi)


TOOL_LEAF = "tool0"  # ROS-Industrial's tool frame (REP 199): the tip when it and other frames end the same joints
GRIPPER_JOINTS = 2  # most movable joints of each branch after the link where the longest chains part (a gripper's
# fingers)


def _fork_depth(trails: list[tuple[str, ...]]) -> int:
    """The index of the last link the trails (links from the base) share: where the chains part."""
    k = 0
    while all(len(t) > k + 1 for t in trails) and len({t[k + 1] for t in trails}) == 1:
        k += 1
    return k


def _up(link: str, by_child: dict, stop: str | None = None) -> list[str]:
    """The links from link up to stop (or the root), link first; bounded against a loop elsewhere in the file."""
    out = [link]
    while link != stop and link in by_child and len(out) <= len(by_child):
        link = by_child[link].parent
        out.append(link)
    return out


def _default_tip(top, by_child, children, movable) -> str | None:
    """The default tip of the leaves (name, movable joints, links from the base) that end the longest chains.

    Frames fixed after the same joints (ROS-Industrial's flange and tool0 on the last link): TOOL_LEAF when it is
    one of them. Else the link where the chains part, when the branches after it are an end effector's (at most
    GRIPPER_JOINTS movable joints each, fewer than before it: a gripper's fingers, or only fixed frames). None when
    neither holds (two arms, a tree of equals): the user chooses."""
    if len({m for _, m, _ in top}) == 1 and TOOL_LEAF in (n for n, _, _ in top):
        return TOOL_LEAF
    trails = [t for _, _, t in top]
    k = _fork_depth(trails)
    fork = trails[0][k]
    before = sum(movable(by_child[link]) for link in trails[0][1:k + 1])
    after = len(top[0][1]) - before
    if not (0 < before and after <= GRIPPER_JOINTS and after < before):
        return None
    # the one chain of fixed frames that leaves the fork beside the fingers is the end effector's frame (Kinova's
    # j2n6s300_end_effector, pybullet Panda's panda_grasptarget); where there are several, the fork itself
    return _frame_beside(fork, children)


def _frame_beside(link: str, children: dict) -> str:
    """Where an end effector's mechanism branches off link: the one chain of fixed frames that leaves it beside the
    mechanism is the end effector's frame (Kinova's j2n6s300_end_effector, pybullet Panda's panda_grasptarget);
    with none or several, link itself."""
    frames = [j.child for j in children[link] if j.type == "fixed" and _fixed_chain(j.child, children) is not None]
    return _fixed_chain(frames[0], children) if len(frames) == 1 and len(children[link]) > 1 else link


def _fixed_chain(link: str, children: dict) -> str | None:
    """The last link of the unbranched chain of fixed joints that starts at link, or None (a branch, a movable
    joint)."""
    seen = 0
    while children[link] and seen <= len(children):
        if len(children[link]) > 1 or children[link][0].type != "fixed":
            return None
        link, seen = children[link][0].child, seen + 1
    return link


def _branch_tips(top, by_child, children, movable) -> list[str]:
    """For the error of leaves that tie as two arms (a dual-arm robot): each branch's default tip, where the chains
    part first, when every branch has one (its fingers or frames, as `_default_tip` takes them); else []."""
    trails = [t for _, _, t in top]
    k = _fork_depth(trails)
    groups: dict = {}
    for leaf in top:
        if len(leaf[2]) > k + 1:
            groups.setdefault(leaf[2][k + 1], []).append(leaf)
    tips = [g[0][0] if len(g) == 1 else _default_tip(g, by_child, children, movable) for g in groups.values()]
    return tips if len(tips) > 1 and None not in tips else []


def _moves(root: str, children: dict, bound: int) -> bool:
    """Whether a movable joint lies below link root (bound: the number of links, against a loop)."""
    stack, seen = [root], 0
    while stack and seen <= bound:
        seen += 1
        for j in children[stack.pop()]:
            if j.type != "fixed":
                return True
            stack.append(j.child)
    return False


def _before_mimics(tip: str, base: str, by_child: dict, children: dict, joints: dict) -> str:
    """The default tip, moved up to where a gripper's coupled mechanism starts when the chain base -> tip passes a
    mimic joint or a joint others mimic (a Robotiq gripper: the longest chain runs through its finger_joint): the
    deepest link of the chain above those joints and the joints mimicking them, provided what that leaves out is an
    end effector's (at most GRIPPER_JOINTS independent joints, fewer than the rest: an industrial arm's joint 2, which
    its counterbalance cylinder mimics, stays)."""
    trail = _up(tip, by_child, base)[::-1]  # base .. tip
    on_chain = [by_child[link] for link in trail[1:]]
    driven = {j.mimic.joint for j in joints.values() if j.mimic is not None}
    drivers = {j.mimic.joint for j in on_chain if j.mimic is not None} | {j.name for j in on_chain if j.name in driven}
    if not drivers:
        return tip
    group = [j for j in joints.values() if j.name in drivers or (j.mimic is not None and j.mimic.joint in drivers)]
    common = set(trail)
    for j in group:
        common &= set(_up(j.parent, by_child))
    cut = max((i for i, link in enumerate(trail) if link in common), default=0)
    independent = [j.type != "fixed" and j.mimic is None for j in on_chain]
    left_out, kept = sum(independent[cut:]), sum(independent[:cut])
    return _frame_beside(trail[cut], children) if kept > 0 and left_out <= GRIPPER_JOINTS and left_out < kept else tip


def read_chain(path: str | os.PathLike, base: str | None = None, tip: str | None = None) -> Chain:
    """The chain from `base` to `tip` of a URDF file.

    Args:
        path: the .urdf file.
        base: base link; default the root link (of several, the only one with a movable joint below it).
        tip: tip link; default the single leaf whose chain from `base` has the most movable joints (where
            several tie, `_default_tip`: tool0 among frames after the same joints, or the link where a
            gripper's fingers branch off).

    Returns:
        The chain, base to tip, with every joint on the way (fixed ones included).

    Raises:
        RobotFileError: malformed file, unknown link, no chain, a mimic/floating/planar joint in the chain.
    """
    path = os.fspath(path)
    model = _parse(path).robot
    links = [l.name for l in model.links]
    link_set = set(links)
    if not links:
        raise _fail(path, "", "has no <link>")
    if len(link_set) != len(links):
        dup = sorted({n for n in links if links.count(n) > 1})
        raise _fail(path, f"link {dup[0]}", "is defined twice")
    by_child, children = {}, {name: [] for name in links}
    seen_joints = set()
    for joint in model.joints:
        if joint.name in seen_joints:
            raise _fail(path, f"joint {joint.name}", "is defined twice")
        seen_joints.add(joint.name)
        for end in ("parent", "child"):
            if getattr(joint, end) not in link_set:
                raise _fail(path, f"joint {joint.name}", f"its {end} link {getattr(joint, end)!r} is not defined")
        if joint.child in by_child:
            raise _fail(path, f"joint {joint.name}", f"link {joint.child!r} is already the child of joint "
                                                     f"{by_child[joint.child].name!r}; a URDF is a tree")
        by_child[joint.child] = joint
        children[joint.parent].append(joint)
    roots = [name for name in links if name not in by_child]
    if base is None:
        if not roots:
            raise _fail(path, "--base", "the URDF has no root link (the joints form a loop); choose the base link "
                                        "with --base")
        if len(roots) > 1:  # links left unattached (a camera, a stand): the root of the only tree that moves
            moving = [r for r in roots if _moves(r, children, len(links))]
            if len(moving) != 1:
                raise _fail(path, "--base", f"the URDF has several root links: {_names(roots)}; choose the base link "
                                            f"with --base")
            roots = moving
        base = roots[0]
    elif base not in link_set:
        raise _fail(path, "--base", f"no link named {base!r} (links: {_names(links)})")

    def movable(j) -> bool:
        return j.type != "fixed"

    def independent(j) -> bool:  # a mimic joint follows another: no joint of its own for the longest chain
        return movable(j) and j.mimic is None

    if tip is None:
        leaves, stack = [], [(base, (), (base,))]
        while stack:  # depth-first over the subtree of base; a loop cannot occur below a tree's node
            link, moving, trail = stack.pop()
            if len(trail) > len(links) + 1:
                raise _fail(path, "", "the joints form a loop")
            if not children[link]:
                leaves.append((link, moving, trail))
            for j in children[link]:
                stack.append((j.child, moving + ((j.name,) if independent(j) else ()), trail + (j.child,)))
        best = max(len(m) for _, m, _ in leaves)
        top = sorted(leaf for leaf in leaves if len(leaf[1]) == best)
        if best == 0:
            raise _fail(path, "--tip", f"no movable joint below link {base!r}")
        by_name = {j.name: j for j in model.joints}
        tip = top[0][0] if len(top) == 1 else _default_tip(top, by_child, children, independent)
        if tip is None:
            each = [_before_mimics(t, base, by_child, children, by_name)
                    for t in _branch_tips(top, by_child, children, independent)]
            hint = f" (the end of each branch: {', '.join(each)})" if each else ""
            raise _fail(path, "--tip", f"several leaves end a chain of {best} movable joints: "
                                       f"{_names([n for n, _, _ in top])}; choose one with --tip{hint}")
        tip = _before_mimics(tip, base, by_child, children, by_name)
    elif tip not in link_set:
        raise _fail(path, "--tip", f"no link named {tip!r} (links: {_names(links)})")

    path_joints, link = [], tip
    while link != base:
        joint = by_child.get(link)
        if joint is None or len(path_joints) > len(links):
            raise _fail(path, "--tip", f"link {tip!r} is not below link {base!r}: no chain joins them")
        path_joints.append(joint)
        link = joint.parent
    path_joints.reverse()
    if not any(movable(j) for j in path_joints):
        raise _fail(path, "--tip", f"the chain {base} -> {tip} has no movable joint")

    chain = []
    for j in path_joints:
        kind = j.type
        field = f"joint {j.name}"
        if kind in ("floating", "planar"):
            raise _fail(path, field, f"is a {kind} joint; ikgen handles revolute, continuous, prismatic and fixed joints")
        if kind not in ("revolute", "continuous", "prismatic", "fixed"):
            raise _fail(path, field, f"unknown joint type {kind!r} (revolute, continuous, prismatic, fixed)")
        if j.mimic is not None and kind != "fixed":
            raise _fail(path, field, f"mimics joint {j.mimic.joint!r}; a mimic joint inside the chain is not supported")
        origin = np.eye(4) if j.origin is None else np.array(j.origin, dtype=float)
        if origin.shape != (4, 4) or not np.all(np.isfinite(origin)):
            raise _fail(path, f"{field}.origin", "must hold finite numbers: xyz and rpy, three each")
        axis = np.array([1.0, 0.0, 0.0]) if j.axis is None else np.array(j.axis, dtype=float).reshape(-1)
        if kind != "fixed":
            norm = float(np.linalg.norm(axis)) if axis.shape == (3,) and np.all(np.isfinite(axis)) else 0.0
            if norm < 1e-9:
                raise _fail(path, f"{field}.axis", "must be a non-zero vector of three numbers")
            axis = axis / norm
        else:
            axis = np.array([0.0, 0.0, 1.0])
        chain.append(ChainJoint(j.name, "revolute" if kind == "continuous" else kind,
                                tuple(tuple(float(v) for v in row) for row in origin),
                                tuple(float(v) for v in axis), _limits(path, j, kind) if kind != "fixed" else None))
    return Chain(model.name or "", base, tip, tuple(chain))


# --------------------------------------------------------------------------------- snapping
@dataclass
class _Snapper:
    """Snaps numbers to exact structure within a tolerance and records what changed."""

    tol: float  # [rad]
    scale: float  # L [m]: lengths snap below tol * scale
    record: bool
    notes: list
    parallel_tol: float | None = None  # [rad]: axes this near parallel are made parallel (None: tol)
    near_parallel: list = dataclasses.field(default_factory=list)
    digits: int | None = _ROUND  # decimals kept of numbers not snapped (None: every digit of the float)
    max_angle: float = 0.0
    max_length: float = 0.0

    def _note(self, what: str, old, new, change: float, unit: str) -> None:
        if unit == "rad":
            self.max_angle = max(self.max_angle, change)
        else:
            self.max_length = max(self.max_length, change)
        if self.record and change > EXACT_SNAP:
            self.notes.append(f"{what} {old} -> {new} ({change:.1e} {unit})")

    @property
    def tol_len(self) -> float:
        return self.tol * self.scale

    def angle(self, value: float, what: str, offset: bool = False) -> tuple[float, sp.Expr]:
        """(float, exact) of an angle: k*pi/12 when within tolerance, else rounded to 1e-12.

        A joint offset (offset=True) never changes the structure, so it snaps at noise level only."""
        value = math.remainder(value, 2 * math.pi)  # (-pi, pi]
        k = round(value / (math.pi / 12))
        snapped = k * math.pi / 12
        if abs(value - snapped) <= (EXACT_SNAP if offset else self.tol):
            k = 12 if k == -12 else k
            exact = sp.pi * sp.Rational(k, 12)
            self._note(what, _short(value), _pi_text(k), abs(value - snapped), "rad")
            return float(exact), exact
        exact = _rational(value, self.digits)
        return float(exact), exact

    def length(self, value: float, what: str, offset: bool = False) -> tuple[float, sp.Expr]:
        """(float, exact) of a length: 0 when below tolerance, else rounded to 1e-12."""
        if abs(value) <= (EXACT_SNAP * self.scale if offset else self.tol_len):
            self._note(what, _short(value), "0", abs(value), "m")
            return 0.0, sp.Integer(0)
        exact = _rational(value, self.digits)
        return float(exact), exact

    def origin(self, M: np.ndarray, what: str) -> np.ndarray:
        """A joint origin with its rpy angles snapped."""
        R = M[:3, :3]
        rpy = _rpy(R)
        grid = [round(v / (math.pi / 12)) for v in rpy]
        on_grid = [abs(v - k * math.pi / 12) <= self.tol for v, k in zip(rpy, grid)]
        snapped = [k * math.pi / 12 if hit else v for v, k, hit in zip(rpy, grid, on_grid)]
        out = np.eye(4)
        if snapped == list(rpy):
            out[:3, :3] = R  # unchanged: the decomposition is ill-conditioned near pitch = ±pi/2
        else:
            out[:3, :3] = _from_rpy(*snapped)
        change = _angle_between(R, out[:3, :3])
        if change > 0:
            old = " ".join(_short(v) for v in rpy)
            new = " ".join(_pi_text(k) if hit else _short(v) for v, k, hit in zip(rpy, grid, on_grid))
            self._note(f"{what} rpy", old, new, change, "rad")
        out[:3, 3] = M[:3, 3]  # offsets stay: tiny ones matter only as DH lengths (snapped there)
        return out

    def axis(self, u: np.ndarray, what: str) -> np.ndarray:
        v = np.where(np.abs(u) <= self.tol, 0.0, u)
        v = v / np.linalg.norm(v)
        change = math.acos(min(1.0, float(np.dot(u, v))))
        if change > 0:
            self._note(f"{what} axis", _vec(u), _vec(v), change, "rad")
        return v


def _pi_text(k: int) -> str:
    """k*pi/12 as the shortest text: 0, pi/2, -pi/3, 5*pi/12, pi."""
    r = sp.Rational(k, 12)
    if r == 0:
        return "0"
    num, den = abs(r.p), r.q
    text = ("pi" if num == 1 else f"{num}*pi") + ("" if den == 1 else f"/{den}")
    return ("-" if r < 0 else "") + text


def _short(x: float) -> str:
    """A number for reports: 10 significant digits, no negative zero."""
    return f"{x + 0.0:.10g}"


def _vec(v) -> str:
    return "(" + " ".join(f"{x + 0.0:.6g}" for x in v) + ")"


def _rational(value: float, digits: int | None = _ROUND) -> sp.Rational:
    """The exact decimal of value rounded to `digits` decimals, or the shortest decimal that reads back as
    the same float when digits is None (a short decimal stays short either way)."""
    text = repr(float(value)) if digits is None else f"{value:.{digits}f}"
    r = sp.Rational(text)
    return sp.Integer(0) if r == 0 else r


def _rpy(R: np.ndarray) -> tuple[float, float, float]:
    """URDF roll, pitch, yaw of R = Rz(yaw) Ry(pitch) Rx(roll) [rad].

    Of the two decompositions, (r, p, y) and (r + pi, pi - p, y + pi), the one nearer the pi/12 grid
    (then the one with the smaller roll and yaw): a file's rpy="0 1.5708 0" reads back as written."""
    sy = math.hypot(R[0, 0], R[1, 0])
    pitch = math.atan2(-R[2, 0], sy)
    if sy <= 1e-9:
        return math.atan2(-R[1, 2], R[1, 1]), pitch, 0.0
    first = (math.atan2(R[2, 1], R[2, 2]), pitch, math.atan2(R[1, 0], R[0, 0]))
    other = tuple(math.remainder(v, 2 * math.pi) for v in (first[0] + math.pi, math.pi - pitch, first[2] + math.pi))

    def key(rpy):
        grid = sum(abs(v - round(v / (math.pi / 12)) * math.pi / 12) for v in rpy)
        return round(grid, 9), abs(rpy[0]) + abs(rpy[2])

    return min((first, other), key=key)


def _from_rpy(roll: float, pitch: float, yaw: float) -> np.ndarray:
    cr, sr, cp, sp_, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch),
                               math.cos(yaw), math.sin(yaw))
    return np.array([[cy * cp, cy * sp_ * sr - sy * cr, cy * sp_ * cr + sy * sr],
                     [sy * cp, sy * sp_ * sr + cy * cr, sy * sp_ * cr - cy * sr],
                     [-sp_, cp * sr, cp * cr]])


def _angle_between(A: np.ndarray, B: np.ndarray) -> float:
    """Rotation angle of A^T B [rad]."""
    c = (np.trace(A.T @ B) - 1.0) / 2.0
    s = np.linalg.norm([(A.T @ B)[2, 1] - (A.T @ B)[1, 2], (A.T @ B)[0, 2] - (A.T @ B)[2, 0],
                        (A.T @ B)[1, 0] - (A.T @ B)[0, 1]]) / 2.0
    return math.atan2(s, c)


# ------------------------------------------------------------------------------ DH construction
@dataclass(frozen=True)
class _Row:
    """One standard DH row at q = 0, as floats and exact numbers."""

    theta: float
    d: float
    a: float
    alpha: float
    exact: tuple[sp.Expr, sp.Expr, sp.Expr, sp.Expr]  # theta, d, a, alpha


def _dh(theta: float, d: float, a: float, alpha: float) -> np.ndarray:
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st],
                     [0.0, sa, ca, d], [0.0, 0.0, 0.0, 1.0]])


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _perpendicular_x(z: np.ndarray, R: np.ndarray) -> np.ndarray:
    """An x axis perpendicular to z: R's x axis projected, or its y axis when x is nearly along z."""
    for k in (0, 1):
        v = R[:, k] - np.dot(R[:, k], z) * z
        if np.linalg.norm(v) > 0.1:
            return _unit(v)
    raise AssertionError("unreachable: x and y of a rotation cannot both lie along z")


def _row(F: np.ndarray, point: np.ndarray, direction: np.ndarray, snap: _Snapper, i: int,
         names: tuple[str, str], revolute: bool) -> tuple[_Row, str]:
    """Standard DH row i from frame F_{i-1} (z along axis i) and axis i+1 (a point and a unit direction).

    Returns:
        The row and the relation of the two axes: skew, intersecting, parallel or coincident.
    """
    Finv = np.linalg.inv(F)
    p = Finv[:3, :3] @ point + Finv[:3, 3]
    v = Finv[:3, :3] @ direction
    sin_phi = math.hypot(v[0], v[1])
    pair = f"axes of {names[0]} and {names[1]}"
    if sin_phi <= (snap.tol if snap.parallel_tol is None else snap.parallel_tol):
        if sin_phi > 0:
            snap._note(f"{pair} made parallel: angle", f"{math.asin(min(1.0, sin_phi)):.3g}", "0",
                       math.asin(min(1.0, sin_phi)), "rad")
        # The point of axis i+1 in the plane z = 0: the normal through F's origin keeps d = 0.
        foot = p - (p[2] / v[2]) * v if abs(v[2]) > 0.5 else p
        r = math.hypot(foot[0], foot[1])
        if r <= snap.tol_len:
            if r > 0:
                snap._note(f"{pair} made coincident: distance", f"{r:.3g}", "0", r, "m")
            theta, d, a, relation = 0.0, 0.0, 0.0, "coincident"
        else:
            theta, d, a, relation = math.atan2(foot[1], foot[0]), 0.0, r, "parallel"
    else:
        # Common normal of the z axis and the line p + t v: along n = e_z x v, at distance p.n/|n|,
        # meeting the z axis at s = (p x v).n/|n|^2. Both without cancellation, also for nearly
        # parallel lines (whose feet lie far away).
        if sin_phi < 1e-6:
            snap.near_parallel.append(f"{pair} are {math.asin(sin_phi):.1e} rad from parallel")
        n = np.array([-v[1], v[0], 0.0])
        x = n / sin_phi
        s = float(np.dot(np.cross(p, v), n)) / (sin_phi * sin_phi)
        dist = float(np.dot(p, x))
        if dist < 0:
            x, dist = -x, -dist
        if dist <= snap.tol_len:
            if dist > 0:
                snap._note(f"{pair} made intersecting: distance", f"{dist:.3g}", "0", dist, "m")
            if x[0] < -1e-12 or (abs(x[0]) <= 1e-12 and x[1] < 0):
                x = -x  # the sign that keeps |theta| <= pi/2
            theta, d, a, relation = math.atan2(x[1], x[0]), s, 0.0, "intersecting"
        else:
            theta, d, a, relation = math.atan2(x[1], x[0]), s, dist, "skew"
    theta, theta_x = snap.angle(theta, f"row {i} theta", offset=revolute)
    d, d_x = snap.length(d, f"row {i} d", offset=not revolute)
    a, a_x = snap.length(a, f"row {i} a")
    # alpha: the angle from z_{i-1} to axis i+1 about x_i, measured after Rz(theta).
    ct, st = math.cos(theta), math.sin(theta)
    y_axis = np.array([-st, ct, 0.0])  # e_z x x_i
    alpha = math.atan2(-float(np.dot(v, y_axis)), float(v[2]))
    alpha, alpha_x = snap.angle(alpha, f"row {i} alpha")
    return _Row(theta, d, a, alpha, (theta_x, d_x, a_x, alpha_x)), relation


def _last_row(F: np.ndarray, tip: np.ndarray, snap: _Snapper, n: int, revolute: bool) -> _Row:
    """Row n: on the last axis at the foot of the tip origin, x along the tip's x (or y) projected."""
    local = np.linalg.inv(F) @ tip
    d = local[2, 3]
    x = _perpendicular_x(np.array([0.0, 0.0, 1.0]), local[:3, :3])
    theta = math.atan2(x[1], x[0])
    theta, theta_x = snap.angle(theta, f"row {n} theta", offset=revolute)
    d, d_x = snap.length(d, f"row {n} d", offset=not revolute)
    return _Row(theta, d, 0.0, 0.0, (theta_x, d_x, sp.Integer(0), sp.Integer(0)))


@dataclass(frozen=True)
class _Model:
    rows: tuple[_Row, ...]
    base: np.ndarray
    tool: np.ndarray
    relations: tuple[str, ...]


def _construct(chain: Chain, snap: _Snapper) -> _Model:
    """DH rows, base and tool of a chain, snapped by `snap`."""
    lines, T = [], np.eye(4)
    for j in chain.joints:
        T = T @ snap.origin(np.array(j.origin), f"joint {j.name} origin")
        if j.actuated:
            u = snap.axis(np.array(j.axis), f"joint {j.name}")
            lines.append((T[:3, 3].copy(), _unit(T[:3, :3] @ u), j.name, j.type == "revolute"))
    tip = T
    p1, u1 = lines[0][0], lines[0][1]
    origin0 = p1 - np.dot(p1, u1) * u1  # foot of the base link's origin on the first axis
    x0 = _perpendicular_x(u1, np.eye(3))
    F = np.eye(4)
    F[:3, 0], F[:3, 1], F[:3, 2], F[:3, 3] = x0, np.cross(u1, x0), u1, origin0
    base = F.copy()
    rows, relations = [], []
    for i in range(1, len(lines)):
        row, relation = _row(F, lines[i][0], lines[i][1], snap, i, (lines[i - 1][2], lines[i][2]), lines[i - 1][3])
        rows.append(row)
        relations.append(relation)
        F = F @ _dh(row.theta, row.d, row.a, row.alpha)
    row = _last_row(F, tip, snap, len(lines), lines[-1][3])
    rows.append(row)
    F = F @ _dh(row.theta, row.d, row.a, row.alpha)
    tool = np.linalg.inv(F) @ tip
    return _Model(tuple(rows), _clean_frame(base), _clean_frame(tool), tuple(relations))


def _clean_frame(M: np.ndarray) -> tuple[tuple[float, ...], ...] | None:
    """A rigid transform rounded to 1e-12 (None for the identity): deterministic, readable files."""
    out = np.round(M, _ROUND) + 0.0  # + 0.0 turns -0.0 into 0.0
    out[3] = (0.0, 0.0, 0.0, 1.0)
    rows = tuple(tuple(float(v) for v in row) for row in out)
    identity = tuple(tuple(1.0 if i == j else 0.0 for j in range(4)) for i in range(4))
    return None if rows == identity else rows


def _joints(model: _Model, chain: Chain, convention: str) -> tuple[Joint, ...]:
    actuated = chain.actuated
    zero = sp.Integer(0)
    out = []
    for i, (row, cj) in enumerate(zip(model.rows, actuated), start=1):
        theta, d, a, alpha = row.exact
        if convention == "modified":
            prev = model.rows[i - 2].exact if i > 1 else (zero, zero, zero, zero)
            a, alpha = prev[2], prev[3]
        out.append(Joint(i, cj.type, a, alpha, d, theta, cj.limits))
    return tuple(out)


def identifier(text: str) -> str:
    """A robot name made into an identifier: letters, digits and '_', starting with a letter."""
    name = re.sub(r"[^A-Za-z0-9_]", "_", text, flags=re.ASCII).strip("_")
    name = re.sub(r"__+", "_", name)
    if not name or not name[0].isalpha():
        name = "robot_" + name if name else "robot"
    return name + "_" if keyword.iskeyword(name) else name


def _sample_q(chain: Chain, rng: np.random.Generator, L: float) -> np.ndarray:
    q = []
    for j in chain.actuated:
        if j.limits is not None:
            q.append(rng.uniform(*j.limits))
        else:
            q.append(rng.uniform(-math.pi, math.pi) if j.type == "revolute" else rng.uniform(-L, L))
    return np.array(q)


def _pose_gap(A: np.ndarray, B: np.ndarray) -> tuple[float, float]:
    """(position difference [m], rotation angle [rad]) of two poses."""
    return float(np.linalg.norm(A[:3, 3] - B[:3, 3])), _angle_between(A[:3, :3], B[:3, :3])


def _dh_fk(robot: Robot):
    """The FK of a DH robot without parameters, as a function of q (this stage's own, for the check)."""
    rows = [(j.revolute, float(j.a), float(j.alpha), float(j.d), float(j.theta)) for j in robot.joints]
    base = np.eye(4) if robot.base is None else np.array(robot.base)
    tool = np.eye(4) if robot.tool is None else np.array(robot.tool)

    def fk(q) -> np.ndarray:
        T = base.copy()
        for (revolute, a, alpha, d, theta), v in zip(rows, q):
            th, dd = (theta + v, d) if revolute else (theta, d + v)
            if robot.convention == "standard":
                T = T @ _dh(th, dd, a, alpha)
            else:  # Rx(alpha) Tx(a) Rz(theta) Tz(d) = Tx(a) Rx(alpha) Rz(theta) Tz(d)
                T = T @ _dh(0.0, 0.0, a, alpha) @ _dh(th, dd, 0.0, 0.0)
        return T @ tool

    return fk


def fk_gap(robot: Robot, chain: Chain, n: int = CHECK_SAMPLES, seed: int = 0) -> tuple[float, float]:
    """Largest (position [m], rotation [rad]) difference between a DH robot's FK and the chain's FK
    over q = 0 and n random joint vectors within the limits."""
    fk = _dh_fk(robot)
    rng = np.random.default_rng(seed)
    worst_p = worst_r = 0.0
    for k in range(n + 1):
        q = np.zeros(robot.n) if k == 0 else _sample_q(chain, rng, chain.length)
        p, r = _pose_gap(fk(q), chain.fk(q))
        worst_p, worst_r = max(worst_p, p), max(worst_r, r)
    return worst_p, worst_r


def load_urdf(path: str | os.PathLike, base: str | None = None, tip: str | None = None,
              name: str | None = None, convention: str = "standard", snap: float = DEFAULT_SNAP) -> Robot:
    """Read the chain base -> tip of a URDF file as a DH robot.

    Args:
        path: the .urdf file.
        base, tip: link names; defaults in `read_chain`.
        name: robot name; default the URDF's robot name made into an identifier.
        convention: "standard" or "modified" DH.
        snap: snapping tolerance [rad], and relative to the arm's length L for lengths (see the module
            docstring); EXACT_SNAP or less keeps the URDF as it is.

    Returns:
        The snapped robot (for derivation). It carries `joint_names`, `base_link`, `tip_link`, the snap
        report `snap`, and `exact`: the unsnapped model, whose FK equals the URDF's to about 1e-12
        (None when snapping changed nothing). Joint values are the URDF joint positions.

    Raises:
        RobotFileError: a bad file or chain, a bad name or tolerance.
        ConversionError: the DH model does not reproduce the URDF (a bug).
    """
    path = os.fspath(path)
    if convention not in ("standard", "modified"):
        raise _fail(path, "--convention", f"must be 'standard' or 'modified', found {convention!r}")
    if not (isinstance(snap, (int, float)) and math.isfinite(snap) and 0 <= snap <= MAX_SNAP):
        raise _fail(path, "--snap", f"must be a number between 0 and {MAX_SNAP} [rad], found {snap!r}")
    chain = read_chain(path, base, tip)
    if name is None:
        name = identifier(chain.robot_name or os.path.splitext(os.path.basename(path))[0])
    elif not re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", name, flags=re.ASCII) or keyword.iskeyword(name):
        raise _fail(path, "--name", f"{name!r} is not an identifier: use letters, digits and '_', starting with a letter")
    L = chain.length
    source = os.path.basename(path)
    names = tuple(j.name for j in chain.actuated)

    def build(tol: float, record: bool, parallel_tol: float | None = None,
              digits: int | None = _ROUND) -> tuple[Robot, _Snapper, _Model]:
        snapper = _Snapper(tol, L, record, [], parallel_tol, digits=digits)
        model = _construct(chain, snapper)
        robot = Robot(name, convention, (), _joints(model, chain, convention), model.base, model.tool, source,
                      joint_names=names, base_link=chain.base_link, tip_link=chain.tip_link)
        return robot, snapper, model

    exact, exact_snapper, exact_model = build(EXACT_SNAP, True)
    gap_p, gap_r = fk_gap(exact, chain)
    if max(gap_p / L, gap_r) > EXACT_GAP and exact_snapper.near_parallel:
        # The common normal of nearly parallel axes lies far away and its DH lengths lose digits:
        # making such axes parallel may reproduce the URDF better.
        alt = build(EXACT_SNAP, True, parallel_tol=NEAR_PARALLEL)
        alt_p, alt_r = fk_gap(alt[0], chain)
        if max(alt_p / L, alt_r) < max(gap_p / L, gap_r):
            (exact, exact_snapper, exact_model), gap_p, gap_r = alt, alt_p, alt_r
    if max(gap_p / L, gap_r) > EXACT_GAP:
        # Axes a few 1e-6 rad from parallel (rpy="1.5708 -1.5708 3.1416") have a common normal some 1e4 m
        # away: rounding its twist to 1e-12 moves the pose by 1e-8 m. Every digit of the floats keeps it. (The
        # UFACTORY 850, rpy="-3.1416 0 -1.5708": 1e-9 m with 12 decimals, enough for CHECK_TOL but not for its
        # solvers, whose solutions then missed the URDF's pose by 1.2e-9..2e-9 of its length scale; 2.5e-11 m with
        # every digit.)
        alt = build(EXACT_SNAP, True, digits=None)
        alt_p, alt_r = fk_gap(alt[0], chain)
        if max(alt_p / L, alt_r) < max(gap_p / L, gap_r):
            (exact, exact_snapper, exact_model), gap_p, gap_r = alt, alt_p, alt_r
    if gap_p > CHECK_TOL * L or gap_r > CHECK_TOL:
        # Common normals of nearly parallel axes lie far away: their DH lengths lose the digits.
        why = ("; " + exact_snapper.near_parallel[0] + ": --snap makes them parallel" if exact_snapper.near_parallel
               else "; this is a bug in ikgen")
        raise ConversionError(f"{source}: the DH model of {chain.base_link} -> {chain.tip_link} does not reproduce "
                              f"the URDF (FK differs by {gap_p:.2e} m, {gap_r:.2e} rad){why}")
    if snap <= EXACT_SNAP:
        robot, snapper, model = exact, exact_snapper, exact_model
    else:
        robot, snapper, model = build(snap, True)
    same = robot.joints == exact.joints and robot.base == exact.base and robot.tool == exact.tool
    # the exact model's own gap is float noise, unless nearly parallel axes had to be made parallel
    fk_p, fk_r = (gap_p, gap_r) if same and snapper.notes else (0.0, 0.0) if same else fk_gap(robot, chain)
    if fk_p > 100 * snap * L + CHECK_TOL * L or fk_r > 100 * snap + CHECK_TOL:
        raise ConversionError(f"{source}: snapping with tolerance {snap:g} moved the pose by {fk_p:.2e} m, "
                              f"{fk_r:.2e} rad, far more than the tolerance allows; give a smaller --snap")
    report = SnapReport(tolerance=float(snap), length_scale=L, max_angle=snapper.max_angle,
                        max_length=snapper.max_length, fk_position=fk_p, fk_rotation=fk_r,
                        entries=tuple(snapper.notes), relations=model.relations)
    return dataclasses.replace(robot, exact=None if same else exact, snap=report)


def summary(robot: Robot) -> str:
    """One line on a robot read from a URDF: its chain, joints and snapping."""
    return (f"URDF chain {robot.base_link} -> {robot.tip_link}: {robot.n} joints "
            f"({', '.join(robot.joint_names)}); {robot.snap.summary()}")
