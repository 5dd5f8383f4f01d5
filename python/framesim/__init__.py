"""framesim: frame-based, meshless simulation of heterogeneous deformable solids.

The Python face of the C++ library (Gilles, Faure, Bousquet & Pai 2011): load or build a scene, precompute its
material image, frames and shape functions, simulate it, and read the state back as NumPy arrays.

    import framesim
    scene = framesim.load_scene("examples/cantilever.json")
    sim = framesim.Simulation(scene)          # precomputes the frames and shape functions
    report = sim.solve_static()
    tip = sim.positions([[0.2, 0.02, 0.02]])  # (1, 3) deformed position of a material point

Names follow the C++ API (framesim::scene::Scene, Simulation, Precomputation, ...). C++ InputError (a bad scene,
value or file) is raised as framesim.InputError, a ValueError with the same message; a step that does not
converge, where a function must report it, raises framesim.SolverError. Tutorial: docs/python.md.
"""

import json as _json
import os as _os
from pathlib import Path as _Path

import numpy as _np

from . import _framesim
from ._framesim import (  # noqa: F401  (re-exported)
    EmbeddedMesh,
    InputError,
    InternalError,
    LiveSettings,
    MaterialImage,
    PointMap,
    Precomputation,
    ResultWriter,
    Scene,
    SolveReport,
    StepReport,
    VoxelGrid,
    World,
    WorldScene,
    WorldStepReport,
    compare_models,
    frame_dof_count,
    load_scene,
    load_world,
    precompute,
    set_log_level,
    set_threads,
)

__version__ = _framesim.__version__

__all__ = [
    "EmbeddedMesh", "InputError", "InternalError", "LiveSettings", "MaterialImage", "PointMap", "Precomputation",
    "ResultWriter", "Scene", "Simulation", "SolveReport", "SolverError", "StepReport", "VoxelGrid", "World",
    "WorldScene", "WorldStepReport", "compare_models", "frame_dof_count", "load_scene", "load_world", "parse_scene",
    "parse_world", "precompute", "resume", "run", "scene_from_arrays", "set_log_level", "set_threads", "validate", "weights",
    "write_weights", "study",
]



def __getattr__(name):
    """framesim.study (parameter studies on Dask), imported on first use so that `import framesim` needs no Dask
    and `python3 -m framesim.study` runs it as a script."""
    if name == "study":
        import importlib

        return importlib.import_module(".study", __name__)
    raise AttributeError(f"module 'framesim' has no attribute {name!r}")


# Quiet by default in scripts and notebooks; set_log_level("info") shows the stages' progress.
set_log_level("warn")


class SolverError(RuntimeError):
    """A solve that did not converge (or left the state non-finite). `report` holds what was reported: a
    StepReport for a step, the stats or validation dict for run() and validate()."""

    def __init__(self, message, report=None):
        super().__init__(message)
        self.report = report


def _to_json(value, what):
    """`value` (a dict, list, str of JSON) as JSON text; NumPy scalars and arrays become numbers and lists."""
    if isinstance(value, str):
        return value

    def default(o):
        if isinstance(o, _np.ndarray):
            return o.tolist()
        if isinstance(o, _np.generic):
            return o.item()
        if isinstance(o, _os.PathLike):
            return _os.fspath(o)
        raise TypeError(f"{what}: {type(o).__name__} is not a JSON value")

    try:
        return _json.dumps(value, default=default, allow_nan=False)
    except (TypeError, ValueError) as e:
        raise ValueError(f"{what}: not a JSON document: {e}") from None


def parse_scene(scene, file="<dict>", directory=None):
    """A Scene from a dict (or JSON text) in the scene-file format (docs/scene-format.md). `file` names the scene in
    error messages; relative paths in it (meshes, images) are resolved against `directory` (default: the current
    directory). Raises InputError exactly as for a scene file."""
    if not isinstance(scene, (dict, str)):
        raise ValueError(f"parse_scene: expected a dict or JSON text, got {type(scene).__name__}")
    directory = _os.getcwd() if directory is None else _os.fspath(directory)
    return _framesim._parse_scene_text(_to_json(scene, "scene"), str(file), directory)


def scene_from_arrays(E, nu=0.3, rho=1000.0, inside=None, labels=None, label_names=(), voxel_size=None,
                      origin=(0.0, 0.0, 0.0), sections=None, file="<arrays>", directory=None):
    """A Scene whose material image comes from NumPy arrays instead of shapes or a volume file.

    E: (nx, ny, nz) Young's modulus in Pa, indexed [i, j, k] = [x, y, z]; voxels with E = 0 are outside.
    nu, rho: a number or an array of the same shape (Poisson ratio, density in kg/m³).
    inside: optional mask of the same shape; voxels where it is 0/False are outside whatever E says, and voxels
        where it is set need E > 0.
    labels: optional integer array of the same shape: material regions (a stiff inclusion, a layer). Samples and
        weight fits do not straddle a label change, as for the materials of a scene file; without labels the
        whole object is one region ("volume"), right for continuously varying material. label_names name them.
    voxel_size: edge length in metres (a number, or 3 numbers per axis); origin: the grid's lower corner.
    sections: the scene's other sections as a dict (frames, shape_functions, model, samples, elasticity, loads,
        boundary_conditions, analysis, solver, output, contact; no "grid" or "material_image"; "materials" with
        "shapes", if given, are painted over the arrays).
    Voxel (i, j, k) spans origin + [i, i+1] · voxel_size along x, and so on (the grid of docs/scene-format.md).
    """
    if voxel_size is None:
        raise ValueError("scene_from_arrays: voxel_size (metres) is required")
    directory = _os.getcwd() if directory is None else _os.fspath(directory)
    return _framesim._scene_from_arrays(E, nu, rho, inside, labels, [str(n) for n in label_names], voxel_size, origin,
                                        _to_json(sections or {}, "sections"), str(file), directory)


# The compiled Simulation is framesim.Simulation itself (so that a World's bodies are Simulations too); what is
# plain Python is attached to it here.
Simulation = _framesim.Simulation


def _simulation_method(function):
    """Attaches `_sim_NAME` to Simulation as NAME (module-level names stay private)."""
    name = function.__name__.removeprefix("_sim_")
    function.__name__ = function.__qualname__ = name
    setattr(Simulation, name, function)
    return function


def _run_steps(model, steps, what):
    """`steps` steps of a Simulation or World (default: the rest of its analysis), their reports; SolverError at
    the first step that is not accepted."""
    if steps is None:
        steps = max(0, model.scene.steps - model.step_index)
    if steps < 0:
        raise ValueError(f"run: steps must be >= 0, got {steps}")
    reports = []
    for _ in range(int(steps)):
        r = model.step()
        if not r.ok():
            raise SolverError(f"{what} {r.step} (t = {r.time:g}) failed: {r.solve.summary()}", r)
        reports.append(r)
    return reports


@_simulation_method
def _sim_run(self, steps=None):
    """Takes `steps` steps (default: the rest of the scene's analysis) and returns their StepReports. Raises
    SolverError (with the failed report) when a step is not accepted; the state is then the last accepted one."""
    return _run_steps(self, steps, "step")


@_simulation_method
def _sim_solve_static(self):
    """Runs the remaining load steps of a static analysis (all of them from the start) and returns the last
    StepReport: the equilibrium under the full loads. Raises SolverError when a step fails, ValueError for a
    dynamic analysis."""
    if self.scene.analysis != "static":
        raise ValueError(f"solve_static: the scene's analysis is {self.scene.analysis}; use step() or run()")
    reports = self.run()
    if not reports:
        raise ValueError(f"solve_static: all {self.scene.steps} load steps are already done (reset() to start over)")
    return reports[-1]


@_simulation_method
def _sim_point_map(self, points):
    """A PointMap of material points at rest positions `points` ((m, 3), metres): their positions,
    displacements, deformation gradients, stresses and weights for any state. Raises InputError naming the
    point for one more than a voxel outside the object."""
    return _framesim._point_map(self, points)


@_simulation_method
def _sim_positions(self, points, q=None):
    """(m, 3) deformed positions of the material points at rest positions `points` (current state, or `q`):
    rest positions plus displacements()."""
    u = self.displacements(points, q)  # checks the points' shape and type
    return _np.asarray(points, dtype=float).reshape(-1, 3) + u


@_simulation_method
def _sim_displacements(self, points, q=None):
    """(m, 3) displacements of the material points at rest positions `points` (current state, or `q`): the
    model's field, which with the relaxed stiffness (has_fine_field) is its fine field, else the frames'
    skinned field (point_map(points).displacements(q)). Raises InputError naming the point for one more than
    a voxel outside the object."""
    return _framesim._displacements_at(self, points, q)


@_simulation_method
def _sim_weights_at(self, points):
    """scipy.sparse.csr_array (m, frames): the shape functions at rest positions `points`."""
    return self.point_map(points).weights()


@_simulation_method
def _sim_samples(self):
    """The integration samples as a dict of arrays: positions (s, 3), volumes, E, nu, rho, voxel_counts."""
    return _framesim._samples(self)


@_simulation_method
def _sim_sample_stresses(self, q=None):
    """(Cauchy stress (s, 3, 3), von Mises (s,)) at the integration samples, Pa."""
    return _framesim._sample_stresses(self, q)


@_simulation_method
def _sim_voxel_displacements(self):
    """(voxels, u, volumes): every inside voxel's linear index (x fastest), its centre's displacement (n, 3)
    and volume, as framesim validate compares them."""
    return _framesim._voxel_displacements(self)


@_simulation_method
def _sim_embed_mesh(self, vertices, triangles, name="mesh"):
    """An EmbeddedMesh of rest `vertices` ((v, 3), metres) and `triangles` ((t, 3) vertex indices) carried by
    the frames; positions() gives its deformed vertices (positions(q) for other DOFs)."""
    return _framesim._embed_mesh(self, vertices, triangles, str(name))


@_simulation_method
def _sim_output_meshes(self):
    """The scene's /output/meshes (and mesh shapes' embedded meshes) as EmbeddedMesh objects."""
    return _framesim._output_meshes(self)


def _world_run(self, steps=None):
    """Takes `steps` steps of every body together (default: the rest of the world's analysis) and returns their
    WorldStepReports; raises SolverError (with the failed report) when a step is not accepted."""
    return _run_steps(self, steps, "world step")


World.run = _world_run


def parse_world(world, file="<dict>"):
    """A WorldScene from a dict (or JSON text) in the world-file format; relative body files and meshes are
    resolved against the current directory."""
    if not isinstance(world, (dict, str)):
        raise ValueError(f"parse_world: expected a dict or JSON text, got {type(world).__name__}")
    return _framesim._parse_world_text(_to_json(world, "world"), str(file))


def _read_json(path):
    with open(path, encoding="utf-8") as f:
        return _json.load(f)


def run(scene, output, steps=None, overrides=(), checkpoint_every=None):
    """`framesim run SCENE -o OUTPUT`: simulates a scene file (or a world file of several bodies) and writes the
    ParaView series, probes.csv and stats.json into `output`. Returns stats.json as a dict; raises SolverError
    (with that dict) when a step failed, InputError for bad input. A checkpoint is written every
    `checkpoint_every` steps (default 100, 0: none), which resume() continues from."""
    output = _Path(output)
    code = _framesim._run(_os.fspath(scene), _os.fspath(output), steps, list(overrides), checkpoint_every, False)
    return _run_result(f"framesim run {scene}", output, code)


def resume(output, steps=None):
    """`framesim run --resume OUTPUT`: continues the run in `output` from its last checkpoint (with `steps`, to
    that many steps in all), bit-identically to a run never stopped. Returns stats.json as a dict; raises
    InputError when there is no checkpoint or the scene changed since."""
    output = _Path(output)
    code = _framesim._run("", _os.fspath(output), steps, [], None, True)
    return _run_result(f"framesim run --resume {output}", output, code)


def _run_result(command, output, code):
    stats = _read_json(output / "stats.json") if (output / "stats.json").exists() else {}
    if code != 0:
        raise SolverError(f"{command}: a step failed (exit code {code}); see {output / 'stats.json'}", stats)
    return stats


def validate(scene, output, overrides=(), fem_overrides=(), sweep=None, series=None, fem_cache=None,
             fem_subdivision=1, fem_gauss_points=3, fem_coarse=(), check=True):
    """`framesim validate SCENE -o OUTPUT`: the frame model against the reference FEM on the same scene. Writes
    validation.json, tables and plots into `output` and returns validation.json as a dict (the same numbers).
    sweep="frames.count=5,10,20" runs the frame model once per value; series repeats the sweep per value. With
    check=True a failed solve raises SolverError (the dict, failed runs included, is its report)."""
    if not 1 <= int(fem_subdivision) <= 4:
        raise ValueError(f"validate: fem_subdivision must be in 1..4, got {fem_subdivision}")
    if not 2 <= int(fem_gauss_points) <= 4:
        raise ValueError(f"validate: fem_gauss_points must be in 2..4, got {fem_gauss_points}")
    output = _Path(output)
    code = _framesim._validate(_os.fspath(scene), _os.fspath(output), list(overrides), list(fem_overrides), sweep,
                               series, None if fem_cache is None else _os.fspath(fem_cache), int(fem_subdivision),
                               int(fem_gauss_points), list(fem_coarse))
    result = _read_json(output / "validation.json")
    if code != 0 and check:
        raise SolverError(f"framesim validate {scene}: a solve failed (exit code {code})", result)
    return result


def weights(scene, output, slice_axis="z", slice_index=-1, frame=0):
    """`framesim weights SCENE -o OUTPUT`: the precomputation's material, frames and shape functions as ParaView
    images and PNG slices (docs/cli.md)."""
    if slice_axis not in ("x", "y", "z"):
        raise ValueError(f"weights: slice_axis must be 'x', 'y' or 'z', got {slice_axis!r}")
    _framesim._weights(_os.fspath(scene), _os.fspath(output), slice_axis, int(slice_index), int(frame))


def write_weights(scene, pre, output, slice_axis="z", slice_index=-1, frame=0):
    """The files of `framesim weights` (material.vti, weights.vti, frames.vtu, PNG slices, stats.json) for a scene
    and its Precomputation already in memory, e.g. a scene from scene_from_arrays."""
    if slice_axis not in ("x", "y", "z"):
        raise ValueError(f"write_weights: slice_axis must be 'x', 'y' or 'z', got {slice_axis!r}")
    if int(frame) < 0:
        raise ValueError(f"write_weights: frame must be >= 0, got {frame}")
    _framesim._write_weights(scene, pre, _os.fspath(output), slice_axis, int(slice_index), int(frame))
