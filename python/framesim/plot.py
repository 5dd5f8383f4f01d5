"""The figures of `framesim validate`, drawn with matplotlib from the files it writes.

    python3 -m framesim.plot DIR [DIR ...]          with the built package (PYTHONPATH=build/python)
    python3 python/framesim/plot.py DIR [DIR ...]   the file alone: only the standard library and matplotlib

DIR is a `framesim validate -o DIR` directory (validation.json, centreline.csv) or a directory holding such
directories at any depth (a `validation/run` results directory). Into each validate directory it writes:

    centreline.png        the displacement component largest along the object's centre line, against the position
                          on it: the FEM (solid) and the last 8 frame runs compared with it (dashed, markers)
    error_vs_frames.png   with --sweep: L2 (solid) and tip (dashed) error against the number of frames, log-log,
                          one colour per --series value; the legend gives each curve's fitted slope
    error_vs_samples.png  with --sweep: L2 error against the number of integration samples, likewise

and into each case directory of a `validation/run` results directory (one holding a fem_resolutions study: the
case's coarser FEMs, `framesim validate --fem-coarse`):

    pareto.png            L2 error against step time and against DOFs, log-log: every frame run of every study of
                          the case (one marker and colour per series, joined in frame-count order), the coarser FEMs
                          (one series per fem_group: re-rasterised, labelled by voxel size; composite, cN for bricks
                          of N³ voxels), the reference FEM's step time and DOFs (dashed vertical lines)
                          and the Pareto front of all points (grey band); errors below 1e-7 (0 included) are drawn
                          at 1e-7 and the caption says how many

The data: validation.json's "runs" (frames, samples, series, sweep, l2_error, tip_error; for the Pareto figure
dofs and step_seconds), "fem" (dofs, step_seconds), "fem_resolutions" (label, ok, l2_error, dofs, step_seconds) and
"centre_line" (axis, component; null when no frame run was compared), and centreline.csv (run,x,y,z,u_x,u_y,u_z
in metres; run is "fem" or the run's index in "runs"). The fitted slope is the least-squares slope of
log(error) against log(frames) (or samples): the observed convergence rate.

The module imports nothing of the compiled framesim extension, so the file runs on its own (validation/run loads
it by path). Figures render on matplotlib's Agg canvas (no display; no pyplot, so a caller's backend and figures
are left alone). Exit status: 0; 1 when matplotlib cannot be imported; 2 for bad input (no validation.json, a
malformed file), the message naming the file, key and value.
As functions: plot(path) for either kind of directory, plot_validation(directory) for one validate directory,
plot_pareto(case_dir, out_file, title) for one case's Pareto figure (None when no run succeeded); they return the
files written and raise PlotError (a ValueError) for bad input.
"""
import csv
import json
import math
import re
import sys
from pathlib import Path

MAX_CENTRE_LINE_RUNS = 8  # frame runs drawn on the centre-line plot (the last ones compared)
FIGURE_SIZE = (9.0, 6.0)  # inches
DPI = 100
MARKERS = ["o", "s", "D", "^", "v", "P", "X", "<", ">", "*"]
MATPLOTLIB_HELP = ("framesim.plot needs matplotlib: on Debian or Ubuntu `apt-get install python3-matplotlib` (and "
                   "run /usr/bin/python3), elsewhere `python3 -m pip install matplotlib`")


class PlotError(ValueError):
    """Bad input: a missing or malformed validation.json or centreline.csv (the message names the file)."""


class MatplotlibMissing(RuntimeError):
    """matplotlib cannot be imported; the message says how to install it."""


def _matplotlib():
    """matplotlib's figure and ticker modules, or MatplotlibMissing. Figures are made without pyplot, so they
    render with the Agg canvas and leave the caller's backend and open figures alone."""
    try:
        import matplotlib.backends.backend_agg
        import matplotlib.colors
        import matplotlib.figure
        import matplotlib.ticker
    except ImportError as e:
        raise MatplotlibMissing(f"{MATPLOTLIB_HELP} ({e})") from e
    return matplotlib


def require_matplotlib():
    """Raises MatplotlibMissing (with how to install it) when matplotlib cannot be imported."""
    _matplotlib()


def plain_label(label):
    """A run label without JSON punctuation, for legends:
    samples={"mode":"elaston","target_per_frame":25} -> samples: mode=elaston target_per_frame=25."""
    out = ""
    for c in label:
        if c in '"}]':
            continue
        if c in "{[":
            if out.endswith("="):
                out = out[:-1] + ":"
            if out and not out.endswith(" "):
                out += " "
            continue
        out += "=" if c == ":" else (" " if c == "," else c)
    return out


def fitted_slope(xs, ys):
    """Least-squares slope of log y against log x over the points with x > 0 and y > 0; None with fewer than two
    points or a single x."""
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x > 0 and y > 0]
    if len(pts) < 2:
        return None
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    if sxx == 0:
        return None
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx


def _wrap(text, width):
    """`text` in lines of at most `width` characters where it can, broken after spaces and commas (a JSON value
    of a --sweep or --series breaks between its items)."""
    lines = [""]
    for piece in re.split(r"(?<=[ ,])", text):
        if lines[-1] and len(lines[-1]) + len(piece) > width:
            lines[-1] = lines[-1].rstrip()
            lines.append("")
        lines[-1] += piece
    return "\n".join(lines)


def _text(s):
    """Plain text for matplotlib (a '$' would start mathtext)."""
    return s.replace("$", r"\$")


# ----------------------------------------------------------------------------------------------------------- input

def _number(value, where, positive=False):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise PlotError(f"{where}: expected a finite number, got {json.dumps(value)}")
    if positive and value < 0:
        raise PlotError(f"{where}: expected a number >= 0, got {json.dumps(value)}")
    return float(value)


def _string(value, where):
    if not isinstance(value, str):
        raise PlotError(f"{where}: expected a string, got {json.dumps(value)}")
    return value


def load_validation(directory):
    """validation.json of `directory`, checked for what the plots read; PlotError naming the file and key."""
    path = Path(directory) / "validation.json"
    if not path.is_file():
        raise PlotError(f"{path}: not found (a `framesim validate -o DIR` directory has one)")
    try:
        v = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise PlotError(f"{path}: not valid JSON ({e})") from e
    if not isinstance(v, dict):
        raise PlotError(f"{path}: expected a JSON object, got {type(v).__name__}")
    runs = v.get("runs")
    for where, r in _rows_with_ok(runs, f"{path}: /runs", "runs"):
        for key in ("label", "series", "sweep"):
            _string(r.get(key), f"{where}/{key}")
        for key in ("frames", "samples"):
            _number(r.get(key), f"{where}/{key}", positive=True)
        if r["ok"]:
            _number(r.get("l2_error"), f"{where}/l2_error", positive=True)
            if r.get("tip_error") is not None:
                _number(r["tip_error"], f"{where}/tip_error", positive=True)
    if v.get("sweep") is not None:
        _string(v["sweep"], f"{path}: /sweep")
    line = v.get("centre_line")
    if line is not None:
        if not isinstance(line, dict):
            raise PlotError(f"{path}: /centre_line: expected an object or null, got {json.dumps(line)}")
        for key in ("axis", "component"):
            if line.get(key) not in ("x", "y", "z"):
                raise PlotError(f"{path}: /centre_line/{key}: expected \"x\", \"y\" or \"z\", "
                                f"got {json.dumps(line.get(key))}")
        _number((v.get("fem") or {}).get("dofs"), f"{path}: /fem/dofs", positive=True)
    v["_path"] = str(path)
    return v


CENTRE_LINE_COLUMNS = ["run", "x", "y", "z", "u_x", "u_y", "u_z"]


def load_centre_line(directory, validation):
    """centreline.csv of `directory` as {run: [(x, y, z, u_x, u_y, u_z), ...]} with run "fem" or a run index;
    None when validation.json has no centre line. PlotError naming the file, row and column."""
    if validation.get("centre_line") is None:
        return None
    path = Path(directory) / validation["centre_line"].get("file", "centreline.csv")
    if not path.is_file():
        raise PlotError(f"{path}: not found (validation.json's /centre_line names it)")
    curves = {}
    with path.open(newline="") as f:
        reader = csv.reader(f)
        header = next(reader, None)
        if header != CENTRE_LINE_COLUMNS:
            raise PlotError(f"{path}: line 1: expected the header {','.join(CENTRE_LINE_COLUMNS)}, "
                            f"got {','.join(header or [])!r}")
        runs = len(validation["runs"])
        for n, row in enumerate(reader, start=2):
            if len(row) != len(CENTRE_LINE_COLUMNS):
                raise PlotError(f"{path}: line {n}: expected {len(CENTRE_LINE_COLUMNS)} fields, got {len(row)}")
            run = row[0]
            if run != "fem":
                if not run.isdigit() or int(run) >= runs:
                    raise PlotError(f"{path}: line {n}: run: expected \"fem\" or a run index below {runs}, "
                                    f"got {run!r}")
                run = int(run)
            values = []
            for column, text in zip(CENTRE_LINE_COLUMNS[1:], row[1:]):
                try:
                    value = float(text)
                except ValueError:
                    value = math.nan
                if not math.isfinite(value):
                    raise PlotError(f"{path}: line {n}: {column}: expected a finite number, got {text!r}")
                values.append(value)
            curves.setdefault(run, []).append(tuple(values))
    if "fem" not in curves:
        raise PlotError(f"{path}: no rows of the FEM (run \"fem\")")
    return curves


# --------------------------------------------------------------------------------------------------------- figures

def _figure(mpl):
    fig = mpl.figure.Figure(figsize=FIGURE_SIZE, dpi=DPI)
    mpl.backends.backend_agg.FigureCanvasAgg(fig)
    ax = fig.subplots()
    ax.grid(True, which="major", color="0.88", linewidth=0.8)
    return fig, ax


def _legend(ax):
    """Inside the axes where it hides the least with few entries, else outside on the right."""
    handles, _ = ax.get_legend_handles_labels()
    if len(handles) <= 4:
        ax.legend(loc="best", fontsize=9, framealpha=0.9)
    else:
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, fontsize=9)


def _short_name(run):
    """A legend entry of a frame run: its series and sweep values (the keys are in validation.json)."""
    name = plain_label(run["series"])
    if run["sweep"]:
        name += (", " if name else "") + plain_label(run["sweep"])
    return name or plain_label(run["label"])


def centreline_figure(validation, curves, mpl=None):
    """The centre-line figure (matplotlib Figure) of a validation and its centreline.csv curves."""
    mpl = mpl or _matplotlib()
    line = validation["centre_line"]
    axis, component = "xyz".index(line["axis"]), 3 + "xyz".index(line["component"])
    fig, ax = _figure(mpl)
    fem = curves["fem"]
    ax.plot([p[axis] for p in fem], [p[component] for p in fem], color="C0", linewidth=2.0,
            label=f"FEM ({int(validation['fem']['dofs'])} DOFs)")
    shown = sorted(k for k in curves if k != "fem")[-MAX_CENTRE_LINE_RUNS:]
    for n, k in enumerate(shown):
        run = validation["runs"][k]
        points = curves[k]
        ax.plot([p[axis] for p in points], [p[component] for p in points], color=f"C{(n + 1) % 10}",
                linestyle="--", linewidth=1.2, marker=MARKERS[n % len(MARKERS)], markersize=3.5,
                markevery=max(1, math.ceil(len(points) / 25)),
                label=_text(f"{_short_name(run)} ({int(run['frames'])} frames)"))
    a, c = line["axis"], line["component"]
    ax.set_title(f"centre line: $u_{c}$ along ${a}$")
    ax.set_xlabel(f"${a}$ [m]")
    ax.set_ylabel(f"$u_{c}$ [m]")
    ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4))
    _legend(ax)
    return fig


def _nice_log_ticks(lo, hi):
    """1-2-5 ticks inside [lo, hi] (> 0), or 1..9 per decade when that gives fewer than three."""
    decades = range(math.floor(math.log10(lo)) - 1, math.ceil(math.log10(hi)) + 1)
    for mantissas in ((1, 2, 5), range(1, 10)):
        ticks = [m * 10.0 ** k for k in decades for m in mantissas if lo <= m * 10.0 ** k <= hi]
        if len(ticks) >= 3:
            return ticks
    return ticks


def _tick_text(v, _position=None):
    """A tick label: 0.05, 20, 1000; 1e-05 and 2e+06 beyond."""
    return f"{v:.6g}" if 1e-3 <= abs(v) < 1e5 else f"{v:.3g}"


def _label_log_axis(mpl, axis, lo, hi, values=()):
    """Readable labels on a log axis spanning less than two decades, where matplotlib labels only the decades:
    ticks at the data's own values when there are at most 12 (frame counts 5, 10, 20, 40), else 1-2-5 ticks."""
    if hi / lo >= 100:
        return
    distinct = sorted(set(values))
    ticks = distinct if 1 < len(distinct) <= 12 else _nice_log_ticks(lo, hi)
    ticker = mpl.ticker
    axis.set_major_locator(ticker.FixedLocator(ticks))
    axis.set_major_formatter(ticker.FuncFormatter(_tick_text))
    axis.set_minor_formatter(ticker.NullFormatter())


def sweep_figure(validation, by_frames, mpl=None):
    """error_vs_frames (by_frames) or error_vs_samples as a matplotlib Figure; None without a sweep or without a
    compared run with an error > 0."""
    if not validation.get("sweep"):
        return None
    mpl = mpl or _matplotlib()
    x_key = "frames" if by_frames else "samples"
    series = []
    for r in validation["runs"]:
        if r["series"] not in series:
            series.append(r["series"])
    curves = []  # (label, xs, ys, colour, dashed, marker)
    for k, name in enumerate(series):
        runs = [r for r in validation["runs"] if r["series"] == name and r["ok"]]
        measures = [("L2", "l2_error", False, "o")] + ([("tip", "tip_error", True, "s")] if by_frames else [])
        for what, key, dashed, marker in measures:
            pts = [(r[x_key], r[key]) for r in runs if r.get(key) is not None and r[key] > 0]
            if not pts:
                continue
            xs, ys = [p[0] for p in pts], [p[1] for p in pts]
            label = f"{plain_label(name)} {what}" if name else what
            slope = fitted_slope(xs, ys)
            if slope is not None:
                label += f", slope {slope:.2f}"
            curves.append((label, xs, ys, f"C{k % 10}", dashed, marker))
    if not curves:
        return None
    fig, ax = _figure(mpl)
    for label, xs, ys, colour, dashed, marker in curves:
        ax.plot(xs, ys, color=colour, linestyle="--" if dashed else "-", linewidth=1.5, marker=marker,
                markersize=5, label=_text(label))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.grid(True, which="minor", color="0.95", linewidth=0.6)
    _label_log_axis(mpl, ax.xaxis, *ax.get_xlim(), [x for c in curves for x in c[1]])
    _label_log_axis(mpl, ax.yaxis, *ax.get_ylim())
    title = f"error against the FEM, sweep {validation['sweep']}"
    if validation.get("series"):
        title += f", series {validation['series']}"
    ax.set_title(_text(_wrap(title, 90)))
    ax.set_xlabel(x_key)
    ax.set_ylabel("relative error")
    _legend(ax)
    return fig


def _save(fig, path):
    try:
        fig.savefig(path, dpi=DPI, bbox_inches="tight")
    except OSError as e:
        raise PlotError(f"{path}: cannot write ({e})") from e
    return Path(path)


# ---------------------------------------------------------------------------------------------------------- pareto

PARETO_FILE = "pareto.png"
PARETO_ERROR_FLOOR = 1e-7  # L2 errors below it (0 included) are drawn on it: log axes have no 0
PARETO_FIGURE_SIZE = (14.0, 6.2)  # inches
FEM_RESOLUTIONS = "fem_resolutions"  # the study directory of a case's coarser FEMs (framesim validate --fem-coarse)
# Series colours: matplotlib's ten without its grey (the FEMs and the front are black and grey), then nine darker
# or more saturated hues; with the ten markers every series of up to 90 has its own pair.
SERIES_COLOURS = ["C0", "C1", "C2", "C3", "C4", "C5", "C6", "C8", "C9",
                  "#1a1a80", "#808000", "#800000", "#008080", "#e600e6", "#66a61e", "#b8860b", "#4b0082", "#ff6f61"]
# The coarse FEM series (fem_group), each with its colour and marker: black squares for the re-rasterised FEM,
# grey diamonds and triangles for the composite FEM's condensed and integrated bricks.
FEM_GROUPS = ["coarser FEM (re-rasterised)", "composite FEM, condensed", "composite FEM, integrated"]
FEM_COLOURS = ["black", "0.35", "0.6"]
FEM_MARKERS = ["s", "D", "v"]


def _optional_seconds(value, where):
    """A step time in seconds (>= 0) or None when absent."""
    return None if value is None else _number(value, where, positive=True)


def _rows_with_ok(rows, where, what):
    """(where, row) for each row of the array `rows` found at `where`, each checked to be an object with a boolean
    "ok"; PlotError naming the place otherwise."""
    if not isinstance(rows, list):
        raise PlotError(f"{where}: expected an array of {what}, got {json.dumps(rows)}")
    out = []
    for i, r in enumerate(rows):
        at = f"{where}/{i}"
        if not isinstance(r, dict):
            raise PlotError(f"{at}: expected an object, got {json.dumps(r)}")
        if not isinstance(r.get("ok"), bool):
            raise PlotError(f"{at}/ok: expected true or false, got {json.dumps(r.get('ok'))}")
        out.append((at, r))
    return out


def _fem_resolution_rows(v, path):
    """The "fem_resolutions" rows of validation.json `v` (read from `path`), checked for what the Pareto figure
    reads: label, ok and, when ok, l2_error, dofs and step_seconds."""
    rows = v.get("fem_resolutions", [])
    for where, f in _rows_with_ok(rows, f"{path}: /fem_resolutions", "coarser FEMs"):
        _string(f.get("label"), f"{where}/label")
        if f["ok"]:
            _number(f.get("l2_error"), f"{where}/l2_error", positive=True)
            _number(f.get("dofs"), f"{where}/dofs", positive=True)
            _optional_seconds(f.get("step_seconds"), f"{where}/step_seconds")
    return rows


def _reference_fem(v, path):
    """(DOFs, step seconds) of the reference FEM of validation.json `v`; either is None when not known (no "fem",
    a failed FEM, or the key absent)."""
    fem = v.get("fem")
    if fem is None:
        return None, None
    if not isinstance(fem, dict):
        raise PlotError(f"{path}: /fem: expected an object, got {json.dumps(fem)}")
    if fem.get("ok") is False:
        return None, None
    dofs = fem.get("dofs")
    dofs = None if dofs is None else _number(dofs, f"{path}: /fem/dofs", positive=True)
    return dofs, _optional_seconds(fem.get("step_seconds"), f"{path}: /fem/step_seconds")


def _series_key(v):
    """The override key of a validation's --series ("elasticity.relaxation" of "elasticity.relaxation=false,true"),
    or None without one."""
    series = v.get("series")
    return series.split("=", 1)[0] if isinstance(series, str) and "=" in series else None


def fem_group(row):
    """The Pareto series of a fem_resolutions row, one of FEM_GROUPS: the FEM on a coarser (re-rasterised) grid, or
    the composite FEM's condensed or integrated bricks on the fine grid (rows without "model" are the FEM)."""
    if row.get("model") == "composite_fem":
        return FEM_GROUPS[1] if row.get("condensation") else FEM_GROUPS[2]
    return FEM_GROUPS[0]


def load_pareto(case_dir):
    """The points of a case's Pareto figure, from the validation.json of each study directory of `case_dir` (a
    `validation/run` results directory of one case) and of its fem_resolutions directory:

        {"series": [{"label", "study", "points": [(frames, dofs, step_seconds, l2_error), ...]}, ...],
         "fems": [(label, dofs, step_seconds, l2_error, group), ...], "reference": (dofs, step_seconds),
         "failed": number of failed frame runs and coarse FEMs}

    Each series is one --series value of one study, its points in frame-count order; the fem_resolutions directory's
    own frame run (the scene's default model, also in the studies) is not a series. Failed runs and runs without an
    L2 error are left out. PlotError naming the file for bad input."""
    case_dir = Path(case_dir)
    if not case_dir.exists():
        raise PlotError(f"{case_dir}: does not exist")
    if not case_dir.is_dir():
        raise PlotError(f"{case_dir}: not a directory (expected a validation/run case directory)")
    studies = sorted(d for d in case_dir.iterdir() if d.is_dir() and (d / "validation.json").exists())
    if not studies:
        raise PlotError(f"{case_dir}: no study directory with a validation.json in it (expected a validation/run "
                        "case directory: one `framesim validate -o DIR` directory per study)")
    series, fems, failed = [], [], 0
    reference = (None, None)
    labels = {}  # legend label: study, to tell apart the same series value in two studies
    for d in studies:
        v = load_validation(d)
        path = v["_path"]
        for i, r in enumerate(v["runs"]):
            if r["ok"]:
                _number(r.get("dofs"), f"{path}: /runs/{i}/dofs", positive=True)
                _optional_seconds(r.get("step_seconds"), f"{path}: /runs/{i}/step_seconds")
        dofs, step = _reference_fem(v, path)
        if d.name == FEM_RESOLUTIONS or reference == (None, None):
            reference = (dofs if dofs is not None else reference[0], step if step is not None else reference[1])
        if d.name == FEM_RESOLUTIONS:
            for f in _fem_resolution_rows(v, path):
                if not f["ok"]:
                    failed += 1
                    continue
                fems.append((f["label"], float(f["dofs"]), f.get("step_seconds"), float(f["l2_error"]),
                             fem_group(f)))
            continue
        key = _series_key(v)
        groups = {}
        for r in v["runs"]:
            if not r["ok"] or r.get("l2_error") is None:
                failed += not r["ok"]
                continue
            groups.setdefault(r["series"], []).append(
                (r["frames"], float(r["dofs"]), r.get("step_seconds"), float(r["l2_error"])))
        for value, points in groups.items():
            label = plain_label(f"{key}={value}" if key and value else (value or d.name))
            if labels.setdefault(label, d.name) != d.name:
                label += f" ({d.name})"
            series.append({"label": label, "study": d.name, "points": sorted(points, key=lambda p: p[0])})
    fems.sort(key=lambda f: f[1])
    return {"series": series, "fems": fems, "reference": reference, "failed": failed}


def pareto_front(points):
    """The lower-left envelope of (cost, error) points: those no other point beats in both (cost no higher and
    error lower, or cost lower and error no higher), in increasing cost."""
    front = []
    for x, y in sorted(points):
        if not front or y < front[-1][1]:
            if front and front[-1][0] == x:
                front.pop()
            front.append((x, y))
    return front


def pareto_figure(data, title=None, mpl=None, floor=PARETO_ERROR_FLOOR):
    """The Pareto figure (matplotlib Figure) of load_pareto's `data`: L2 error against step time and against DOFs,
    log-log; None when no run has a positive cost to draw."""
    mpl = mpl or _matplotlib()
    clipped = set()  # (kind, index, point index) of errors drawn on the floor

    def error(e, ident):
        if e < floor:
            clipped.add(ident)
            return floor
        return e

    panels = [(2, "step time [s]"), (1, "DOFs")]  # index into a point: (frames, dofs, step, l2) / (label, ...)
    if not any((p[i] or 0) > 0 for i, _ in panels for s in data["series"] for p in s["points"]) and \
            not any((f[i] or 0) > 0 for i, _ in panels for f in data["fems"]):
        return None
    fig = mpl.figure.Figure(figsize=PARETO_FIGURE_SIZE, dpi=DPI)
    mpl.backends.backend_agg.FigureCanvasAgg(fig)
    axes = fig.subplots(1, 2, sharey=True)
    ref_dofs, ref_step = data["reference"]
    for ax, (i, xlabel) in zip(axes, panels):
        everything = []
        for k, s in enumerate(data["series"]):
            pts = [(p[i], error(p[3], ("s", k, n)), p[0]) for n, p in enumerate(s["points"]) if (p[i] or 0) > 0]
            if not pts:
                continue
            colour = SERIES_COLOURS[k % len(SERIES_COLOURS)]
            ax.plot([p[0] for p in pts], [p[1] for p in pts], color=mpl.colors.to_rgba(colour, 0.6), linewidth=1.0,
                    marker=MARKERS[k % len(MARKERS)], markersize=5.5, markerfacecolor=colour,
                    markeredgewidth=0.6, markeredgecolor="white", label=_text(s["label"]), zorder=3)
            everything += [(x, y, ("frames", p_frames, colour)) for x, y, p_frames in pts]
        for g, group in enumerate(FEM_GROUPS):
            fems = [(f[i], error(f[3], ("f", n, 0)), f[0]) for n, f in enumerate(data["fems"])
                    if f[4] == group and (f[i] or 0) > 0]
            if not fems:
                continue
            colour = FEM_COLOURS[g % len(FEM_COLOURS)]
            ax.plot([f[0] for f in fems], [f[1] for f in fems], color=colour, linestyle=":", linewidth=1.0,
                    marker=FEM_MARKERS[g % len(FEM_MARKERS)], markersize=6.5, markerfacecolor="white",
                    markeredgewidth=1.4, markeredgecolor=colour, label=group, zorder=4)
            for n, (x, y, label) in enumerate(fems):  # above and below in turn: neighbours may share a height
                ax.annotate(_text(label), (x, y), xytext=(4, 5 if n % 2 == 0 else -13), textcoords="offset points",
                            fontsize=8, color=colour, zorder=5)
            everything += [(x, y, ("fem", label, colour)) for x, y, label in fems]
        front = pareto_front([(x, y) for x, y, _ in everything])
        if len(front) > 1:
            ax.step([p[0] for p in front], [p[1] for p in front], where="post", color="0.55", linewidth=7.0,
                    alpha=0.25, solid_capstyle="round", label="Pareto front (all points)", zorder=1)
        on_front = set(front)
        for x, y, (kind, what, colour) in everything:
            if kind == "frames" and (x, y) in on_front:
                ax.annotate(f"{what}", (x, y), xytext=(-4, -11), textcoords="offset points", fontsize=7,
                            color=colour, ha="right", zorder=5)
        ref = ref_step if i == 2 else ref_dofs
        if ref is not None and ref > 0:
            ax.axvline(ref, color="0.3", linestyle="--", linewidth=1.2, zorder=2,
                       label="reference FEM (L2 0 by definition)")
            ax.annotate(f"reference FEM\n{ref:.3g} s" if i == 2 else f"reference FEM\n{int(ref)} DOFs",
                        (ref, 1.0), xycoords=("data", "axes fraction"), xytext=(-4, -4),
                        textcoords="offset points", ha="right", va="top", fontsize=8, color="0.3")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.grid(True, which="major", color="0.88", linewidth=0.8)
        ax.grid(True, which="minor", color="0.95", linewidth=0.6)
        ax.set_xlabel(xlabel)
        if ax.get_xlim()[1] / ax.get_xlim()[0] < 100:
            _label_log_axis(mpl, ax.xaxis, *ax.get_xlim())
    if clipped:
        for ax in axes:
            ax.axhline(floor, color="0.6", linestyle=":", linewidth=0.8, zorder=1)
    lo, hi = axes[0].get_ylim()
    if hi / lo < 100:
        _label_log_axis(mpl, axes[0].yaxis, lo, hi)
    axes[0].set_ylabel("L2 error against the reference FEM")
    axes[0].set_title("against step time")
    axes[1].set_title("against DOFs")
    handles, labels = axes[1].get_legend_handles_labels()
    axes[1].legend(handles, labels, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, fontsize=8)
    if title:
        fig.suptitle(_text(title))
    caption = ("Every frame-model run of the case's studies (one marker and colour per series, joined in "
               "frame-count order; the frame count labels the runs on the Pareto front) and the coarser FEMs "
               "(re-rasterised, labelled by voxel size; composite, cN for bricks of N³ voxels), each against the "
               "reference FEM. Step time: wall-clock seconds of one "
               "solve step. Grey band: the Pareto front (lower-left envelope of all points).")
    frame_clips = sum(1 for c in clipped if c[0] == "s")
    fem_clips = len(clipped) - frame_clips
    if clipped:
        caption += (f" L2 errors below {floor:.0e} (0 included) are drawn on the dotted line at {floor:.0e}: "
                    f"{frame_clips} frame-run and {fem_clips} coarse-FEM points.")
    if data["failed"]:
        caption += f" {data['failed']} failed run{'s' if data['failed'] != 1 else ''} left out."
    fig.text(0.01, -0.01, _text(_wrap(caption, 170)), ha="left", va="top", fontsize=8, color="0.25")
    return fig


def plot_pareto(case_dir, out_file=None, title=None):
    """Draws the Pareto figure of a validation/run case directory (its studies and fem_resolutions) into
    `out_file` (default CASE_DIR/pareto.png); returns the file, or None (nothing written) when no run succeeded
    with a positive cost. PlotError naming the file for bad input."""
    data = load_pareto(case_dir)
    fig = pareto_figure(data, title if title is not None else Path(case_dir).name)
    if fig is None:
        return None
    return _save(fig, Path(out_file) if out_file is not None else Path(case_dir) / PARETO_FILE)


# ---------------------------------------------------------------------------------------------------------------- files

def plot_validation(directory):
    """Draws the figures of one `framesim validate` directory into it; returns the files written."""
    directory = Path(directory)
    validation = load_validation(directory)
    curves = load_centre_line(directory, validation)
    mpl = _matplotlib()
    written = []
    if curves is not None:
        written.append(_save(centreline_figure(validation, curves, mpl), directory / "centreline.png"))
    for by_frames, name in ((True, "error_vs_frames.png"), (False, "error_vs_samples.png")):
        fig = sweep_figure(validation, by_frames, mpl)
        if fig is not None:
            written.append(_save(fig, directory / name))
    return written


def validation_directories(path):
    """`path` when it holds validation.json, else every directory below it that does (sorted); PlotError when
    there is none."""
    path = Path(path)
    if not path.exists():
        raise PlotError(f"{path}: does not exist")
    if not path.is_dir():
        raise PlotError(f"{path}: not a directory (expected a `framesim validate -o DIR` directory)")
    if (path / "validation.json").exists():
        return [path]
    found = sorted(f.parent for f in path.rglob("validation.json"))
    if not found:
        raise PlotError(f"{path}: no validation.json in it or below it (expected a `framesim validate -o DIR` "
                        "directory or a directory of them)")
    return found


def case_directories(path):
    """The validation/run case directories at or below `path`: those with a fem_resolutions study (sorted)."""
    path = Path(path)
    if not path.is_dir():
        return []
    found = [f.parent.parent for f in path.rglob(f"{FEM_RESOLUTIONS}/validation.json")]
    if (path / FEM_RESOLUTIONS / "validation.json").exists():
        found.append(path)
    return sorted(set(found))


def plot(path):
    """Draws the figures of a `framesim validate` directory, or of every one below `path`, and the Pareto figure
    of every case directory at or below it (one with a fem_resolutions study); returns the files."""
    written = []
    for directory in validation_directories(path):
        written += plot_validation(directory)
    for case in case_directories(path):
        pareto = plot_pareto(case)
        if pareto is not None:
            written.append(pareto)
    return written


def main(argv=None):
    import argparse
    parser = argparse.ArgumentParser(prog="python3 -m framesim.plot", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("directories", nargs="+", metavar="DIR",
                        help="a framesim validate output directory, or a directory of them")
    parser.add_argument("-q", "--quiet", action="store_true", help="do not list the files written")
    args = parser.parse_args(argv)
    try:
        require_matplotlib()
        for d in args.directories:
            for f in plot(d):
                if not args.quiet:
                    print(f)
    except MatplotlibMissing as e:
        print(f"framesim.plot: {e}", file=sys.stderr)
        return 1
    except PlotError as e:
        print(f"framesim.plot: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
