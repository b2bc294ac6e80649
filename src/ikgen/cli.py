"""Command line: ikgen generate | verify | fk | dh | plan | plot | animate | view."""

from __future__ import annotations

import argparse
import math
import os
import sys
import time

from . import __version__
from .errors import IkgenError, UsageError
from .robot import TASKS


def _progress(quiet: bool):
    t0 = time.monotonic()

    def report(msg: str) -> None:
        if not quiet:
            print(f"[ikgen {time.monotonic() - t0:6.1f}s] {msg}", file=sys.stderr, flush=True)

    return report


def _params(items: list[str] | None) -> dict[str, float]:
    out = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        if not sep:
            raise UsageError(f"--param {item!r}: write it as name=value")
        try:
            out[name.strip()] = float(value)
        except ValueError:
            raise UsageError(f"--param {item!r}: {value!r} is not a number") from None
    return out


def _robot_options(args) -> dict:
    """The URDF options given on the command line (None: not given)."""
    from .robot import URDF_OPTIONS

    return {k: getattr(args, k, None) for k in URDF_OPTIONS}


def _load(args, progress=None):
    """The robot of args.robot: a DH table, or the chain of a URDF (then its snap report is shown),
    with --task applied."""
    import dataclasses

    from .robot import load_any

    robot = load_any(args.robot, **_robot_options(args))
    if progress is not None and robot.snap is not None:
        from .urdf import summary

        progress(summary(robot))
    if getattr(args, "task", None):
        robot = dataclasses.replace(robot, task=args.task)
    if getattr(args, "free", None):
        from .robot import with_free

        robot = with_free("--free", "", args.free, robot)
    return robot


def cmd_generate(args) -> int:
    from .pipeline import generate

    from .pipeline import DEFAULT_LANGS, LANGS

    langs = tuple(l.strip() for l in args.lang.split(",")) if args.lang else DEFAULT_LANGS
    bad = [l for l in langs if l not in LANGS]
    if bad:
        raise UsageError(f"--lang: unknown language {bad[0]!r} (choose from {', '.join(LANGS)})")
    from .errors import DerivationError

    def warn(msg: str) -> None:  # shown even with --quiet
        print(f"ikgen: warning: {msg}", file=sys.stderr, flush=True)

    progress = _progress(args.quiet)
    try:
        paths = generate(args.robot, args.output, langs=langs, latex=args.latex, md=args.md,
                         verify_n=0 if args.no_verify else args.verify_n, time_limit=args.time_limit,
                         progress=progress, robot=_load(args, progress), numeric=args.numeric, warn=warn,
                         langs_default=not args.lang)
    except DerivationError as exc:
        if args.numeric:
            raise
        raise DerivationError(f"{exc} To write a numeric (Newton-Raphson) solver that may miss solutions, "
                              f"run ikgen generate with --numeric.") from None
    for path in paths:
        print(path)
    return 0


def _module_for(args, progress):
    from .pipeline import build_plan, outputs, write_outputs
    from .verify import load_module

    robot = _load(args, progress)
    plan = build_plan(robot, args.time_limit, progress)
    import tempfile

    tmp = tempfile.mkdtemp(prefix="ikgen_")
    write_outputs(outputs(plan, ("python",)), tmp)
    return robot, plan, load_module(os.path.join(tmp, f"{robot.name}_ik.py"), f"{robot.name}_ik")


def cmd_verify(args) -> int:
    from .pipeline import sample_params
    from .verify import verify

    progress = _progress(args.quiet)
    robot, plan, module = _module_for(args, progress)
    params = sample_params(plan)
    params.update(_params(args.param))
    progress(f"checking {args.n} random configurations and {max(1, args.n // 10)} round-angle ones")
    report = verify(robot, module, n=args.n, seed=args.seed, params=params)
    print(f"{robot.name}: derivation {plan.derivation_seconds:.2f} s, up to {plan.max_solutions} solutions, "
          f"runtime check {'on' if plan.needs_check else 'off'}")
    for line in report.lines():
        print("  " + line)
    for kind, q, sols in report.failures[:3]:
        print(f"  {kind}: q = {q}")
    polished = plan.robot.exact is not None  # a URDF arm polished onto its exact chain: generate's acceptance too
    ok = report.accepted(plan.general, polished)
    if ok and report.special_missed and not plan.general:
        print(f"  note: {report.special_missed}")
    if plan.general and ok:
        print("OK (general 6R path: no wrong solution and recall >= 0.99; round-angle poses are counted, not required)")
    elif polished and ok:
        print("OK (polished onto the URDF's exact chain: no wrong solution, recall >= 0.999 random and >= 0.99 "
              "round-angle)")
    else:
        print("OK" if ok else "FAILED")
    return 0 if ok else 4


def cmd_fk(args) -> int:
    import numpy as np

    from .kinematics import NumericFK, parameter_values

    robot = _load(args)
    if args.snap is None:
        robot = robot.exact or robot  # a URDF's own pose, not its snapped model's
    if len(args.q) != robot.n:
        raise UsageError(f"fk: {robot.name} has {robot.n} joints, {len(args.q)} values given")
    try:
        q = [float(v) for v in args.q]
    except ValueError:
        raise UsageError(f"fk: joint values must be numbers, found {' '.join(args.q)!r}") from None
    if not all(math.isfinite(v) for v in q):
        raise UsageError("fk: joint values must be finite numbers")
    if args.deg:
        q = [math.radians(v) if j.revolute else v for v, j in zip(q, robot.joints)]
    values = parameter_values(robot, _params(args.param))
    missing = [p.name for p in robot.free_parameters if p.name not in values]
    if missing:
        raise UsageError(f"fk: give values for {', '.join(missing)} with --param name=value")
    T = NumericFK(robot, values)(q)
    with np.printoptions(precision=6, suppress=True):
        print(T)
    return 0


def cmd_plan(args) -> int:
    from .pipeline import build_plan

    progress = _progress(args.quiet)
    plan = build_plan(_load(args, progress), args.time_limit, progress)
    from .codegen.python_backend import family_summary

    def walk(steps, indent):
        for st in steps:
            src = "; ".join(f"{e.kind} {e.entries} of form {e.form}" for e in st.equations)
            print(f"{'  ' * indent}{st.var}: {st.method} ({st.branches} branch{'es' if st.branches > 1 else ''})"
                  + (f" from {src}" if src else "") + (f"  [{st.note}]" if st.note else ""))
            if st.singular is not None:
                print(f"{'  ' * indent}  singular when {st.singular.measure} ~ 0: q{st.singular.free_joint} free")
                walk(st.singular.rest, indent + 2)

    print(f"{plan.robot.name}: up to {plan.max_solutions} solutions, derived in {plan.derivation_seconds:.2f} s")
    walk(plan.steps, 1)
    for line in family_summary(plan):
        print("  " + line)
    return 0


def cmd_dh(args) -> int:
    from .robotfile import dump_yaml
    from .robot import load_any

    if not args.robot.lower().endswith(".urdf"):
        raise UsageError(f"dh: {args.robot} is not a .urdf file; dh writes the DH table of a URDF chain")
    options = _robot_options(args)
    options["snap"] = 0.0 if args.snap is None else args.snap  # by default the table reproduces the URDF
    text = dump_yaml(load_any(args.robot, **options))
    if args.output is None:
        sys.stdout.write(text)
        return 0
    try:
        with open(args.output, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
    except OSError as exc:
        raise UsageError(f"dh: cannot write {args.output} ({exc.strerror or exc})") from None
    print(args.output)
    return 0


def cmd_plot(args) -> int:
    from .plot import plot_command

    progress = _progress(args.quiet)
    return plot_command(args, _load(args, progress), progress, _params(args.param))


def cmd_animate(args) -> int:
    from .plot import animate_command

    progress = _progress(args.quiet)
    return animate_command(args, _load(args, progress), progress, _params(args.param))


def cmd_view(args) -> int:
    from .view import view_command

    from .errors import DerivationError

    progress = _progress(args.quiet)
    try:
        return view_command(args, _load(args, progress), progress, _params(args.param))
    except DerivationError as exc:
        if args.numeric:
            raise
        raise DerivationError(f"{exc} To view a numeric (Newton-Raphson) solver that may miss solutions, "
                              f"run ikgen view with --numeric.") from None


def _tolerance(text: str) -> float:
    """An argparse type: a snap tolerance, a number in [0, 0.1]."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (math.isfinite(value) and 0.0 <= value <= 0.1):
        raise argparse.ArgumentTypeError(f"must be between 0 and 0.1, found {text}")
    return value


def _positive_int(text: str) -> int:
    """An argparse type: an integer >= 1 (a check of nothing must not report OK)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, found {value}")
    return value


class _Parser(argparse.ArgumentParser):
    """argparse with one-line usage errors: `ikgen: error: ...`, exit 2 (as for a bad robot file)."""

    def error(self, message: str):
        self.exit(2, f"ikgen: error: {self.prog.removeprefix('ikgen ')}: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="ikgen", description="Symbolic inverse-kinematics compiler for serial arms.")
    parser.add_argument("--version", action="version", version=f"ikgen {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    from .urdf import DEFAULT_SNAP

    def urdf_options(p, snap_default: str):
        u = p.add_argument_group("URDF input (a .urdf robot file)")
        u.add_argument("--base", help="base link (default: the root link)")
        u.add_argument("--tip", help="tip link (default: the single leaf of the longest chain)")
        u.add_argument("--name", help="robot name (default: the URDF robot name, made an identifier)")
        u.add_argument("--convention", choices=("standard", "modified"), help="DH convention (default standard)")
        u.add_argument("--snap", type=_tolerance, help="snap tolerance [rad], relative to the arm's length for "
                       f"lengths (default {snap_default}; 0: no snapping)")

    def common(p):
        p.add_argument("robot", help="robot file (.yaml, .csv or .urdf)")
        p.add_argument("--task", choices=TASKS, help="what is solved for (overrides the robot file's task: pose, "
                       "position, position+direction, planar or rotation)")
        p.add_argument("--free", help="free joints of a redundant arm, comma-separated 1-based numbers or URDF joint "
                       "names (overrides the robot file's free; default: ikgen chooses)")
        p.add_argument("--time-limit", type=float, default=120.0, help="time limit of the closed-form search [s] (default 120; a six-joint arm then takes the general path)")
        p.add_argument("--quiet", "-q", action="store_true", help="no progress messages")
        urdf_options(p, f"{DEFAULT_SNAP:g}")

    g = sub.add_parser("generate", help="derive, verify and write the solver modules")
    common(g)
    g.add_argument("-o", "--output", required=True, help="output directory")
    g.add_argument("--lang", help="comma-separated outputs: python, c, js (default: python,c)")
    g.add_argument("--latex", action="store_true", help="also write the derivation as LaTeX (and PDF if pdflatex exists)")
    g.add_argument("--md", action="store_true", help="also write the derivation as Markdown")
    g.add_argument("--no-verify", action="store_true", help="skip the quick numeric verification")
    g.add_argument("--numeric", action="store_true",
                   help="when no closed form exists, write a numeric (Newton-Raphson, multi-start) solver; "
                        "it may miss solutions")
    g.add_argument("--verify-n", type=_positive_int, default=200,
                   help="samples for the quick verification (default 200; --no-verify skips it)")
    g.set_defaults(func=cmd_generate)

    v = sub.add_parser("verify", help="round-trip the solver on random configurations")
    common(v)
    v.add_argument("--n", type=_positive_int, default=10000, help="random configurations, at least 1 (default 10000)")
    v.add_argument("--seed", type=int, default=0)
    v.add_argument("--param", action="append", help="value of a runtime parameter: name=value")
    v.set_defaults(func=cmd_verify)

    f = sub.add_parser("fk", help="print the pose at a joint vector")
    f.add_argument("robot", help="robot file (.yaml, .csv or .urdf)")
    f.add_argument("q", nargs="+", help="joint values [rad] / [m] (for a URDF: its joint positions, chain order)")
    f.add_argument("--deg", action="store_true", help="revolute values are in degrees")
    f.add_argument("--param", action="append", help="value of a runtime parameter: name=value")
    urdf_options(f, "0: the URDF's own pose")
    f.set_defaults(func=cmd_fk)

    dh = sub.add_parser("dh", help="write the DH table of a URDF chain as a robot file (YAML)")
    dh.add_argument("robot", help="the .urdf file")
    dh.add_argument("-o", "--output", help="output .yaml file (default: standard output)")
    urdf_options(dh, "0: the table reproduces the URDF exactly")
    dh.set_defaults(func=cmd_dh)

    p = sub.add_parser("plan", help="print the derivation steps")
    common(p)
    p.set_defaults(func=cmd_plan)

    pl = sub.add_parser("plot", help="draw every IK branch of one pose to a PNG")
    common(pl)
    pl.add_argument("--pose", nargs="+", type=float, help="x y z [roll pitch yaw] of the tool [m, rad], "
                    "R = Rz(yaw) Ry(pitch) Rx(roll); without angles, the orientation of a mid-range configuration")
    pl.add_argument("--q", nargs="+", type=float, help="a joint vector [rad] / [m]; its pose is drawn in every branch")
    pl.add_argument("--param", action="append", help="value of a runtime parameter: name=value")
    pl.add_argument("-o", "--output", required=True, help="output PNG")
    pl.set_defaults(func=cmd_plot)

    an = sub.add_parser("animate", help="move the tool along a path and write a GIF")
    common(an)
    an.add_argument("--path", help="line:x0,y0,z0:x1,y1,z1 (or line:x1,y1,z1 from the start) or "
                    "circle:cx,cy,cz:radius[:axis] [m]; default: a circle about z through the start. "
                    "A frame without IK solution stops with an error naming the frame")
    an.add_argument("--q", nargs="+", type=float, help="start configuration [rad] / [m] (sets the orientation and "
                    "branch; default: a well-conditioned mid-range configuration)")
    an.add_argument("--frames", type=_positive_int, default=40)
    an.add_argument("--param", action="append", help="value of a runtime parameter: name=value")
    an.add_argument("-o", "--output", required=True, help="output GIF")
    an.set_defaults(func=cmd_animate)

    vw = sub.add_parser("view", help="write one self-contained HTML page showing every IK branch, live")
    common(vw)
    vw.add_argument("-o", "--output", required=True, help="output HTML file (open it in any browser; no server, "
                    "no network)")
    vw.add_argument("--q", nargs="+", type=float, help="start configuration [rad] / [m] (the target starts at its "
                    "pose, and a redundant arm's free joints its values; default: a well-conditioned mid-range configuration); "
                    "the page's #q= and #T= override it")
    vw.add_argument("--param", action="append", help="value of a runtime parameter: name=value (fixed in the page)")
    vw.add_argument("--numeric", action="store_true", help="when no closed form exists, use the numeric "
                    "(Newton-Raphson, multi-start) solver; it may miss solutions")
    vw.set_defaults(func=cmd_view)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except IkgenError as exc:
        print(f"ikgen: error: {exc}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt:
        print("ikgen: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
