"""Shared fixtures: one derivation per robot file per test session."""

from __future__ import annotations

import fcntl
import functools
import glob
import hashlib
import os
import pickle
import tempfile

import pytest
import sympy

from ikgen.codegen.python_backend import emit_python
from ikgen.pipeline import build_plan, sample_params
from ikgen.robot import load_robot
from ikgen.verify import load_module

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXAMPLES = sorted(glob.glob(os.path.join(ROOT, "examples", "*.yaml")) + glob.glob(os.path.join(ROOT, "examples", "*.csv")))
ARMS = sorted(glob.glob(os.path.join(ROOT, "tests", "arms", "*.yaml")))
UNSOLVABLE = {"coaxial", "random5r"}


def _source_digest() -> str:
    """A digest of ikgen's own sources and SymPy's version: a plan cached under it is what build_plan gives now."""
    h = hashlib.sha256(sympy.__version__.encode())
    for name in sorted(glob.glob(os.path.join(ROOT, "src", "ikgen", "**", "*.py"), recursive=True)):
        h.update(os.path.relpath(name, ROOT).encode())
        with open(name, "rb") as fh:
            h.update(fh.read())
    return h.hexdigest()[:16]


TEST_TIME_LIMIT = 900.0  # [s] the CLI's 120 s is for one derivation on a quiet core; test workers share cores
PLAN_CACHE = os.path.join(tempfile.gettempdir(), f"ikgen-test-plans-{_source_digest()}")


@functools.lru_cache(maxsize=None)
def cached_plan(path: str, time_limit: float = TEST_TIME_LIMIT):
    """The plan of a robot file, derived once: per session, and shared through a pickle between pytest-xdist
    workers (and later runs of the same sources), under a lock so that two workers do not derive it twice."""
    with open(path, "rb") as fh:
        key = hashlib.sha256(fh.read() + path.encode()).hexdigest()[:24]
    os.makedirs(PLAN_CACHE, exist_ok=True)
    target = os.path.join(PLAN_CACHE, key + ".pickle")
    with open(target + ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if os.path.exists(target):
            with open(target, "rb") as fh:
                return pickle.load(fh)
        plan = build_plan(load_robot(path), time_limit=max(time_limit, TEST_TIME_LIMIT))
        with open(target + ".tmp", "wb") as fh:
            pickle.dump(plan, fh)
        os.replace(target + ".tmp", target)
        return plan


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
