#!/usr/bin/python3
"""How far truncated influences (/samples/influence_threshold, /samples/max_influences) move the validation suite.

For every case of validation/suite.json, `framesim validate` runs the samples' energy (the suite's
elasticity.relaxation=false, the model whose cost the influences set) with elastons (25 per frame, the scene's
other settings) at 10, 20 and 40 frames, once without truncation and once per truncation given, against the
case's reference FEM (kept in a cache across the runs). The table gives each L2 error and its change in
percentage points (absolute), the measure the truncation's accuracy budget is stated in.

Usage: bench/studies/influence_truncation.py [--build DIR] [--out DIR] [--truncation SPEC ...] [CASE ...]
  SPEC: "threshold=T", "cap=K" or "threshold=T,cap=K" (default: threshold=0.01, threshold=0.03, cap=6)
Writes OUT/CASE/ (the validate directories), OUT/influence_truncation.json and .md; prints the markdown table.
"""
import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SUITE = ROOT / "validation" / "suite.json"
FRAMES = "frames.count=10,20,40"
ELASTONS = {"mode": "elaston", "target_per_frame": 25}


def parse_spec(text):
    """'threshold=T,cap=K' -> the samples keys it sets."""
    keys = {}
    for part in text.split(","):
        name, _, value = part.partition("=")
        if name == "threshold":
            keys["influence_threshold"] = float(value)
        elif name == "cap":
            keys["max_influences"] = int(value)
        else:
            raise SystemExit(f"influence_truncation: --truncation '{text}': expected threshold=T and/or cap=K")
    return keys


def label(keys):
    parts = []
    if "influence_threshold" in keys:
        parts.append(f"τ = {keys['influence_threshold']:g}")
    if "max_influences" in keys:
        parts.append(f"cap {keys['max_influences']}")
    return ", ".join(parts) or "none"


def study(framesim, case, truncations, out, cache):
    series = [dict(ELASTONS)] + [dict(ELASTONS, **t) for t in truncations]
    cmd = [str(framesim), "-q", "validate", str(ROOT / case["scene"]), "-o", str(out), "--fem-cache", str(cache),
           "--sweep", FRAMES, "--series", "samples=" + ",".join(json.dumps(s, separators=(",", ":"))
                                                                 for s in series)]
    for s in case.get("set", []):
        if not s.startswith("elasticity.relaxation="):
            cmd += ["--set", s]
    cmd += ["--set", "elasticity.relaxation=false"]
    result = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if result.returncode not in (0, 4):
        sys.stderr.write(result.stderr)
        raise SystemExit(f"influence_truncation: {' '.join(cmd)} failed with exit code {result.returncode}")
    runs = json.loads((out / "validation.json").read_text())["runs"]
    # runs come series by series, each swept over the frame counts.
    per = len(runs) // len(series)
    rows = []
    for f in range(per):
        base = runs[f]
        row = {"case": case["name"], "frames": base["frames"], "points": base["integration_points"],
               "l2": base.get("l2_error"), "truncated": []}
        for k, t in enumerate(truncations):
            r = runs[(k + 1) * per + f]
            if r.get("sweep") != base.get("sweep"):
                raise SystemExit(f"influence_truncation: {case['name']}: runs out of order in {out}/validation.json")
            row["truncated"].append({"truncation": label(t), "l2": r.get("l2_error"),
                                     "step_seconds": r.get("step_seconds"), "ok": r.get("ok")})
        row["step_seconds"] = base.get("step_seconds")
        rows.append(row)
    return rows


def pct(x):
    return "failed" if x is None else f"{100 * x:.3g}%"


def table(rows, truncations):
    head = "| case | frames | L2, none | " + " | ".join(f"L2, {label(t)} (change)" for t in truncations) + " |"
    lines = [head, "| --- | ---: | ---: | " + " | ".join("---:" for _ in truncations) + " |"]
    worst = [0.0] * len(truncations)
    for r in rows:
        cells = []
        for k, t in enumerate(r["truncated"]):
            if t["l2"] is None or r["l2"] is None:
                cells.append("failed")
                continue
            change = 100 * (t["l2"] - r["l2"])
            worst[k] = max(worst[k], abs(change))
            cells.append(f"{pct(t['l2'])} ({change:+.3g} pp)")
        lines.append(f"| {r['case']} | {r['frames']} | {pct(r['l2'])} | " + " | ".join(cells) + " |")
    lines.append("| largest change | | | " + " | ".join(f"{w:.3g} pp" for w in worst) + " |")
    return "\n".join(lines) + "\n"


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--build", default=str(ROOT / "build"))
    p.add_argument("--out", default=str(ROOT / "results" / "influence_truncation"))
    p.add_argument("--truncation", action="append", help="threshold=T, cap=K or both (repeatable)")
    p.add_argument("cases", nargs="*")
    a = p.parse_args()
    framesim = Path(a.build) / "framesim"
    if not framesim.exists():
        raise SystemExit(f"influence_truncation: {framesim} does not exist: build first (./scripts/build)")
    truncations = [parse_spec(t) for t in (a.truncation or ["threshold=0.01", "threshold=0.03", "cap=6"])]
    suite = {c["name"]: c for c in json.loads(SUITE.read_text())["cases"]}
    names = a.cases or list(suite)
    unknown = [c for c in names if c not in suite]
    if unknown:
        raise SystemExit(f"influence_truncation: unknown case(s) {', '.join(unknown)}")
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for name in names:
        rows += study(framesim, suite[name], truncations, out / name, out / "fem_cache")
        print(f"{name}: done", file=sys.stderr, flush=True)
        # Written after every case, so an interrupted study keeps the cases it finished.
        (out / "influence_truncation.json").write_text(json.dumps(rows, indent=1) + "\n")
        (out / "influence_truncation.md").write_text(table(rows, truncations))
    sys.stdout.write(table(rows, truncations))


if __name__ == "__main__":
    main()
