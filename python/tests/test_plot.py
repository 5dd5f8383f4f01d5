"""framesim.plot: the figures of `framesim validate` from a real validate directory (a small bar, a sweep and a
series), the data they are drawn from, the fitted slopes, both ways of running it, and bad input."""
import csv
import json
import os
import shutil
import struct
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT, bar, cli

PLOT = ROOT / "python" / "framesim" / "plot.py"
PNG = b"\x89PNG\r\n\x1a\n"
FIGURES = ["centreline.png", "error_vs_frames.png", "error_vs_samples.png"]

needs_cli = pytest.mark.skipif(cli() is None, reason="the framesim executable is not built")


@pytest.fixture(scope="module")
def validated(tmp_path_factory):
    """A `framesim validate --sweep --series` directory of the test bar (6 frame runs, about 5 s)."""
    if cli() is None:
        pytest.skip("the framesim executable is not built")
    root = tmp_path_factory.mktemp("validate")
    scene = root / "bar.json"
    scene.write_text(json.dumps(bar()))
    out = root / "out"
    subprocess.run([cli(), "-q", "validate", str(scene), "-o", str(out), "--sweep", "frames.count=2,4,8",
                    "--series", "model.frame_type=affine,quadratic"], check=True, timeout=300)
    return out


@pytest.fixture
def copy_of(validated, tmp_path):
    """A fresh copy of the validate directory, without figures, to plot or to break."""
    out = tmp_path / "v"
    shutil.copytree(validated, out, ignore=shutil.ignore_patterns(*FIGURES))
    return out


def png_size(path):
    data = path.read_bytes()
    assert data[:8] == PNG, path
    assert data[12:16] == b"IHDR", path
    return struct.unpack(">II", data[16:24])


def run_plot(args, env=None, cwd=None):
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, env=env, cwd=cwd, timeout=300)


def plot_module():
    from framesim import plot
    return plot


def test_the_figures_of_a_sweep_are_pictures_of_the_curves(copy_of):
    plot = plot_module()
    written = plot.plot(copy_of)
    assert sorted(p.name for p in written) == sorted(FIGURES)
    import matplotlib.image
    for name in FIGURES:
        width, height = png_size(copy_of / name)
        assert 600 <= width <= 2000 and 400 <= height <= 1200, (name, width, height)
        pixels = matplotlib.image.imread(copy_of / name)
        assert pixels.shape[:2] == (height, width)
        rgb = (pixels[..., :3] * 255).round().astype(int)
        # The first curve is matplotlib's blue (the FEM on the centre line, the first series' L2 on a sweep plot),
        # the second series orange; most of the picture is the white background.
        for colour in ((31, 119, 180), (255, 127, 14)):
            assert np.any(np.all(np.abs(rgb - colour) <= 2, axis=-1)), (name, colour)
        assert np.mean(np.all(rgb == 255, axis=-1)) > 0.5, name


def test_the_centre_line_data_runs_through_the_middle_of_the_bar(validated):
    v = json.loads((validated / "validation.json").read_text())
    assert v["centre_line"] == {"file": "centreline.csv", "axis": "x", "component": "z", "points": 20}
    with (validated / "centreline.csv").open() as f:
        rows = list(csv.DictReader(f))
    runs = {}
    for r in rows:
        runs.setdefault(r["run"], []).append(r)
    assert list(runs) == ["fem", "0", "1", "2", "3", "4", "5"]  # the FEM, then every compared run in order
    for points in runs.values():
        x = [float(p["x"]) for p in points]
        # The 20 voxel centres along x (0.01 m voxels), at the middle voxel (index 1 of 4) across the 0.04 m bar.
        np.testing.assert_allclose(x, 0.005 + 0.01 * np.arange(20), atol=1e-12)
        assert {(float(p["y"]), float(p["z"])) for p in points} == {(0.015, 0.015)}
    fem_z = [float(p["u_z"]) for p in runs["fem"]]
    assert abs(fem_z[0]) < 1e-12 * abs(fem_z[-1])  # the clamped voxel does not move
    assert all(b < a for a, b in zip(fem_z, fem_z[1:])), fem_z  # pulled down at the tip: falling along the bar
    # u_z is the component the FEM moves most along the line.
    largest = {c: max(abs(float(p[f"u_{c}"])) for p in runs["fem"]) for c in "xyz"}
    assert max(largest, key=largest.get) == "z"


def test_the_centre_line_figure_draws_the_csv_values(validated):
    plot = plot_module()
    v = plot.load_validation(validated)
    curves = plot.load_centre_line(validated, v)
    fig = plot.centreline_figure(v, curves)
    ax = fig.axes[0]
    fem = np.array(curves["fem"])
    np.testing.assert_array_equal(ax.lines[0].get_xydata(), fem[:, [0, 5]])
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels[0] == f"FEM ({v['fem']['dofs']} DOFs)"
    assert labels[1:] == [f"{r['series']}, {r['sweep']} ({r['frames']} frames)" for r in v["runs"]]
    assert len(ax.lines) == 1 + len(v["runs"])


def test_the_sweep_legend_gives_the_least_squares_slope(validated):
    plot = plot_module()
    v = plot.load_validation(validated)
    fig = plot.sweep_figure(v, by_frames=True)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert [label.split(",")[0] for label in labels] == ["affine L2", "affine tip", "quadratic L2", "quadratic tip"]
    for label, (series, key) in zip(labels, [("affine", "l2_error"), ("affine", "tip_error"),
                                            ("quadratic", "l2_error"), ("quadratic", "tip_error")]):
        runs = [r for r in v["runs"] if r["series"] == series]
        slope = np.polyfit(np.log([r["frames"] for r in runs]), np.log([r[key] for r in runs]), 1)[0]
        assert label.endswith(f", slope {slope:.2f}"), (label, slope)
    assert fig.axes[0].get_xscale() == "log" and fig.axes[0].get_yscale() == "log"
    # Without a sweep there is no sweep figure.
    assert plot.sweep_figure(dict(v, sweep=None), by_frames=True) is None


def test_fitted_slope_and_plain_label():
    plot = plot_module()
    xs = [5, 10, 20, 40]
    assert plot.fitted_slope(xs, [3.0 * x ** -2 for x in xs]) == pytest.approx(-2.0, rel=1e-12)
    assert plot.fitted_slope(xs + [80], [3.0 * x ** -1.5 for x in xs] + [0.0]) == pytest.approx(-1.5, rel=1e-12)
    assert plot.fitted_slope([5], [0.1]) is None
    assert plot.fitted_slope([5, 5], [0.1, 0.2]) is None
    assert plot.plain_label('samples={"mode":"elaston","target_per_frame":25}') == \
        "samples: mode=elaston target_per_frame=25"
    assert plot.plain_label("frames.count=20") == "frames.count=20"


def test_a_results_tree_gets_the_figures_of_every_validate_directory(validated, tmp_path):
    for study in ("case_a/study_1", "case_b/study_2"):
        shutil.copytree(validated, tmp_path / study, ignore=shutil.ignore_patterns(*FIGURES))
    (tmp_path / "fem_cache").mkdir()
    r = run_plot([str(PLOT), str(tmp_path)], cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    for study in ("case_a/study_1", "case_b/study_2"):
        for name in FIGURES:
            assert str(tmp_path / study / name) in r.stdout.splitlines()
            png_size(tmp_path / study / name)


def test_the_module_runs_with_python_dash_m_and_the_file_without_the_compiled_module(copy_of, tmp_path):
    r = run_plot(["-m", "framesim.plot", "-q", str(copy_of)])  # PYTHONPATH: the built package
    assert r.returncode == 0, r.stderr
    assert all((copy_of / name).exists() for name in FIGURES)
    env = {k: val for k, val in os.environ.items() if k != "PYTHONPATH"}
    assert run_plot(["-c", "import framesim"], env=env, cwd=tmp_path).returncode != 0
    for name in FIGURES:
        (copy_of / name).unlink()
    r = run_plot([str(PLOT), str(copy_of)], env=env, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert sorted(r.stdout.split()) == sorted(str(copy_of / name) for name in FIGURES)


def test_without_matplotlib_it_says_so_and_fails(copy_of, tmp_path):
    blocked = tmp_path / "blocked"
    (blocked / "matplotlib").mkdir(parents=True)
    (blocked / "matplotlib" / "__init__.py").write_text("raise ImportError('No module named matplotlib')\n")
    r = run_plot([str(PLOT), str(copy_of)], env=dict(os.environ, PYTHONPATH=str(blocked)))
    assert r.returncode == 1
    assert "needs matplotlib" in r.stderr and "python3-matplotlib" in r.stderr, r.stderr
    assert not any((copy_of / name).exists() for name in FIGURES)


def plot_error(directory):
    r = run_plot([str(PLOT), str(directory)])
    assert r.returncode == 2, r.stdout + r.stderr
    assert "Traceback" not in r.stderr, r.stderr
    return r.stderr


def test_a_directory_without_validation_json_is_an_error(tmp_path):
    (tmp_path / "empty").mkdir()
    message = plot_error(tmp_path / "empty")
    assert "no validation.json" in message and str(tmp_path / "empty") in message
    assert f"{tmp_path / 'missing'}: does not exist" in plot_error(tmp_path / "missing")
    (tmp_path / "file").write_text("x")
    assert "not a directory" in plot_error(tmp_path / "file")
    with pytest.raises(plot_module().PlotError, match="not found"):
        plot_module().plot_validation(tmp_path / "empty")


def test_malformed_validation_json_names_the_file_and_key(copy_of):
    path = copy_of / "validation.json"
    good = json.loads(path.read_text())
    path.write_text('{"runs": [')
    assert "validation.json: not valid JSON" in plot_error(copy_of)
    path.write_text(json.dumps(dict(good, runs={"a": 1})))
    assert "/runs: expected an array" in plot_error(copy_of)
    bad = json.loads(json.dumps(good))
    bad["runs"][2]["l2_error"] = "small"
    path.write_text(json.dumps(bad))
    assert '/runs/2/l2_error: expected a finite number, got "small"' in plot_error(copy_of)
    bad = dict(good, centre_line=dict(good["centre_line"], axis="w"))
    path.write_text(json.dumps(bad))
    assert '/centre_line/axis: expected "x", "y" or "z", got "w"' in plot_error(copy_of)
    assert not any((copy_of / name).exists() for name in FIGURES)


def test_a_malformed_centre_line_csv_names_the_line_and_column(copy_of):
    path = copy_of / "centreline.csv"
    lines = path.read_text().splitlines()
    broken = lines[:3] + [lines[3].rsplit(",", 1)[0] + ",nan"] + lines[4:]
    path.write_text("\n".join(broken) + "\n")
    assert "centreline.csv: line 4: u_z: expected a finite number, got 'nan'" in plot_error(copy_of)
    path.write_text("\n".join(["run,x,y,z,u_x,u_y"] + lines[1:]) + "\n")
    assert "centreline.csv: line 1: expected the header run,x,y,z,u_x,u_y,u_z" in plot_error(copy_of)
    path.write_text("\n".join(lines[:2] + ["99" + lines[2][3:]]) + "\n")
    assert 'line 3: run: expected "fem" or a run index below 6' in plot_error(copy_of)
    path.unlink()
    assert "centreline.csv: not found" in plot_error(copy_of)


# ------------------------------------------------------------------------------------------------ Pareto figure
# Small synthetic validation/run case directories: two studies (a sweep with a series) and the coarser FEMs.

FEM = {"ok": True, "dofs": 5000, "elements": 200, "integration_points": 5400, "law": "linear", "step_seconds": 2.0}


def frame_run(value, frames, l2, step, ok=True):
    """A row of validation.json's "runs": --series value `value`, `frames` frames (sweep value frames - 1)."""
    return {"label": f"key={value} frames.count={frames - 1}", "series": value, "sweep": str(frames - 1), "ok": ok,
            "failure": "" if ok else "the Newton solve did not converge", "frames": frames, "samples": 40 * frames,
            "dofs": 30 * frames, "l2_error": l2 if ok else None, "max_error": l2 if ok else None,
            "tip_error": l2 if ok else None, "energy_error": -l2 if ok else None, "precompute_seconds": 0.01,
            "step_seconds": step if ok else None}


def coarse_fem(label, dofs, l2, step, ok=True):
    """A row of validation.json's "fem_resolutions"."""
    return {"label": label, "ok": ok, "failure": "" if ok else "the FEM solve did not converge", "voxel_size": 0.1,
            "elements": dofs // 20, "dofs": dofs, "l2_error": l2 if ok else None, "tip_error": l2 if ok else None,
            "energy_error": -l2 if ok else None, "step_seconds": step if ok else None}


def write_validation(directory, runs, series=None, sweep=None, fem_resolutions=()):
    directory.mkdir(parents=True, exist_ok=True)
    (directory / "validation.json").write_text(json.dumps(
        {"fem": FEM, "runs": runs, "series": series, "sweep": sweep, "centre_line": None,
         "fem_resolutions": list(fem_resolutions)}))
    return directory / "validation.json"


def synthetic_case(root):
    """A case directory: a relaxation study (2 series, one failed run, one L2 of exactly 0), a frame-type study and
    the coarser FEMs (one failed)."""
    case = root / "case"
    write_validation(case / "relaxation", [
        frame_run("false", 6, 0.3, 0.002), frame_run("false", 11, 0.1, 0.01), frame_run("false", 21, 0.05, 0.05),
        frame_run("true", 6, 0.004, 0.001), frame_run("true", 11, 0.0, 0.008),
        frame_run("true", 21, None, None, ok=False)],
        series="elasticity.relaxation=false,true", sweep="frames.count=5,10,20")
    write_validation(case / "frame_type", [
        frame_run("affine", 6, 0.6, 0.001), frame_run("affine", 11, 0.4, 0.003),
        frame_run("quadratic", 6, 0.03, 0.004), frame_run("quadratic", 11, 0.02, 0.02)],
        series="model.frame_type=affine,quadratic", sweep="frames.count=5,10")
    write_validation(case / "fem_resolutions", [dict(frame_run("", 11, 0.1, 0.01), label="frames", sweep="")],
                     fem_resolutions=[coarse_fem("h=0.1", 2000, 0.002, 0.5), coarse_fem("h=0.2", 400, 0.03, 0.02),
                                      coarse_fem("h=0.4", 100, None, None, ok=False),
                                      dict(coarse_fem("c4", 300, 0.001, 0.2), model="composite_fem",
                                           coarsening=4, condensation=True)])
    return case


def test_the_pareto_figure_of_a_case_is_a_png(tmp_path):
    plot = plot_module()
    case = synthetic_case(tmp_path)
    out = tmp_path / "figures" / "case_pareto.png"
    out.parent.mkdir()
    assert plot.plot_pareto(case, out, "1. A case") == out
    width, height = png_size(out)
    assert 1000 <= width <= 2500 and 400 <= height <= 1200, (width, height)
    import matplotlib.image
    rgb = (matplotlib.image.imread(out)[..., :3] * 255).round().astype(int)
    # The first series in matplotlib's blue; the coarse FEMs' black squares; mostly white background.
    for colour in ((31, 119, 180), (0, 0, 0)):
        assert np.any(np.all(np.abs(rgb - colour) <= 2, axis=-1)), colour
    assert np.mean(np.all(rgb == 255, axis=-1)) > 0.5
    assert plot.plot_pareto(case) == case / "pareto.png"  # the default file and title
    png_size(case / "pareto.png")


def test_the_pareto_data_leaves_out_failed_runs_and_the_caption_says_so(tmp_path):
    plot = plot_module()
    data = plot.load_pareto(synthetic_case(tmp_path))
    labels = [s["label"] for s in data["series"]]
    assert labels == ["model.frame_type=affine", "model.frame_type=quadratic", "elasticity.relaxation=false",
                      "elasticity.relaxation=true"]
    relaxed = data["series"][3]["points"]
    assert [p[0] for p in relaxed] == [6, 11]  # the failed 21-frame run is left out, in frame-count order
    assert relaxed[1][3] == 0.0
    assert [f[0] for f in data["fems"]] == ["c4", "h=0.2", "h=0.1"]  # the failed h=0.4 is left out; by DOFs
    assert [f[4] for f in data["fems"]] == ["composite FEM, condensed", "coarser FEM (re-rasterised)",
                                            "coarser FEM (re-rasterised)"]
    assert data["failed"] == 2
    assert data["reference"] == (5000, 2.0)
    fig = plot.pareto_figure(data, "a case")
    caption = " ".join(t.get_text().replace("\n", " ") for t in fig.texts)
    assert "below 1e-07 (0 included) are drawn on the dotted line at 1e-07: 1 frame-run and 0 coarse-FEM" in caption
    assert "2 failed runs left out" in caption
    step_axes, dofs_axes = fig.axes
    for ax in fig.axes:
        assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
        assert ax.get_ylim()[0] > 0
    legend = [t.get_text() for t in dofs_axes.get_legend().get_texts()]
    assert legend[:4] == labels
    assert "coarser FEM (re-rasterised)" in legend and "composite FEM, condensed" in legend
    assert "Pareto front (all points)" in legend
    assert any(t.startswith("reference FEM") for t in legend)
    # The reference FEM's vertical lines at its step time and DOFs.
    xs = {ax: [line.get_xdata()[0] for line in ax.get_lines() if line.get_linestyle() == "--"] for ax in fig.axes}
    assert xs[step_axes] == [2.0] and xs[dofs_axes] == [5000]


def test_the_pareto_front_is_the_lower_left_envelope():
    front = plot_module().pareto_front
    assert front([(1, 0.5), (2, 0.6), (3, 0.1), (3, 0.2), (0.5, 0.9), (4, 0.1), (5, 0.01)]) == \
        [(0.5, 0.9), (1, 0.5), (3, 0.1), (5, 0.01)]
    assert front([(1, 1)]) == [(1, 1)] and front([]) == []


def test_a_case_without_a_successful_run_has_no_pareto_figure(tmp_path):
    plot = plot_module()
    case = tmp_path / "case"
    write_validation(case / "study", [frame_run("a", 6, None, None, ok=False)], series="key=a", sweep="x=5")
    assert plot.plot_pareto(case) is None
    assert not (case / "pareto.png").exists()


def test_bad_pareto_input_raises_plot_error_naming_the_file(tmp_path):
    plot = plot_module()
    with pytest.raises(plot.PlotError, match=f"{tmp_path / 'missing'}: does not exist"):
        plot.plot_pareto(tmp_path / "missing")
    (tmp_path / "empty").mkdir()
    with pytest.raises(plot.PlotError, match="no study directory with a validation.json"):
        plot.plot_pareto(tmp_path / "empty")
    case = synthetic_case(tmp_path)
    path = case / "relaxation" / "validation.json"
    good = path.read_text()
    path.write_text('{"runs": [')
    with pytest.raises(plot.PlotError, match=f"{path}: not valid JSON"):
        plot.plot_pareto(case)
    bad = json.loads(good)
    del bad["runs"][1]["dofs"]
    path.write_text(json.dumps(bad))
    with pytest.raises(plot.PlotError, match=f"{path}: /runs/1/dofs: expected a finite number, got null"):
        plot.plot_pareto(case)
    bad = json.loads(good)
    bad["runs"][0]["step_seconds"] = "fast"
    path.write_text(json.dumps(bad))
    with pytest.raises(plot.PlotError, match=f'{path}: /runs/0/step_seconds: expected a finite number, got "fast"'):
        plot.plot_pareto(case)
    path.write_text(good)
    path = case / "fem_resolutions" / "validation.json"
    bad = json.loads(path.read_text())
    bad["fem_resolutions"][0]["l2_error"] = -1
    path.write_text(json.dumps(bad))
    with pytest.raises(plot.PlotError, match=f"{path}: /fem_resolutions/0/l2_error: expected a number >= 0"):
        plot.plot_pareto(case)
    bad["fem_resolutions"] = {"h=0.1": 1}
    path.write_text(json.dumps(bad))
    with pytest.raises(plot.PlotError, match=f"{path}: /fem_resolutions: expected an array"):
        plot.plot_pareto(case)
    assert not (case / "pareto.png").exists()


def test_a_results_tree_gets_the_pareto_figure_of_each_case_from_the_file_alone(tmp_path):
    synthetic_case(tmp_path / "results")
    write_validation(tmp_path / "results" / "other" / "study", [frame_run("a", 6, 0.1, 0.01)], series="k=a",
                     sweep="frames.count=5")  # no fem_resolutions: not a case with a Pareto figure
    env = {k: val for k, val in os.environ.items() if k != "PYTHONPATH"}
    r = run_plot([str(PLOT), str(tmp_path / "results")], env=env, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert str(tmp_path / "results" / "case" / "pareto.png") in r.stdout.splitlines()
    png_size(tmp_path / "results" / "case" / "pareto.png")
    assert not (tmp_path / "results" / "other" / "pareto.png").exists()
    path = tmp_path / "results" / "case" / "fem_resolutions" / "validation.json"
    bad = json.loads(path.read_text())
    bad["fem_resolutions"][1]["ok"] = "yes"
    path.write_text(json.dumps(bad))
    r = run_plot([str(PLOT), str(tmp_path / "results")], env=env, cwd=tmp_path)
    assert r.returncode == 2 and f"{path}: /fem_resolutions/1/ok: expected true or false" in r.stderr, r.stderr


def test_validation_run_embeds_each_case_s_pareto_figure_in_its_page(tmp_path):
    """validation/run's report step (on a copy: its ROOT set to tmp_path) copies the figure and embeds it."""
    import importlib.machinery
    import importlib.util
    loader = importlib.machinery.SourceFileLoader("validation_run", str(ROOT / "validation" / "run"))
    run = importlib.util.module_from_spec(importlib.util.spec_from_loader("validation_run", loader))
    loader.exec_module(run)
    run.ROOT = tmp_path
    results = tmp_path / "results"
    synthetic_case(results)
    suite = {"cases": [{"name": "case", "title": "1. A case", "scene": "scene.json", "set": [],
                        "studies": [{"name": "relaxation", "sweep": "frames.count=5,10,20",
                                     "series": "elasticity.relaxation=false,true"}],
                        "fem_resolutions": [{"label": "h=0.1", "set": []}]},
                       {"name": "not_run", "title": "2. Not run", "scene": "scene.json", "set": [], "studies": [],
                        "fem_resolutions": [{"label": "h=0.1", "set": []}]}]}
    plot = run.load_plot_module()
    for case in suite["cases"]:
        run.draw_pareto(plot, results, case)
    png_size(results / "case" / "pareto.png")
    assert not (results / "not_run").exists()
    run.write_report(suite, results, {})
    page = (tmp_path / "docs" / "validation.md").read_text()
    assert "![case Pareto: L2 error against step time and DOFs](images/validation/case_pareto.png)" in page
    assert "not_run_pareto" not in page
    assert (tmp_path / "docs" / "images" / "validation" / "case_pareto.png").read_bytes() == \
        (results / "case" / "pareto.png").read_bytes()
