"""The committed generated/ tree is what the current code generates (regenerate and diff).

Update it with:  pytest tests/test_generated.py --update-generated
"""

from __future__ import annotations

import difflib
import os

import pytest

from conftest import EXAMPLES, ROOT, cached_plan
from ikgen.pipeline import outputs, printable_langs

GENERATED = os.path.join(ROOT, "generated")


def expected_files() -> dict[str, str]:
    """Relative path -> text for every example's outputs."""
    files = {}
    for path in EXAMPLES:
        plan = cached_plan(path)
        langs, _ = printable_langs(plan, ("python", "c", "js"))
        for name, text in outputs(plan, langs=langs, latex=True, md=True).items():
            files[f"{plan.robot.name}/{name}"] = text
    return files


def test_generated_tree_is_up_to_date(request):
    files = expected_files()
    if request.config.getoption("--update-generated"):
        for rel, text in files.items():
            target = os.path.join(GENERATED, rel)
            os.makedirs(os.path.dirname(target), exist_ok=True)
            with open(target, "w", encoding="utf-8", newline="\n") as fh:
                fh.write(text)
    problems = []
    for rel, text in sorted(files.items()):
        target = os.path.join(GENERATED, rel)
        if not os.path.exists(target):
            problems.append(f"missing: generated/{rel}")
            continue
        with open(target, encoding="utf-8") as fh:
            old = fh.read()
        if old != text:
            diff = difflib.unified_diff(old.splitlines(), text.splitlines(), f"generated/{rel}", "regenerated", lineterm="", n=1)
            problems.append("\n".join(list(diff)[:40]))
    committed = set()
    for dirpath, _, names in os.walk(GENERATED):
        for n in names:
            committed.add(os.path.relpath(os.path.join(dirpath, n), GENERATED).replace(os.sep, "/"))
    stale = sorted(c for c in committed - set(files) if not c.endswith(".pdf"))
    problems += [f"stale (no longer generated): generated/{s}" for s in stale]
    assert not problems, "generated/ is out of date; run pytest tests/test_generated.py --update-generated\n" + "\n".join(problems)


def test_generation_is_deterministic():
    """Two emissions of the same plan, and a fresh derivation, give byte-identical files."""
    path = [p for p in EXAMPLES if os.path.basename(p) == "ur5.yaml"][0]
    from ikgen.pipeline import build_plan
    from ikgen.robot import load_robot

    first = outputs(cached_plan(path), langs=("python",))
    second = outputs(build_plan(load_robot(path)), langs=("python",))
    assert first == second
