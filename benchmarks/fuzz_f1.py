"""F1 of docs/findings/random_tables.md: UR-like arms at a wrist singularity (q5 in {0, pi}) with the elbow straight or folded
(q3 in {0, pi}): how often the generating configuration is lost. Independent numpy FK (fuzz_dh.fk).

    python benchmarks/fuzz_f1.py /tmp/rs/tables /tmp/rs/work b_ur_sta_00 b_ur_mod_05 ...
"""
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fuzz_dh as F  # noqa: E402


def main():
    tables, work, names = sys.argv[1], sys.argv[2], sys.argv[3:]
    for name in names:
        spec = json.load(open(os.path.join(tables, name + ".json")))
        py = F._load_py(os.path.join(work, name, name + "_ik.py"), name)
        rng = np.random.default_rng(1)
        row = []
        for q3 in (0.0, np.pi):
            for q5 in (0.0, np.pi):
                miss = empty = 0
                for _ in range(200):
                    q = rng.uniform(-np.pi, np.pi, 6)
                    q[2], q[4] = q3, q5
                    T = F.fk(spec, q)
                    Q, fam, _ = py.solve_ex(T, limits=False)
                    ok = False
                    for s, f in zip(Q, fam):
                        rest = [i for i in range(6) if i + 1 not in f]
                        if F.joint_distance(spec, s, q)[rest].max(initial=0) < 1e-5 and \
                                F.task_error(spec, F.fk(spec, s), T) < 1e-7:
                            ok = True
                    miss += not ok
                    empty += len(Q) == 0
                row.append(f"q3={q3:.2f},q5={q5:.2f}: missed {miss}/200 (empty {empty})")
        print(name, "; ".join(row), flush=True)


if __name__ == "__main__":
    main()
