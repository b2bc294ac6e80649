"""Benchmark of the general 6R path: ikgen's generated C, Python and JavaScript against ssik's prebuilt general-6R
solvers, on the same arms and poses.

    python benchmarks/bench_general6r.py [--n 1000] [--ssik xarm6,jaco2,...] [--arms jaco,mico,...] [--time-limit 600]

For every ssik module whose solver is general 6R (pip install ssik; `ssik.prebuilt.<vendor>.<arm>_ik`), the arm
is rebuilt as an ikgen robot from the module's DH table and base/tool frames, and its FK is compared with ssik's
on random configurations before anything is timed (a mismatch skips the arm and says so). Then, for n
configurations sampled within ssik's joint limits, every solver gets the same poses (built by ikgen's
independent numpy FK) and reports:
  - derivation time of ikgen [s],
  - microseconds per pose, all solutions (medians over 9 chunks):
      the generated C in a C loop (<name>_ik_solve per pose, cc -O2),
      the generated C through ikgen.load (solve_batch, one call per chunk),
      the generated Python (solve per pose), ssik (solve per pose, its Python API),
      the generated JavaScript under node (solve(T, {limits: false}) per pose after one untimed warm-up pass, as
      bench.py times it);
  - solutions per pose, recall (the sampled configuration is among the solutions) and wrong solutions (FK misses
    the pose by more than 1e-6, judged by the same independent FK),
and the speed ratios ssik / C (and Python / JS). ikgen's test arms without an ssik counterpart are measured alone (--arms).
The machine is shared and noisy: read the ratios of one run, not the absolute numbers.
"""

from __future__ import annotations

import argparse
import importlib
import os
import json
import subprocess
import sys
import tempfile
import time

import numpy as np
import sympy as sp

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "src"))

from ikgen.codegen.js_backend import emit_js  # noqa: E402
from ikgen.errors import IkgenError  # noqa: E402
from ikgen.kinematics import NumericFK  # noqa: E402
from ikgen.native import load as load_native  # noqa: E402
from ikgen.pipeline import build_plan, outputs, sample_params  # noqa: E402
from ikgen.robot import Joint, Robot, load_robot  # noqa: E402
from ikgen.verify import POSE_TOL, angle_diff, load_module, pose_errors  # noqa: E402

SSIK = {"xarm6": "ufactory.xarm6_ik", "jaco2": "kinova.jaco2_ik", "gen3_lite": "kinova.gen3_lite_ik",
        "crx10ia": "fanuc.crx10ia_ik", "piper": "agilex.piper_ik", "m0609": "doosan.m0609_ik",
        "hc10": "yaskawa.hc10_ik", "xmatecr7": "rokae.xmatecr7_ik"}
ARMS = ("jaco", "mico", "kinova_lite", "kawasaki_rs05l", "armrobo", "painter60", "xarm6", "crx10ia",
        "random6r_std", "random6r_mod")
CHUNKS = 9
RECALL_TOL = 1e-5


def _exact(x: float) -> sp.Expr:
    return sp.Rational(repr(float(x)))


def robot_from_ssik(name: str, mod) -> Robot:
    """The ssik module's arm as an ikgen robot: standard DH rows, base = T_PRE, tool = T_POST, its limits."""
    lim = [None if x is None else (float(x[0]), float(x[1])) for x in mod._JOINT_LIMITS]
    joints = tuple(Joint(i + 1, "revolute", _exact(a), _exact(al), _exact(d), _exact(th), lim[i])
                   for i, (a, al, d, th) in enumerate(zip(mod._DH_A, mod._DH_ALPHA, mod._DH_D, mod._DH_THETA_OFFSET)))
    frame = lambda M: tuple(tuple(float(v) for v in row) for row in np.asarray(M, dtype=float))  # noqa: E731
    return Robot(f"ssik_{name}", "standard", (), joints, frame(mod._T_PRE), frame(mod._T_POST), f"ssik:{name}")


C_DRIVER = r"""
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "{name}_ik.h"
static double now(void) {{ struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }}
int main(int argc, char **argv) {{
    int m = atoi(argv[2]), chunks = atoi(argv[3]), c, i;
    double *T = malloc(sizeof(double) * 16 * m);
    double q[{NAME}_IK_MAX_SOLUTIONS * {NAME}_IK_N_JOINTS];
    long total = 0;
    FILE *f = fopen(argv[1], "rb");
    if (argc != 4 || !f || fread(T, sizeof(double), 16 * (size_t)m, f) != 16 * (size_t)m) return 1;
    fclose(f);
    for (c = 0; c < chunks; ++c) {{  /* chunk c: the poses c, c + chunks, ... */
        double t0 = now();
        int k = 0;
        for (i = c; i < m; i += chunks, ++k) total += {name}_ik_solve(T + 16 * i, q);
        printf("%.6f\n", (now() - t0) / k * 1e6);
    }}
    fprintf(stderr, "%ld\n", total);
    free(T);
    return 0;
}}
"""


def _solvers(plan, tmp: str):
    """(the generated Python module, the generated C loaded by ikgen.load, its directory)."""
    out = os.path.join(tmp, plan.robot.name)
    os.makedirs(out, exist_ok=True)
    for fname, text in outputs(plan, langs=("python", "c")).items():
        with open(os.path.join(out, fname), "w", encoding="utf-8") as fh:
            fh.write(text)
    module = load_module(os.path.join(out, f"{plan.robot.name}_ik.py"), f"bench_{plan.robot.name}_ik")
    return module, load_native(out), out


def _c_loop_us(out: str, name: str, Ts) -> float:
    """Median over chunks of the generated C's time per pose [us], in a C loop (cc -O2)."""
    posefile = os.path.join(out, "poses.bin")
    np.ascontiguousarray(Ts, dtype=np.float64).tofile(posefile)
    drv = os.path.join(out, "bench_main.c")
    with open(drv, "w", encoding="utf-8") as fh:
        fh.write(C_DRIVER.format(name=name, NAME=name.upper()))
    exe = os.path.join(out, "bench_main")
    subprocess.run(["cc", "-std=c99", "-O2", "-o", exe, drv, os.path.join(out, f"{name}_ik.c"), "-lm"], check=True)
    res = subprocess.run([exe, posefile, str(len(Ts)), str(CHUNKS)], capture_output=True, text=True, check=True)
    return float(np.median([float(x) for x in res.stdout.split()]))


JS_DRIVER = r"""
const fs = require("fs");
const ik = require(process.argv[1]);
const buf = fs.readFileSync(process.argv[2]);
const all = new Float64Array(buf.buffer, buf.byteOffset, buf.length / 8);
const m = all.length / 16, chunks = Number(process.argv[3]);
const poses = [];
for (let i = 0; i < m; ++i) poses.push(Array.from(all.subarray(16 * i, 16 * i + 16)));
const opts = {limits: false};
const sols = poses.map((T) => ik.solve(T, opts));  // warm-up: the JIT compiles the solver; scored in Python
const per = Math.ceil(m / chunks);
const times = [];
for (let c = 0; c < chunks; ++c) {
    const part = poses.slice(c * per, (c + 1) * per);
    const t0 = process.hrtime.bigint();
    for (const T of part) ik.solve(T, opts);
    times.push(Number(process.hrtime.bigint() - t0) / 1e3 / Math.max(1, part.length));
}
process.stdout.write(JSON.stringify({times, sols}));
"""


def _js(plan, out: str, Ts) -> tuple[float, list]:
    """The generated JavaScript under node on the poses: (median us per pose, the solutions of each pose)."""
    path = os.path.join(out, f"{plan.robot.name}_ik.js")
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(emit_js(plan))
    posefile = os.path.join(out, "js_poses.bin")
    np.asarray(Ts, dtype=np.float64).tofile(posefile)
    res = subprocess.run(["node", "-e", JS_DRIVER, path, posefile, str(CHUNKS)], capture_output=True, text=True,
                         check=True)
    got = json.loads(res.stdout)
    return float(np.median(got["times"])), [np.array(s, dtype=float).reshape(-1, 6) for s in got["sols"]]


def _replay(sols):
    """A solve() that returns the given solutions, pose after pose (for scoring node's answers)."""
    it = iter(sols)
    return lambda T: next(it)


def _derive(robot, time_limit: float):
    """(plan or None, derivation time [s], the error message when the derivation failed)."""
    t0 = time.perf_counter()
    try:
        plan = build_plan(robot, time_limit=time_limit)
    except IkgenError as exc:
        return None, time.perf_counter() - t0, str(exc)
    return plan, time.perf_counter() - t0, ""


def _batch_us(native, Ts, **kw) -> float:
    """Median over chunks of the time per pose [us] of one solve_batch call per chunk."""
    out = []
    for idx in np.array_split(np.arange(len(Ts)), CHUNKS):
        t0 = time.perf_counter()
        native.solve_batch(np.asarray(Ts)[idx], **kw)
        out.append((time.perf_counter() - t0) / max(len(idx), 1) * 1e6)
    return float(np.median(out))


def _time_per_pose(fn, Ts) -> float:
    """Median over chunks of the mean time of fn(T) [us]."""
    chunks = np.array_split(np.arange(len(Ts)), CHUNKS)
    out = []
    for idx in chunks:
        t0 = time.perf_counter()
        for i in idx:
            fn(Ts[i])
        out.append((time.perf_counter() - t0) / max(len(idx), 1) * 1e6)
    return float(np.median(out))


def _score(robot, fk, scale, qs, Ts, solve) -> dict:
    recalled = wrong = total = 0
    most = 0
    for q, T in zip(qs, Ts):
        Q = solve(T)
        total += len(Q)
        most = max(most, len(Q))
        found = False
        for s in Q:
            pe, re_ = pose_errors(fk(s), T, scale)
            if pe > POSE_TOL or re_ > POSE_TOL:
                wrong += 1
            elif np.abs(angle_diff(robot, s, q)).max() < RECALL_TOL:
                found = True
        recalled += found
    return dict(recall=recalled / len(qs), wrong=wrong, mean=total / len(qs), most=most)


def _sample(robot, rng, n):
    qs = []
    for _ in range(n):
        q = []
        for j in robot.joints:
            lo, hi = j.limits if j.limits is not None else ((-np.pi, np.pi) if j.revolute else (0.05, 0.5))
            if j.revolute:
                lo, hi = max(lo, -np.pi), min(hi, np.pi)
            q.append(rng.uniform(lo, hi))
        qs.append(np.array(q))
    return qs


def bench_ssik(names, n: int, rng, tmp: str, time_limit: float = 600.0) -> list[str]:
    rows = []
    for name in names:
        try:
            mod = importlib.import_module(f"ssik.prebuilt.{SSIK[name]}")
        except ImportError as exc:
            rows.append(f"| {name} | ssik not importable ({exc}) |")
            continue
        robot = robot_from_ssik(name, mod)
        fk = NumericFK(robot, {})
        probe = [np.random.default_rng(k).uniform(-2, 2, 6) for k in range(20)]
        mismatch = max(float(np.abs(fk(q) - np.asarray(mod.fk(q))).max()) for q in probe)
        if mismatch > 1e-9:
            rows.append(f"| {name} | FK differs from ssik's by {mismatch:.1e}: not compared |")
            continue
        plan, derive_s, why = _derive(robot, time_limit)
        if plan is None:
            rows.append(f"| {name} | not derived ({why}) |")
            print(rows[-1], flush=True)
            continue
        module, native, out = _solvers(plan, tmp)
        scale = float(module._LENGTH_SCALE)
        qs = _sample(robot, rng, n)
        Ts = [fk(q) for q in qs]
        c = _score(robot, fk, scale, qs, Ts, native.solve)
        py = _score(robot, fk, scale, qs, Ts, module.solve)
        c_us = _c_loop_us(out, plan.robot.name, Ts)
        batch_us = _batch_us(native, Ts)
        py_us = _time_per_pose(module.solve, Ts)
        ss_solve = lambda T: np.array([s.q for s in mod.solve(T)]).reshape(-1, 6)  # noqa: E731
        ss = _score(robot, fk, scale, qs, Ts, ss_solve)
        ss_us = _time_per_pose(mod.solve, Ts)
        js_us, js_sols = _js(plan, out, Ts)
        js = _score(robot, fk, scale, qs, Ts, _replay(js_sols))
        rows.append(f"| {name} | {'general' if plan.general else 'closed form'} | {derive_s:.1f} | {c_us:.1f} | "
                    f"{batch_us:.1f} | {py_us:.0f} | {js_us:.0f} | {ss_us:.0f} | {ss_us / c_us:.0f} | "
                    f"{ss_us / batch_us:.0f} | {c['mean']:.2f} / {ss['mean']:.2f} | {c['most']} / {ss['most']} | "
                    f"{c['recall']:.4f} / {py['recall']:.4f} / {js['recall']:.4f} / {ss['recall']:.4f} | "
                    f"{c['wrong']} / {py['wrong']} / {js['wrong']} / {ss['wrong']} |")
        print(rows[-1], flush=True)
    return rows


def bench_arms(names, n: int, rng, tmp: str, time_limit: float = 600.0) -> list[str]:
    rows = []
    for name in names:
        robot = load_robot(os.path.join(ROOT, "tests", "arms", f"{name}.yaml"))
        plan, derive_s, why = _derive(robot, time_limit)
        if plan is None:
            rows.append(f"| {name} | not derived ({why}) |")
            print(rows[-1], flush=True)
            continue
        module, native, out = _solvers(plan, tmp)
        params = sample_params(plan)
        fk = NumericFK(robot, {**{p.name: float(p.value) for p in robot.parameters if p.value is not None}, **params})
        scale = float(module._LENGTH_SCALE)
        qs = _sample(robot, rng, n)
        Ts = [fk(q) for q in qs]
        c = _score(robot, fk, scale, qs, Ts, lambda T: native.solve(T, limits=False))
        c_us = _c_loop_us(out, plan.robot.name, Ts) if not robot.free_parameters and not any(
            j.limits for j in robot.joints) else float("nan")  # (the C loop calls solve: limits on, no parameters)
        batch_us = _batch_us(native, Ts, limits=False)
        us = _time_per_pose(lambda T: module.solve(T, limits=False), Ts)
        js_us, js_sols = _js(plan, out, Ts)
        js = _score(robot, fk, scale, qs, Ts, _replay(js_sols))
        arr = plan.steps[0].elimination.arrangement if plan.general else None
        how = (f"e={arr.eliminated}{'r' if arr.reverse else ''}, u={arr.univariate}" if arr else "closed form")
        rows.append(f"| {name} | {how} | {derive_s:.1f} | {c_us:.1f} | {batch_us:.1f} | {us:.0f} | {js_us:.0f} | "
                    f"{us / js_us:.1f} | {c['mean']:.2f} / {js['mean']:.2f} | {c['most']} | "
                    f"{c['recall']:.4f} / {js['recall']:.4f} | {c['wrong']} / {js['wrong']} |")
        print(rows[-1], flush=True)
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1000, help="configurations per arm")
    ap.add_argument("--ssik", default=",".join(SSIK), help="ssik arms to compare (comma separated; '' for none)")
    ap.add_argument("--arms", default=",".join(ARMS), help="ikgen test arms to measure alone ('' for none)")
    ap.add_argument("--time-limit", type=float, default=600.0,
                    help="derivation time limit per arm [s] (a loaded machine needs more than ikgen's default 120)")
    args = ap.parse_args(argv)
    rng = np.random.default_rng(2026)
    with tempfile.TemporaryDirectory() as tmp:
        sys.path.insert(0, tmp)
        if args.ssik:
            print("| arm (ssik module) | ikgen plan | derivation [s] | C loop [us/pose] | C solve_batch [us/pose] | "
                  "Python [us/pose] | JS (node) [us/pose] | ssik [us/pose] | ssik / C loop | ssik / C batch | "
                  "solutions/pose C / ssik | max C / ssik | recall C / Python / JS / ssik | wrong C / Python / JS / ssik |")
            print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
            bench_ssik([s for s in args.ssik.split(",") if s], args.n, rng, tmp, args.time_limit)
            print()
        if args.arms:
            print("| test arm | arrangement | derivation [s] | C loop [us/pose] | C solve_batch [us/pose] | Python [us/pose] | "
                  "JS (node) [us/pose] | Python / JS | solutions/pose C / JS | max | recall C / JS | wrong C / JS |")
            print("|---|---|---|---|---|---|---|---|---|---|---|---|")
            bench_arms([s for s in args.arms.split(",") if s], args.n, rng, tmp, args.time_limit)
    return 0


if __name__ == "__main__":
    sys.exit(main())
