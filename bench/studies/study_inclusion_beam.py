#!/usr/bin/python3
"""Runs the 100-configuration study examples/studies/study_inclusion_beam.json (frames x shape functions x law on
the inclusion beam, framesim validate each) with framesim.study and draws its table: L2 error against the FEM per
frame count, one panel per law, one line per shape function (docs/images/study_inclusion_beam.png).

    PYTHONPATH=build/python /usr/bin/python3 bench/studies/study_inclusion_beam.py [--scheduler local|serial|ADDR]
        [--folder results/study_inclusion_beam] [--figure docs/images/study_inclusion_beam.png] [--plot-only]

Prints the wall time and the statuses. Started again on the same folder it reuses the rows already done
(--plot-only draws the stored table without running anything).
"""
import argparse
import json
import sys
import time
from pathlib import Path

import framesim.study as study

ROOT = Path(__file__).resolve().parents[2]
SPEC = ROOT / "examples" / "studies" / "study_inclusion_beam.json"
LABELS = {'{"metric":"compliance","type":"voronoi"}': "Voronoi, compliance",
          '{"metric":"euclidean","type":"voronoi"}': "Voronoi, Euclidean",
          '{"type":"shepard"}': "Shepard", '{"type":"hat"}': "hat"}


def draw(table, figure):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    laws = list(dict.fromkeys(table["elasticity.law"]))
    fig, axes = plt.subplots(1, len(laws), figsize=(3.2 * len(laws), 3.4), sharey=True, constrained_layout=True)
    for ax, law in zip(axes, laws):
        rows = table[(table["elasticity.law"] == law) & (table["status"] == "ok")]
        for sf, group in rows.groupby("shape_functions", sort=False):
            group = group.sort_values("frames")
            ax.loglog(group["frames"], group["l2_error"], marker="o", label=LABELS.get(sf, sf))
        ax.set_xticks(sorted(set(rows["frames"])))
        ax.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_title(law.replace("_", " "))
        ax.set_xlabel("frames")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("L2 error against the FEM")
    axes[0].yaxis.set_major_formatter(matplotlib.ticker.PercentFormatter(1.0, decimals=0))
    axes[0].yaxis.set_minor_formatter(matplotlib.ticker.PercentFormatter(1.0, decimals=0))
    axes[-1].legend(fontsize=7)
    fig.suptitle(f"Inclusion beam: {len(table)} configurations of framesim.study "
                 f"({int((table['status'] == 'ok').sum())} ok)", fontsize=10)
    Path(figure).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(figure, dpi=110)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scheduler", default="local")
    parser.add_argument("--folder", default=str(ROOT / "results" / "study_inclusion_beam"))
    parser.add_argument("--figure", default=str(ROOT / "docs" / "images" / "study_inclusion_beam.png"))
    parser.add_argument("--plot-only", action="store_true")
    args = parser.parse_args()
    s = study.load_spec(SPEC, folder=args.folder)
    if args.plot_only:
        table = s.table()
    else:
        start = time.monotonic()
        table = s.run(args.scheduler)
        seconds = time.monotonic() - start
        counts = table["status"].value_counts().to_dict()
        print(f"{len(table)} configurations in {seconds:.1f} s ({args.scheduler}): {counts}; mean task "
              f"{table['seconds'].mean():.2f} s; {table['cpu'].iloc[0]}")
        (Path(args.folder) / "timing.json").write_text(json.dumps(
            {"seconds": seconds, "scheduler": args.scheduler, "statuses": counts,
             "mean_task_seconds": table["seconds"].mean()}, indent=2) + "\n")
    if len(table) == 0:
        sys.exit("study_inclusion_beam: no rows to draw")
    draw(table, args.figure)
    print(f"wrote {args.figure}")


if __name__ == "__main__":
    main()
