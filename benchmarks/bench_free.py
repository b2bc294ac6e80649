"""Redundant arms (7R): ikgen's free-joint solvers against ssik's prebuilt modules, in one run.

    python benchmarks/bench_free.py [--n 200]

For the Panda and the iiwa 14 (examples/panda.yaml, examples/iiwa14.yaml, whose FK equals ssik's to 1e-15;
checked first; and the iiwa with its arm angle as the free input, examples/iiwa14_swivel.yaml) on the same random configurations within the limits: microseconds per pose (median of
chunks) of ssik's solve(T) (its default sweep), ikgen's C sweep (`solve(T)` without free values), one set
of free values (`solve(T, free)`) and solve_nearest, and the Python module's sweep; the same three calls
of the generated JavaScript under node (after one untimed warm-up pass for the JIT; its sweep's solution
count checked equal to Python's); solutions per pose and wrong ones (FK error above 1e-9).
"""

from __future__ import annotations

import argparse
import importlib
import os
import json
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "src"))

import ikgen  # noqa: E402
from ikgen.pipeline import build_plan, outputs, write_outputs  # noqa: E402
from ikgen.robot import load_robot  # noqa: E402
from ikgen.verify import load_module  # noqa: E402

ARMS = [("panda", "ssik.prebuilt.franka.panda_ik"), ("iiwa14", "ssik.prebuilt.kuka.iiwa14_ik"),
        ("iiwa14_swivel", "ssik.prebuilt.kuka.iiwa14_ik")]  # (the iiwa with its arm angle free: free: swivel)
CHUNKS = 9

JS_DRIVER = r"""
const fs = require("fs");
const ik = require(process.argv[1]);
const data = JSON.parse(fs.readFileSync(process.argv[2], "utf8"));
const chunks = Number(process.argv[3]);
const calls = {
    free: (x) => ik.solve(x.T, {free: x.free}).length,
    sweep: (x) => ik.solve(x.T).length,
    nearest: (x) => ik.solveNearest(x.T, x.seed) === null ? 0 : 1,
};
const out = {};
for (const [mode, fn] of Object.entries(calls)) {
    let total = 0;
    for (const x of data) total += fn(x);  // warm-up: the JIT compiles the solver
    const per = Math.ceil(data.length / chunks), times = [];
    for (let c = 0; c < chunks; ++c) {
        const part = data.slice(c * per, (c + 1) * per);
        const t0 = process.hrtime.bigint();
        for (const x of part) fn(x);
        times.push(Number(process.hrtime.bigint() - t0) / 1e3 / Math.max(1, part.length));
    }
    times.sort((a, b) => a - b);
    out[mode] = {us: times[Math.floor(times.length / 2)], total};
}
process.stdout.write(JSON.stringify(out));
"""


def _timed(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def median_us(fn, items, chunks=CHUNKS) -> float:
    size = max(1, len(items) // chunks)
    times = []
    for i in range(0, len(items), size):
        part = items[i:i + size]
        t0 = time.perf_counter()
        for x in part:
            fn(x)
        times.append((time.perf_counter() - t0) / len(part))
    return statistics.median(times) * 1e6


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=200)
    args = ap.parse_args()
    print(f"us per pose, {args.n} random configurations within the limits; median of chunks")
    print("| arm | ssik (sweep) | ikgen C sweep | ikgen C one free value | C one free value, batch | ikgen C solve_nearest "
          "| ikgen Python sweep | JS sweep | JS one free value | JS solveNearest | sols/pose ssik | sols/pose ikgen sweep "
          "| wrong (ssik / ikgen) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    ratios = []
    for name, ssik_module in ARMS:
        ref = importlib.import_module(ssik_module)
        plan = build_plan(load_robot(os.path.join(HERE, "..", "examples", f"{name}.yaml")))
        tmp = tempfile.mkdtemp(prefix="ikgen_bench_free_")
        write_outputs(outputs(plan, ("python", "c", "js")), tmp)
        py = load_module(os.path.join(tmp, f"{name}_ik.py"), f"bench_{name}_ik")
        c = ikgen.load(tmp, name=name)
        rng = np.random.default_rng(1)
        lo = np.array([j.limits[0] for j in plan.robot.joints])
        hi = np.array([j.limits[1] for j in plan.robot.joints])
        qs = rng.uniform(lo, hi, (args.n, 7))
        fk_gap = max(float(np.abs(py.fk(q) - ref.fk(q)).max()) for q in qs[:20])
        assert fk_gap < 1e-12, f"{name}: the two models differ by {fk_gap}"
        Ts = [py.fk(q) for q in qs]
        t_ssik = median_us(ref.solve, Ts)
        t_sweep = median_us(c.solve, Ts)
        free = [(T, np.array(py.free_values(q))) for T, q in zip(Ts, qs)]  # the free joints' values, or the arm angle
        t_free = median_us(lambda x: c.solve(x[0], x[1]), free)
        # the same in one C call for all poses (solve_batch with each pose's free values): the C's own cost
        # per pose, without the ctypes call of every solve()
        TT, FF = np.array(Ts), np.array([f for _, f in free])
        t_batch = statistics.median(_timed(lambda: c.solve_batch(TT, free=FF)) for _ in range(CHUNKS)) / len(Ts) * 1e6
        near = [(T, q + 0.01) for T, q in zip(Ts, qs)]
        t_near = median_us(lambda x: c.solve_nearest(x[0], x[1]), near)
        t_py = median_us(py.solve, Ts[: max(9, args.n // 10)])
        js = _node(os.path.join(tmp, f"{name}_ik.js"), free, near, tmp)
        py_sweep = sum(len(py.solve(T)) for T in Ts)
        assert js["sweep"]["total"] == py_sweep, f"{name}: the JS sweep gave {js['sweep']['total']} solutions, Python {py_sweep}"
        n_ssik = n_ikgen = wrong_ssik = wrong_ikgen = 0
        for T in Ts:
            sols = ref.solve(T)
            n_ssik += len(sols)
            wrong_ssik += sum(np.abs(py.fk(s.q) - T).max() > 1e-9 for s in sols)
            Q = c.solve(T)
            n_ikgen += len(Q)
            wrong_ikgen += sum(np.abs(py.fk(q) - T).max() > 1e-9 for q in Q)
        print(f"| {name} | {t_ssik:.0f} | {t_sweep:.0f} | {t_free:.2f} | {t_batch:.2f} | {t_near:.0f} | {t_py:.0f} | "
              f"{js['sweep']['us']:.0f} | {js['free']['us']:.2f} | {js['nearest']['us']:.0f} | "
              f"{n_ssik / len(Ts):.1f} | {n_ikgen / len(Ts):.1f} | {wrong_ssik} / {wrong_ikgen} |")
        ratios.append((name, t_ssik / t_sweep, t_ssik / t_free, t_ssik / t_batch, js["sweep"]["us"] / t_sweep,
                       t_py / js["sweep"]["us"]))
    print("\nRatios (ssik time / ikgen time, higher is faster for ikgen; the JavaScript against C and Python):")
    for name, sweep, one, batch, js_c, py_js in ratios:
        print(f"  {name}: C sweep {sweep:.0f}x, C one free value {one:.0f}x (in a batch {batch:.0f}x); JS sweep {js_c:.1f}x slower than C, "
              f"{py_js:.1f}x faster than Python")


def _node(js_path: str, free, near, tmp: str) -> dict:
    """{mode: {us, total}} of the generated JavaScript's free, sweep and nearest calls under node."""
    data = [{"T": T.tolist(), "free": [float(v) for v in f], "seed": [float(v) for v in s]}
            for (T, f), (_, s) in zip(free, near)]
    path = os.path.join(tmp, "poses_js.json")
    with open(path, "w", encoding="utf-8") as fh:
        json.dump(data, fh)
    out = subprocess.run(["node", "-e", JS_DRIVER, js_path, path, str(CHUNKS)], capture_output=True, text=True,
                         check=True)
    return json.loads(out.stdout)


if __name__ == "__main__":
    main()
