"""Shared fixtures: one derivation per robot file per test session."""

from __future__ import annotations

import functools
import glob
import os

import pytest

from ikgen.codegen.python_backend import emit_python
from ikgen.pipeline import build_plan, sample_params
from ikgen.robot import load_robot
from ikgen.verify import load_module

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXAMPLES = sorted(glob.glob(os.path.join(ROOT, "examples", "*.yaml")) + glob.glob(os.path.join(ROOT, "examples", "*.csv")))
ARMS = sorted(glob.glob(os.path.join(ROOT, "tests", "arms", "*.yaml")))
UNSOLVABLE = {"coaxial", "random5r"}


@functools.lru_cache(maxsize=None)
def cached_plan(path: str, time_limit: float = 120.0):
    """The plan of a robot file, derived once per session (time_limit [s]: of the derivation)."""
    return build_plan(load_robot(path), time_limit=time_limit)


@functools.lru_cache(maxsize=None)
def cached_module(path: str, tmpdir: str):
    plan = cached_plan(path)
    target = os.path.join(tmpdir, f"{plan.robot.name}_ik.py")
    with open(target, "w", encoding="utf-8") as fh:
        fh.write(emit_python(plan))
    return load_module(target, f"test_{plan.robot.name}_ik")


@pytest.fixture(scope="session")
def module_dir(tmp_path_factory):
    return str(tmp_path_factory.mktemp("modules"))


@pytest.fixture(scope="session")
def solver(module_dir):
    """solver(path) -> (plan, imported generated module, runtime parameter values)."""

    def get(path: str):
        plan = cached_plan(path)
        return plan, cached_module(path, module_dir), sample_params(plan)

    return get


def pytest_addoption(parser):
    parser.addoption("--update-generated", action="store_true", help="rewrite generated/ instead of diffing it")
