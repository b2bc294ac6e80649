"""Independent check of a generated solver (its Python module and its C library) against yourdfpy's FK.

usage: PYTHONPATH=src python tools/urdf_sweep_check.py URDF OUTDIR [n_random n_round] > report.json

OUTDIR holds the output of `ikgen generate URDF ... --lang python,c`. n_random configurations within the limits
and n_round ones (every joint a multiple of pi/2 within its limits) give poses by yourdfpy's FK of the URDF; both
solvers answer each pose (a redundant arm with its free joints at their values); a solution is wrong when its
yourdfpy pose differs by more than 1e-9 (positions / the arm's length scale, rotation entries); a configuration is
recalled when a right solution lies within 1e-5 rad of it (found_loose: 1e-3), free-family joints ignored. A
redundant arm's sweep (solve without free values) must give a right solution on 50 random poses. Needs the urdf
extra (yourdfpy). Used for the URDF sweep of docs/findings/urdf_sweep.md.
"""
import glob
import importlib.util
import json
import math
import sys
import time

import numpy as np
import yourdfpy
import ikgen


class Oracle:
    """yourdfpy's joint transforms (its parser, origins, axes, mimic joints), composed along the chain here: trimesh's
    scene graph, which yourdfpy's get_transform reads, stores a transform within 1e-8 of the identity as the identity,
    so a joint within ~1e-8 rad of 0 did not move its pose (solutions next to a singularity looked 5e-9 wrong)."""

    def __init__(self, path):
        self.urdf = yourdfpy.URDF.load(path, build_scene_graph=False, load_meshes=False)
        self.parent = {j.child: j for j in self.urdf.joint_map.values()}

    def __call__(self, names, q, base, tip):
        self.urdf.update_cfg({n: float(v) for n, v in zip(names, q)})
        T, link = np.eye(4), tip
        while link != base:
            joint = self.parent[link]
            T = self.urdf._forward_kinematics_joint(joint)[0] @ T
            link = joint.parent
        return T


def main():
    urdf, out = sys.argv[1], sys.argv[2]
    n_rand = int(sys.argv[3]) if len(sys.argv) > 3 else 200
    n_round = int(sys.argv[4]) if len(sys.argv) > 4 else 200
    py = glob.glob(out + "/*_ik.py")[0]
    spec = importlib.util.spec_from_file_location("m", py)
    m = importlib.util.module_from_spec(spec); spec.loader.exec_module(m)
    c = ikgen.load(out)
    orc = Oracle(urdf)
    names, base, tip = m.JOINT_NAMES, m.BASE_LINK, m.TIP_LINK
    rev = np.array(m.REVOLUTE)
    lims = m.LIMITS
    scale = m._LENGTH_SCALE
    free = tuple(m.FREE_JOINTS)
    rng = np.random.default_rng(7)

    def rand_q():
        q = []
        for lim, r in zip(lims, rev):
            lo, hi = lim if lim is not None else (-math.pi, math.pi)
            if r:
                lo, hi = max(lo, -math.pi), min(hi, math.pi)
            q.append(rng.uniform(lo, hi))
        return np.array(q)

    def round_q():
        q = []
        for lim, r in zip(lims, rev):
            ch = [k * math.pi / 2 for k in (-1, 0, 1, 2)]
            if lim is not None:
                lo, hi = lim
                ch = [x for x in ch if lo <= x <= hi] or [0.5 * (lo + hi)]
            q.append(ch[rng.integers(len(ch))])
        return np.array(q)

    def err(T1, T2):
        return max(float(np.abs(T1[:3, 3] - T2[:3, 3]).max()) / scale, float(np.abs(T1[:3, :3] - T2[:3, :3]).max()))

    res = {}
    for label, gen, n in (("random", rand_q, n_rand), ("round", round_q, n_round)):
        stats = {k: dict(found=0, found_loose=0, wrong=0, maxerr=0.0, nsol=0, t=0.0, empty=0, wrong_1e6=0) for k in ("py", "c")}
        agree = 0
        subset = 0
        examples = {"py": [], "c": []}
        for _ in range(n):
            q = gen()
            T = orc(names, q, base, tip)
            kw = {"free": [float(q[j - 1]) for j in free]} if free else {}
            sets = {}
            for k, solver in (("py", m), ("c", c)):
                t0 = time.perf_counter()
                r = solver.solve_ex(T, **kw)
                stats[k]["t"] += time.perf_counter() - t0
                Q, fams = r[0], r[1]
                st = stats[k]
                found = loose = False
                st["nsol"] += len(Q)
                good = []
                for sol, fam in zip(Q, fams):
                    e = err(orc(names, sol, base, tip), T)
                    st["maxerr"] = max(st["maxerr"], e)
                    if e > 1e-6:
                        st["wrong_1e6"] += 1
                    if e > 1e-9:
                        st["wrong"] += 1
                        if len(examples[k]) < 3:
                            examples[k].append(("wrong", label, q.tolist(), np.asarray(sol).tolist(), e))
                        continue
                    good.append(np.asarray(sol))
                    d = np.asarray(sol, float) - q
                    d[rev] = (d[rev] + math.pi) % (2 * math.pi) - math.pi
                    d = np.abs(d)
                    if fam:
                        d[[j - 1 for j in fam]] = 0.0
                    found |= bool(d.max() < 1e-5)
                    loose |= bool(d.max() < 1e-3)
                st["empty"] += not good
                st["found"] += found
                st["found_loose"] += loose
                if not found and len(examples[k]) < 3:
                    examples[k].append(("missed", label, q.tolist(), [np.asarray(s).tolist() for s in Q]))
                sets[k] = good
            # C agrees with Python: same number of valid solutions, each C one within 1e-6 of a Python one
            a, b = sets["py"], sets["c"]
            def near(x, S):
                for y in S:
                    d = x - y; d[rev] = (d[rev] + math.pi) % (2 * math.pi) - math.pi
                    if np.abs(d).max() < 1e-6:
                        return True
                return False
            sub = all(near(x, a) for x in b)
            agree += sub and all(near(x, b) for x in a)
            subset += sub
            if not sub and len(examples["c"]) < 6:
                examples["c"].append(("c_not_in_py", label, q.tolist()))
        for k in stats:
            stats[k]["us"] = stats[k]["t"] / n * 1e6
            del stats[k]["t"]
        res[label] = dict(n=n, **{k: stats[k] for k in stats}, c_agree=agree, c_subset=subset, examples=examples)
    if free:  # sweep
        n = 50
        ok = {"py": 0, "c": 0}
        for _ in range(n):
            q = rand_q()
            T = orc(names, q, base, tip)
            for k, solver in (("py", m), ("c", c)):
                Q = solver.solve(T)
                ok[k] += bool(any(err(orc(names, s, base, tip), T) <= 1e-9 for s in Q))
        res["sweep"] = dict(n=n, **ok)
    res["free"] = free
    print(json.dumps(res, default=lambda o: o.item() if hasattr(o, "item") else str(o)))


if __name__ == "__main__":
    main()
