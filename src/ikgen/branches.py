"""Branch names: which solution is which, in the words coursework uses.

Every two-root step of the main path picks one of two roots. Where the geometry has a classical
meaning, that choice gets its name, decided on the solution itself from the joint axes (so it does not
depend on how the derivation wrote the equation):

    shoulder  right / left    (W - o1) . (z1 x z2) > 0: the arm point W in front of axis 1 along the arm
                              plane's outward direction z1 x z2 (for the PUMA, Lee's right arm: a positive
                              turn of joint 2 lifts W along axis 1; for an arm without shoulder offset,
                              front / back)
    elbow     up / down       the elbow E off the line from the shoulder S to the arm point W: above it
                              (vertical arms), or, for arms turning about the base z axis, on the
                              side a clockwise turn puts it (the seed's elbow up, theta2 < 0)
    wrist     flip / no-flip  (z_{m-1} x z_{m+1}) . z_m > 0 for the wrist's middle joint m

These agree with roboticstoolbox's `ikine_a(T, config="lun")` letters (l/r, u/d, n/f) on the PUMA 560.
The arm point W is the wrist centre (a spherical wrist), a point of the next parallel axis (a planar
chain: UR-type arms, planar 3R) or the tool origin. The other two-root steps are named by their root,
"q3+" / "q3-", read back from the solution (k = sign(a sin(theta) - b cos(theta)) for
a cos(theta) + b sin(theta) = e).

A name is kept only when it tells the solutions of sampled poses apart (checked by the pipeline).
"""

from __future__ import annotations

import math
import numpy as np

from .kinematics import NumericFK
from .plan import BRANCH_NAMES, BranchNames, Plan, Role
from .structure import analyse, joint_axes
from .verify import free_of

NAMES = BRANCH_NAMES
TWO_ROOTS = ("acos_bsin", "cos", "sin", "quadratic")


def two_root_joints(plan: Plan) -> list[int]:
    """Joints of the main path's two-root steps on single joints, in solution order."""
    return [st.joints[0] for st in plan.steps if st.branches == 2 and st.method in TWO_ROOTS and not st.is_compound]


def _samples(plan: Plan, n: int = 4, seed: int = 9):
    robot = plan.robot
    values = {p.name: float(p.value) for p in robot.parameters if p.value is not None}
    values.update(dict(plan.sample_parameters))
    fk = NumericFK(robot, values)
    rng = np.random.default_rng(seed)
    scale = max(plan.length_scale, 1e-9)
    qs = [np.array([rng.uniform(-math.pi, math.pi) if j.revolute else rng.uniform(0.2, 1.0) * scale
                    for j in robot.joints]) for _ in range(n)]
    return values, fk, qs


def candidate_names(plan: Plan) -> BranchNames:
    """The roles the arm's geometry suggests for its two-root steps (the pipeline validates them)."""
    robot = plan.robot
    steps = {st.joints[0]: st for st in plan.steps if st.branches == 2 and st.method in TWO_ROOTS and not st.is_compound}
    if not steps:
        return BranchNames()
    values, fk, qs = _samples(plan)
    axes = [joint_axes(robot, fk, q) for q in qs]
    rev = {j.index: j.revolute for j in robot.joints}

    def parallel(i: int, k: int) -> bool:
        return all(abs(abs(float(ax[i - 1][1] @ ax[k - 1][1])) - 1.0) < 1e-9 for ax in axes)

    vertical_z = np.array([0.0, 0.0, 1.0])
    wrist = analyse(robot, dict(plan.sample_parameters)).wrist
    roles = []
    n = robot.n
    elbow_point = None
    for e, st in steps.items():  # the elbow: a law of cosines between two parallel axes
        if e < 2 or not rev[e] or not any(eq.kind == "sum_of_squares" for eq in st.equations):
            continue
        shoulders = [s for s in range(e - 1, 0, -1) if rev[s] and parallel(s, e)]
        if not shoulders:
            continue
        if e < n and rev[e + 1] and parallel(e, e + 1):
            point = ("axis", e + 1)
        elif wrist and e < wrist[0]:
            point = ("meet", wrist)
        else:
            point = ("tool",)
        horizontal = all(abs(abs(float(ax[e - 1][1] @ vertical_z)) - 1.0) < 1e-9 for ax in axes)
        roles.append(Role("elbow", e, (shoulders[0], e), point, "horizontal" if horizontal else "vertical"))
        elbow_point = point
        break
    if 1 in steps and n >= 2 and rev[1] and rev[2] and not parallel(1, 2):
        # the arm point: the wrist centre, else where the last two axes meet, else the tool origin
        if wrist:
            point = ("meet", wrist)
        elif n >= 4 and rev[n - 1] and rev[n] and not parallel(n - 1, n):
            point = ("meet", (n, n - 1))
        else:
            point = elbow_point or ("tool",)
        roles.append(Role("shoulder", 1, (1, 2), point))
    for m in range(n - 1, 1, -1):  # the wrist: the middle of the last three revolute joints
        if m in steps and rev[m - 1] and rev[m] and rev[m + 1] and not any(r.joint == m for r in roles):
            roles.append(Role("wrist", m, (m - 1, m, m + 1)))
            break
    order = {"shoulder": 0, "elbow": 1, "wrist": 2}
    roles.sort(key=lambda r: order[r.kind])
    named = {r.joint for r in roles}
    return BranchNames(tuple(roles), tuple(j for j in steps if j not in named))


def without(names: BranchNames, role: Role) -> BranchNames:
    """The names with one role given up: its step is then named by its root's sign."""
    roles = tuple(r for r in names.roles if r is not role)
    return BranchNames(roles, tuple(sorted(names.signed + (role.joint,))))


def label(names: BranchNames, values) -> str:
    """The label of one solution from its criterion values (roles first, then the signed steps)."""
    parts = []
    for role, v in zip(names.roles, values):
        parts.append(f"{role.kind} {role.words[0] if v > 0 else role.words[1]}" if v != 0 else f"{role.kind} ?")
    for j, v in zip(names.signed, values[len(names.roles):]):
        parts.append(f"q{j}{'+' if v > 0 else '-' if v < 0 else '='}")
    return ", ".join(parts)


def validate(plan: Plan, module, samples: int = 40, seed: int = 2) -> BranchNames:
    """The candidate roles that tell solutions apart, checked on sampled configurations.

    `module` is a generated solver of `plan` whose BranchNames are the candidate roles plus every
    two-root step as a signed step (its root read back from the solution). A role is kept when, at
    every sampled pose, two solutions whose roots differ only in the role's step get opposite signs
    of its criterion, and the criterion is not zero there. The other two-root steps keep their sign.
    """
    names = plan.branches
    roles = list(names.roles)
    steps = list(names.signed)
    values, fk, _ = _samples(plan, 1)
    params = dict(plan.sample_parameters)
    rng = np.random.default_rng(seed)
    scale = max(plan.length_scale, 1e-9)
    bad = set()
    for _ in range(samples):
        q = np.array([rng.uniform(-math.pi, math.pi) if j.revolute else rng.uniform(0.2, 1.0) * scale
                      for j in plan.robot.joints])
        Q, fams = module.solve_ex(fk(q), limits=False, **free_of(module, q), **params)[:2]
        if any(fams):
            continue
        vals = [module._branch_values(tuple(s), **params) for s in Q]
        for r, role in enumerate(roles):
            s = steps.index(role.joint)
            for a in range(len(Q)):
                if abs(vals[a][r]) < 1e-6:
                    bad.add(r)
                for b in range(a + 1, len(Q)):
                    ka = [v > 0 for v in vals[a][len(roles):]]
                    kb = [v > 0 for v in vals[b][len(roles):]]
                    if ka[s] != kb[s] and all(x == y for i, (x, y) in enumerate(zip(ka, kb)) if i != s):
                        if (vals[a][r] > 0) == (vals[b][r] > 0):
                            bad.add(r)
    kept = tuple(role for r, role in enumerate(roles) if r not in bad)
    named = {role.joint for role in kept}
    return BranchNames(kept, tuple(j for j in steps if j not in named))


def probe_names(candidate: BranchNames, plan: Plan) -> BranchNames:
    """The names a validation probe prints: the candidate roles, and every two-root step signed."""
    return BranchNames(candidate.roles, tuple(two_root_joints(plan)))
