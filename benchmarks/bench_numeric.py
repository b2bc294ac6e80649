"""Benchmark: ikgen's generated solve_numeric (Newton-Raphson) against the Robotics Toolbox's C++ ik_NR / ik_LM.

    python benchmarks/bench_numeric.py [--n 2000] [--robots puma560,ur5,kr5,jaco]

Same poses and initial guesses for every solver (poses of q sampled within the joint limits):
  - near: from q0 = q* + uniform(-0.05, 0.05) per joint, one start (ikgen restarts=0, RTB slimit=1);
  - restart: from no guess, with restarts (ikgen: its splitmix64 starts, seed = pose index; RTB: its own
    random starts, slimit=100).
Reported per solver: success rate, convergence to q* (near mode; also among the poses whose q* is
isolated: no other root within 2 x 0.05 of it, roots from the closed form or, for an arm without one, the
multi-start solve()), mean iterations (Newton steps over all starts), median microseconds per solve (9 chunks), invalid answers (a success whose pose misses by more
than 1e-9 relative, or outside the joint limits), and ratios RTB time / ikgen time from the same run.

RTB's robots are built as an ETS from ikgen's DH rows (its C++ solvers reject joints with offsets, so a
theta offset becomes a constant Rz); its FK is checked against ikgen's before timing. RTB stops when
E = e^T e / 2 < tol; tol = 1e-24 matches ikgen's 1e-12 task error (RTB's default 1e-6 stops at ~1e-3 m).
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

from ikgen.errors import DerivationError  # noqa: E402
from ikgen.numeric import numeric_plan  # noqa: E402
from ikgen.pipeline import build_plan, outputs, write_outputs  # noqa: E402
from ikgen.robot import load_robot  # noqa: E402
from ikgen.verify import angle_diff, load_module, sample_q  # noqa: E402

ROBOTS = {
    "puma560": os.path.join(ROOT, "examples", "puma560.yaml"),
    "ur5": os.path.join(ROOT, "examples", "ur5.yaml"),
    "kr5": os.path.join(ROOT, "tests", "arms", "kr5.yaml"),
    "jaco": os.path.join(ROOT, "tests", "arms", "jaco.yaml"),
}
CHUNKS = 9
NOISE = 0.05
RTB_TOL = 1e-24

C_DRIVER = r"""
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "{name}_ik.h"
static double now(void) {{ struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }}
int main(int argc, char **argv) {{
    int m = atoi(argv[3]), near = atoi(argv[4]), chunks = atoi(argv[5]);
    double *T = malloc(sizeof(double) * 16 * m), *Q0 = malloc(sizeof(double) * {NAME}_IK_N_JOINTS * m);
    double *Q = malloc(sizeof(double) * {NAME}_IK_N_JOINTS * m);
    int *ok = malloc(sizeof(int) * m), *it = malloc(sizeof(int) * m);
    FILE *f = fopen(argv[1], "rb");
    if (!f || fread(T, sizeof(double), 16 * (size_t)m, f) != 16 * (size_t)m) return 1;
    if (fread(Q0, sizeof(double), {NAME}_IK_N_JOINTS * (size_t)m, f) != {NAME}_IK_N_JOINTS * (size_t)m) return 1;
    fclose(f);
    for (int c = 0; c < chunks; ++c) {{
        int lo = m * c / chunks, hi = m * (c + 1) / chunks;
        double t0 = now();
        for (int i = lo; i < hi; ++i) {{
            {name}_ik_numeric_options opt;
            {name}_ik_default_numeric_options(&opt);
            opt.seed = (uint64_t)i;
            if (near) opt.restarts = 0;
            ok[i] = {name}_ik_solve_numeric_ex(T + 16 * i, near ? Q0 + {NAME}_IK_N_JOINTS * i : NULL, &opt,
                                               Q + {NAME}_IK_N_JOINTS * i, &it[i]);
        }}
        printf("%.6f\n", (now() - t0) / (hi - lo > 0 ? hi - lo : 1) * 1e6);
    }}
    f = fopen(argv[2], "wb");
    fwrite(Q, sizeof(double), {NAME}_IK_N_JOINTS * (size_t)m, f);
    fwrite(ok, sizeof(int), (size_t)m, f);
    fwrite(it, sizeof(int), (size_t)m, f);
    fclose(f);
    return 0;
}}
"""


def _chunk_median(dts: list[float]) -> float:
    return float(np.median([np.mean(c) for c in np.array_split(np.array(dts), CHUNKS)])) * 1e6


def rtb_ets(robot):
    """The arm as a Robotics Toolbox ETS: standard A = Rz(theta) Tz(d) Tx(a) Rx(alpha), modified
    A = Rx(alpha) Tx(a) Rz(theta) Tz(d), theta = offset + q (revolute), d = offset + q (prismatic)."""
    import sympy as sp
    from roboticstoolbox import ET, ETS

    values = {p.symbol: p.value for p in robot.parameters if p.value is not None}

    def num(e):
        return float(sp.N(e.xreplace(values)))

    items = [ET.SE3(np.array(robot.base))] if robot.base is not None else []
    for j in robot.joints:
        a, alpha, d, theta = num(j.a), num(j.alpha), num(j.d), num(j.theta)
        lim = np.array(j.limits) if j.limits is not None else None
        if robot.convention == "modified":
            items += [ET.Rx(alpha), ET.tx(a)]
        if j.revolute:
            items += [ET.Rz(theta), ET.Rz(qlim=lim) if lim is not None else ET.Rz(), ET.tz(d)]
        else:
            items += [ET.Rz(theta), ET.tz(d), ET.tz(qlim=lim) if lim is not None else ET.tz()]
        if robot.convention == "standard":
            items += [ET.tx(a), ET.Rx(alpha)]
    if robot.tool is not None:
        items.append(ET.SE3(np.array(robot.tool)))
    return ETS([e for e in items if e.isjoint or not np.allclose(e.A(), np.eye(4))])


def _valid(module, robot, q, T) -> bool:
    F = module.fk(q)
    pe = np.abs(F[:3, 3] - T[:3, 3]).max() / module._LENGTH_SCALE
    re = np.abs(F[:3, :3] - T[:3, :3]).max()
    inside = all(j.limits is None or j.limits[0] - 1e-9 <= v <= j.limits[1] + 1e-9 for v, j in zip(q, robot.joints))
    return pe <= 1e-9 and re <= 1e-9 and inside


def _record(rows, robot_key, mode, solver, module, robot, qs, Ts, isolated, results, dts):
    """results: (q or None, iterations) per pose; isolated: per pose, q* has no other root nearby."""
    n = len(Ts)
    ok = [r[0] is not None for r in results]
    invalid = sum(1 for (q, _), T in zip(results, Ts) if q is not None and not _valid(module, robot, q, T))
    star = [q is not None and np.abs(angle_diff(robot, q, qs_)).max() < 1e-6 for (q, _), qs_ in zip(results, qs)]
    its = [r[1] for r in results]
    near = mode == "near"
    rows.append(dict(robot=robot_key, mode=mode, solver=solver, success=sum(ok) / n,
                     to_star=sum(star) / n if near else None,
                     to_star_isolated=sum(s for s, i in zip(star, isolated) if i) / max(1, sum(isolated)) if near else None,
                     iters=float(np.mean(its)), us=_chunk_median(dts) if dts is not None else None, invalid=invalid))


def bench_robot(key: str, path: str, n: int, rows: list[dict]) -> None:
    robot = load_robot(path)
    try:
        plan = build_plan(robot)
    except DerivationError:
        plan = numeric_plan(robot)
    tmp = tempfile.mkdtemp(prefix="ikgen_bench_numeric_")
    write_outputs(outputs(plan, ("python", "c")), tmp)
    module = load_module(os.path.join(tmp, f"{robot.name}_ik.py"), f"bench_numeric_{robot.name}")
    rng = np.random.default_rng(0)
    L = module._LENGTH_SCALE
    scale = np.array([1.0 if j.revolute else L for j in robot.joints])
    qs = np.array([sample_q(robot, rng, L) for _ in range(n)])
    Ts = np.array([module.fk(q) for q in qs])
    q0s = qs + rng.uniform(-NOISE, NOISE, size=qs.shape) * scale
    from ikgen.native import load

    lib = load(os.path.join(tmp, robot.name))
    roots = lib if plan.numeric else module  # the multi-start solve() in C: Python's is 50x slower
    isolated = []
    for q, T in zip(qs, Ts):
        d = [np.abs(angle_diff(robot, r, q) / scale).max() for r in roots.solve(T, limits=False)]
        isolated.append(all(x <= 1e-6 or x > 2 * NOISE for x in d))

    for mode in ("near", "restart"):
        # generated Python
        res, dts = [], []
        for i in range(n):
            t0 = time.perf_counter()
            q, it, _ = module.solve_numeric_ex(Ts[i], q0s[i] if mode == "near" else None,
                                               restarts=0 if mode == "near" else module.NUMERIC_RESTARTS, seed=i)
            dts.append(time.perf_counter() - t0)
            res.append((q, it))
        _record(rows, key, mode, "ikgen Python", module, robot, qs, Ts, isolated, res, dts)

    # generated C: through ctypes, and in a C loop
    for mode in ("near", "restart"):
        res, dts = [], []
        for i in range(n):
            t0 = time.perf_counter()
            q, it = lib.solve_numeric_ex(Ts[i], q0s[i] if mode == "near" else None,
                                         restarts=0 if mode == "near" else None, seed=i)
            dts.append(time.perf_counter() - t0)
            res.append((q, it))
        _record(rows, key, mode, "ikgen C (ctypes)", module, robot, qs, Ts, isolated, res, dts)
    data = os.path.join(tmp, "cases.bin")
    with open(data, "wb") as fh:
        fh.write(np.ascontiguousarray(Ts, dtype=np.float64).tobytes())
        fh.write(np.ascontiguousarray(q0s, dtype=np.float64).tobytes())
    drv = os.path.join(tmp, "bench_numeric.c")
    with open(drv, "w") as fh:
        fh.write(C_DRIVER.format(name=robot.name, NAME=robot.name.upper()))
    exe = os.path.join(tmp, "bench_numeric")
    subprocess.run(["cc", "-std=c99", "-O2", "-o", exe, drv, os.path.join(tmp, f"{robot.name}_ik.c"), "-lm"], check=True)
    for mode in ("near", "restart"):
        outfile = os.path.join(tmp, "out.bin")
        out = subprocess.run([exe, data, outfile, str(n), "1" if mode == "near" else "0", str(CHUNKS)],
                             capture_output=True, text=True, check=True)
        raw = open(outfile, "rb").read()
        Q = np.frombuffer(raw[:8 * n * robot.n], dtype=np.float64).reshape(n, robot.n)
        ints = np.frombuffer(raw[8 * n * robot.n:], dtype=np.intc)
        res = [(Q[i] if ints[i] else None, int(ints[n + i])) for i in range(n)]
        _record(rows, key, mode, "ikgen C (C loop)", module, robot, qs, Ts, isolated, res, None)
        rows[-1]["us"] = float(np.median([float(x) for x in out.stdout.split()]))

    # Robotics Toolbox (C++), on the same poses and guesses
    try:
        ets = rtb_ets(robot)
        err = max(np.abs(ets.fkine(q).A - module.fk(q)).max() for q in qs[:50])
        if err > 1e-12:
            raise ValueError(f"RTB's FK differs from ikgen's by {err:.1e}")
        for name in ("ik_NR", "ik_LM"):
            fn = getattr(ets, name)
            for mode in ("near", "restart"):
                res, dts = [], []
                for i in range(n):
                    t0 = time.perf_counter()
                    sol = fn(Ts[i], q0=q0s[i], slimit=1, tol=RTB_TOL) if mode == "near" else fn(Ts[i], tol=RTB_TOL)
                    dts.append(time.perf_counter() - t0)
                    res.append((np.array(sol.q) if sol.success else None, int(sol.iterations)))
                _record(rows, key, mode, f"RTB {name}", module, robot, qs, Ts, isolated, res, dts)
    except Exception as exc:  # noqa: BLE001 - report, don't hide
        print(f"  {key}: Robotics Toolbox: {type(exc).__name__}: {exc}", file=sys.stderr)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=2000)
    ap.add_argument("--robots", default=",".join(ROBOTS))
    args = ap.parse_args()
    rows: list[dict] = []
    for key in args.robots.split(","):
        print(f"... {key}", file=sys.stderr, flush=True)
        bench_robot(key, ROBOTS[key], args.n, rows)
    print(f"{args.n} poses per robot (q within the joint limits); near: q0 = q* + U(-{NOISE}, {NOISE}), one start; "
          f"restart: no guess. µs: median of {CHUNKS} chunks. RTB tol {RTB_TOL:g} (E = |e|^2 / 2).")
    print("| robot | mode | solver | success | to q* | to q* (isolated) | iterations | µs per solve | invalid |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        star = f"{100 * r['to_star']:.2f} %" if r["to_star"] is not None else "–"
        iso = f"{100 * r['to_star_isolated']:.2f} %" if r["to_star_isolated"] is not None else "–"
        print(f"| {r['robot']} | {r['mode']} | {r['solver']} | {100 * r['success']:.2f} % | {star} | {iso} | "
              f"{r['iters']:.1f} | {r['us']:.1f} | {r['invalid']} |")
    print()
    print("Ratios (RTB time / ikgen time, higher is faster for ikgen):")
    for key in dict.fromkeys(r["robot"] for r in rows):
        for mode in ("near", "restart"):
            mine = {r["solver"]: r["us"] for r in rows if r["robot"] == key and r["mode"] == mode}
            for peer in ("RTB ik_NR", "RTB ik_LM"):
                if peer in mine:
                    parts = [f"{s.removeprefix('ikgen ')} {mine[peer] / mine[s]:.1f}x" for s in
                             ("ikgen C (C loop)", "ikgen C (ctypes)", "ikgen Python")]
                    print(f"  {key} {mode}, {peer}: " + ", ".join(parts))
    return 0


if __name__ == "__main__":
    sys.exit(main())
