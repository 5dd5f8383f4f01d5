"""Embedded meshes, result files, model comparison and the CLI's commands (run, validate, weights)."""
import json
import subprocess
from pathlib import Path

import numpy as np
import pytest
from conftest import EXAMPLES, ROOT, bar, cli

import framesim

BAR_1D = ROOT / "validation" / "scenes" / "bar_1d.json"


def test_an_embedded_mesh_moves_with_the_frames(bar_sim):
    vertices = np.array([[0.02, 0.01, 0.01], [0.18, 0.01, 0.01], [0.18, 0.03, 0.03], [0.02, 0.03, 0.03]])
    triangles = np.array([[0, 1, 2], [0, 2, 3]])
    mesh = bar_sim.embed_mesh(vertices, triangles, name="quad")
    assert isinstance(mesh, framesim.EmbeddedMesh)
    assert mesh.name == "quad" and mesh.outside_vertices == 0
    np.testing.assert_array_equal(mesh.rest_vertices, vertices)
    np.testing.assert_array_equal(mesh.triangles, triangles)
    np.testing.assert_allclose(mesh.positions(), vertices, atol=1e-15)
    np.testing.assert_allclose(mesh.positions(bar_sim.rest_q.ravel()), vertices, atol=1e-15)
    with pytest.raises(ValueError, match=r"q: expected an array of shape \(5, 12\)"):
        mesh.positions(np.zeros(3))
    bar_sim.solve_static()
    np.testing.assert_allclose(mesh.positions(), bar_sim.positions(vertices), atol=1e-15)
    with pytest.raises(ValueError, match=r"triangles\[1, 2\] = 4: not a vertex index"):
        bar_sim.embed_mesh(vertices, [[0, 1, 2], [0, 2, 4]])
    with pytest.raises(ValueError, match=r"triangles: expected an integer array of shape \(t, 3\)"):
        bar_sim.embed_mesh(vertices, [0, 1, 2])
    with pytest.raises(framesim.InputError, match="vertex 1"):
        bar_sim.embed_mesh([[0.1, 0.02, 0.02], [3, 3, 3], [0.1, 0.03, 0.02]], [[0, 1, 2]], name="far")
    assert bar_sim.output_meshes() == []


def test_the_scene_output_meshes_of_a_mesh_example():
    scene = framesim.load_scene(EXAMPLES / "finger.json", ["frames.count=6"])
    sim = framesim.Simulation(scene)
    meshes = sim.output_meshes()
    assert [m.name for m in meshes] == ["finger_skin"]
    skin = meshes[0]
    assert skin.triangles.shape[1] == 3 and skin.rest_vertices.shape[1] == 3
    np.testing.assert_allclose(skin.positions(sim.q), skin.rest_vertices, atol=1e-12)


def test_the_result_writer_writes_the_run_series(tmp_path, bar_sim):
    writer = framesim.ResultWriter(bar_sim, tmp_path / "out")
    writer.write()
    bar_sim.step()
    writer.write()
    for name in ("surface.pvd", "frames.pvd", "samples.pvd", "probes.csv"):
        assert (tmp_path / "out" / name).exists(), name
    assert len(list((tmp_path / "out" / "surface").glob("*.vtu"))) == 2
    u = writer.probe_displacements()
    np.testing.assert_allclose(u, bar_sim.displacements([[0.195, 0.02, 0.02]]), atol=1e-15)
    writer.write_picture(tmp_path / "out" / "deformed.png")
    assert (tmp_path / "out" / "deformed.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(framesim.InputError):
        framesim.ResultWriter(bar_sim, "/proc/no/such/dir")


def test_compare_models_gives_the_numbers_framesim_validate_reports(tmp_path):
    result = framesim.validate(BAR_1D, tmp_path / "v", overrides=["elasticity.relaxation=false"])
    run = result["runs"][0]
    assert run["l2_error"] < 1e-6  # exact in 1D with the samples' energy
    fem = framesim.Simulation(framesim.load_scene(BAR_1D, ["model.kind=fem", "model.subdivision=1",
                                                           "model.gauss_points=3"]))
    assert fem.is_fem and fem.frame_type == "node" and fem.dofs_per_frame == 3
    fem.solve_static()
    frames = framesim.Simulation(framesim.load_scene(BAR_1D, ["elasticity.relaxation=false"]))
    frames.solve_static()
    c = framesim.compare_models(frames, fem)
    assert c["l2_error"] == pytest.approx(run["l2_error"], rel=1e-9, abs=1e-15)
    assert c["max_error"] == pytest.approx(run["max_error"], rel=1e-9, abs=1e-15)
    assert c["probes"][0]["name"] == "tip"
    np.testing.assert_allclose(c["probes"][0]["reference"], run["probes"]["tip"]["fem"], rtol=1e-12)
    np.testing.assert_allclose(c["probes"][0]["model"], run["probes"]["tip"]["frames"], rtol=1e-12)
    assert c["voxel_error"].shape == (62, 2, 2)
    assert np.isfinite(c["energy_error"]) and c["energy_model"] > 0 and c["energy_reference"] > 0
    same = framesim.compare_models(fem, fem)
    assert same["l2_error"] == 0 and same["max_error"] == 0 and np.nanmax(same["voxel_error"]) == 0


def test_the_composite_fem_solves_the_bar_from_python_on_its_bricks(tmp_path):
    # The 1D bar on bricks of 2³ voxels (brick boundaries at the odd voxel indices, so one lies on the left grip's
    # far face): a mesh model like the FEM, whose nodes are the bricks', close to the FEM's answer.
    scene = framesim.load_scene(BAR_1D, ["model.kind=composite_fem", "model.coarsening=2",
                                         "model.coarse_offset=[1,0,0]"])
    assert scene.model == "composite_fem"
    composite = framesim.Simulation(scene)
    assert composite.is_fem and composite.frame_type == "node" and composite.dofs_per_frame == 3
    composite.solve_static()
    fem = framesim.Simulation(framesim.load_scene(BAR_1D, ["model.kind=fem"]))
    fem.solve_static()
    assert composite.dof_count < fem.dof_count
    c = framesim.compare_models(composite, fem)
    assert 0 < c["l2_error"] < 1e-3  # docs/validation.md, bar_1d "FEM resolution": c2 9.7e-4% L2
    assert np.all(np.isfinite(composite.displacements([[0.3, 0.01, 0.01], [0.615, 0.01, 0.01]])))


@pytest.mark.skipif(cli() is None, reason="the framesim executable is not built")
def test_validate_from_python_matches_the_cli(tmp_path):
    from_python = framesim.validate(BAR_1D, tmp_path / "py", sweep="frames.count=0,1")
    subprocess.run([cli(), "-q", "validate", str(BAR_1D), "-o", str(tmp_path / "cli"), "--sweep", "frames.count=0,1"],
                   check=True)
    from_cli = json.loads((tmp_path / "cli" / "validation.json").read_text())
    assert len(from_python["runs"]) == 2
    for a, b in zip(from_python["runs"], from_cli["runs"]):
        for key in ("l2_error", "max_error", "energy_error"):
            assert a[key] == b[key], key
    assert (tmp_path / "py" / "table.md").exists() and (tmp_path / "py" / "centreline.csv").exists()


def test_validate_argument_errors(tmp_path):
    with pytest.raises(ValueError, match="fem_subdivision"):
        framesim.validate(BAR_1D, tmp_path, fem_subdivision=7)
    with pytest.raises(ValueError, match="fem_gauss_points"):
        framesim.validate(BAR_1D, tmp_path, fem_gauss_points=1)
    with pytest.raises(framesim.InputError, match="frames.count"):
        framesim.validate(BAR_1D, tmp_path, sweep="frames.count")


@pytest.mark.skipif(cli() is None, reason="the framesim executable is not built")
def test_run_from_python_matches_the_cli(tmp_path):
    scene = tmp_path / "bar.json"
    scene.write_text(json.dumps(bar()))
    stats = framesim.run(scene, tmp_path / "py", overrides=["frames.count=3"])
    subprocess.run([cli(), "-q", "run", str(scene), "-o", str(tmp_path / "cli"), "--set", "frames.count=3"],
                   check=True)
    from_cli = json.loads((tmp_path / "cli" / "stats.json").read_text())
    def numbers(steps):  # every step's energies, iterations and norms (not its wall-clock times)
        return [{k: v for k, v in step.items() if not k.endswith("_seconds")} for step in steps]

    assert numbers(stats["steps"]) == numbers(from_cli["steps"])
    assert stats["frames"] == from_cli["frames"] == 4
    assert (tmp_path / "py" / "surface.pvd").exists()
    assert (tmp_path / "py" / "probes.csv").read_text() == (tmp_path / "cli" / "probes.csv").read_text()
    once = framesim.run(scene, tmp_path / "one", steps=1)
    assert len(once["steps"]) == 1


def test_resume_continues_a_run_to_the_same_files(tmp_path):
    scene = tmp_path / "bar.json"
    scene.write_text(json.dumps(bar(analysis={"type": "dynamic", "steps": 12, "time_step": 0.01})))
    whole = framesim.run(scene, tmp_path / "whole", steps=20, checkpoint_every=5)
    framesim.run(scene, tmp_path / "part", steps=12, checkpoint_every=5)
    resumed = framesim.resume(tmp_path / "part", steps=20)
    assert resumed["resumed"] == [{"from_step": 10, "time": pytest.approx(0.1)}]
    assert (tmp_path / "part" / "probes.csv").read_text() == (tmp_path / "whole" / "probes.csv").read_text()
    assert resumed["final_probe_displacements"] == whole["final_probe_displacements"]
    with pytest.raises(framesim.InputError, match="checkpoint.bin"):
        framesim.resume(tmp_path / "nowhere")


def test_run_reports_a_failed_solve_as_solver_error(tmp_path):
    scene = tmp_path / "hard.json"
    scene.write_text(json.dumps(bar(solver={"max_iterations": 1, "gradient_tolerance": 1e-14},
                                    elasticity={"law": "corotational"},
                                    loads=[{"type": "force", "region": {"min": [0.19, 0, 0], "max": [0.2, 0.04, 0.04]},
                                            "force": [0, 0, -50]}])))
    with pytest.raises(framesim.SolverError) as e:
        framesim.run(scene, tmp_path / "out")
    assert isinstance(e.value.report, dict) and "steps" in e.value.report
    with pytest.raises(framesim.InputError, match="nothing.json"):
        framesim.run(tmp_path / "nothing.json", tmp_path / "out2")


def test_weights_writes_the_precomputation_files(tmp_path):
    scene = tmp_path / "bar.json"
    scene.write_text(json.dumps(bar()))
    framesim.weights(scene, tmp_path / "w", slice_axis="y", frame=1)
    for name in ("material.vti", "weights.vti", "frames.vtu", "stats.json"):
        assert (tmp_path / "w" / name).exists(), name
    with pytest.raises(ValueError, match="slice_axis"):
        framesim.weights(scene, tmp_path / "w", slice_axis="w")


def test_write_weights_writes_a_scene_built_in_memory(tmp_path):
    E = np.full((10, 4, 3), 1e5)
    E[5:, :, :] = 1e7
    scene = framesim.scene_from_arrays(E, labels=(E > 1e6).astype(int), voxel_size=0.01,
                                       sections={"frames": {"count": 3}})
    pre = framesim.precompute(scene)
    framesim.write_weights(scene, pre, tmp_path / "mem", slice_axis="z", frame=2)
    for name in ("material.vti", "weights.vti", "frames.vtu", "slice_weight_frame2.png", "stats.json"):
        assert (tmp_path / "mem" / name).exists(), name
    stats = json.loads((tmp_path / "mem" / "stats.json").read_text())
    assert stats["frames"]["total"] == 3
    assert set(stats["frames"]["per_material"]) <= {"label_0", "label_1"}
    with pytest.raises(framesim.InputError, match="--frame 5"):
        framesim.write_weights(scene, pre, tmp_path / "bad", frame=5)
    with pytest.raises(framesim.InputError, match="no frames"):
        framesim.write_weights(scene, framesim.precompute(scene, frames=False), tmp_path / "none")
    with pytest.raises(ValueError, match="slice_axis"):
        framesim.write_weights(scene, pre, tmp_path / "bad", slice_axis="q")


def test_module_level_settings():
    assert framesim.frame_dof_count("affine") == 12
    assert framesim.frame_dof_count("quadratic") == 30
    assert framesim.frame_dof_count("node") == 3
    with pytest.raises(framesim.InputError, match="cubic"):
        framesim.frame_dof_count("cubic")
    framesim.set_log_level("error")
    framesim.set_log_level("warn")
    with pytest.raises(ValueError, match="set_log_level"):
        framesim.set_log_level("loud")
    framesim.set_threads(1)
    framesim.set_threads(0)
    with pytest.raises(ValueError, match="set_threads"):
        framesim.set_threads(-2)
    assert framesim.__version__ == "0.1.0"
    assert issubclass(framesim.InputError, ValueError)
    assert issubclass(framesim.InternalError, RuntimeError)
    assert issubclass(framesim.SolverError, RuntimeError)


def public_names():
    """Every public function of the package and every public attribute of its classes."""
    names = set()
    for name in framesim.__all__:
        obj = getattr(framesim, name)
        names.add(name)
        if isinstance(obj, type) and not issubclass(obj, BaseException):
            names.update(a for a in vars(obj) if not a.startswith("_"))
            for base in obj.__mro__[1:]:
                if base.__module__.startswith("framesim"):
                    names.update(a for a in vars(base) if not a.startswith("_"))
    return names


def test_every_binding_is_called_by_the_tests():
    """Each public name appears in the test sources (as .name, name( or "name"), so a binding added without a
    test fails here."""
    text = "\n".join(p.read_text() for p in Path(__file__).parent.glob("test_*.py"))
    missing = sorted(n for n in public_names()
                     if not any(pattern in text for pattern in (f".{n}", f"{n}(", f'"{n}"', f"{n} =")))
    assert not missing, f"bindings no test calls: {missing}"


def test_precompute_places_frames_as_framesim_run_does(tmp_path):
    """frames.placement = "error_insertion" (and frames.density) are honoured by precompute() and Simulation(), so
    a model built in Python is the one validate() measures."""
    doc = bar(frames={"count": 4, "placement": "error_insertion"})
    scene_file = tmp_path / "insertion.json"
    scene_file.write_text(json.dumps(doc))
    scene = framesim.load_scene(scene_file)
    plain = framesim.precompute(framesim.parse_scene(bar()))
    inserted = framesim.precompute(scene)
    assert inserted.frame_count == plain.frame_count
    assert not np.array_equal(inserted.frame_positions, plain.frame_positions)
    model = framesim.Simulation(scene)
    np.testing.assert_array_equal(model.precomputation.frame_positions, inserted.frame_positions)
    model.solve_static()
    fem = framesim.Simulation(framesim.load_scene(scene_file, ["model.kind=fem"]))
    assert fem.precomputation.frame_count == 0  # an FEM needs the material image only
    fem.solve_static()
    run = framesim.validate(scene_file, tmp_path / "v")["runs"][0]
    assert framesim.compare_models(model, fem)["l2_error"] == pytest.approx(run["l2_error"], rel=1e-12)
