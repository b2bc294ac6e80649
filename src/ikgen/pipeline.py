"""The main job: robot file -> plan -> verified solver files. Used by the CLI and the tests."""

from __future__ import annotations

import dataclasses
import os
import tempfile

from .codegen.python_backend import emit_python
from .derive import derive
from .errors import VerificationError
from .plan import Plan
from .robot import Robot, load_robot
from .verify import load_module, plan_is_exact, verify

LANGS = ("python", "c")


def sample_params(plan: Plan) -> dict[str, float]:
    return dict(plan.sample_parameters)


def _import_source(source: str, tag: str):
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, f"_ikgen_probe_{tag}.py")
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(source)
        return load_module(path, f"_ikgen_probe_{tag}")


def build_plan(robot: Robot, time_limit: float = 120.0, progress=None) -> Plan:
    """Derive the plan, then decide whether its solvers must check candidates by FK at runtime.

    Arms with fewer than 6 joints always check (a pose has more constraints than the arm has
    joints). A 6-joint plan skips the check when it never produced a wrong candidate on sampled and
    random poses.
    """
    progress = progress or (lambda msg: None)
    plan = derive(robot, time_limit=time_limit, progress=progress)
    if robot.n >= 6:
        probe = dataclasses.replace(plan, needs_check=False)
        module = _import_source(emit_python(probe), robot.name)
        exact = plan_is_exact(robot, module, sample_params(plan))
        progress("runtime FK check " + ("not needed: every candidate reproduced its pose" if exact else
                                        "kept: some candidates miss the pose"))
        plan = dataclasses.replace(plan, needs_check=not exact)
    return plan


def outputs(plan: Plan, langs=LANGS, latex: bool = False, md: bool = False) -> dict[str, str]:
    """File name -> text for every requested output."""
    name = plan.robot.name
    files: dict[str, str] = {}
    if "python" in langs:
        files[f"{name}_ik.py"] = emit_python(plan)
    if "c" in langs:
        try:
            from .codegen.c_backend import emit_c
        except ImportError:  # backend not built yet
            emit_c = None
        if emit_c is not None:
            files.update(emit_c(plan))
    if latex:
        from .codegen.latex_backend import emit_latex

        files[f"{name}_ik.tex"] = emit_latex(plan)
    if md:
        from .codegen.latex_backend import emit_markdown

        files[f"{name}_ik.md"] = emit_markdown(plan)
    return files


def write_outputs(files: dict[str, str], out_dir: str) -> list[str]:
    os.makedirs(out_dir, exist_ok=True)
    paths = []
    for fname in sorted(files):
        path = os.path.join(out_dir, fname)
        with open(path, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(files[fname])
        paths.append(path)
    return paths


def quick_verify(plan: Plan, source: str, n: int, progress=None) -> None:
    """Round-trip the generated Python on n samples; raise VerificationError on any failure."""
    module = _import_source(source, plan.robot.name + "_verify")
    report = verify(plan.robot, module, n=n, params=sample_params(plan), n_special=max(1, n // 4))
    if progress:
        progress(f"verified on {report.samples}+{report.special_samples} poses: recall {report.recall:.4f} "
                 f"(round-angle {report.special_recalled}/{report.special_samples}), "
                 f"{report.wrong + report.special_wrong} wrong, {report.mean_solutions:.2f} solutions per pose")
    if not (report.ok_general if plan.general else report.ok):
        raise VerificationError(
            f"{plan.robot.name}: the generated solver failed its check: recall {report.recalled}/{report.samples}, "
            f"special {report.special_recalled}/{report.special_samples}, wrong {report.wrong}+{report.special_wrong}; "
            f"first failure: {report.failures[:1]}")


def generate(robot_path: str, out_dir: str, langs=LANGS, latex: bool = False, md: bool = False,
             verify_n: int = 200, time_limit: float = 120.0, progress=None) -> list[str]:
    """Derive, verify and write the solver files of one robot file. Returns the written paths."""
    robot = load_robot(robot_path)
    plan = build_plan(robot, time_limit, progress)
    files = outputs(plan, langs, latex, md)
    if verify_n:
        quick_verify(plan, emit_python(plan), verify_n, progress)
    paths = write_outputs(files, out_dir)
    if latex:
        from .codegen.latex_backend import compile_pdf

        pdf = compile_pdf(os.path.join(out_dir, f"{robot.name}_ik.tex"))
        if pdf is not None:
            paths.append(pdf)
        elif progress:
            progress("pdflatex not found: wrote the .tex only")
    return paths
