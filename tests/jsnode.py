"""Run functions of a generated JavaScript module under node, from the tests.

`run(js_path, calls)` loads the module with `require()` in one node process and returns the JSON of
`module[fn](...args)` for every call ({"error": message} when it threw). NaN and infinities cross as
the strings "NaN", "Infinity", "-Infinity" (JSON has no such numbers).
"""

from __future__ import annotations

import json
import math
import shutil
import subprocess

import numpy as np

DRIVER = r"""
const fs = require("fs");
const special = {"NaN": NaN, "Infinity": Infinity, "-Infinity": -Infinity};
const calls = JSON.parse(fs.readFileSync(0, "utf8"), (k, v) => (typeof v === "string" && v in special ? special[v] : v));
const ik = require(process.argv[1]);
const out = calls.map(([fn, args]) => {
    try {
        return ik[fn](...args);
    } catch (e) {
        return {error: String(e && e.message !== undefined ? e.name + ": " + e.message : e)};
    }
});
process.stdout.write(JSON.stringify(out, (k, v) => (typeof v === "number" && !Number.isFinite(v) ? String(v) : v)));
"""


def node() -> str:
    path = shutil.which("node")
    assert path, "node is needed for the JavaScript tests (Debian: apt-get install nodejs)"
    return path


def _plain(value):
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (float, np.floating)):
        v = float(value)
        return v if math.isfinite(v) else str(v).replace("inf", "Infinity").replace("nan", "NaN")
    if isinstance(value, np.integer):
        return int(value)
    return value


def run(js_path: str, calls: list[tuple[str, list]], timeout: float = 600.0) -> list:
    """[module[fn](*args) for fn, args in calls], evaluated by node."""
    payload = json.dumps([[fn, _plain(list(args))] for fn, args in calls])
    res = subprocess.run([node(), "-e", DRIVER, str(js_path)], input=payload, capture_output=True, text=True,
                         timeout=timeout)
    assert res.returncode == 0, res.stderr[-2000:]
    special = {"NaN": math.nan, "Infinity": math.inf, "-Infinity": -math.inf}
    return json.loads(res.stdout, parse_constant=lambda c: special[c])
