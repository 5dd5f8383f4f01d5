"""The examples in python/examples/ run at small size and write what they say."""
import json
import os
import subprocess
import sys
from pathlib import Path

from conftest import ROOT

EXAMPLES = ROOT / "python" / "examples"
PNG = b"\x89PNG\r\n\x1a\n"


def run_example(name, *args):
    env = dict(os.environ)
    env.setdefault("MPLBACKEND", "Agg")
    result = subprocess.run([sys.executable, str(EXAMPLES / name), *args], env=env, capture_output=True, text=True,
                            timeout=600)
    assert result.returncode == 0, result.stdout + result.stderr
    return result.stdout


def test_the_frames_sweep_writes_its_plot_and_an_error_that_falls_with_the_frames(tmp_path):
    # The samples' energy: a reduction that converges to the FEM as frames are added. (The relaxed stiffness, the
    # linear law's default, gives its fine model's static answer whatever the frames: a flat line.)
    out = run_example("frames_sweep.py", "--small", "--set", "elasticity.relaxation=false", "--output", str(tmp_path))
    assert "L2 error" in out
    sweep = json.loads((tmp_path / "sweep.json").read_text())
    runs = sweep["runs"]
    assert [r["frames_count"] for r in runs] == [2, 4, 8]
    errors = [r["l2_error"] for r in runs]
    assert all(b < a for a, b in zip(errors, errors[1:])), errors  # more frames, less error
    assert 0 < errors[-1] < 0.5 and sweep["l2_rate"] < -0.5
    assert (tmp_path / "error_vs_frames.png").read_bytes()[:8] == PNG


def test_the_animation_export_writes_a_series_pictures_and_a_gif(tmp_path):
    run_example("export_animation.py", "--steps", "10", "--every", "5", "--output", str(tmp_path))
    frames = sorted((tmp_path / "png").glob("frame_*.png"))
    assert [f.name for f in frames] == ["frame_000000.png", "frame_000005.png", "frame_000010.png"]
    assert all(f.read_bytes()[:8] == PNG for f in frames)
    assert (tmp_path / "animation.gif").read_bytes()[:6] in (b"GIF89a", b"GIF87a")
    assert len(list((tmp_path / "surface").glob("*.vtu"))) == 3 and (tmp_path / "surface.pvd").exists()
    records = json.loads((tmp_path / "animation.json").read_text())["records"]
    assert len(records) == 3


def test_the_examples_reject_bad_arguments(tmp_path):
    result = subprocess.run([sys.executable, str(EXAMPLES / "frames_sweep.py"), "--frames", "0,x"],
                            capture_output=True, text=True)
    assert result.returncode != 0 and "comma-separated list of integers" in result.stderr
    result = subprocess.run([sys.executable, str(EXAMPLES / "export_animation.py"), "--scene",
                             str(ROOT / "examples" / "cantilever.json"), "--output", str(tmp_path)],
                            capture_output=True, text=True)
    assert result.returncode != 0
