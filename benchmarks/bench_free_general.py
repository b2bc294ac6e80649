"""Non-SRS 7R arms (the free joint leaves a general 6R): ikgen's general path with a free joint, and ssik.

    python benchmarks/bench_free_general.py [--n 200]

For the Rizon-4-like and the Kassow-like test arms (tests/arms_redundant/): the derivation time (the closed-form
search of every choice of free joint, then the general path), then on the same random configurations within the
limits, microseconds per pose (median of chunks) of the generated C (through `ikgen.load`) and Python modules
with one free value (`solve(T, free)`), their sweep (`solve(T)`, inside the C) and `solve_nearest`; solutions per pose, wrong ones (FK error above
1e-9 through the independent NumericFK), and recall with the free joint at the sampled value. ssik 8.2
(`pip install ssik`) builds its own solver from the same standard DH table (`Manipulator.from_dh`, so the
Rizon-like arm only; its FK is compared with ikgen's first) and is timed on the same poses: its `solve(T)`
(every branch of its sweep) and `solve(T, q_seed, max_solutions=1)`. `--clock cpu` times the process's CPU
time (the machine is shared), `--clock wall` the wall clock.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "src"))

from ikgen.kinematics import NumericFK  # noqa: E402
from ikgen.pipeline import build_plan, outputs, write_outputs  # noqa: E402
from ikgen.robot import load_robot  # noqa: E402
from ikgen.verify import angle_diff, load_module, sample_q  # noqa: E402

ARMS = ("rizon_like", "kassow_like")


CLOCK = time.process_time


def median_us(fn, items, chunks=9) -> float:
    size = max(1, len(items) // chunks)
    times = []
    for i in range(0, len(items), size):
        part = items[i:i + size]
        t0 = CLOCK()
        for x in part:
            fn(x)
        times.append((CLOCK() - t0) / len(part))
    return statistics.median(times) * 1e6


def ssik_manipulator(robot):
    """ssik's solver of a standard-DH table without theta offsets (None otherwise, or without ssik)."""
    try:
        import ssik
    except ImportError:
        return None
    if robot.convention != "standard" or any(float(j.theta) for j in robot.joints):
        return None
    vals = {p.symbol: p.value for p in robot.parameters if p.value is not None}
    col = [[float(getattr(j, k).xreplace(vals)) for j in robot.joints] for k in ("alpha", "a", "d")]
    limits = [list(map(float, j.limits)) for j in robot.joints] if all(j.limits for j in robot.joints) else None
    man = ssik.Manipulator.from_dh(*col, limits=limits)
    man.prepare()
    return man


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=200)
    ap.add_argument("--clock", choices=("cpu", "wall"), default="cpu")
    args = ap.parse_args()
    global CLOCK
    CLOCK = time.process_time if args.clock == "cpu" else time.perf_counter
    import ikgen

    print(f"us per pose, {args.n} random configurations within the limits; median of chunks; {args.clock} clock")
    print("| arm | free (chosen) | derivation [s] | C one free value | C sweep | C solve_nearest | Python one free value "
          "| Python sweep | Python solve_nearest | ssik solve (sweep) | ssik nearest | ssik / C sweep "
          "| sols/pose one value / sweep / ssik | recall | wrong ikgen / ssik |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name in ARMS:
        robot = load_robot(os.path.join(HERE, "..", "tests", "arms_redundant", f"{name}.yaml"))
        t0 = time.perf_counter()
        plan = build_plan(robot, time_limit=900.0)
        derivation = time.perf_counter() - t0
        tmp = tempfile.mkdtemp(prefix="ikgen_bench_free_general_")
        write_outputs(outputs(plan, ("python", "c")), tmp)
        py = load_module(os.path.join(tmp, f"{name}_ik.py"), f"bench_{name}_ik")
        native = ikgen.load(tmp)
        fk = NumericFK(plan.robot, {p.name: float(p.value) for p in plan.robot.parameters if p.value is not None})
        rng = np.random.default_rng(1)
        qs = [sample_q(plan.robot, rng, 1.0) for _ in range(args.n)]
        Ts = [fk(q) for q in qs]
        f = [j - 1 for j in plan.robot.free]
        t_free = median_us(lambda x: py.solve(x[0], x[1][f]), list(zip(Ts, qs)))
        few = list(zip(Ts, qs))[: max(9, args.n // 5)]
        c_free = median_us(lambda x: native.solve(x[0], free=x[1][f]), list(zip(Ts, qs)))
        c_sweep = median_us(lambda x: native.solve(x[0]), list(zip(Ts, qs)))
        c_near = median_us(lambda x: native.solve_nearest(x[0], x[1] + 0.01), few)
        t_sweep = median_us(lambda x: py.solve(x[0]), few)
        t_near = median_us(lambda x: py.solve_nearest(x[0], x[1] + 0.01), few)
        n_one = n_sweep = wrong = recalled = 0
        for T, q in zip(Ts, qs):
            Q = py.solve(T, q[f])
            n_one += len(Q)
            wrong += sum(np.abs(fk(s) - T).max() > 1e-9 for s in Q)
            recalled += any(np.abs(angle_diff(plan.robot, s, q)).max() < 1e-5 for s in Q)
        for T, q in zip(Ts, qs):
            Q = native.solve(T, free=q[f])
            wrong += sum(np.abs(fk(s) - T).max() > 1e-9 for s in Q)
            recalled_c = any(np.abs(angle_diff(plan.robot, s, q)).max() < 1e-5 for s in Q)
            assert recalled_c or not any(np.abs(angle_diff(plan.robot, s, q)).max() < 1e-5 for s in py.solve(T, q[f])), q
        for T, _ in few:
            Q = py.solve(T)
            n_sweep += len(Q)
            wrong += sum(np.abs(fk(s) - T).max() > 1e-9 for s in Q)
            wrong += sum(np.abs(fk(s) - T).max() > 1e-9 for s in native.solve(T))
        man = ssik_manipulator(plan.robot)
        ssik_cols = "– | – | – | –"
        wrong_ssik = "–"
        if man is not None:
            gap = max(float(np.abs(man.fk(q) - T).max()) for q, T in zip(qs[:20], Ts))
            assert gap < 1e-12, f"{name}: ssik's model differs by {gap}"
            t_ssik = median_us(lambda x: man.solve(x[0]), few)
            t_ssik_near = median_us(lambda x: man.solve(x[0], q_seed=x[1] + 0.01, max_solutions=1), few)
            n_ssik = bad = 0
            for T, _ in few:
                sols = man.solve(T)
                n_ssik += len(sols)
                bad += sum(np.abs(fk(np.asarray(s.q)) - T).max() > 1e-9 for s in sols)
            ssik_cols = f"{t_ssik:.0f} | {t_ssik_near:.0f} | {t_ssik / c_sweep:.1f}× | {n_ssik / len(few):.1f}"
            wrong_ssik = str(bad)
        cols = ssik_cols.split(" | ")
        print(f"| {name} | q{', q'.join(map(str, plan.robot.free))} | {derivation:.1f} | {c_free:.1f} | {c_sweep:.0f} | "
              f"{c_near:.0f} | {t_free:.0f} | {t_sweep:.0f} | {t_near:.0f} | {cols[0]} | {cols[1]} | {cols[2]} | "
              f"{n_one / len(Ts):.2f} / {n_sweep / len(few):.1f} / {cols[3]} | {recalled / len(Ts):.4f} | "
              f"{wrong} / {wrong_ssik} |")


if __name__ == "__main__":
    main()
