"""World: several bodies stepped together with contact between them."""
import numpy as np
import pytest

import framesim


def box_body(name, lo, hi, E):
    return {"name": name,
            "grid": {"voxel_size": 0.01, "bounds": {"min": lo, "max": hi}},
            "materials": [{"name": "m", "E": E, "nu": 0.3, "rho": 1000}],
            "shapes": [{"type": "box", "min": lo, "max": hi, "material": "m"}],
            "frames": {"count": 4}, "model": {"frame_type": "affine"},
            "loads": [{"type": "gravity", "acceleration": [0, 0, -9.81]}]}


def two_blocks(steps=20, **contact):
    """A 0.1 × 0.1 × 0.04 m base 0.5 mm above the ground and a 6 cm cube 5 mm above it."""
    return {"name": "two_blocks",
            "bodies": [box_body("base", [0, 0, 0.0005], [0.1, 0.1, 0.0405], 1e5),
                       box_body("cube", [0.02, 0.02, 0.0455], [0.08, 0.08, 0.1055], 1e6)],
            "contact": {"friction": 0.5, "dhat": 2e-4,
                        "obstacles": [{"type": "plane", "name": "ground", "normal": [0, 0, 1]}], **contact},
            "analysis": {"type": "dynamic", "steps": steps, "time_step": 0.005}}


@pytest.fixture(scope="module")
def world():
    return framesim.World(framesim.parse_world(two_blocks(), file="two_blocks.json"))


def test_a_world_steps_its_bodies_together_and_keeps_them_apart(world):
    scene = world.scene
    assert isinstance(scene, framesim.WorldScene)
    assert scene.name == "two_blocks" and scene.file == "two_blocks.json"
    assert scene.body_names == ["base", "cube"] and scene.steps == 20 and scene.time_step == 0.005
    assert [s.name for s in scene.bodies] == ["base", "cube"]
    assert "2 bodies (base, cube)" in repr(scene)
    assert world.body_count == 2 and world.body_names == ["base", "cube"] and world.has_body_contact
    base, cube = world.bodies
    assert isinstance(cube, framesim.Simulation) and cube.in_world and not base.is_fem
    assert cube.q.shape == (4, 12)
    z0 = cube.positions([0.05, 0.05, 0.0455])[0, 2]
    reports = world.run()
    assert len(reports) == 20 and world.step_index == 20 and world.time == pytest.approx(0.1)
    r = reports[-1]
    assert isinstance(r, framesim.WorldStepReport) and r.ok() and r.accepted and r.solve.converged
    assert r.step == 20 and r.contact_substeps >= 1 and r.seconds > 0 and r.time == pytest.approx(0.1)
    assert len(r.bodies) == 2 and all(b.min_contact_distance > 0 for b in r.bodies)
    assert all(np.isfinite(x.min_body_distance) and x.min_body_distance > 0 for x in reports[-5:])  # touching
    assert r.body_contact_energy > 0
    assert "WorldStepReport step 20" in repr(r) and "framesim.World 'two_blocks'" in repr(world)
    # The cube has landed on the base: its bottom is within d̂ of the base's top, never below it.
    bottom = cube.positions([0.05, 0.05, 0.0455])[0, 2]
    top = base.positions([0.05, 0.05, 0.0405])[0, 2]
    assert bottom < z0 and 0 < bottom - top < 2e-4 + 1e-6
    forces = world.body_contact_forces()
    assert forces["active"] > 0 and len(forces["on_points"]) == 2
    np.testing.assert_allclose(forces["totals"].sum(axis=0), 0.0, atol=1e-9 * np.abs(forces["totals"]).max())
    assert forces["totals"][1, 2] > 0  # the base pushes the cube up
    assert forces["friction_totals"].shape == (2, 3)


def test_a_bodys_state_is_read_through_the_world(world):
    cube = world.body(1)
    with pytest.raises(ValueError, match="belongs to a World"):
        cube.step()
    with pytest.raises(IndexError, match="the world has 2 bodies"):
        world.body(2)
    # Views stay valid however the Python names go.
    q = cube.q
    b = world.bodies[0]
    del cube
    assert q.shape == (4, 12) and np.isfinite(q).all()
    assert b.precomputation.frame_count == 4 and b.scene.name == "base"


def test_world_errors():
    with pytest.raises(framesim.InputError, match="two_blocks.json.*body_friction/0: no body is named \"lid\""):
        framesim.World(framesim.parse_world(
            two_blocks(body_friction=[{"bodies": ["cube", "lid"], "friction": 0.3}]), file="two_blocks.json"))
    with pytest.raises(framesim.InputError, match="unknown key"):
        framesim.parse_world(dict(two_blocks(), bodys=[]))
    with pytest.raises(ValueError, match="expected a dict or JSON text"):
        framesim.parse_world(3)
    with pytest.raises(ValueError, match="world scene is None"):
        framesim.World(None)
    with pytest.raises(framesim.InputError):
        framesim.load_world("/no/such/world.json")
    apart = framesim.World(framesim.parse_world(two_blocks(between_bodies=False)))
    assert not apart.has_body_contact
    with pytest.raises(ValueError, match="do not collide"):
        apart.body_contact_forces()


def test_run_takes_world_files(tmp_path):
    from conftest import EXAMPLES

    stats = framesim.run(EXAMPLES / "two_blocks.json", tmp_path / "w", steps=2)
    assert len(stats["steps"]) == 2 and len(stats["bodies"]) == 2
    assert (tmp_path / "w" / "cube" / "surface.pvd").exists() and (tmp_path / "w" / "base" / "surface.pvd").exists()
