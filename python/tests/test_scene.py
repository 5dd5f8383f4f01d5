"""Scenes from files, dicts and NumPy arrays; the precomputation's arrays."""
import json

import numpy as np
import pytest
from conftest import BAR, EXAMPLES, bar

import framesim


def test_load_scene_reads_an_example_and_applies_overrides():
    scene = framesim.load_scene(EXAMPLES / "cantilever.json", ["frames.count=3", "analysis.steps=2"])
    assert scene.name == "cantilever"
    assert scene.file.endswith("cantilever.json")
    assert scene.analysis == "static" and scene.steps == 2
    assert scene.model == "frames" and scene.frame_type == "quadratic"
    assert scene.grid.dims == (41, 8, 8)
    np.testing.assert_allclose(scene.grid.spacing, [0.05, 0.05, 0.05])
    np.testing.assert_allclose(scene.grid.origin, [-0.05, 0, 0])
    assert scene.document["frames"] == {"count": 3}
    assert "VoxelGrid(dims=(41, 8, 8)" in repr(scene.grid)
    assert "cantilever" in repr(scene)


def test_missing_file_and_bad_override_raise_input_error_naming_them(tmp_path):
    missing = tmp_path / "nothing.json"
    with pytest.raises(framesim.InputError, match="nothing.json"):
        framesim.load_scene(missing)
    with pytest.raises(ValueError):  # InputError is a ValueError
        framesim.load_scene(missing)
    with pytest.raises(framesim.InputError, match="frames.count"):
        framesim.load_scene(EXAMPLES / "cantilever.json", ["frames.count"])


def test_parse_scene_takes_dicts_and_text_and_reports_keys():
    scene = framesim.parse_scene(bar(), file="bar.json", directory="/tmp")
    assert isinstance(scene, framesim.Scene)
    assert scene.name == "bar" and scene.frame_type == "affine" and scene.directory == "/tmp"
    assert scene.time_step == 1.0
    assert framesim.parse_scene(json.dumps(BAR)).grid.dims == (20, 4, 4)
    with pytest.raises(framesim.InputError, match=r"bar\.json: unknown key /framse; did you mean 'frames'\?"):
        framesim.parse_scene(bar(framse={"count": 2}), file="bar.json")
    with pytest.raises(framesim.InputError, match="malformed JSON"):
        framesim.parse_scene("{ not json", file="text.json")
    with pytest.raises(framesim.InputError, match="E"):
        framesim.parse_scene(bar(materials=[{"name": "m", "E": -1, "nu": 0.3, "rho": 1000}]))
    with pytest.raises(ValueError, match="expected a dict or JSON text"):
        framesim.parse_scene(42)
    with pytest.raises(ValueError, match="not a JSON document"):
        framesim.parse_scene({"name": object()})
    # NumPy values are JSON numbers and lists.
    doc = bar(frames={"count": np.int64(3)})
    doc["grid"]["bounds"]["max"] = np.array([0.2, 0.04, 0.04])
    assert framesim.precompute(framesim.parse_scene(doc)).frame_count == 4  # 3 automatic + the clamp's


def test_precomputation_arrays_and_weights(bar_scene):
    pre = framesim.precompute(bar_scene)
    assert isinstance(pre, framesim.Precomputation) and isinstance(pre.material, framesim.MaterialImage)
    assert pre.frame_count == 5 and len(pre.frame_names) == 5  # 4 automatic + the clamp region's
    assert pre.frame_names[0] == "root_frame"
    assert pre.frame_positions.shape == (5, 3)
    mat = pre.material
    assert mat.grid.dims == (20, 4, 4)
    for name in ("E", "nu", "rho", "inside", "label"):
        a = getattr(mat, name)
        assert a.shape == (20, 4, 4), name
        assert not a.flags.writeable, name
        with pytest.raises(ValueError):
            a[0, 0, 0] = 1
    assert mat.inside.dtype == np.bool_ and mat.inside.all()
    assert mat.inside_count == 320 and mat.label_names == ["m"]
    np.testing.assert_array_equal(mat.E, 1e5)
    # Zero-copy views keep the precomputation alive.
    E = mat.E
    del pre, mat
    assert E[3, 2, 1] == 1e5
    pre = framesim.precompute(bar_scene)
    W = pre.weights()
    assert W.shape == (320, 5)
    np.testing.assert_allclose(W.sum(axis=1), 1.0, atol=1e-12)  # partition of unity at every inside voxel
    assert (W.data >= 0).all()
    voronoi = pre.voronoi
    assert voronoi.shape == (20, 4, 4) and set(np.unique(voronoi)) == {0, 1, 2, 3, 4}
    # The voxel where frame f sits has its largest weight on f (its Voronoi cell).
    centres = bar_scene.grid.centres()
    for f, c in enumerate(pre.frame_positions):
        v = int(np.argmin(np.linalg.norm(centres - c, axis=1)))
        assert W[[v], :].toarray().argmax() == f
    assert set(pre.timings) >= {"material", "frame placement", "shape functions"}
    assert pre.lloyd_iterations >= 0
    material_only = framesim.precompute(bar_scene, frames=False)
    assert material_only.frame_count == 0 and material_only.voronoi is None


def test_voxel_grid_centres_follow_the_linear_index(bar_scene):
    c = bar_scene.grid.centres()
    assert c.shape == (320, 3)
    # index i + nx (j + ny k): voxel (i, j, k) = (3, 2, 1) at 3 + 20 (2 + 4·1)
    np.testing.assert_allclose(c[3 + 20 * (2 + 4 * 1)], [0.035, 0.025, 0.015])
    assert bar_scene.grid.voxel_count == 320
    assert bar_scene.grid.voxel_volume == pytest.approx(1e-6)


def sections_of(doc):
    """`doc` without the sections the arrays replace."""
    return {k: v for k, v in doc.items() if k not in ("grid", "materials", "shapes")}


def test_a_scene_from_arrays_gives_bit_identical_results_to_the_same_scene_from_json():
    doc = bar()
    # The samples' energy, whose samples follow the labels (the relaxed stiffness sees only E per voxel).
    doc["elasticity"]["relaxation"] = False
    # Two materials: the arrays carry the heterogeneity (a stiff half), and the masked-out voxels are outside.
    doc["materials"].append({"name": "stiff", "E": 1e6, "nu": 0.25, "rho": 2000})
    doc["shapes"].append({"type": "box", "min": [0.1, 0, 0], "max": [0.2, 0.04, 0.04], "material": "stiff"})
    json_scene = framesim.parse_scene(doc, file="two.json")
    json_sim = framesim.Simulation(json_scene)
    json_sim.solve_static()

    mat = framesim.precompute(json_scene, frames=False).material
    arrays_scene = framesim.scene_from_arrays(
        E=np.array(mat.E), nu=np.array(mat.nu), rho=np.array(mat.rho), inside=np.array(mat.inside),
        labels=np.array(mat.label), label_names=mat.label_names, voxel_size=0.01, origin=(0, 0, 0),
        sections=sections_of(doc), file="arrays.json")
    assert arrays_scene.grid.dims == (20, 4, 4)
    arrays_pre = framesim.precompute(arrays_scene)
    np.testing.assert_array_equal(arrays_pre.material.E, mat.E)
    arrays_sim = framesim.Simulation(arrays_scene, arrays_pre)
    arrays_sim.solve_static()
    np.testing.assert_array_equal(arrays_sim.q, json_sim.q)  # bit-identical
    np.testing.assert_array_equal(arrays_pre.frame_positions, json_sim.precomputation.frame_positions)
    assert arrays_pre.material.label_names == ["m", "stiff"]
    np.testing.assert_array_equal(arrays_pre.material.label, mat.label)
    # Without labels the object is one region: the samples straddle the material change, and the solution differs.
    unlabelled = framesim.Simulation(framesim.scene_from_arrays(
        E=np.array(mat.E), nu=np.array(mat.nu), rho=np.array(mat.rho), voxel_size=0.01, sections=sections_of(doc)))
    assert unlabelled.precomputation.material.label_names == ["volume"]
    unlabelled.solve_static()
    assert not np.array_equal(unlabelled.q, json_sim.q)


def test_scene_from_arrays_takes_fortran_and_c_order_alike_and_indexes_x_first():
    E = np.full((6, 3, 2), 1e5)
    E[0, :, :] = 0.0  # the x = 0 slab outside
    sections = {"frames": {"count": 2}, "model": {"frame_type": "affine"}}
    c_order = framesim.precompute(framesim.scene_from_arrays(E, voxel_size=0.01, sections=sections), frames=False)
    f_order = framesim.precompute(framesim.scene_from_arrays(np.asfortranarray(E), voxel_size=[0.01, 0.01, 0.01],
                                                             sections=sections), frames=False)
    np.testing.assert_array_equal(c_order.material.E, E)
    np.testing.assert_array_equal(f_order.material.E, E)
    assert not c_order.material.inside[0].any() and c_order.material.inside[1:].all()
    np.testing.assert_allclose(c_order.material.nu[1:], 0.3)
    np.testing.assert_allclose(c_order.material.rho[1:], 1000.0)
    # NumPy scalars are numbers too.
    scalars = framesim.precompute(framesim.scene_from_arrays(E, nu=np.float32(0.25), rho=np.int64(900),
                                                             voxel_size=np.float32(0.01), sections=sections), False)
    np.testing.assert_allclose(scalars.material.nu[1:], 0.25)
    np.testing.assert_allclose(scalars.material.rho[1:], 900.0)
    np.testing.assert_allclose(scalars.material.grid.spacing, 0.01, rtol=1e-7)


def test_scene_from_arrays_errors_name_the_argument_and_the_shape():
    E = np.full((4, 3, 2), 1e5)
    with pytest.raises(ValueError, match=r"E: expected a 3-D array of shape \(nx, ny, nz\), got \(4, 6\)"):
        framesim.scene_from_arrays(E.reshape(4, 6), voxel_size=0.01)
    with pytest.raises(ValueError, match=r"nu: expected an array of shape \(4, 3, 2\), got \(4, 3\)"):
        framesim.scene_from_arrays(E, nu=np.full((4, 3), 0.3), voxel_size=0.01)
    with pytest.raises(ValueError, match=r"inside: expected an array of shape \(4, 3, 2\)"):
        framesim.scene_from_arrays(E, inside=np.ones((2, 3, 4), bool), voxel_size=0.01)
    with pytest.raises(ValueError, match="rho: expected a number or a numeric array"):
        framesim.scene_from_arrays(E, rho=np.array(["a"] * 24).reshape(4, 3, 2), voxel_size=0.01)
    with pytest.raises(ValueError, match="voxel_size"):
        framesim.scene_from_arrays(E)
    with pytest.raises(ValueError, match=r"origin: expected an array of shape \(m, 3\)"):
        framesim.scene_from_arrays(E, voxel_size=0.01, origin=(0, 0))
    with pytest.raises(framesim.InputError, match="voxel_size must be > 0"):
        framesim.scene_from_arrays(E, voxel_size=-0.01)
    hole = E.copy()
    hole[1, 1, 1] = 0.0
    with pytest.raises(framesim.InputError, match=r"E\[1, 1, 1\] is 0 Pa inside the mask"):
        framesim.scene_from_arrays(hole, inside=np.ones(E.shape, bool), voxel_size=0.01, file="holes.json")
    negative = E.copy()
    negative[2, 0, 1] = -5.0
    with pytest.raises(framesim.InputError, match="holes.json"):
        framesim.scene_from_arrays(negative, voxel_size=0.01, file="holes.json")
    with pytest.raises(framesim.InputError):
        framesim.scene_from_arrays(E, nu=0.7, voxel_size=0.01)
    with pytest.raises(framesim.InputError, match="/grid: the material image is given"):
        framesim.scene_from_arrays(E, voxel_size=0.01, sections={"grid": BAR["grid"]})
    with pytest.raises(framesim.InputError, match="framse"):
        framesim.scene_from_arrays(E, voxel_size=0.01, sections={"framse": {}})
    with pytest.raises(ValueError, match=r"labels\[0, 0, 0\] = -1: inside voxels need an integer label"):
        framesim.scene_from_arrays(E, labels=np.full(E.shape, -1), voxel_size=0.01)
    with pytest.raises(ValueError, match="label_names: 1 names for labels up to 2"):
        framesim.scene_from_arrays(E, labels=np.full(E.shape, 2), label_names=["a"], voxel_size=0.01)
    with pytest.raises(ValueError, match="label_names: given without labels"):
        framesim.scene_from_arrays(E, label_names=["a"], voxel_size=0.01)
    named = framesim.precompute(framesim.scene_from_arrays(E, labels=np.full(E.shape, 1), voxel_size=0.01), False)
    assert named.material.label_names == ["label_0", "label_1"]
    with pytest.raises(framesim.InputError):  # no inside voxel at all
        framesim.precompute(framesim.scene_from_arrays(np.zeros((4, 3, 2)), voxel_size=0.01))
