"""The arm angle (swivel) of an SRS arm: a 7R whose axes 1-3 meet in a shoulder point S and whose axes 5-7 meet
in a wrist point W, with the elbow, joint 4, between them.

For a pose the wrist point W is known, and joint 4 alone sets the distance |SW| (a cos + b sin = e: two elbows).
The rest of the self-motion is the turn of the shoulder-elbow-wrist triangle about the line SW: the arm angle
psi. It is measured about u = (W - S) / |W - S|, from the horizontal reference h = z0 x u (x0 x u when SW is
vertical) to the elbow axis (joint 4's). With psi and q4 given, the rotation R03 of link 3 maps joint 4's
position of W, u3 = W_3(q4) - S_3, onto W - S and the elbow axis a3 onto its direction at psi (a pair of
vectors, one rotation: TRIAD):

    R03 = e1 f1^T + e2 f2^T + e3 f3^T,  e1 = u, e2 = cos psi r + sin psi (u x r), e3 = e1 x e2 (r = h / |h|),
                                        f1 = u3 / |SW|, f2 = (a3 - (a3 . f1) f1) / |a3 x f1|, f3 = f1 x f2.

Then the shoulder's three joints come from R03 (an orientation task of joints 1-3) and the wrist's from
R47 with q1..q4 known (an orientation task of joints 5-7): both are derived by the ordinary engine. The plan
is the q4 step, one `swivel` step (R03), the shoulder's steps with R03 for their target, then the wrist's
steps after every branch (and singular case) of the shoulder.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np
import sympy as sp

from .errors import DerivationError, RobotFileError
from .kinematics import NumericFK, link_matrix
from .plan import Equation, Plan, Singular, Step
from .robot import Robot, name_lengths
from .structure import _meet, joint_axes
from .task import POSE_NAMES, POSE_TASK

SWIVEL_INPUT = "_fr0"  # the arm angle: the solver's free input 0
R03_NAMES = tuple(f"_sw{i}{j}" for i in range(1, 4) for j in range(1, 4))  # R03 of the swivel step
H_NAMES = ("_swhx", "_swhy", "_swhz")  # the reference direction (not normalised), chosen by the step
SNAP_GAP = 1e-9  # a URDF snapped by more than this (FK, relative) is refused: the polish would move the arm angle
VERTICAL = 1e-14  # |z0 x (W - S)|^2 below this times |W - S|^2: SW is vertical, the reference is x0 x u


@dataclasses.dataclass(frozen=True)
class Geometry:
    """The constant points and directions of an SRS arm (exact SymPy vectors in its parameters).

    s0: the shoulder point in the DH base frame; s3: in link 3's frame. w4: the wrist point in link 4's
    frame; w7: in the flange (DH frame 7). a3: joint 4's axis direction in link 3's frame.
    """

    s0: tuple[sp.Expr, ...]
    s3: tuple[sp.Expr, ...]
    w4: tuple[sp.Expr, ...]
    w7: tuple[sp.Expr, ...]
    a3: tuple[sp.Expr, ...]


def _sym(name: str) -> sp.Symbol:
    return sp.Symbol(name, real=True)


def _refuse(robot: Robot, why: str) -> RobotFileError:
    return RobotFileError(robot.source, "free", f"'swivel' (the arm angle) needs an SRS arm: {why}; "
                                                 f"omit free to let ikgen choose free joints, or name them (free: [3])")


def _values(robot: Robot) -> dict[str, float]:
    return {p.name: float(p.value) for p in robot.parameters if p.value is not None}


def check_srs(robot: Robot) -> None:
    """Whether the arm angle applies: seven revolute joints, axes 1-3 through one point, axes 5-7 through another.

    Raises:
        RobotFileError: naming the file's `free` field and what is missing.
    """
    if robot.n != 7 or not all(j.revolute for j in robot.joints):
        raise _refuse(robot, f"seven revolute joints ({robot.name} has {robot.n}"
                             f"{', some prismatic' if not all(j.revolute for j in robot.joints) else ''})")
    if robot.task != "pose":
        raise _refuse(robot, f"a pose task (this file's task is {robot.task})")
    snap = robot.snap
    if robot.exact is not None and snap is not None and snap.gap > SNAP_GAP:
        # a URDF whose numbers were snapped to exact structure by more than rounding: the polish onto its exact
        # chain, which does not hold the arm angle, would move it
        raise RobotFileError(robot.source, "free", f"'swivel' (the arm angle) needs the URDF's own numbers, and this "
                             f"one's were snapped to exact structure (FK moved by {snap.fk_position:.1e} m / "
                             f"{snap.fk_rotation:.1e} rad; the polish onto the exact chain would not hold the arm "
                             f"angle); name a free joint instead, or omit free to let ikgen choose")
    if robot.free_parameters:
        raise _refuse(robot, "every parameter with a value (" + ", ".join(p.name for p in robot.free_parameters)
                      + " has none)")
    values = _values(robot)
    fk = NumericFK(robot, values)
    rng = np.random.default_rng(11)
    scale = max([abs(v) for v in values.values()] + [1.0])
    for _ in range(4):
        axes = joint_axes(robot, fk, rng.uniform(-math.pi, math.pi, 7))
        if not _meet(axes[0:3], 1e-9 * scale):
            raise _refuse(robot, "the axes of q1, q2, q3 do not meet in one point (a spherical shoulder)")
        if not _meet(axes[4:7], 1e-9 * scale):
            raise _refuse(robot, "the axes of q5, q6, q7 do not meet in one point (a spherical wrist)")


def _frames0(robot: Robot) -> list[sp.Matrix]:
    """The exact DH frames F_0 = I, F_1, ..., F_7 at q = 0 (without the base), in the parameter symbols."""
    F = [sp.eye(4)]
    for j in robot.joints:
        m = link_matrix(robot.convention, sp.cos(j.theta), sp.sin(j.theta), sp.cos(j.alpha), sp.sin(j.alpha), j.a, j.d)
        F.append(F[-1] * sp.Matrix(m))
    return F


def _axis(robot: Robot, F: list[sp.Matrix], k: int) -> tuple[sp.Matrix, sp.Matrix]:
    """(point, direction) of joint k's axis at q = 0 in the DH base frame."""
    G = F[k - 1] if robot.convention == "standard" else F[k]
    return G[:3, 3], G[:3, 2]


def _meet_point(lines: list[tuple[sp.Matrix, sp.Matrix]]) -> sp.Matrix:
    """The point nearest lines (p, d) in the least-squares sense (their common point when they meet)."""
    A, b = sp.zeros(3, 3), sp.zeros(3, 1)
    for p, d in lines:
        P = sp.eye(3) - d * d.T
        A += P
        b += P * p
    return (A.inv() * b).applyfunc(lambda e: sp.nsimplify(sp.expand(e)) if e.is_number else sp.expand(e))


def _local(F: sp.Matrix, x: sp.Matrix) -> sp.Matrix:
    """x (base frame) in the frame F's coordinates."""
    R, p = F[:3, :3], F[:3, 3]
    return (R.T * (x - p)).applyfunc(sp.expand)


def geometry(robot: Robot) -> Geometry:
    """The constant points and directions of an SRS arm (see Geometry), exact at q = 0."""
    F = _frames0(robot)
    S = _meet_point([_axis(robot, F, k) for k in (1, 2, 3)])
    W = _meet_point([_axis(robot, F, k) for k in (5, 6, 7)])
    a = _axis(robot, F, 4)[1]
    a3 = (F[3][:3, :3].T * a).applyfunc(sp.nsimplify)
    tup = lambda m: tuple(sp.simplify(e) for e in m)  # noqa: E731
    return Geometry(tup(S), tup(_local(F[3], S)), tup(_local(F[4], W)), tup(_local(F[7], W)), tup(a3))


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def wrist_vector(g: Geometry) -> tuple[sp.Expr, ...]:
    """W - S in the DH base frame, from the target (p + R w7 - s0)."""
    R = [[_sym(POSE_NAMES[4 * i + k]) for k in range(3)] for i in range(3)]
    p = [_sym(POSE_NAMES[4 * i + 3]) for i in range(3)]
    return tuple(p[i] + sum(R[i][k] * g.w7[k] for k in range(3)) - g.s0[i] for i in range(3))


def _u3(robot: Robot, g: Geometry) -> tuple[sp.Expr, ...]:
    """W - S in link 3's frame, in c4, s4: A4 w4 - s3."""
    j = robot.joints[3]
    A = link_matrix(robot.convention, _sym("c4"), _sym("s4"), sp.cos(j.alpha), sp.sin(j.alpha), j.a, j.d)
    return tuple(sp.expand(sum(A[i][k] * g.w4[k] for k in range(3)) + A[i][3] - g.s3[i]) for i in range(3))


def elbow_step(robot: Robot, g: Geometry) -> Step:
    """q4 from |W - S|^2 = |u3(q4)|^2: a cos theta4 + b sin theta4 = e (two elbows)."""
    u3 = _u3(robot, g)
    c4, s4 = _sym("c4"), _sym("s4")
    poly = sp.Poly(sp.expand(sp.expand(sum(x * x for x in u3)).subs(s4 ** 2, 1 - c4 ** 2)), c4, s4)
    a, b = poly.coeff_monomial(c4), poly.coeff_monomial(s4)
    k0 = poly.coeff_monomial(1)
    if set(poly.monoms()) - {(1, 0), (0, 1), (0, 0)}:
        raise DerivationError(f"{robot.source}: internal error: |W - S|^2 is not linear in cos/sin q4")
    if sp.simplify(a * a + b * b) == 0:
        raise _refuse(robot, "q4 does not change the distance between the shoulder and wrist points")
    d = wrist_vector(g)
    # |W - S|^2 as the squares of W - S's components: the least rounding (the expanded polynomial cancels px^2
    # against 2 d7 px r13 ..., and at a straight or folded elbow, where the two roots meet, those ulps decide
    # whether the elbow is the double root it is)
    L2 = sum(x * x for x in d)
    e = L2 - k0
    eq = Equation((0, robot.n), (), "distance", L2, sum(x * x for x in u3))
    method = "acos_bsin" if a != 0 and b != 0 else ("cos" if b == 0 else "sin")
    return Step("q4", (4,), method, (("a", a), ("b", b), ("e", e)), (eq,), branches=2,
                guard=sp.expand(a * a + b * b - e * e),
                note="|W - S|^2 = |A4 w4 - s3|^2: the elbow sets the distance from the shoulder to the wrist")


def _reference(g: Geometry) -> list[tuple[str, sp.Expr]]:
    """h2 = |z0 x (W - S)|^2, L2 = |W - S|^2, the reference h = z0 x (W - S) and its fallback x0 x (W - S)."""
    d = wrist_vector(g)
    return [("h2", d[0] * d[0] + d[1] * d[1]), ("L2", sum(x * x for x in d)),
            ("hx", -d[1]), ("hy", d[0]), ("hz", sp.Integer(0)), ("gx", sp.Integer(0)), ("gy", -d[2]), ("gz", d[1])]


def swivel_step(robot: Robot, g: Geometry) -> Step:
    """R03 from the arm angle psi and q4 (see the module docstring). Inputs: h2 (the verticality measure
    |z0 x (W - S)|^2), the reference h and its vertical fallback, then the nine entries of R03 in the chosen h
    (H_NAMES)."""
    d = wrist_vector(g)
    L2 = sum(x * x for x in d)
    L = sp.sqrt(L2)
    h = tuple(_sym(n) for n in H_NAMES)
    hn = sp.sqrt(_dot(h, h))
    e1 = tuple(x / L for x in d)
    r = tuple(x / hn for x in h)
    ur = _cross(e1, r)
    psi = _sym(SWIVEL_INPUT)
    cp, sp_ = sp.cos(psi), sp.sin(psi)
    e2 = tuple(cp * r[i] + sp_ * ur[i] for i in range(3))
    e3 = _cross(e1, e2)
    u3 = _u3(robot, g)
    f1 = tuple(x / L for x in u3)
    al = _dot(g.a3, f1)
    be = sp.sqrt(1 - al * al)
    f2 = tuple((g.a3[i] - al * f1[i]) / be for i in range(3))
    f3 = _cross(f1, f2)
    R = [[e1[i] * f1[k] + e2[i] * f2[k] + e3[i] * f3[k] for k in range(3)] for i in range(3)]
    inputs = _reference(g)
    inputs += [(f"d{x}", v) for x, v in zip("xyz", d)] + [(f"u{x}", v) for x, v in zip("xyz", u3)]
    inputs += [(f"a{x}", v) for x, v in zip("xyz", g.a3)]
    inputs += [(n[3:], R[int(n[3]) - 1][int(n[4]) - 1]) for n in R03_NAMES]
    return Step("psi", (), "swivel", tuple(inputs), branches=1,
                note="R03 from the arm angle psi: u3 -> W - S, the elbow axis a3 -> its direction at psi")


def arm_angle(robot: Robot, g: Geometry) -> tuple[tuple[str, sp.Expr], ...]:
    """psi(q) (Plan.arm_angle): the reference of the swivel step, then psi = atan2(num, den) in the target (the
    FK of q) and c1..s3, with the elbow axis a0 = R03(q) a3: num = a0 . ((W - S) x h), den = |W - S| (a0 . h)."""
    d = wrist_vector(g)
    F = sp.eye(3)
    for j in robot.joints[:3]:
        c, s = _sym(f"c{j.index}"), _sym(f"s{j.index}")
        m = link_matrix(robot.convention, c, s, sp.cos(j.alpha), sp.sin(j.alpha), j.a, j.d)
        F = F * sp.Matrix([row[:3] for row in m[:3]])
    a0 = [sum(F[i, k] * g.a3[k] for k in range(3)) for i in range(3)]
    h = tuple(_sym(n) for n in H_NAMES)
    num = _dot(a0, _cross(d, h))
    den = sp.sqrt(sum(x * x for x in d)) * _dot(a0, h)
    return tuple(_reference(g)) + (("num", sp.expand(num)), ("den", den))


# ----------------------------------------------------------------------------------------------- plan
def _replace_exprs(obj, subs: dict):
    """obj (a Step, Singular, Equation, tuple, expression) with subs applied to every SymPy expression."""
    if isinstance(obj, sp.Basic):
        return obj.xreplace(subs)
    if isinstance(obj, tuple):
        return tuple(_replace_exprs(x, subs) for x in obj)
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        changes = {f.name: _replace_exprs(getattr(obj, f.name), subs) for f in dataclasses.fields(obj)}
        return dataclasses.replace(obj, **changes)
    return obj


def _on_r03(obj):
    """The shoulder's steps with their equations' forms starting from R03 (a chain of three joints)."""
    if isinstance(obj, Equation):
        return dataclasses.replace(obj, target="R_{03}", chain=3)
    if isinstance(obj, tuple):
        return tuple(_on_r03(x) for x in obj)
    if isinstance(obj, (Step, Singular)):
        return dataclasses.replace(obj, **{f.name: _on_r03(getattr(obj, f.name)) for f in dataclasses.fields(obj)
                                           if f.name in ("equations", "singular", "rest")})
    return obj


def _then(steps: tuple, tail: tuple) -> tuple:
    """steps followed by tail, also inside every singular case (whose rest replaces the steps after it)."""
    out = []
    for st in steps:
        if st.singular is not None:
            sing = st.singular
            st = dataclasses.replace(st, singular=dataclasses.replace(sing, rest=_then(sing.rest, tail)))
        out.append(st)
    return tuple(out) + tail


def derive_swivel(robot: Robot, time_limit: float = 120.0, progress=None) -> Plan:
    """The plan of an SRS arm with the arm angle as its free input (see the module docstring).

    Raises:
        RobotFileError: the arm is not SRS (the message says what is missing).
        DerivationError: a sub-derivation fails.
    """
    from .derive import Deriver, _count_max

    progress = progress or (lambda msg: None)
    t0 = time.monotonic()
    robot = name_lengths(robot)  # as the ordinary derivation names them: a_i, d_i
    check_srs(robot)
    g = geometry(robot)
    progress("the arm angle: the axes of q1, q2, q3 meet at the shoulder, those of q5, q6, q7 at the wrist")
    shoulder_robot = dataclasses.replace(robot, joints=robot.joints[:3], tool=None, task="rotation", free=(),
                                         swivel=False, exact=None, snap=None, joint_names=robot.joint_names[:3])
    shoulder = Deriver(shoulder_robot, time_limit, lambda msg: None).derive()
    wrist_robot = dataclasses.replace(robot, task="rotation", free=(1, 2, 3, 4), swivel=False, exact=None, snap=None)
    main = Deriver(wrist_robot, time_limit, lambda msg: None)  # (its algebra is the whole arm's)
    wrist = main.derive()
    wrist_steps = tuple(st for st in wrist.steps if st.method != "free")
    rename = {_sym(f"r{i}{j}"): _sym(f"_sw{i}{j}") for i in range(1, 4) for j in range(1, 4)}
    shoulder_steps = _on_r03(_replace_exprs(tuple(shoulder.steps), rename))
    steps = (elbow_step(robot, g), swivel_step(robot, g)) + _then(shoulder_steps, wrist_steps)
    constants = dict(main.alg.constants)
    for plan in (shoulder, wrist):
        constants.update(dict(plan.constants))
    progress(f"the arm angle: q4, then R03, q1..q3 from it ({shoulder.max_solutions} solutions), q5..q7 "
             f"({wrist.max_solutions}) ({time.monotonic() - t0:.1f} s)")
    return Plan(
        robot=robot,
        steps=steps,
        max_solutions=_count_max(list(steps)),
        needs_check=True,
        check_tol=1e-6,
        length_scale=main.alg.length_scale,
        fk=tuple(tuple(main.alg.to_expr(main.fk_matrix[i][j]) for j in range(4)) for i in range(3)),
        constants=tuple(sorted(constants.items())),
        offsets=tuple(j.theta for j in robot.joints),
        derivation_seconds=time.monotonic() - t0,
        sample_parameters=tuple(sorted(main.alg.generic_values.items())),
        wrist="the axes of q1, q2, q3 meet at the shoulder point S, those of q5, q6, q7 at the wrist point W",
        task=POSE_TASK,
        free_note="the arm angle psi (free: swivel): the turn of the elbow about the shoulder-wrist line",
        arm_angle=arm_angle(robot, g),
    )
