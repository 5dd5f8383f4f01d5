#!/usr/bin/python3
"""The frame model against the coarse FEMs in dynamics, at equal error, on the heterogeneous validation cases.

For each case of validation/suite.json (default: the heterogeneous ones but the 1D bar), under the corotational
law and implicit Euler with the consistent mass:

1. The time step. The case's default frame model (the relaxed stiffness, 20 frames) runs from rest under the
   case's load, applied at t = 0, until its tip probe's displacement first stops growing: that time is half the
   first period T1 (a step load's first peak). The comparison steps 10 times by a tenth of it, so that it ends
   at the peak, with dt = T1 / 20.
2. One `framesim validate` of the dynamic scene: the reference FEM on the case's voxels, the frame model, and the
   case's coarse FEMs ("fem_resolutions": re-rasterised FEMs and composite FEMs; under the corotational law the
   composite bricks integrate the fine material, so a condensed brick and its "i" twin are the same model and
   only one runs). Every model takes the same 10 steps; the errors are those of the final states against the
   reference FEM's, the step time is the solve time per step.
3. The ratio at equal error: the cheapest coarse FEM whose L2 error is at most the frames' is the frames' equal;
   its step time over the frames' is the ratio. When no coarse FEM tried is as accurate, the most accurate one
   gives a lower bound (written "≥"). And the other way round, at equal cost: the most accurate coarse FEM no
   slower per step than the frames, and its L2 error over the frames'.

With --frame-gradient-tolerance T the frame model's Newton solves stop at |∇E| ≤ T·|∇E(q₀)|, while the reference
and coarse FEMs keep the default 1e-8 (the thin_layers row of docs/performance.md ran at 1e-6).

Usage: bench/studies/dynamics_vs_fem.py [--build DIR] [--out DIR] [--frames N] [--frame-gradient-tolerance T]
                                        [CASE ...]
Writes OUT/CASE/ (the validate directories), OUT/dynamics_vs_fem.json and OUT/dynamics_vs_fem.md, and prints
the markdown table.
"""
import argparse
import csv
import json
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SUITE = ROOT / "validation" / "suite.json"
CASES = ("inclusions", "graded", "gravity", "microstructure", "thin_layers", "microstructure_fine")
STEPS = 10
DYNAMIC = ["elasticity.law=corotational", "analysis.type=dynamic", "analysis.mass=consistent"]


def model_sets(case, frames):
    """The case's overrides for the default frame model: its own, without the samples' energy it forces for the
    suite's other studies (elasticity.relaxation=false), at `frames` frames, corotational and dynamic."""
    own = [s for s in case.get("set", []) if not s.startswith("elasticity.relaxation=")]
    # A case may set a nonlinear law (large_deformation); the comparison is the corotational step.
    own = [s for s in own if not s.startswith("elasticity.law=") and not s.startswith("analysis.")]
    return own + [f"frames.count={frames}"] + DYNAMIC


def run(cmd, what):
    result = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if result.returncode not in (0, 4):
        sys.stderr.write(result.stderr)
        raise SystemExit(f"dynamics_vs_fem: {what}: {' '.join(cmd)} failed with exit code {result.returncode}")
    return result


def tip_series(probes_csv):
    """(time, |u_tip|) per step from a run's probes.csv: the probe named tip, else the first."""
    with open(probes_csv) as f:
        rows = list(csv.reader(f))
    header = rows[0]
    names = [h[:-3] for h in header[2:] if h.endswith("_ux")]
    name = "tip" if "tip" in names else names[0]
    i = header.index(f"{name}_ux")
    return [(float(r[1]), sum(float(v) ** 2 for v in r[i:i + 3]) ** 0.5) for r in rows[1:]]


def half_period(framesim, case, sets, work):
    """Half the first period, from the first peak of the frame model's tip under the step load: 500 steps of 4 ms
    (the suite's beams peak between 0.2 and 1.6 s), four times longer while they do not reach the peak, eight
    times shorter when it comes within 20 steps. Each try builds the model again, so the first is meant to do."""
    dt = 4e-3
    while dt < 100:
        out = work / "period"
        cmd = [str(framesim), "-q", "run", str(ROOT / case["scene"]), "-o", str(out),
               "--set", "output.surface=false", "--set", "output.frames=false", "--set", "output.samples=false",
               "--set", "output.meshes=[]", "--set", f"analysis.time_step={dt}", "--set", "analysis.steps=500"]
        for s in sets:
            cmd += ["--set", s]
        run(cmd, f"{case['name']}: the period run")
        series = tip_series(out / "probes.csv")
        for k in range(2, len(series)):
            if series[k][1] < series[k - 1][1]:
                if k < 20:  # the peak within 20 steps: too coarse to place it, take smaller steps
                    dt /= 8
                    break
                return series[k - 1][0]
        else:
            dt *= 4
    raise SystemExit(f"dynamics_vs_fem: {case['name']}: the tip does not peak within 500 steps of 100 s")


def coarse_values(case):
    """The case's coarse FEMs as --fem-coarse values; a composite brick and its integrated twin ("cN" and "cNi")
    are the same model under the corotational law, so the twin is left out."""
    out, labels = [], {c["label"] for c in case.get("fem_resolutions", [])}
    for c in case.get("fem_resolutions", []):
        if c["label"].endswith("i") and c["label"][:-1] in labels:
            continue
        out.append(c["label"] + ":" + ";".join(c["set"]))
    return out


def compare(framesim, case, frames, work, frame_tolerance=None):
    sets = model_sets(case, frames)
    start = time.monotonic()
    t_half = half_period(framesim, case, sets, work)
    dt = t_half / STEPS
    out = work / "validate"
    cmd = [str(framesim), "-q", "validate", str(ROOT / case["scene"]), "-o", str(out)]
    for s in sets + [f"analysis.time_step={dt:.6g}", f"analysis.steps={STEPS}"]:
        cmd += ["--set", s]
    if frame_tolerance is not None:
        cmd += ["--set", f"solver.gradient_tolerance={frame_tolerance:g}",
                "--fem-set", "solver.gradient_tolerance=1e-8"]
    for c in coarse_values(case):
        cmd += ["--fem-coarse", c]
    run(cmd, f"{case['name']}: validate")
    v = json.loads((out / "validation.json").read_text())
    seconds = time.monotonic() - start
    frame_run = v["runs"][0]
    fems = [f for f in v["fem_resolutions"] if f.get("ok") and f.get("l2_error") is not None]
    as_good = [f for f in fems if f["l2_error"] <= frame_run["l2_error"]]
    if as_good:
        equal, bound = min(as_good, key=lambda f: f["step_seconds"]), False
    else:
        equal, bound = min(fems, key=lambda f: f["l2_error"]), True
    cheap = [f for f in fems if f["step_seconds"] <= frame_run["step_seconds"]]
    same_cost = min(cheap, key=lambda f: f["l2_error"]) if cheap else None
    return {
        "case": case["name"], "frame_gradient_tolerance": frame_tolerance, "t_half_period": t_half,
        "time_step": dt, "steps": STEPS,
        "frames": {"count": frame_run["frames"], "dofs": frame_run["dofs"], "l2_error": frame_run["l2_error"],
                   "step_seconds": frame_run["step_seconds"]},
        "fem": {"dofs": v["fem"]["dofs"], "step_seconds": v["fem"]["step_seconds"]},
        "coarse": [{k: f.get(k) for k in ("label", "dofs", "l2_error", "step_seconds")} for f in fems],
        "equal_error": {"label": equal["label"], "l2_error": equal["l2_error"], "step_seconds": equal["step_seconds"],
                        "lower_bound": bound, "ratio": equal["step_seconds"] / frame_run["step_seconds"]},
        "equal_cost": None if same_cost is None else {
            "label": same_cost["label"], "l2_error": same_cost["l2_error"], "step_seconds": same_cost["step_seconds"],
            "error_ratio": same_cost["l2_error"] / frame_run["l2_error"] if frame_run["l2_error"] > 0 else None},
        "seconds": seconds}


def pct(x):
    return f"{100 * x:.3g}%"


def table(rows):
    lines = ["| case | dt (s) | frames: DOFs, L2, step (s) | coarse FEM of equal error: DOFs, L2, step (s) | "
             "its step / the frames' | coarse FEM of equal cost: L2, step (s) | its L2 / the frames' | "
             "reference FEM: DOFs, step (s), its step / the frames' |",
             "| --- | ---: | --- | --- | ---: | --- | ---: | --- |"]
    for r in rows:
        f, e = r["frames"], r["equal_error"]
        c = next(c for c in r["coarse"] if c["label"] == e["label"])
        note = " (none as accurate: the most accurate)" if e["lower_bound"] else ""
        q = r["equal_cost"]
        if q is None:
            cost = "none as cheap | |"
        else:
            ratio = "" if q["error_ratio"] is None else f"{q['error_ratio']:.3g}×"
            cost = f"{q['label']}: {pct(q['l2_error'])}, {q['step_seconds']:.3g} | {ratio} |"
        lines.append(f"| {r['case']} | {r['time_step']:.3g} | {f['count']} frames: {f['dofs']}, {pct(f['l2_error'])}, "
                     f"{f['step_seconds']:.3g} | {e['label']}{note}: {c['dofs']}, {pct(e['l2_error'])}, "
                     f"{e['step_seconds']:.3g} | {'≥ ' if e['lower_bound'] else ''}{e['ratio']:.3g}× | {cost} "
                     f"{r['fem']['dofs']}, {r['fem']['step_seconds']:.3g}, "
                     f"{r['fem']['step_seconds'] / f['step_seconds']:.3g}× |")
    lines += ["", "Every coarse FEM tried (L2 error, step seconds):", ""]
    for r in rows:
        lines.append(f"- {r['case']}: " + "; ".join(f"{c['label']} {pct(c['l2_error'])}, {c['step_seconds']:.3g} s"
                                                     for c in r["coarse"]))
    return "\n".join(lines) + "\n"


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--build", default=str(ROOT / "build"), help="the build directory holding framesim")
    p.add_argument("--out", default=str(ROOT / "results" / "dynamics_vs_fem"), help="where results go")
    p.add_argument("--frames", type=int, default=20, help="frames.count of the frame model (default 20)")
    p.add_argument("--frame-gradient-tolerance", type=float, default=None,
                   help="the frame model's solver.gradient_tolerance (default: the scene's, 1e-8)")
    p.add_argument("cases", nargs="*", default=list(CASES), help="suite case names")
    a = p.parse_args()
    framesim = Path(a.build) / "framesim"
    if not framesim.exists():
        raise SystemExit(f"dynamics_vs_fem: {framesim} does not exist: build first (./scripts/build)")
    suite = {c["name"]: c for c in json.loads(SUITE.read_text())["cases"]}
    unknown = [c for c in a.cases if c not in suite]
    if unknown:
        raise SystemExit(f"dynamics_vs_fem: unknown case(s) {', '.join(unknown)} (validation/suite.json has "
                         f"{', '.join(suite)})")
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for name in a.cases:
        rows.append(compare(framesim, suite[name], a.frames, out / name, a.frame_gradient_tolerance))
        r = rows[-1]
        print(f"{name}: dt {r['time_step']:.3g} s, frames L2 {pct(r['frames']['l2_error'])}, "
              f"equal error {r['equal_error']['label']} ratio {r['equal_error']['ratio']:.3g} ({r['seconds']:.0f} s)",
              file=sys.stderr, flush=True)
        # Written after every case, so an interrupted study keeps the cases it finished.
        (out / "dynamics_vs_fem.json").write_text(json.dumps(rows, indent=1) + "\n")
        (out / "dynamics_vs_fem.md").write_text(table(rows))
    sys.stdout.write(table(rows))


if __name__ == "__main__":
    main()
