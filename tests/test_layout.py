"""The repository layout: top-level templates shipped in the wheel, and no library module importing the CLI."""

from __future__ import annotations

import ast
import glob
import os
import subprocess
import sys
import zipfile

from conftest import ROOT

SRC = os.path.join(ROOT, "src", "ikgen")


def test_templates_live_at_the_top_level_only():
    assert set(os.listdir(os.path.join(ROOT, "templates"))) >= {"c", "js", "latex", "python", "view"}
    assert glob.glob(os.path.join(ROOT, "templates", "*", "*.j2"))
    assert not [p for p in glob.glob(os.path.join(SRC, "**", "*"), recursive=True) if p.endswith(".j2")]


def test_the_loader_finds_the_templates():
    from ikgen.codegen.render import template_dir

    path = template_dir()
    assert os.path.isfile(os.path.join(path, "python", "solver.py.j2"))


def _imports(path: str) -> set[str]:
    tree = ast.parse(open(path, encoding="utf-8").read())
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            mod = ("." * node.level) + (node.module or "")
            out.add(mod)
            out |= {f"{mod}.{a.name}" for a in node.names}
        elif isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
    return out


def test_no_library_module_imports_the_cli():
    offenders = []
    for path in glob.glob(os.path.join(SRC, "**", "*.py"), recursive=True):
        if os.path.basename(path) in ("cli.py", "__main__.py"):
            continue
        if any(m.split(".")[-1] == "cli" for m in _imports(path)):
            offenders.append(os.path.relpath(path, ROOT))
    assert not offenders


def test_wheel_carries_the_templates(tmp_path):
    import hatchling  # noqa: F401  (a test extra: the build backend, so the wheel builds offline)

    res = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q",
                          "-w", str(tmp_path), ROOT], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    wheel = glob.glob(str(tmp_path / "ikgen-*.whl"))
    assert len(wheel) == 1
    names = zipfile.ZipFile(wheel[0]).namelist()
    expected = {"ikgen/templates/" + os.path.relpath(p, os.path.join(ROOT, "templates")).replace(os.sep, "/")
                for p in glob.glob(os.path.join(ROOT, "templates", "*", "*.j2")) + glob.glob(os.path.join(ROOT, "templates", "view", "*"))}
    assert expected and expected <= set(names)
