"""Shared fixtures of the Python module's tests: small scenes that precompute and solve in well under a second."""
import copy
import os
from pathlib import Path

import pytest

import framesim

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = Path(os.environ.get("FRAMESIM_EXAMPLES", ROOT / "examples"))

# A 0.2 × 0.04 × 0.04 m bar of 20 × 4 × 4 voxels, clamped at x = 0, pulled down at its tip.
BAR = {
    "name": "bar",
    "grid": {"voxel_size": 0.01, "bounds": {"min": [0, 0, 0], "max": [0.2, 0.04, 0.04]}},
    "materials": [{"name": "m", "E": 1e5, "nu": 0.3, "rho": 1000}],
    "shapes": [{"type": "box", "min": [0, 0, 0], "max": [0.2, 0.04, 0.04], "material": "m"}],
    "frames": {"count": 4},
    "model": {"frame_type": "affine"},
    "elasticity": {"law": "linear"},
    "boundary_conditions": [{"type": "clamp", "name": "root", "region": {"min": [0, 0, 0], "max": [0.01, 0.04, 0.04]}}],
    "loads": [{"type": "force", "name": "tip", "region": {"min": [0.19, 0, 0], "max": [0.2, 0.04, 0.04]},
               "force": [0, 0, -0.05]}],
    "analysis": {"type": "static", "steps": 2},
    "output": {"probes": [{"name": "tip", "point": [0.195, 0.02, 0.02]}]},
}


def bar(**changes):
    """A copy of BAR with top-level sections replaced (None removes one)."""
    doc = copy.deepcopy(BAR)
    for key, value in changes.items():
        if value is None:
            doc.pop(key, None)
        else:
            doc[key] = value
    return doc


def dynamic_bar():
    return bar(analysis={"type": "dynamic", "steps": 3, "time_step": 0.01},
               loads=[{"type": "gravity", "acceleration": [0, 0, -9.81]}])


@pytest.fixture
def bar_scene():
    return framesim.parse_scene(bar(), file="bar.json")


@pytest.fixture
def bar_sim(bar_scene):
    return framesim.Simulation(bar_scene)


@pytest.fixture
def dynamic_sim():
    return framesim.Simulation(framesim.parse_scene(dynamic_bar(), file="dynamic_bar.json"))


def cli():
    """The framesim executable the build made (ctest passes it), or None."""
    path = os.environ.get("FRAMESIM_CLI")
    if path and Path(path).exists():
        return path
    candidate = ROOT / "build" / "framesim"
    return str(candidate) if candidate.exists() else None
