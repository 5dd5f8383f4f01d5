#!/usr/bin/python3
"""Throughput of framesim.study: the same 24-configuration study serially (one task after another, in this
process) and on a LocalCluster of WORKERS workers, one framesim thread per task in both; prints a markdown table.

    PYTHONPATH=build/python /usr/bin/python3 bench/studies/study_throughput.py [--workers 2] [--out DIR]

The study: `framesim validate` of the inclusion beam (examples/cantilever_inclusion.json, samples' energy) for 3
frame counts × 2 laws × 4 shape functions: each task solves the reference FEM (about 2 s on one core) and the
frame model. Throughput is configurations per second of wall time; the cluster's wall time includes starting it.
The tables of both runs must agree in every number (timings aside), else the script fails.
"""
import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

import framesim.study as study

ROOT = Path(__file__).resolve().parents[2]
SCENE = ROOT / "examples" / "cantilever_inclusion.json"
AXES = {
    "frames.count": [5, 10, 20],
    "elasticity.law": ["linear", "corotational"],
    "shape_functions": [{"type": "voronoi", "metric": "compliance"}, {"type": "voronoi", "metric": "euclidean"},
                        {"type": "shepard"}, {"type": "hat"}],
}
NUMBERS = ("status", "dofs", "fem_dofs", "l2_error", "max_error", "tip_error", "energy_error")


def measure(folder, client, workers):
    s = study.Study(SCENE, axes=AXES, command="validate", set=["elasticity.relaxation=false"], folder=folder)
    start = time.monotonic()
    if client == "serial":
        rows = s.run("serial", resume=False, progress=False, frame=False)
        started = 0.0
    else:
        c, _ = study.connect(None, workers, 1)
        started = time.monotonic() - start
        try:
            rows = s.run(c, resume=False, progress=False, frame=False)
        finally:
            study.disconnect(c)
    return rows, time.monotonic() - start, started


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", help="keep the studies' folders and the figures as JSON here")
    args = parser.parse_args()
    out = Path(args.out) if args.out else Path(tempfile.mkdtemp(prefix="study_throughput_"))
    load = os.getloadavg()[0]
    serial, serial_wall, _ = measure(out / "serial", "serial", 1)
    parallel, parallel_wall, startup = measure(out / "cluster", None, args.workers)
    for a, b in zip(serial, parallel):
        if any(a.get(k) != b.get(k) for k in NUMBERS) or a["status"] != "ok":
            sys.exit(f"study_throughput: configuration {a['key']} differs or failed: {a} / {b}")
    n = len(serial)
    task = sum(r["seconds"] for r in serial) / n
    busy = sum(r["seconds"] for r in parallel)
    cpu_serial = sum(r["cpu_seconds"] for r in serial) / n
    cpu_cluster = sum(r["cpu_seconds"] for r in parallel) / n
    result = {
        "configurations": n, "workers": args.workers, "cpu": serial[0].get("cpu"), "mean_task_seconds": task,
        "serial_seconds": serial_wall, "cluster_seconds": parallel_wall, "cluster_start_seconds": startup,
        "cluster_task_seconds": busy, "ratio": serial_wall / parallel_wall,
        "ratio_without_start": serial_wall / (parallel_wall - startup),
        "efficiency": busy / (args.workers * (parallel_wall - startup)), "load_before": load,
        "mean_task_cpu_seconds_serial": cpu_serial, "mean_task_cpu_seconds_cluster": cpu_cluster,
        "cpu_share_serial": cpu_serial * n / serial_wall,
        "cpu_share_cluster": cpu_cluster * n / (parallel_wall - startup),
    }
    (out / "throughput.json").write_text(json.dumps(result, indent=2) + "\n")
    print(f"| run | wall [s] | configurations / s | ratio |\n| --- | ---: | ---: | ---: |\n"
          f"| serial, 1 thread | {serial_wall:.1f} | {n / serial_wall:.3f} | 1 |\n"
          f"| LocalCluster, {args.workers} workers × 1 thread | {parallel_wall:.1f} | {n / parallel_wall:.3f} | "
          f"{result['ratio']:.2f} |\n"
          f"| the same without the cluster's start ({startup:.1f} s) | {parallel_wall - startup:.1f} | "
          f"{n / (parallel_wall - startup):.3f} | {result['ratio_without_start']:.2f} |\n\n"
          f"{n} configurations, mean task {task:.2f} s serially and {busy / n:.2f} s on the cluster (workers busy "
          f"{100 * result['efficiency']:.0f}% of the time); CPU time per task {cpu_serial:.2f} s serially and "
          f"{cpu_cluster:.2f} s on the cluster; cores' worth of CPU the study got: "
          f"{result['cpu_share_serial']:.2f} serially, {result['cpu_share_cluster']:.2f} on the cluster; "
          f"{result['cpu']}; load average before "
          f"{load:.2f}, after {os.getloadavg()[0]:.2f}. Folders: {out}")


if __name__ == "__main__":
    main()
