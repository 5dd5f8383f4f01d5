#!/usr/bin/env python3
"""Error of the frame model against the reference FEM as the number of frames grows.

Solves the scene's reference FEM once (the scene with model.kind=fem: 20-node hexahedra on the same voxels, the
same law, loads and boundary conditions), then the frame model once per frame count (frames.count=N), and
compares each with the FEM by framesim.compare_models: the numbers `framesim validate --sweep frames.count=...`
reports (docs/validation.md). Writes into --output:

    error_vs_frames.png   L2 and max displacement error against the number of frames, log-log
    sweep.json            the numbers: per run frames, DOFs, samples, errors, times; the FEM's size and time

    PYTHONPATH=build/python /usr/bin/python3 python/examples/frames_sweep.py
    PYTHONPATH=build/python /usr/bin/python3 python/examples/frames_sweep.py --frames 5,10,20,40

With the linear law the frame model defaults to the relaxed stiffness (elasticity.relaxation), whose static answer
is the solution of its fine model (hexahedra on the voxels) whatever the frames: the sweep then shows a flat line at
that model's difference from the FEM. `--set elasticity.relaxation=false` sweeps the samples' energy, which
converges to the FEM as frames are added.

The default scene, examples/cantilever_inclusion.json (a 2 m cantilever with two 1000x stiffer inclusions under
a tip load, 2624 voxels), has an FEM of 38k DOFs that solves in about 3 s on 2 cores; each frame model takes
well under a second. --small sweeps 2, 4, 8 frames only.
"""

import argparse
import json
import math
import time
from pathlib import Path

import numpy as np

import framesim

REPOSITORY = Path(__file__).resolve().parents[2]
DEFAULT_SCENE = REPOSITORY / "examples" / "cantilever_inclusion.json"


def frame_counts(text):
    try:
        counts = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a comma-separated list of integers, got {text!r}") from None
    if not counts or min(counts) < 1:
        raise argparse.ArgumentTypeError(f"expected frame counts >= 1, got {text!r}")
    return sorted(set(counts))


def solve(sim):
    """Runs the scene's analysis to its end (static load steps or time steps); returns the Newton iterations."""
    reports = [sim.solve_static()] if sim.scene.analysis == "static" and sim.scene.steps == 1 else sim.run()
    return sum(r.solve.iterations for r in reports)


def build(scene_file, overrides, fem):
    """The scene with `overrides` solved: (Simulation, dict of precompute, build and solve seconds and Newton
    iterations, as framesim validate reports them)."""
    start = time.perf_counter()
    scene = framesim.load_scene(scene_file, overrides)
    # The FEM needs only the material image (as framesim run and validate do it).
    pre = framesim.precompute(scene, frames=not fem)
    precomputed = time.perf_counter()
    sim = framesim.Simulation(scene, pre)
    built = time.perf_counter()
    iterations = solve(sim)
    return sim, {"precompute_seconds": precomputed - start, "build_seconds": built - precomputed,
                 "solve_seconds": time.perf_counter() - built, "newton_iterations": iterations}


def log_slope(x, y):
    """Least-squares slope of log y against log x (the observed convergence rate); None for < 2 usable points."""
    pts = [(math.log(a), math.log(b)) for a, b in zip(x, y) if a > 0 and b > 0]
    if len(pts) < 2 or len({p[0] for p in pts}) < 2:
        return None
    lx, ly = np.array(pts).T
    return float(np.polyfit(lx, ly, 1)[0])


def plot(runs, fem, scene_name, file):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import ticker

    frames = [r["frames"] for r in runs]
    fig, ax = plt.subplots(figsize=(6.0, 4.5), dpi=120)
    ax.loglog(frames, [100 * r["l2_error"] for r in runs], "o-", label="L2 (volume-weighted, all voxel centres)")
    ax.loglog(frames, [100 * r["max_error"] for r in runs], "s--", label="max |u − u_FEM| / max |u_FEM|")
    if all(r["tip_error"] is not None for r in runs):
        ax.loglog(frames, [100 * r["tip_error"] for r in runs], "^:", label="tip probe")
    ax.set_xlabel("frames (automatic + user)")
    ax.set_ylabel("displacement error relative to the FEM [%]")
    ax.set_title(f"{scene_name}: frame model vs FEM ({fem['dofs']} DOFs)", fontsize=10)
    # Ticks at the frame counts run, and 1-2-5 steps of the error in plain numbers (log axes otherwise label
    # only the decades, often none on a sweep that spans less than one).
    ax.xaxis.set_major_locator(ticker.FixedLocator(frames))
    ax.xaxis.set_major_formatter(ticker.FixedFormatter([str(f) for f in frames]))
    ax.xaxis.set_minor_locator(ticker.NullLocator())
    ax.yaxis.set_major_locator(ticker.LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    ax.yaxis.set_major_formatter(ticker.FormatStrFormatter("%g"))
    ax.yaxis.set_minor_locator(ticker.NullLocator())
    ax.grid(True, which="major", alpha=0.3)
    rate = log_slope(frames, [r["l2_error"] for r in runs])
    if rate is not None:
        ax.plot([], [], " ", label=f"L2 rate: {rate:.2f} (slope of the log-log fit)")
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(file)
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scene", type=Path, default=DEFAULT_SCENE, help="scene file (a static frame scene)")
    parser.add_argument("--frames", type=frame_counts, default=None,
                        help="automatic frame counts, comma-separated (default 2,4,8,16; --small: 2,4,8)")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                        help="override a scene value for both models, as framesim run --set (repeatable)")
    parser.add_argument("--small", action="store_true",
                        help="a quick run: frames 2,4,8 (the FEM is solved as always)")
    parser.add_argument("--threads", type=int, default=0, help="worker threads (0: all cores)")
    parser.add_argument("--output", type=Path, default=Path("results/frames_sweep"), help="output directory")
    args = parser.parse_args(argv)

    counts = args.frames or ([2, 4, 8] if args.small else [2, 4, 8, 16])
    overrides = list(args.overrides)
    framesim.set_threads(args.threads)
    args.output.mkdir(parents=True, exist_ok=True)

    fem_sim, fem_times = build(args.scene, overrides + ["model.kind=fem"], fem=True)
    fem = {"dofs": fem_sim.dof_count, "free_dofs": fem_sim.free_dof_count, **fem_times,
           "elastic_energy": fem_sim.elastic_energy()}
    scene_name = fem_sim.scene.name
    print(f"{scene_name}: FEM {fem['dofs']} DOFs, built in {fem['build_seconds']:.2f} s, solved in "
          f"{fem['solve_seconds']:.2f} s ({fem['newton_iterations']} Newton iterations)")

    runs = []
    print(f"{'count':>5} {'frames':>6} {'DOFs':>6} {'samples':>7} {'L2 error':>9} {'max error':>9} "
          f"{'tip error':>9} {'solve [s]':>9}")
    for n in counts:
        sim, times = build(args.scene, overrides + [f"frames.count={n}"], fem=False)
        c = framesim.compare_models(sim, fem_sim)
        tip = next((p for p in c["probes"] if p["name"] == "tip"), c["probes"][0] if c["probes"] else None)
        run = {"frames_count": n, "frames": sim.frame_count, "frame_type": sim.frame_type, "dofs": sim.dof_count,
               "samples": len(sim.samples()["volumes"]), "l2_error": c["l2_error"], "max_error": c["max_error"],
               "energy_error": c["energy_error"], "tip_error": None if tip is None else tip["relative_error"],
               **times}
        runs.append(run)
        tip_text = "" if tip is None else f"{100 * run['tip_error']:.3g}%"
        print(f"{n:>5} {run['frames']:>6} {run['dofs']:>6} {run['samples']:>7} {100 * run['l2_error']:>8.3g}% "
              f"{100 * run['max_error']:>8.3g}% {tip_text:>9} {times['solve_seconds']:>9.3f}")

    rate = log_slope([r["frames"] for r in runs], [r["l2_error"] for r in runs])
    if rate is not None:
        print(f"observed rate (slope of log L2 error against log frames): {rate:.2f}")
    result = {"scene": str(args.scene), "name": scene_name, "overrides": overrides, "fem": fem, "runs": runs,
              "l2_rate": rate}
    (args.output / "sweep.json").write_text(json.dumps(result, indent=2) + "\n", encoding="utf-8")
    plot(runs, fem, scene_name, args.output / "error_vs_frames.png")
    print(f"wrote {args.output / 'sweep.json'} and {args.output / 'error_vs_frames.png'}")
    return result


if __name__ == "__main__":
    main()
