"""The targets of the validation suite (docs/validation.md "Targets"), measured from the stored results of
validation/run, and the small helpers the page shares (percentages, convergence rates, runs by series and frames).
Imported by validation/run; only the Python standard library."""
import json
import math

def pct(v):
    return "–" if v is None else f"{100.0 * v:.3g}%"


def rate(rows):
    """Least-squares slope of log L2 error against log frames (the observed convergence rate)."""
    pts = [(math.log(r["frames"]), math.log(r["l2_error"])) for r in rows if r.get("l2_error")]
    if len(pts) < 2:
        return None
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx if sxx > 0 else None


def load_runs(out_root, case, study):
    f = out_root / case / study / "validation.json"
    return json.loads(f.read_text()) if f.exists() else None


def pick(v, series, frames):
    """The run of `series` (a substring of its series value) with `frames` frames, or None."""
    for r in (v or {}).get("runs", []):
        if series in r["series"] and r["frames"] == frames and r.get("l2_error") is not None:
            return r
    return None


HETEROGENEOUS = ("inclusions", "graded", "bar_1d", "gravity", "microstructure", "thin_layers", "microstructure_fine")
# The cost comparisons leave out the 1D bar: its coarse FEMs are exact (nodes on the interfaces of a piecewise-
# constant bar under an end load), so it tests exactness, not cost.
PER_COST = tuple(c for c in HETEROGENEOUS if c != "bar_1d")
INCLUSION_CASES = ("inclusions", "thin_layers")
MICROSTRUCTURE_CASES = ("microstructure", "microstructure_fine")


def near(runs, frames):
    """The run with `frames` frames, or with one or two more (a scene's region and user frames come on top of
    frames.count), or None."""
    for extra in (0, 1, 2):
        for r in runs:
            if r["frames"] == frames + extra:
                return r
    return None


def nearest(runs, frames):
    """The run whose frame count is nearest `frames` (in ratio), or None."""
    return min(runs, key=lambda r: abs(math.log(r["frames"] / frames)), default=None)


def default_runs(out_root, case):
    """The runs of a case's default frame model, by frame count: the relaxed stiffness (the default for the linear
    and corotational laws, elasticity.relaxation "auto") where the case has a "relaxation" study, else the samples'
    energy of its
    "shape_functions" (compliance weights) or "frame_type" (quadratic frames) study. Returns (study label, runs)."""
    for study, series, label in (("relaxation", "true", "relaxed stiffness"),
                                 ("shape_functions", "compliance", "samples' energy"),
                                 ("frame_type", "quadratic", "samples' energy")):
        v = load_runs(out_root, case, study)
        runs = [r for r in (v or {}).get("runs", []) if series in r["series"] and r.get("l2_error") is not None]
        if runs:
            return label, sorted(runs, key=lambda r: r["frames"])
    return None, []


def coarse_fems(out_root, case):
    v = load_runs(out_root, case, "fem_resolutions")
    return [f for f in (v or {}).get("fem_resolutions", []) if f.get("ok") and f.get("l2_error") is not None]


def equal_time(fems, frames):
    """(measured text, met) for "at equal step time, the frames' L2 error is at most half the better coarse FEM's":
    the most accurate coarse FEM whose step is no slower than the frames'; when every FEM tried is slower, the
    cheapest (a comparison that favours the FEM)."""
    if not fems or not frames.get("step_seconds"):
        return None, None
    step = frames["step_seconds"]
    cheaper = [f for f in fems if f["step_seconds"] <= step]
    if cheaper:
        best = min(cheaper, key=lambda f: f["l2_error"])
        text = f"{best['label']} (step {best['step_seconds']:.3g} s) L2 {pct(best['l2_error'])}"
    else:
        best = min(fems, key=lambda f: f["step_seconds"])
        text = (f"every FEM tried is slower; the cheapest, {best['label']} (step {best['step_seconds']:.3g} s), "
                f"L2 {pct(best['l2_error'])}")
    return text, frames["l2_error"] <= 0.5 * best["l2_error"]


def targets_section(out_root):
    """The suite's targets, measured from the stored results (docs/validation.md "Targets")."""
    lines = ["## Targets", "", "Measured from the studies below. \"Default model\" is what a scene gets without "
             "further settings: quadratic frames, compliance Voronoi weights, voxel samples, and for the linear and "
             "corotational laws the relaxed stiffness (elasticity.relaxation \"auto\", corotated by parts under the "
             "corotational law of the graded and gravity cases; docs/design/016-relaxed-stiffness.md), measured by the "
             "\"relaxation\" studies' relaxed runs. The other studies set elasticity.relaxation = false to compare "
             "options of the samples' energy. Frame counts are frames.count; region and user frames come on top.", "",
             "| target | measured | met |", "| --- | --- | --- |"]

    def row(target, measured, met):
        lines.append(f"| {target} | {measured} | {'unknown' if met is None else ('yes' if met else 'no')} |")

    bar_relaxed = load_runs(out_root, "bar_1d", "relaxation")
    if bar_relaxed:
        runs = sorted([r for r in bar_relaxed["runs"] if "true" in r["series"] and r.get("l2_error") is not None],
                      key=lambda r: r["frames"])
        two = [r for r in runs if r["frames"] == 2]
        added = [r for r in runs if r["frames"] > 2]
        samples = [r for r in bar_relaxed["runs"] if "false" in r["series"] and r.get("l2_error") is not None]
        if two and added:
            row("case 4, default model: L2 ≤ 1e-6 with the two grip frames; ≤ 0.5% with 1, 3, 10, 20 frames added",
                f"2 frames: {two[0]['l2_error']:.2g}; " + ", ".join(
                    f"{r['frames']}: {r['l2_error']:.2g}" for r in added) + " (samples' energy: " + ", ".join(
                    f"{r['frames']}: {pct(r['l2_error'])}" for r in sorted(samples, key=lambda r: r["frames"])) + ")",
                two[0]["l2_error"] <= 1e-6 and all(r["l2_error"] <= 0.005 for r in added))
    time_text, time_met, error_text, error_met = [], [], [], []
    for case in PER_COST:
        label, runs = default_runs(out_root, case)
        r = nearest(runs, 20)
        fems = coarse_fems(out_root, case)
        if not r or not fems:
            continue
        head = f"{case} ({label}, {r['frames']} frames, step {r['step_seconds']:.3g} s, L2 {pct(r['l2_error'])}): "
        text, met = equal_time(fems, r)
        if text:
            time_text.append(head + text)
            time_met.append(met)
        text, met = equal_accuracy(fems, r, 10.0)
        if text:
            error_text.append(head + text)
            error_met.append(met)
    if time_text:
        row("every heterogeneous case but the 1D bar, default model at 20 frames: L2 at most half that of the better coarse FEM "
            "at equal step time (the most accurate of \"FEM resolution\" no slower than the frames)",
            "; ".join(time_text), all(time_met))
    if error_text:
        row("every heterogeneous case but the 1D bar, default model at 20 frames: step at least 10× cheaper than the coarse FEM of "
            "equal error (the coarsest of \"FEM resolution\" whose L2 error is at most the frames'; its step / the "
            "frames' step)", "; ".join(error_text),
            False if False in error_met else (None if None in error_met else True))
    for cases, name in ((INCLUSION_CASES, "inclusion beams"), (MICROSTRUCTURE_CASES, "random micro-structures")):
        parts, verdicts = [], []
        for case in cases:
            label, runs = default_runs(out_root, case)
            r20, r40 = near(runs, 20), near(runs, 40)
            if r20 and r40:
                parts.append(f"{case}: 20: {pct(r20['l2_error'])}, 40: {pct(r40['l2_error'])}")
                verdicts.append(r20["l2_error"] <= 0.05 and r40["l2_error"] <= 0.02)
        if parts:
            row(f"{name} ({', '.join(cases)}), default model: L2 ≤ 5% with 20 frames, ≤ 2% with 40",
                "; ".join(parts), all(verdicts))
    parts, verdicts = [], []
    for case in ("cantilever_nu0",) + HETEROGENEOUS:
        label, runs = default_runs(out_root, case)
        pts = [near(runs, n) for n in (10, 20, 40, 80)]
        pts = [p for p in pts if p]
        if len(pts) < 2:
            continue
        slope = rate(pts)
        falling = all(b["l2_error"] < a["l2_error"] for a, b in zip(pts, pts[1:]))
        parts.append(f"{case}: " + " → ".join(pct(p["l2_error"]) for p in pts) +
                     (f" (rate {-slope:.2f})" if slope is not None else ""))
        verdicts.append(falling and slope is not None and slope <= -1.0)
    if parts:
        row("default model: L2 falls with every doubling of frames (10 → 20 → 40 → 80), observed rate ≥ 1",
            "; ".join(parts), all(verdicts))
    for case, name, factor in (("inclusions", "case 2", 2.0), ("thin_layers", "case 8", 2.0),
                               ("microstructure_fine", "case 9", 2.0), ("graded", "case 3", 1.0)):
        v = load_runs(out_root, case, "shape_functions")
        if not v:
            continue
        pairs = []
        for r in sorted(v["runs"], key=lambda r: r["frames"]):
            if "compliance" in r["series"] and r.get("l2_error"):
                e = pick(v, "euclidean", r["frames"])
                if e:
                    pairs.append((r["frames"], r["l2_error"], e["l2_error"]))
        if not pairs:
            continue
        if factor > 1.0:
            row(f"{name}, samples' energy: compliance weights ≥ 2× better than Euclidean (L2, equal frames)",
                ", ".join(f"{f} frames: {b / a:.2g}×" for f, a, b in pairs), all(b >= 2.0 * a for _, a, b in pairs))
        else:
            row(f"{name}, samples' energy: compliance weights never worse than Euclidean",
                ", ".join(f"{f}: {pct(a)} vs {pct(b)}" for f, a, b in pairs), all(a <= b * 1.0001 for _, a, b in pairs))
    parts, verdicts = [], []
    for case in ("cantilever_nu0", "graded"):
        label, runs = default_runs(out_root, case)
        r = near(runs, 10)
        if r:
            parts.append(f"{case} ({label}, {r['frames']} frames): {pct(r['l2_error'])}")
            verdicts.append(r["l2_error"] <= 0.02)
    if parts:
        row("homogeneous and graded beams, default model: L2 ≤ 2% with 11 frames", "; ".join(parts), all(verdicts))
    for case, study, name in (("inclusions", "frame_type", "case 2"), ("graded", "shape_functions", "case 3")):
        v = load_runs(out_root, case, study)
        series = "quadratic" if study == "frame_type" else "compliance"
        r = pick(v, series, 21) or pick(v, series, 20)
        if r:
            row(f"{name}, samples' energy (relaxation off): L2 ≤ 5% with 20 frames",
                f"{pct(r['l2_error'])} ({r['frames']} frames)", r["l2_error"] <= 0.05)
    cant = load_runs(out_root, "cantilever_nu0", "frame_type")
    r = pick(cant, "quadratic", 11)
    if r:
        row("case 1, samples' energy: tip error ≤ 2% with 11 frames", pct(r.get("tip_error")),
            (r.get("tip_error") or 1) <= 0.02)
    bar = load_runs(out_root, "bar_1d", "samples")
    r = pick(bar, "voxel", 2)
    if r:
        row("case 4, samples' energy: exact (≤ 1e-6) with voxel samples", f"L2 {r['l2_error']:.2g}, max "
            f"{r['max_error']:.2g}", r["max_error"] <= 1e-6)
    for case in ("cantilever_nu0", "inclusions"):
        v = load_runs(out_root, case, "samples")
        if not v:
            continue
        best = None
        for r in v["runs"]:
            if "elaston" not in r["series"] or not r.get("l2_error"):
                continue
            vox = pick(v, "voxel", r["frames"])
            if vox and r["samples"] * 20 <= vox["samples"]:
                gap = abs(r["l2_error"] - vox["l2_error"])
                if best is None or gap < best[0]:
                    best = (gap, r, vox)
        if best:
            gap, r, vox = best
            row(f"{case}: elastons within 1% of voxel samples with ≤ 1/20 of the samples",
                f"{r['frames']} frames: {r['samples']} elastons {pct(r['l2_error'])} vs {vox['samples']} voxels "
                f"{pct(vox['l2_error'])}", gap <= 0.01)
    ratios = []
    for case in ("cantilever_nu0",) + HETEROGENEOUS:
        label, runs = default_runs(out_root, case)
        r = nearest(runs, 20)
        if r and r.get("fem_step_time_ratio"):
            ratios.append((case, r["frames"], r["fem_step_time_ratio"], r["l2_error"]))
    if ratios:
        row("default model at 20 frames ≥ 100× cheaper per step than the reference FEM on the same voxels",
            ", ".join(f"{c} ({f} frames, L2 {pct(e)}): {x:.0f}×" for c, f, x, e in ratios),
            all(x >= 100 for *_, x, _ in ratios))
    return "\n".join(lines)


def equal_accuracy(fems, frames, factor):
    """(measured text, met) for the equal-error cost target: the coarsest of the coarse FEMs `fems` whose L2 error
    is at most the frame run `frames`' and its step time / the frames' step time, met at `factor`. met is None when
    it cannot be told: every FEM tried beats the frames, so the FEM that only matches them is coarser and cheaper
    than any tried, and the ratio is only an upper bound."""
    if not fems or not frames.get("step_seconds"):
        return None, None
    fems = sorted(fems, key=lambda f: -f["dofs"])  # finest first
    step = frames["step_seconds"]
    as_good = [f for f in fems if f["l2_error"] <= frames["l2_error"]]

    def describe(f):
        return (f"{f['label']} ({f['dofs']} DOFs) L2 {pct(f['l2_error'])}, step {f['step_seconds']:.3g} s: "
                f"{f['step_seconds'] / step:.3g}×")

    if len(as_good) == len(fems):
        return "every FEM tried is more accurate; coarsest: " + describe(fems[-1]) + " (an upper bound)", \
            (False if fems[-1]["step_seconds"] / step < factor else None)
    if not as_good:
        return "no FEM tried is as accurate; finest: " + describe(fems[0]) + " (a lower bound)", \
            (True if fems[0]["step_seconds"] / step >= factor else None)
    best = as_good[-1]
    return describe(best), best["step_seconds"] / step >= factor
