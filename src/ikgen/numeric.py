"""Plans without closed-form steps: the arm is solved numerically (Newton-Raphson) by every backend.

`ikgen generate --numeric` falls back to such a plan when the derivation finds no closed form. The
plan carries what the backends need besides steps: the DH product for fk(), the length scale, the
constants and the offsets, computed by the same `Algebra` the derivation uses.
"""

from __future__ import annotations

import dataclasses

from .algebra import Algebra
from .kinematics import matmul4
from .plan import Plan
from .robot import Robot
from .task import VECTOR_TASKS, analyse_task

NUMERIC_MAX_SOLUTIONS = 16  # most distinct solutions the multi-start solve() of a numeric plan returns


def numeric_plan(robot: Robot) -> Plan:
    """The plan of a numeric solver for `robot`: no steps, `numeric=True`.

    Args:
        robot: any arm.

    Returns:
        A Plan whose solve() runs Newton-Raphson from several deterministic starts.
    """
    robot = dataclasses.replace(robot, swivel=False)  # Newton on the whole arm holds joints, not the arm angle
    alg = Algebra(robot, vector_task=robot.task in VECTOR_TASKS)
    prod = alg.links[0]
    for link in alg.links[1:]:
        prod = matmul4(prod, link)
    return Plan(
        robot=robot,
        steps=(),
        max_solutions=NUMERIC_MAX_SOLUTIONS,
        needs_check=False,
        check_tol=1e-6,
        length_scale=alg.length_scale,
        fk=tuple(tuple(alg.to_expr(alg.nf(prod[i][j])) for j in range(4)) for i in range(3)),
        constants=tuple(sorted(alg.constants.items())),
        offsets=tuple(j.theta if j.revolute else j.d for j in robot.joints),
        sample_parameters=tuple(sorted(alg.generic_values.items())),
        numeric=True,
        task=analyse_task(robot, alg.generic_values, redundant=True),
    )
