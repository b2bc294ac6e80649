"""What reading a URDF adds to `ikgen generate`, against the same arm's DH table in YAML.

For each URDF: `ikgen dh X.urdf --snap 1e-4` writes the table that `generate X.urdf` derives from, so
both runs derive the same model; the difference is the URDF path (importing yourdfpy, reading the
chain, building and checking both DH models). Each command runs in a fresh interpreter, as a user
runs it; medians of --repeat runs, alternating the two.

    python benchmarks/urdf_overhead.py [--repeat 5]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASES = [  # file in tests/data, ikgen options
    ("ur5_ros_industrial", ["--tip", "tool0"]),
    ("abb_irb2400", []),
    ("fanuc_lrmate200id", []),
]


def _run(argv: list[str], env: dict) -> float:
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "ikgen", *argv], check=True, capture_output=True, env=env)
    return time.perf_counter() - t0


def _load_only(code: str, env: dict) -> float:
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, env=env)
    return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "src") + os.pathsep + os.environ.get("PYTHONPATH", ""))
    print(f"seconds, median of {args.repeat} fresh-interpreter runs")
    print("| arm | load YAML | load URDF | generate YAML | generate URDF | URDF adds |")
    print("|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for name, options in CASES:
            urdf = os.path.join(ROOT, "tests", "data", name + ".urdf")
            yaml_file = os.path.join(tmp, name + ".yaml")
            subprocess.run([sys.executable, "-m", "ikgen", "dh", urdf, *options, "--snap", "1e-4", "-o", yaml_file],
                           check=True, capture_output=True, env=env)
            common = ["-o", os.path.join(tmp, "out"), "--lang", "python,c", "--no-verify", "-q"]
            gen_yaml, gen_urdf, load_yaml, load_urdf = [], [], [], []
            for _ in range(args.repeat):
                gen_yaml.append(_run(["generate", yaml_file, *common], env))
                gen_urdf.append(_run(["generate", urdf, *options, *common], env))
                load_yaml.append(_load_only(f"from ikgen.robot import load_any; load_any({yaml_file!r})", env))
                tip = options[1] if options else None
                load_urdf.append(_load_only(f"from ikgen.robot import load_any; load_any({urdf!r}, tip={tip!r})", env))
            med = [statistics.median(v) for v in (load_yaml, load_urdf, gen_yaml, gen_urdf)]
            print(f"| {name} | {med[0]:.2f} | {med[1]:.2f} | {med[2]:.2f} | {med[3]:.2f} | {med[3] - med[2]:+.2f} |")


if __name__ == "__main__":
    main()
