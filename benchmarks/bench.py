"""Benchmark: ikgen against EAIK (and the Robotics Toolbox, if installed) on the same poses.

    python benchmarks/bench.py [--n 10000] [--robots puma560,ur5,kr5,irb140,ur10]

For each robot: derivation time, then microseconds per pose for
  - the generated C, timed in a C loop (solve_ex() per pose, built with ikgen.load's tuned options and
    with the portable -O2; and _ik_solve_batch_simd over all the poses in one thread, the vectorised
    kernel) and through the Python binding (solve_batch: the pose-by-pose loop and the vectorised kernel,
    each on every core and in one thread),
  - the generated Python, single pose (solve) and batch (solve_batch),
  - the generated JavaScript under node, single pose (solve), after one untimed warm-up pass,
  - EAIK (pip install eaik) on the same poses, single and batched (IK_batched on every core and on one),
  - ssik's prebuilt Python module of the arm where it ships one (pip install ssik; PUMA 560, UR5), on poses of its
    own FK (its URDF's frames), limits off and without its +-2 pi copies,
with joint limits off everywhere (EAIK has none), solution counts, wrong solutions and ratios against EAIK. Medians over 9 chunks: the machine is shared
and noisy, so read the ratios from one run rather than the absolute numbers. With --clock cpu the single-thread
rows (C loop, Python, EAIK per call, the one-thread batches) are timed by the thread's CPU time, which other
processes on a busy machine do not inflate (EAIK's one-worker batch, which may run on a worker thread, by the
process's CPU time); the threaded batches (ikgen's and EAIK's) always by the wall clock. The Python solver's
ratio to EAIK per call is also measured with ikgen's and EAIK's chunks timed alternately (the median of each
pair's ratio: `paired_ratio`), so that both sides see the same minutes of a machine whose speed changes from one
minute to the next.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "src"))

from ikgen.kinematics import NumericFK  # noqa: E402
from ikgen.pipeline import build_plan, outputs, write_outputs  # noqa: E402
from ikgen.robot import load_robot  # noqa: E402
from ikgen.verify import load_module  # noqa: E402

ROBOTS = {
    "puma560": os.path.join(ROOT, "examples", "puma560.yaml"),
    "ur5": os.path.join(ROOT, "examples", "ur5.yaml"),
    "kr5": os.path.join(ROOT, "tests", "arms", "kr5.yaml"),
    "irb140": os.path.join(ROOT, "tests", "arms", "irb140.yaml"),
    "ur10": os.path.join(ROOT, "benchmarks", "arms", "ur10.yaml"),
}
# ssik's generated Python module of the same arm, where its wheel ships one (`ssik.prebuilt`): built from its
# own URDF, so it is timed on poses of its own FK; limits off and no +-2 pi copies (respect_limits=False,
# enumerate_windings=False), as ikgen's rows
SSIK = {"puma560": "unimation.puma560_ik", "ur5": "universal_robots.ur5_ik"}
THREADS = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
CHUNKS = 9

C_DRIVER = r"""
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "{name}_ik.h"
#ifndef BENCH_CLOCK
#define BENCH_CLOCK CLOCK_MONOTONIC
#endif
static double now(void) {{ struct timespec t; clock_gettime(BENCH_CLOCK, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }}
int main(int argc, char **argv) {{
    int m = atoi(argv[2]), reps = atoi(argv[3]);
    double *T = malloc(sizeof(double) * 16 * m);
    double q[{NAME}_IK_MAX_SOLUTIONS * {NAME}_IK_N_JOINTS];
    {name}_ik_options opt;
    FILE *f = fopen(argv[1], "rb");
    if (!f || fread(T, sizeof(double), 16 * (size_t)m, f) != 16 * (size_t)m) return 1;
    fclose(f);
    {name}_ik_default_options(&opt);
    opt.limits = 0;
    long total = 0;
    double *Q = malloc(sizeof(double) * {NAME}_IK_MAX_SOLUTIONS * {NAME}_IK_N_JOINTS * (size_t)m);
    int *counts = malloc(sizeof(int) * (size_t)m);
    for (int r = 0; r < reps; ++r) {{
        double t0 = now();
        if (argc > 4) {{  /* the vectorised batch (one thread: the driver is built without IKGEN_PTHREADS) */
            total += {name}_ik_solve_batch_simd(m, T, &opt, Q, counts, NULL);
        }} else {{
            for (int i = 0; i < m; ++i) total += {name}_ik_solve_ex(T + 16 * i, &opt, q, NULL);
        }}
        printf("%.6f\n", (now() - t0) / m * 1e6);
    }}
    fprintf(stderr, "%ld\n", total);
    free(T);
    free(Q);
    free(counts);
    return 0;
}}
"""


JS_DRIVER = r"""
const fs = require("fs");
const ik = require(process.argv[1]);
const buf = fs.readFileSync(process.argv[2]);
const all = new Float64Array(buf.buffer, buf.byteOffset, buf.length / 8);
const m = all.length / 16, chunks = Number(process.argv[3]);
const poses = [];
for (let i = 0; i < m; ++i) poses.push(Array.from(all.subarray(16 * i, 16 * i + 16)));
const opts = {limits: false};
let total = 0;
for (const T of poses) total += ik.solve(T, opts).length;  // warm-up: the JIT compiles the solver
const per = Math.ceil(m / chunks);
const times = [];
for (let c = 0; c < chunks; ++c) {
    const part = poses.slice(c * per, (c + 1) * per);
    const t0 = process.hrtime.bigint();
    for (const T of part) ik.solve(T, opts);
    times.push(Number(process.hrtime.bigint() - t0) / 1e3 / Math.max(1, part.length));
}
process.stdout.write(JSON.stringify({times, total}));
"""


CLOCK = {"wall": time.perf_counter, "cpu": time.thread_time, "process": time.process_time}
SINGLE_CLOCK = "wall"  # the clock of the single-thread rows (--clock)


def median_us(fn, items, chunks=CHUNKS, clock=None) -> float:
    """Median over chunks of the mean time per item [us], by the single-thread rows' clock unless given."""
    now = CLOCK[clock or SINGLE_CLOCK]
    parts = np.array_split(np.arange(len(items)), chunks)
    times = []
    for idx in parts:
        t0 = now()
        fn(idx)
        times.append((now() - t0) / max(1, len(idx)) * 1e6)
    return float(np.median(times))


def paired_ratio(fa, fb, items, chunks=CHUNKS, clock=None) -> float:
    """Median over chunks of (time of fb) / (time of fa) [-], the two timed alternately on each chunk (a, b, a,
    b, ...): a slow period of the shared machine then slows both sides of a pair, which separate medians of
    the two over different minutes do not guarantee."""
    now = CLOCK[clock or SINGLE_CLOCK]
    ratios = []
    for idx in np.array_split(np.arange(len(items)), chunks):
        times = []
        for f in (fa, fb):
            t0 = now()
            f(idx)
            times.append(now() - t0)
        ratios.append(times[1] / max(times[0], 1e-12))
    return float(np.median(ratios))


def dh_arrays(robot, values):
    import sympy as sp

    subs = {sp.Symbol(k, real=True): v for k, v in values.items()}
    alpha = np.array([float(sp.N(j.alpha.subs(subs))) for j in robot.joints])
    a = np.array([float(sp.N(j.a.subs(subs))) for j in robot.joints])
    d = np.array([float(sp.N(j.d.subs(subs))) for j in robot.joints])
    theta = np.array([float(sp.N(j.theta.subs(subs))) for j in robot.joints])
    return alpha, a, d, theta


def bench_robot(key: str, path: str, n: int, rows: list[dict]) -> None:
    robot = load_robot(path)
    t0 = time.perf_counter()
    plan = build_plan(robot)
    derive_s = time.perf_counter() - t0
    tmp = tempfile.mkdtemp(prefix="ikgen_bench_")
    write_outputs(outputs(plan, ("python", "c", "js")), tmp)
    module = load_module(os.path.join(tmp, f"{robot.name}_ik.py"), f"bench_{robot.name}")
    values = {p.name: float(p.value) for p in robot.parameters if p.value is not None}
    fk = NumericFK(robot, values)
    rng = np.random.default_rng(0)
    qs = rng.uniform(-np.pi, np.pi, size=(n, robot.n))
    Ts = np.array([fk(q) for q in qs])
    row = {"robot": key, "derive_s": derive_s}

    # generated Python
    counts = np.zeros(n, dtype=int)

    def py_single(idx):
        for i in idx:
            module.solve(Ts[i], limits=False)

    row["py_us"] = median_us(py_single, Ts)
    for i in range(n):
        counts[i] = len(module.solve(Ts[i], limits=False))
    row["py_sols"] = counts.mean()
    wrong = 0
    for i in range(0, n, max(1, n // 500)):
        for s in module.solve(Ts[i], limits=False):
            wrong += np.abs(fk(s) - Ts[i]).max() > 1e-6
    row["py_wrong_sampled"] = wrong
    row["py_batch_us"] = median_us(lambda idx: module.solve_batch(Ts[idx], limits=False), Ts)

    # generated C
    try:
        from ikgen.native import load

        lib = load(os.path.join(tmp, robot.name))
        row["c_flags"] = " ".join(lib.cflags) + f" ({lib.threads})"
        row["c_binding_us"] = median_us(lambda idx: lib.solve_batch(Ts[idx], limits=False, simd=False), Ts, clock="wall")
        one = load(os.path.join(tmp, robot.name), threads=False)
        row["c_binding1_us"] = median_us(lambda idx: one.solve_batch(Ts[idx], limits=False, simd=False), Ts)
        row["c_simd_lanes"] = lib.simd
        if lib.simd:
            row["c_simd_us"] = median_us(lambda idx: lib.solve_batch(Ts[idx], limits=False, simd=True), Ts, clock="wall")
            row["c_simd1_us"] = median_us(lambda idx: one.solve_batch(Ts[idx], limits=False, simd=True), Ts)
        posefile = os.path.join(tmp, "poses.bin")
        Ts.astype(np.float64).tofile(posefile)
        drv = os.path.join(tmp, "bench_main.c")
        with open(drv, "w") as fh:
            fh.write(C_DRIVER.format(name=robot.name, NAME=robot.name.upper()))
        tuned = [f for f in one.cflags if f not in ("-shared", "-fPIC")]
        clock = ["-DBENCH_CLOCK=CLOCK_THREAD_CPUTIME_ID"] if SINGLE_CLOCK == "cpu" else []
        for key, flags in (("c_loop_us", tuned + clock), ("c_loop_o2_us", ["-std=c99", "-O2"] + clock)):
            exe = os.path.join(tmp, "bench_main")
            subprocess.run(["cc", *flags, "-o", exe, drv, os.path.join(tmp, f"{robot.name}_ik.c"), "-lm"], check=True)
            out = subprocess.run([exe, posefile, str(n), str(CHUNKS)], capture_output=True, text=True, check=True)
            row[key] = float(np.median([float(x) for x in out.stdout.split()]))
            if key == "c_loop_us" and lib.simd:
                out = subprocess.run([exe, posefile, str(n), str(CHUNKS), "simd"], capture_output=True, text=True,
                                     check=True)
                row["c_loop_simd_us"] = float(np.median([float(x) for x in out.stdout.split()]))
    except Exception as exc:  # noqa: BLE001 - report, don't hide
        row["c_error"] = f"{type(exc).__name__}: {exc}"

    # generated JavaScript under node (limits off, as the Python row)
    try:
        import json

        posefile = os.path.join(tmp, "poses_js.bin")
        Ts.astype(np.float64).tofile(posefile)
        out = subprocess.run(["node", "-e", JS_DRIVER, os.path.join(tmp, f"{robot.name}_ik.js"), posefile, str(CHUNKS)],
                             capture_output=True, text=True, check=True)
        res = json.loads(out.stdout)
        row["js_us"] = float(np.median(res["times"]))
        row["js_sols"] = res["total"] / n
    except Exception as exc:  # noqa: BLE001 - report, don't hide
        row["js_error"] = f"{type(exc).__name__}: {exc}"

    # EAIK on the same poses (standard DH, no base/tool; with theta offsets it solves the same pose for
    # the DH angles theta + q, at the same cost)
    try:
        from eaik.IK_DH import DhRobot

        alpha, a, d, theta = dh_arrays(robot, values)
        if robot.convention != "standard" or robot.base is not None or robot.tool is not None:
            raise ValueError("EAIK needs standard DH without base or tool")
        bot = DhRobot(alpha, a, d)
        ecount = np.zeros(n, dtype=int)

        def eaik_single(idx):
            for i in idx:
                bot.IK(Ts[i])

        row["eaik_us"] = median_us(eaik_single, Ts)
        for i in range(n):  # counted outside the timing
            ecount[i] = int(np.sum(~np.asarray(bot.IK(Ts[i]).is_LS, dtype=bool)))
        row["eaik_sols"] = ecount.mean()
        row["eaik_batch_us"] = median_us(lambda idx: bot.IK_batched(list(Ts[idx]), num_worker_threads=THREADS), Ts,
                                         clock="wall")
        row["eaik_batch1_us"] = median_us(lambda idx: bot.IK_batched(list(Ts[idx]), num_worker_threads=1), Ts,
                                          clock="process" if SINGLE_CLOCK == "cpu" else "wall")
        # the same comparison with ikgen's and EAIK's chunks interleaved (paired_ratio). Not for the batches: a
        # batch chunk of ikgen's takes ~0.2 ms, so it pays for what the other's run leaves behind (EAIK's worker
        # threads still spinning on the cores, or, after a pause, cold caches and a waking core), which measured
        # ratios of 4-9x where the separate medians give 12-33x
        row["py_per_eaik"] = paired_ratio(eaik_single, py_single, Ts, chunks=50)  # (a stable median: 3 runs within 3 %)
    except Exception as exc:  # noqa: BLE001
        row["eaik_error"] = f"{type(exc).__name__}: {exc}"

    if row["robot"] in SSIK:  # (not `key`: the C rows reuse that name)
        try:
            import importlib

            smod = importlib.import_module(f"ssik.prebuilt.{SSIK[row['robot']]}")
            sq = np.random.default_rng(0).uniform(-np.pi, np.pi, size=(n, smod.DOF))
            sTs = [np.asarray(smod.fk(q), dtype=float) for q in sq]

            def ssik_single(idx):
                for i in idx:
                    smod.solve(sTs[i], respect_limits=False, enumerate_windings=False)

            row["ssik_us"] = median_us(ssik_single, sTs)
            row["ssik_sols"] = float(np.mean([len(smod.solve(sTs[i], respect_limits=False, enumerate_windings=False))
                                              for i in range(0, n, max(1, n // 500))]))
        except Exception as exc:  # noqa: BLE001
            row["ssik_error"] = f"{type(exc).__name__}: {exc}"
    rows.append(row)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=10000)
    ap.add_argument("--robots", default=",".join(ROBOTS))
    ap.add_argument("--clock", choices=("wall", "cpu"), default="wall",
                    help="clock of the single-thread rows (the threaded batches: always wall)")
    args = ap.parse_args()
    global SINGLE_CLOCK
    SINGLE_CLOCK = args.clock
    rows: list[dict] = []
    for key in args.robots.split(","):
        print(f"... {key}", file=sys.stderr, flush=True)
        bench_robot(key, ROBOTS[key], args.n, rows)
    cols = [("robot", "robot", "{}"), ("derive_s", "derive [s]", "{:.2f}"), ("c_loop_us", "C loop", "{:.3f}"),
            ("c_loop_o2_us", "C loop -O2", "{:.3f}"), ("c_loop_simd_us", "C SIMD loop", "{:.3f}"),
            ("c_binding_us", f"C batch ({THREADS} threads)", "{:.3f}"),
            ("c_binding1_us", "C batch (1 thread)", "{:.3f}"), ("c_simd_us", f"C SIMD batch ({THREADS} threads)", "{:.3f}"),
            ("c_simd1_us", "C SIMD batch (1 thread)", "{:.3f}"), ("py_us", "Python", "{:.1f}"),
            ("py_batch_us", "Python batch", "{:.1f}"), ("js_us", "JS (node)", "{:.2f}"), ("eaik_us", "EAIK", "{:.2f}"),
            ("eaik_batch_us", f"EAIK batch ({THREADS} threads)", "{:.2f}"), ("eaik_batch1_us", "EAIK batch (1 thread)", "{:.2f}"),
            ("py_sols", "sols/pose", "{:.2f}"), ("js_sols", "JS sols", "{:.2f}"),
            ("eaik_sols", "EAIK sols", "{:.2f}"), ("ssik_us", "ssik (prebuilt)", "{:.1f}"),
            ("ssik_sols", "ssik sols", "{:.2f}"), ("py_wrong_sampled", "wrong", "{}")]
    print(f"µs per pose, {args.n} random poses (q uniform in (-pi, pi)), limits off; median of {CHUNKS} chunks; "
          f"single-thread rows by the {args.clock} clock, threaded batches by the wall clock")
    print("| " + " | ".join(c[1] for c in cols) + " |")
    print("|" + "---|" * len(cols))
    for r in rows:
        print("| " + " | ".join(c[2].format(r[c[0]]) if c[0] in r else "–" for c in cols) + " |")
    print()
    print("Ratios (EAIK time / ikgen time, higher is faster for ikgen; and the JavaScript against Python and C):")
    for r in rows:
        if "eaik_us" in r:
            parts = [f"{label} {r['eaik_us'] / r[k]:.1f}x" for k, label in
                     (("c_loop_us", "C loop"), ("c_loop_o2_us", "C loop -O2"), ("c_loop_simd_us", "C SIMD loop"),
                      ("py_us", "Python")) if k in r]
            # one clock per ratio: the threaded batches by the wall clock, the one-thread ones by --clock
            parts += [f"{label} {r[e] / r[k]:.1f}x" for k, e, label in
                      (("c_binding_us", "eaik_batch_us", f"C batch against EAIK batch ({THREADS} threads each)"),
                       ("c_simd_us", "eaik_batch_us", f"C SIMD batch against EAIK batch ({THREADS} threads each)"),
                       ("c_binding1_us", "eaik_batch1_us", "C batch against EAIK batch (1 thread each)"),
                       ("c_simd1_us", "eaik_batch1_us", "C SIMD batch against EAIK batch (1 thread each)"),
                       ("c_simd1_us", "eaik_batch_us", f"C SIMD batch 1 thread against EAIK batch {THREADS} threads"))
                      if k in r and e in r and (k != "c_simd1_us" or e != "eaik_batch_us" or SINGLE_CLOCK == "wall")]
            print(f"  {r['robot']}: " + ", ".join(parts) + f"; Python takes {r['py_us'] / r['eaik_us']:.1f}x EAIK's time per call")
        if "py_per_eaik" in r:
            print(f"  {r['robot']}: interleaved chunks (median of the pairs' ratios): Python takes "
                  f"{r['py_per_eaik']:.2f}x EAIK's time per call")
        if "ssik_us" in r:
            print(f"  {r['robot']}: ssik's prebuilt module takes {r['ssik_us'] / r['py_us']:.1f}x the generated Python's time per call")
        if "js_us" in r:
            parts = [f"{r['py_us'] / r['js_us']:.1f}x faster than Python"]
            if "c_loop_us" in r:
                parts.append(f"{r['js_us'] / r['c_loop_us']:.1f}x slower than the C loop")
            print(f"  {r['robot']}: JS (node) " + ", ".join(parts))
        if "c_simd1_us" in r:
            print(f"  {r['robot']}: the vectorised kernel ({r['c_simd_lanes']} lanes) against the pose-by-pose batch: "
                  f"{r['c_binding1_us'] / r['c_simd1_us']:.1f}x in one thread, {r['c_binding_us'] / r['c_simd_us']:.1f}x "
                  f"on {THREADS} threads; C loop {r['c_loop_us'] / r['c_loop_simd_us']:.1f}x")
        if "c_flags" in r:
            print(f"  {r['robot']}: C built with {r['c_flags']}")
        for k in ("c_error", "js_error", "eaik_error", "ssik_error"):
            if k in r:
                print(f"  {r['robot']}: {k}: {r[k]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
