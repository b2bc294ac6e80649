"""Accuracy near singular configurations: python benchmarks/fuzz_band.py NAME [WORKDIR] (tables in WORKDIR with work -> tables)."""
import sys, json, numpy as np
sys.path.insert(0, "benchmarks"); sys.path.insert(0, "src")
import fuzz_dh as F, ikgen
name = sys.argv[1]; work = sys.argv[2] if len(sys.argv) > 2 else "/tmp/rs/work"; tables = work.replace("work", "tables")
spec = json.load(open(f"{tables}/{name}.json"))
py = F._load_py(f"{work}/{name}/{name}_ik.py", name)
free = list(getattr(py, "FREE_JOINTS", ())); spec["free"] = free
rng = np.random.default_rng(7)
sing = F.singular_configs(spec, rng, 60)
print(name, len(sing), "singular configs")
for delta in (0, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4):
    errs = []; wrong = 0; fam = 0; reg_bad = 0; reg_worst = 0.0
    for q in sing:
        qq = q.copy()
        # move every joint a little (direction random) off the singular configuration
        qq = qq + delta * rng.choice([-1, 1], len(q))
        T = F.fk(spec, qq)
        Q, fams, _ = py.solve_ex(T, free=[qq[j - 1] for j in free]) if free else py.solve_ex(T)
        each = [F.task_error(spec, F.fk(spec, x), T) for x in Q]
        e = max(each, default=0)
        errs.append(e); wrong += e > 1e-9; fam += any(fams)
        # solutions outside a free family (a singular case's held value is O(1) off a pose that is not singular)
        reg = [x for x, f in zip(each, fams) if not f]
        reg_worst = max([reg_worst] + reg); reg_bad += max(reg, default=0) > 1e-10
    print(f"  delta {delta:7.0e}: wrong {wrong:2d}/{len(sing)}  with family {fam:2d}  worst err {max(errs):.1e}  median "
          f"{np.median(errs):.1e}  outside families: > 1e-10 {reg_bad:2d}, worst {reg_worst:.1e}")
