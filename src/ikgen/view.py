"""`ikgen view`: one self-contained HTML page that shows every IK branch of a target, live.

The page inlines the generated JavaScript solver (codegen/js_backend.py) and a small hand-written
canvas viewer (templates/view/view.js, view.css): no library, no server, nothing loaded from the
network; its Content-Security-Policy allows only its own inline scripts and style, by hash. The arm is
drawn from a numeric DH table in the page's config (the exact chain for a URDF arm), with the runtime
parameters fixed at generation (--param, else the plan's sample values).

The address sets the state: `#q=q1,...,qn` puts the target at fk(q), `#T=t1,...,t16` takes the pose
(row-major); moving the target rewrites `#T=`. A redundant arm's free joints get a slider each (the
values the solver holds them at): `#q=` sets them to q's, `#T=...&free=v1,...` to the values given.
The page writes the number of solutions it shows (joint limits ignored) into `#solution-count`, and the
worst FK error of the drawn arms in the task's parts of the target into `#fk-residual`.
"""

from __future__ import annotations

import base64
import hashlib
import html
import json
import math
import os
import re

import numpy as np

from . import __version__
from .errors import UsageError
from .kinematics import NumericFK, parameter_values
from .plan import Plan
from .codegen.js_backend import emit_js
from .codegen.render import render, template_dir

SAMPLES = 64  # configurations whose frames bound the view


def _script_text(text: str) -> str:
    """JavaScript made safe inside an HTML <script> element (no "</script", no "<!--")."""
    text = re.sub(r"</(script)", r"<\\/\1", text, flags=re.IGNORECASE)
    return text.replace("<!--", "<\\u0021--")


def _sha256(text: str) -> str:
    return "'sha256-" + base64.b64encode(hashlib.sha256(text.encode("utf-8")).digest()).decode("ascii") + "'"


def _static(name: str) -> str:
    with open(os.path.join(template_dir(), "view", name), encoding="utf-8") as fh:
        return fh.read()


def _round(x: float, digits: int = 6) -> float:
    return float(f"{x:.{digits}g}") + 0.0


def _matrix(M) -> list | None:
    return None if M is None else [[float(v) for v in row] for row in M]


def view_geometry(plan: Plan, fk: NumericFK, scale: float) -> dict:
    """The camera's start: centre and radius of the frame origins over sampled configurations [m],
    the height of the floor grid (the base origin), and the orbit angles (a top view for a planar arm)."""
    from .verify import sample_q

    rng = np.random.default_rng(0)
    points = []
    for _ in range(SAMPLES):
        points += [F[:3, 3] for F in fk.frames(sample_q(plan.robot, rng, scale))]
    P = np.array(points)
    lo, hi = P.min(axis=0), P.max(axis=0)
    center = 0.5 * (lo + hi)
    radius = max(0.6 * float((hi - lo).max()), 0.3 * scale)
    planar = plan.task.plane_z is not None
    return dict(center=[_round(v) for v in center], radius=_round(radius), floor=_round(float(fk.base[2, 3])),
                az=-math.pi / 2 if planar else -1.0, el=1.45 if planar else 0.38, dist=_round(0.95 * radius / math.tan(0.3)))


def page_html(plan: Plan, q0=None, given: dict[str, float] | None = None) -> str:
    """The page of `plan` as one HTML string.

    Args:
        plan: the solution plan (closed form or numeric).
        q0: start configuration [rad] / [m] (default: a well-conditioned mid-range one).
        given: values of runtime parameters (default: the plan's sample values).
    """
    from .plot import default_configuration

    robot = plan.robot
    model = robot.exact or robot  # a URDF arm: draw its exact chain (the solver's fk is that one too)
    values = dict(plan.sample_parameters)
    values.update(given or {})
    values = parameter_values(robot, values)
    fk = NumericFK(model, values)
    scale = float(max(plan.length_scale, 1e-9))
    if q0 is None:
        q0 = default_configuration(robot, fk, scale)
    runtime = {p.name: float(values[p.name]) for p in robot.free_parameters}
    names = list(robot.joint_names) or [f"q{j.index}" for j in robot.joints]
    config = dict(
        module=f"{robot.name}_ik", name=robot.name, task=plan.task.kind, n=robot.n, convention=model.convention,
        rows=[[bool(r[0]), *(float(v) for v in r[1:])] for r in fk.rows], base=_matrix(model.base),
        tool=_matrix(model.tool), limits=[None if j.limits is None else [float(j.limits[0]), float(j.limits[1])]
                                          for j in robot.joints],
        revolute=[j.revolute for j in robot.joints], joint_names=names, params=runtime,
        q0=[float(v) for v in q0], length_scale=scale,
        plane_z=None if plan.task.plane_z is None else float(plan.task.plane_z),
        view=view_geometry(plan, fk, scale),
    )
    config_text = json.dumps(config, separators=(",", ":")).replace("<", "\\u003c")
    solver = _script_text(emit_js(plan))
    view = _script_text(_static("view.js"))
    css = _static("view.css")
    csp = (f"default-src 'none'; script-src {_sha256(solver)} {_sha256(view)}; style-src {_sha256(css)}; "
           "img-src 'none'; connect-src 'none'; base-uri 'none'; form-action 'none'")
    return render("view/page.html.j2", dict(
        version=__version__, source=html.escape(robot.source).replace("--", "- -"), name=robot.name,
        task=plan.task.kind, n=robot.n, csp=csp, css=css, config=config_text, solver=solver, view=view,
        params=[(k, f"{v:g}") for k, v in runtime.items()], n_free=robot.n_free,
        free_names=html.escape("the arm angle" if robot.swivel else ", ".join(names[j - 1] for j in robot.free))))


def view_command(args, robot, progress, given: dict[str, float]) -> int:
    """`ikgen view ROBOT -o page.html [--q ...] [--param name=value]`."""
    from .pipeline import build_plan
    from .plot import _check_params, _joint_values

    _check_params(robot, given)
    q0 = _joint_values(robot, args.q) if args.q is not None else None
    plan = build_plan(robot, args.time_limit, progress, numeric=args.numeric)
    text = page_html(plan, q0, given)
    try:
        folder = os.path.dirname(os.path.abspath(args.output))
        os.makedirs(folder, exist_ok=True)
        with open(args.output, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
    except OSError as exc:
        raise UsageError(f"view: cannot write {args.output} ({exc.strerror or exc})") from None
    progress(f"wrote {args.output} ({len(text.encode('utf-8')) / 1024:.0f} KiB); open it in any browser")
    print(args.output)
    return 0
