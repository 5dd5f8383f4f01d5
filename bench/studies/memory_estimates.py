#!/usr/bin/python3
"""Memory estimates against measured peak memory (docs/design/022-checkpoints-and-resources.md).

    bench/studies/memory_estimates.py [--build DIR] [--quick] [--case fem|frames ...]

Runs `framesim -v run` under `/usr/bin/time -v` at four sizes of two cases and prints a markdown table:
  fem      the memory scene of the reference FEM (bench/scenes/fem_cantilever_inclusions.json) under the stable
           Neo-Hookean law (its Gauss-point data and the sparse Cholesky factor), h = 0.1 … 0.04 m;
  frames   the same beam as a frame model, 20 quadratic frames, voxel samples, h = 0.1 … 0.04 m (with the relaxed stiffness, whose fine model is the FEM's mesh).
Each row gives every estimate the run checked ("memory: WHAT needs about ... (N bytes); resident now ... (R
bytes)" in the -v log), the predicted peak max(R + N) and the peak resident set size time(1) measured.
Standard library only; Debian's /usr/bin/time (package time).
"""
import argparse
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCENE = ROOT / "bench" / "scenes" / "fem_cantilever_inclusions.json"
CHECK = re.compile(r"memory: (.*) needs about .* \((\d+) bytes\); resident now .* \((\d+) bytes\)")

CASES = {
    "fem": (["elasticity.law=stable_neo_hookean"], [0.1, 0.08, 0.05, 0.04]),
    "frames": (["model.kind=frames", "frames.count=20", "model.frame_type=quadratic", "samples.mode=voxel",
                "elasticity.law=corotational"], [0.1, 0.08, 0.05, 0.04]),
}


def run(build, overrides, h, out):
    sets = overrides + [f"grid.voxel_size={h}", f"grid.bounds.min=[{-h},0,0]"]
    command = ["/usr/bin/time", "-v", str(build / "framesim"), "-v", "-j", "2", "run", str(SCENE), "-o", str(out)]
    for s in sets:
        command += ["--set", s]
    p = subprocess.run(command, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"memory_estimates: {' '.join(command)} failed:\n{p.stderr[-2000:]}")
    checks = [(m.group(1), int(m.group(2)), int(m.group(3))) for m in CHECK.finditer(p.stderr)]
    peak = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", p.stderr).group(1)) * 1024
    voxels = re.search(r"material image: (\d+) x (\d+) x (\d+) voxels", p.stderr)
    return checks, peak, voxels.group(0).split(": ")[1] if voxels else "?"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", type=Path, default=ROOT / "build")
    parser.add_argument("--quick", action="store_true", help="the two smallest sizes of each case")
    parser.add_argument("--case", action="append", choices=sorted(CASES), help="only this case (repeatable)")
    args = parser.parse_args()
    print("| case | h (m) | grid | largest estimate | predicted peak | measured peak | predicted / measured |")
    print("| --- | ---: | --- | --- | ---: | ---: | ---: |")
    with tempfile.TemporaryDirectory() as tmp:
        for name, (overrides, sizes) in CASES.items():
            if args.case and name not in args.case:
                continue
            for h in sizes[:2] if args.quick else sizes:
                checks, peak, grid = run(args.build, overrides, h, Path(tmp) / f"{name}_{h}")
                what, bytes_, resident = max(checks, key=lambda c: c[1])
                predicted = max(r + n for _, n, r in checks)
                print(f"| {name} | {h} | {grid} | {what}: {bytes_ / 1e6:.0f} MB | {predicted / 1e6:.0f} MB | "
                      f"{peak / 1e6:.0f} MB | {predicted / peak:.2f} |", flush=True)


if __name__ == "__main__":
    main()
