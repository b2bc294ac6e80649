"""The main job: robot file -> plan -> verified solver files. Used by the CLI and the tests."""

from __future__ import annotations

import dataclasses
import os
import tempfile

from .codegen.python_backend import emit_python
from .derive import derive
from .errors import DerivationError, VerificationError
from .codegen.numeric_backend import NUMERIC_STARTS
from .numeric import numeric_plan
from .plan import Plan
from .robot import MAX_JOINTS, Robot, load_any
from .verify import NUMERIC_MIN_FOUND, load_module, plan_is_exact, verify, verify_numeric

LANGS = ("python", "c", "js")  # the solver languages `outputs` can write
DEFAULT_LANGS = ("python", "c")  # what `ikgen generate` writes without --lang


def sample_params(plan: Plan) -> dict[str, float]:
    return dict(plan.sample_parameters)


def _import_source(source: str, tag: str):
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, f"_ikgen_probe_{tag}.py")
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(source)
        return load_module(path, f"_ikgen_probe_{tag}")


def build_plan(robot: Robot, time_limit: float = 120.0, progress=None, numeric: bool = False) -> Plan:
    """Derive the plan, then decide whether its solvers must check candidates by FK at runtime.

    Arms with fewer joints than the task has dimensions always check (the target has more
    constraints than the arm has joints: e.g. a pose for a 5-joint arm). Otherwise the plan skips the
    check when it never produced a wrong candidate on sampled and random targets.
    With `numeric`, an arm without a closed form gets a numeric plan (Newton-Raphson from several
    starts) instead of a DerivationError.
    """
    progress = progress or (lambda msg: None)
    try:
        plan = derive(robot, time_limit=time_limit, progress=progress)
    except DerivationError as exc:
        if numeric:
            progress("no closed form found: building a NUMERIC plan (Newton-Raphson from several starts)")
            return numeric_plan(robot)
        if robot.snap is None or robot.n > MAX_JOINTS:
            raise
        raise DerivationError(f"{exc} (the URDF chain was snapped with tolerance {robot.snap.tolerance:g}: where its "
                              f"axes are meant to be parallel or to meet, a larger --snap makes them so)") from None
    if not plan.general and robot.exact is not None and robot.snap is not None:
        # the closed form solves the snapped model; its candidates reach the exact URDF pose only to
        # within the snapping (the polish on the exact chain then makes them exact)
        gap = max(robot.snap.fk_position / max(plan.length_scale, 1e-9), robot.snap.fk_rotation)
        plan = dataclasses.replace(plan, check_tol=max(plan.check_tol, 100.0 * gap), guard_rel=100.0 * gap)
    if plan.general:
        # the kernel certifies every candidate by its FK residual (1e-9): a second check would only repeat it
        progress("runtime FK check not needed: the general path certifies every candidate by its FK residual")
        plan = dataclasses.replace(plan, needs_check=False)
    elif robot.n >= plan.task.dims:
        probe = dataclasses.replace(plan, needs_check=False)
        module = _import_source(emit_python(probe), robot.name)
        exact = plan_is_exact(robot, module, sample_params(plan), task=plan.task)
        progress("runtime FK check " + ("not needed: every candidate reproduced its pose" if exact else
                                        "kept: some candidates miss the pose"))
        plan = dataclasses.replace(plan, needs_check=not exact)
    return dataclasses.replace(plan, branches=name_branches(plan, progress))


def name_branches(plan: Plan, progress=None):
    """The branch names of the plan's solutions (shoulder, elbow, wrist where the geometry has that
    meaning, validated on sampled poses; the root's sign for the other two-root steps)."""
    from . import branches

    candidate = branches.candidate_names(plan)
    if not candidate.roles:
        return candidate
    probe = dataclasses.replace(plan, branches=branches.probe_names(candidate, plan))
    module = _import_source(emit_python(probe), plan.robot.name + "_branches")
    names = branches.validate(probe, module)
    if progress:
        progress("branch names: " + (", ".join(f"{r.kind} (q{r.joint})" for r in names.roles) or "none")
                 + ("; by the root's sign: " + ", ".join(f"q{j}" for j in names.signed) if names.signed else ""))
    return names
    return plan


def outputs(plan: Plan, langs=DEFAULT_LANGS, latex: bool = False, md: bool = False) -> dict[str, str]:
    """File name -> text for every requested output."""
    name = plan.robot.name
    files: dict[str, str] = {}
    if "python" in langs:
        files[f"{name}_ik.py"] = emit_python(plan)
    if "c" in langs:
        from .codegen.c_backend import emit_c

        files.update(emit_c(plan))
    if "js" in langs:
        from .codegen.js_backend import emit_js

        files[f"{name}_ik.js"] = emit_js(plan)
    if latex:
        from .codegen.latex_backend import emit_latex

        files[f"{name}_ik.tex"] = emit_latex(plan)
    if md:
        from .codegen.latex_backend import emit_markdown

        files[f"{name}_ik.md"] = emit_markdown(plan)
    return files


def printable_langs(plan: Plan, langs) -> tuple[tuple[str, ...], list[str]]:
    """(the languages of `langs` whose backend prints this plan, a line for each one left out)."""
    from .codegen import c_backend, js_backend

    checks = {"c": c_backend.unsupported, "js": js_backend.unsupported}
    keep, notes = [], []
    for lang in langs:
        why = checks[lang](plan) if lang in checks else ""
        if why:
            notes.append(f"{plan.robot.name}: no {lang} solver written: {why}")
        else:
            keep.append(lang)
    return tuple(keep), notes


def write_outputs(files: dict[str, str], out_dir: str) -> list[str]:
    os.makedirs(out_dir, exist_ok=True)
    paths = []
    for fname in sorted(files):
        path = os.path.join(out_dir, fname)
        with open(path, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(files[fname])
        paths.append(path)
    return paths


def quick_verify(plan: Plan, source: str, n: int, progress=None, warn=None) -> None:
    """Round-trip the generated Python on n samples; raise VerificationError on any failure (`warn`, a callable
    taking one line, is told of round-angle configurations missed where the acceptance allows it)."""
    module = _import_source(source, plan.robot.name + "_verify")
    if plan.numeric:
        _quick_verify_numeric(plan, module, n, progress)
        return
    report = verify(plan.robot, module, n=n, params=sample_params(plan), n_special=max(1, n // 4))
    if progress:
        progress(f"verified on {report.samples}+{report.special_samples} poses: recall {report.recall:.4f} "
                 f"(round-angle {report.special_recalled}/{report.special_samples}), "
                 f"{report.wrong + report.special_wrong} wrong, {report.mean_solutions:.2f} solutions per pose")
    polished = plan.robot.exact is not None  # the solver polishes onto the exact chain (as the backends decide)
    if not report.accepted(plan.general, polished):
        raise VerificationError(
            f"{plan.robot.name}: the generated solver failed its check: recall {report.recalled}/{report.samples}, "
            f"special {report.special_recalled}/{report.special_samples}, wrong {report.wrong}+{report.special_wrong}; "
            f"first failure: {report.failures[:1]}")
    if report.special_missed and not plan.general:  # (the general path counts round-angle poses, see ok_general)
        (warn or progress or (lambda m: None))(f"{plan.robot.name}: {report.special_missed}")


def _quick_verify_numeric(plan: Plan, module, n: int, progress=None) -> None:
    """A numeric plan's solve() may miss solutions, but must never return a wrong one and must find
    some solution of (almost) every reachable pose."""
    report = verify_numeric(plan.robot, module, n=n, params=sample_params(plan))
    if progress:
        progress(f"numeric solver on {report.samples} reachable poses: {report.found_any}/{report.samples} with a "
                 f"solution, the sampled one among them for {report.recalled}, {report.wrong} wrong, "
                 f"{report.mean_solutions:.2f} solutions per pose")
    if not report.ok:
        raise VerificationError(
            f"{plan.robot.name}: the generated numeric solver failed its check: {report.wrong} wrong solutions, "
            f"{report.found_any}/{report.samples} reachable poses with a solution (at least "
            f"{NUMERIC_MIN_FOUND:.0%} needed); first failure: {report.failures[:1]}")


def generate(robot_path: str, out_dir: str, langs=DEFAULT_LANGS, latex: bool = False, md: bool = False,
             verify_n: int = 200, time_limit: float = 120.0, progress=None, robot: Robot | None = None,
             robot_options: dict | None = None, numeric: bool = False, warn=None,
             langs_default: bool = False) -> list[str]:
    """Derive, verify and write the solver files of one robot file. Returns the written paths.

    Args:
        robot: the robot already read from robot_path (e.g. with a task set on the command line).
        robot_options: else, the URDF options of `robot.load_any` (base, tip, name, convention, snap).
        numeric: an arm without a closed form gets a numeric solver (see `build_plan`), and `warn`
            (a callable taking one line) is told so.
        langs_default: langs are the defaults, not the user's: a language whose backend cannot print
            the plan is left out (and `warn` told) instead of failing.
    """
    if robot is None:
        robot = load_any(robot_path, **(robot_options or {}))
        if robot.snap is not None and progress:
            from .urdf import summary

            progress(summary(robot))
    plan = build_plan(robot, time_limit, progress, numeric=numeric)
    if plan.numeric and warn is not None:
        warn(f"{robot_path}: no closed form: the solver written is NUMERIC (Newton-Raphson from "
             f"{NUMERIC_STARTS} starts) and may miss solutions")
    if langs_default:  # the languages not asked for by name: those that cannot print this plan are left out
        langs, notes = printable_langs(plan, langs)
        for note in notes:
            (warn or progress or (lambda m: None))(note)
    files = outputs(plan, langs, latex, md)
    if verify_n:
        quick_verify(plan, emit_python(plan), verify_n, progress, warn)
    paths = write_outputs(files, out_dir)
    if latex:
        from .codegen.latex_backend import compile_pdf

        pdf = compile_pdf(os.path.join(out_dir, f"{robot.name}_ik.tex"))
        if pdf is not None:
            paths.append(pdf)
        elif progress:
            progress("pdflatex not found: wrote the .tex only")
    return paths
