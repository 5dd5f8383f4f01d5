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

The data: validation.json's "runs" (frames, samples, series, sweep, l2_error, tip_error), "fem" (dofs) and
"centre_line" (axis, component; null when no frame run was compared), and centreline.csv (run,x,y,z,u_x,u_y,u_z
in metres; run is "fem" or the run's index in "runs"). The fitted slope is the least-squares slope of
log(error) against log(frames) (or samples): the observed convergence rate.

The module imports nothing of the compiled framesim extension, so the file runs on its own (validation/run loads
it by path). Figures render on matplotlib's Agg canvas (no display; no pyplot, so a caller's backend and figures
are left alone). Exit status: 0; 1 when matplotlib cannot be imported; 2 for bad input (no validation.json, a
malformed file), the message naming the file, key and value.
As functions: plot(path) for either kind of directory, plot_validation(directory) for one validate directory;
both return the files written and raise PlotError (a ValueError) for bad input.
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
    if not isinstance(runs, list):
        raise PlotError(f"{path}: /runs: expected an array of runs, got {json.dumps(runs)}")
    for i, r in enumerate(runs):
        where = f"{path}: /runs/{i}"
        if not isinstance(r, dict):
            raise PlotError(f"{where}: expected an object, got {json.dumps(r)}")
        for key in ("label", "series", "sweep"):
            _string(r.get(key), f"{where}/{key}")
        if not isinstance(r.get("ok"), bool):
            raise PlotError(f"{where}/ok: expected true or false, got {json.dumps(r.get('ok'))}")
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


def plot(path):
    """Draws the figures of a `framesim validate` directory, or of every one below `path`; returns the files."""
    written = []
    for directory in validation_directories(path):
        written += plot_validation(directory)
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
