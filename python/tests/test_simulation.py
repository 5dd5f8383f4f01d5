"""Simulation: stepping, the state as NumPy arrays, the point map, stresses, live interaction."""
import numpy as np
import pytest
from conftest import EXAMPLES, ROOT, bar, dynamic_bar

import framesim


def affine_parts(q):
    """(t (n, 3), A (n, 3, 3)) of affine frame DOFs q (n, 12): [t, A row-major]."""
    return q[:, :3], q[:, 3:].reshape(-1, 3, 3)


def test_the_state_is_a_zero_copy_read_only_view_that_follows_the_steps(bar_sim):
    assert bar_sim.frame_type == "affine" and bar_sim.dofs_per_frame == 12 and bar_sim.frame_count == 5
    assert bar_sim.dof_count == 60 and 0 < bar_sim.free_dof_count < 60
    q = bar_sim.q
    assert q.shape == (5, 12) and q.dtype == np.float64
    np.testing.assert_array_equal(q, bar_sim.rest_q)
    t, A = affine_parts(q)
    np.testing.assert_array_equal(t, bar_sim.frame_rest_positions)
    np.testing.assert_array_equal(A, np.broadcast_to(np.eye(3), (5, 3, 3)))
    with pytest.raises(ValueError):
        q[0, 0] = 1.0
    report = bar_sim.step()
    assert report.ok() and report.accepted and report.step == 1 and bar_sim.step_index == 1
    assert not np.array_equal(q, bar_sim.rest_q)  # the same memory, now the new state
    assert np.shares_memory(q, bar_sim.q)
    # A static analysis has no velocity.
    np.testing.assert_array_equal(bar_sim.velocity, 0.0)
    with pytest.raises(ValueError, match="static analysis has no velocity"):
        bar_sim.velocity = np.zeros((5, 12))
    assert bar_sim.fixed_dofs.shape == (5, 12) and bar_sim.fixed_dofs.dtype == np.bool_
    assert bar_sim.fixed_dofs.sum() == bar_sim.dof_count - bar_sim.free_dof_count


def test_solve_static_reports_and_refuses_a_dynamic_scene(bar_sim, dynamic_sim):
    r = bar_sim.solve_static()
    assert isinstance(r, framesim.StepReport)
    assert r.step == 2 and r.time == pytest.approx(2.0) and r.solve.converged
    assert r.solve.status.startswith("converged") and r.solve.iterations >= 1
    assert r.solve.gradient_norm < r.solve.initial_gradient_norm
    assert r.elastic_energy > 0 and r.elastic_energy == pytest.approx(bar_sim.elastic_energy())
    assert r.kinetic_energy == 0 and r.contact_energy == 0 and r.contact_substeps == 1
    assert r.min_contact_distance == float("inf") and r.seconds > 0
    for name in ("line_search_backtracks", "regularisations", "projected_iterations", "step_norm", "energy",
                 "initial_energy"):
        assert np.isfinite(getattr(r.solve, name))
    assert "converged" in r.solve.summary() and "StepReport" in repr(r) and "SolveReport" in repr(r.solve)
    with pytest.raises(ValueError, match="already done"):
        bar_sim.solve_static()
    tip = bar_sim.displacements([0.195, 0.02, 0.02])
    assert tip.shape == (1, 3) and tip[0, 2] < 0  # pulled down
    bar_sim.reset()
    np.testing.assert_array_equal(bar_sim.q, bar_sim.rest_q)
    assert bar_sim.step_index == 0 and bar_sim.time == 0
    with pytest.raises(ValueError, match="dynamic"):
        dynamic_sim.solve_static()


def test_dynamic_steps_run_and_the_velocity_is_settable(dynamic_sim):
    reports = dynamic_sim.run()
    assert [r.step for r in reports] == [1, 2, 3]
    assert reports[-1].time == pytest.approx(0.03) and reports[-1].kinetic_energy > 0
    assert dynamic_sim.kinetic_energy() == pytest.approx(reports[-1].kinetic_energy)
    v = np.array(dynamic_sim.velocity)
    assert np.abs(v).max() > 0
    dynamic_sim.velocity = np.zeros_like(v)
    assert dynamic_sim.kinetic_energy() == 0
    dynamic_sim.set_state(dynamic_sim.rest_q, v)
    np.testing.assert_array_equal(dynamic_sim.velocity, v)
    assert dynamic_sim.run(0) == []
    with pytest.raises(ValueError):
        dynamic_sim.run(-1)


def test_a_failed_step_raises_solver_error_and_keeps_the_state():
    # One Newton iteration cannot solve the corotational bar under a large load.
    doc = bar(solver={"max_iterations": 1, "gradient_tolerance": 1e-14},
              elasticity={"law": "corotational"},
              loads=[{"type": "force", "region": {"min": [0.19, 0, 0], "max": [0.2, 0.04, 0.04]}, "force": [0, 0, -50]}])
    sim = framesim.Simulation(framesim.parse_scene(doc))
    with pytest.raises(framesim.SolverError) as e:
        sim.run()
    assert isinstance(e.value.report, framesim.StepReport) and not e.value.report.ok()
    assert "iteration cap" in str(e.value)
    np.testing.assert_array_equal(sim.q, sim.rest_q)


def test_writing_frame_dofs_then_reading_positions_reproduces_the_point_map():
    # The samples' energy: the model's field is the frames' skinned one.
    bar_sim = framesim.Simulation(framesim.parse_scene(bar(elasticity={"law": "linear", "relaxation": False})))
    rng = np.random.default_rng(7)
    q = bar_sim.rest_q + 0.01 * rng.standard_normal((5, 12))
    bar_sim.q = q
    np.testing.assert_array_equal(bar_sim.q, q)
    points = np.array([[0.005, 0.005, 0.005], [0.1, 0.02, 0.03], [0.195, 0.035, 0.002], [0.2, 0.04, 0.04]])
    pm = bar_sim.point_map(points)
    assert pm.point_count == 4
    np.testing.assert_array_equal(pm.rest_positions, points)
    x = pm.positions()
    # x(p) = Σ_i w_i(p) [t_i + A_i (p − c_i)] (linear blend skinning of affine frames)
    W = pm.weights().toarray()
    assert W.shape == (4, 5)
    np.testing.assert_allclose(W.sum(axis=1), 1.0, atol=1e-12)
    t, A = affine_parts(q)
    c = bar_sim.frame_rest_positions
    expected = np.einsum("pi,pij->pj", W, t[None, :, :] + np.einsum("irc,pic->pir", A, points[:, None, :] - c[None]))
    np.testing.assert_allclose(x, expected, rtol=0, atol=1e-14)
    # x is linear in q: x = J q.
    J = pm.jacobian()
    assert J.shape == (12, 60)
    np.testing.assert_allclose(J @ q.ravel(), x.ravel(), rtol=0, atol=1e-14)
    np.testing.assert_allclose(bar_sim.positions(points), x, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(pm.displacements(), x - points)
    np.testing.assert_allclose(pm.positions(bar_sim.rest_q), points, atol=1e-15)
    np.testing.assert_array_equal(bar_sim.weights_at(points).toarray(), W)


def test_a_uniform_affine_state_is_reproduced_exactly_with_its_stress(bar_sim):
    """Patch test: every frame moved by the same affine map x = B p + b gives F = B at every point, and the
    linear law's stress for that F."""
    B = np.array([[1.01, 0.002, 0.0], [0.0, 0.995, 0.003], [0.001, 0.0, 1.002]])
    b = np.array([0.001, -0.002, 0.0005])
    c = bar_sim.frame_rest_positions
    q = np.hstack([c @ B.T + b, np.broadcast_to(B.ravel(), (5, 9))])
    bar_sim.q = q
    points = np.random.default_rng(3).uniform([0, 0, 0], [0.2, 0.04, 0.04], (25, 3))
    pm = bar_sim.point_map(points)
    assert isinstance(pm, framesim.PointMap)
    np.testing.assert_allclose(pm.positions(), points @ B.T + b, atol=1e-15)
    F = pm.deformation_gradients()
    assert F.shape == (25, 3, 3)
    np.testing.assert_allclose(F, np.broadcast_to(B, (25, 3, 3)), atol=1e-13)
    E, nu = 1e5, 0.3
    lam, mu = E * nu / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))
    eps = 0.5 * (B + B.T) - np.eye(3)
    P = lam * np.trace(eps) * np.eye(3) + 2 * mu * eps  # linear elasticity: P = σ_small
    sigma = P @ B.T / np.linalg.det(B)
    np.testing.assert_allclose(pm.stresses(), np.broadcast_to(sigma, (25, 3, 3)), rtol=1e-10, atol=1e-9)
    sym = 0.5 * (sigma + sigma.T)
    s = sym - np.trace(sym) / 3 * np.eye(3)
    vm = np.sqrt(1.5 * np.sum(s**2))
    np.testing.assert_allclose(pm.von_mises(), vm, rtol=1e-10)
    sample_sigma, sample_vm = bar_sim.sample_stresses()
    n = len(bar_sim.samples()["volumes"])
    assert sample_sigma.shape == (n, 3, 3) and sample_vm.shape == (n,)
    np.testing.assert_allclose(sample_sigma, np.broadcast_to(sigma, (n, 3, 3)), rtol=1e-9, atol=1e-8)
    bar_sim.q = bar_sim.rest_q  # the samples' map is kept between calls, their state is not
    rest_sigma, rest_vm = bar_sim.sample_stresses()
    np.testing.assert_allclose(rest_sigma, 0.0, atol=1e-9)
    np.testing.assert_allclose(bar_sim.sample_stresses(q)[0], sample_sigma, rtol=0, atol=0)


def test_shape_and_dtype_mistakes_raise_value_error_with_the_expected_shape(bar_sim):
    with pytest.raises(ValueError, match=r"q: expected an array of shape \(5, 12\), got \(3, 3\)"):
        bar_sim.q = np.zeros((3, 3))
    with pytest.raises(ValueError, match=r"q: expected a float array of shape \(5, 12\), got dtype <U1"):
        bar_sim.q = np.array([["a"] * 12] * 5)
    with pytest.raises(ValueError, match="q: entry 5 is nan"):
        q = np.array(bar_sim.rest_q)
        q[0, 5] = np.nan
        bar_sim.q = q
    bar_sim.q = bar_sim.rest_q.ravel()  # a flat vector of the right size is accepted
    with pytest.raises(ValueError, match=r"velocity: expected an array of shape \(5, 12\)"):
        bar_sim.set_state(bar_sim.rest_q, np.zeros(5))
    with pytest.raises(ValueError, match=r"points: expected an array of shape \(m, 3\), got \(2, 2\)"):
        bar_sim.positions(np.zeros((2, 2)))
    with pytest.raises(ValueError, match=r"points: expected a float array of shape \(m, 3\), got dtype <U4"):
        bar_sim.positions("here")
    with pytest.raises(framesim.InputError, match=r"points\[1\].*lies outside the object"):
        bar_sim.positions([[0.1, 0.02, 0.02], [1.0, 1.0, 1.0]])
    pm = bar_sim.point_map([0.1, 0.02, 0.02])
    with pytest.raises(ValueError, match=r"q: expected an array of shape \(5, 12\)"):
        pm.positions(np.zeros(7))


def test_samples_voxel_displacements_and_energies(bar_sim):
    samples = bar_sim.samples()
    n = len(samples["volumes"])
    assert samples["positions"].shape == (n, 3)
    assert samples["volumes"].sum() == pytest.approx(0.2 * 0.04 * 0.04)
    np.testing.assert_allclose(samples["E"], 1e5)
    np.testing.assert_allclose(samples["nu"], 0.3)
    np.testing.assert_allclose(samples["rho"], 1000)
    assert samples["voxel_counts"].sum() == 320
    bar_sim.solve_static()
    voxels, u, volumes = bar_sim.voxel_displacements()
    assert voxels.shape == (320,) and u.shape == (320, 3) and volumes.sum() == pytest.approx(3.2e-4)
    centres = bar_sim.scene.grid.centres()[voxels]
    np.testing.assert_allclose(u, bar_sim.displacements(centres), atol=1e-15)
    assert bar_sim.max_penalty_violation() == 0


def test_live_settings_drag_springs_and_the_grab(dynamic_sim):
    live = dynamic_sim.live_settings
    assert live.time_step == pytest.approx(0.01) and live.newton_iterations == 0
    live.gravity_scale = 0.0
    live.mass_damping = 0.5
    live.stiffness_scale = 1.0
    dynamic_sim.live_settings = live
    assert dynamic_sim.live_settings.mass_damping == 0.5
    assert dynamic_sim.live_settings.gravity_scale == 0.0
    assert "LiveSettings(" in repr(live)
    bad = framesim.LiveSettings()
    bad.time_step = -1.0
    with pytest.raises(framesim.InputError, match="time"):
        dynamic_sim.live_settings = bad
    tip = [0.195, 0.02, 0.02]
    assert not dynamic_sim.grabbing
    dynamic_sim.grab(tip, [0.195, 0.02, 0.03], 50.0)
    assert dynamic_sim.grabbing
    dynamic_sim.move_grab([0.195, 0.02, 0.04])
    dynamic_sim.set_grab_stiffness(100.0)
    dynamic_sim.run(3)
    assert dynamic_sim.displacements(tip)[0, 2] > 0  # pulled up, gravity off
    dynamic_sim.release()
    assert not dynamic_sim.grabbing
    with pytest.raises(framesim.InputError):
        dynamic_sim.set_grab_stiffness(-1.0)
    index = dynamic_sim.add_drag_spring(tip, [0.195, 0.0, 0.02], 100.0)
    dynamic_sim.set_drag_target(index, [0.195, -0.01, 0.02])
    y0 = dynamic_sim.positions(tip)[0, 1]
    dynamic_sim.run(2)
    assert dynamic_sim.positions(tip)[0, 1] < y0
    with pytest.raises(framesim.InputError, match="outside"):
        dynamic_sim.add_drag_spring([5, 5, 5], [0, 0, 0], 1.0)


def test_contact_forces_on_the_ground(tmp_path):
    doc = bar(analysis={"type": "dynamic", "steps": 8, "time_step": 0.01},
              boundary_conditions=None,
              loads=[{"type": "gravity", "acceleration": [0, 0, -9.81]}],
              contact={"dhat": 0.002, "obstacles": [{"type": "plane", "name": "ground", "point": [0, 0, -0.001],
                                                     "normal": [0, 0, 1]}]})
    sim = framesim.Simulation(framesim.parse_scene(doc))
    assert sim.has_contact
    reports = sim.run()
    assert all(r.min_contact_distance > 0 for r in reports)
    f = sim.contact_forces()
    m = f["points"].shape[0]
    assert f["normal"].shape == (m, 3) and f["friction"].shape == (m, 3) and f["distance"].shape == (m,)
    assert (f["distance"] > 0).all() and f["active"] > 0
    assert f["total_normal"][2] > 0  # the ground pushes up
    assert f["on_obstacle"].shape == (1, 3)
    np.testing.assert_allclose(f["on_obstacle"][0], -f["total_normal"] - f["total_friction"], rtol=1e-9, atol=1e-12)
    with pytest.raises(ValueError, match="no /contact"):
        framesim.Simulation(framesim.parse_scene(bar())).contact_forces()


def test_simulations_share_a_precomputation_and_keep_their_scene_alive():
    scene = framesim.parse_scene(dynamic_bar())
    pre = framesim.precompute(scene)
    a, b = framesim.Simulation(scene, pre), framesim.Simulation(scene, pre)
    del scene, pre
    a.run()
    b.run()
    np.testing.assert_array_equal(a.q, b.q)  # deterministic
    assert a.precomputation.frame_count == 5 and a.scene.name == "bar"
    assert "framesim.Simulation 'bar'" in repr(a)
    with pytest.raises(ValueError, match="scene is None"):
        framesim.Simulation(None)


def test_the_relaxed_bar_displaces_by_its_exact_fine_field():
    # The 1D validation bar with three frames added: the relaxed stiffness (the linear law's default) gives the fine
    # field, u(x) = F/A * integral of dx/E between the grips, at every point, while the frames' own skinned field
    # is only its projection; with the samples' energy the model's field is the frames' one.
    scene = ROOT / "validation" / "scenes" / "bar_1d.json"
    relaxed = framesim.Simulation(framesim.load_scene(scene, ["frames.count=3"]))
    assert relaxed.has_fine_field
    relaxed.solve_static()
    x = np.linspace(0.015, 0.605, 60)
    points = np.column_stack([x, np.full_like(x, 0.01), np.full_like(x, 0.01)])
    soft, stiff, medium = (np.clip(x - a, 0.0, 0.2) for a in (0.01, 0.21, 0.41))
    exact = 0.01 / (0.02 * 0.02) * (soft / 1e5 + stiff / 1e7 + medium / 1e6)
    u = relaxed.displacements(points)
    np.testing.assert_allclose(u[:, 0], exact, rtol=0, atol=1e-5 * exact.max())
    np.testing.assert_allclose(relaxed.positions(points), points + u, rtol=0, atol=1e-15)
    skinned = relaxed.point_map(points).displacements()
    assert np.abs(skinned[:, 0] - exact).max() > 10 * np.abs(u[:, 0] - exact).max()
    samples = framesim.Simulation(framesim.load_scene(scene, ["frames.count=3", "elasticity.relaxation=false"]))
    assert not samples.has_fine_field
    samples.solve_static()
    np.testing.assert_allclose(samples.displacements(points), samples.point_map(points).displacements(), atol=1e-15)


def test_rigid_frames_are_listed_and_stay_rigid_through_a_solve():
    doc = bar(frames={"count": 3, "user": [{"name": "bone", "point": [0.12, 0.02, 0.02], "type": "rigid"}]},
              elasticity={"law": "stable_neo_hookean"})
    sim = framesim.Simulation(framesim.parse_scene(doc, file="rigid.json"))
    motions = sim.precomputation.frame_motions
    assert motions[0] == "rigid" and motions.count("rigid") == 1 and set(motions) == {"rigid", "model"}
    assert sim.solve_static().solve.converged
    A = np.asarray(sim.q)[0, 3:12].reshape(3, 3)  # the rigid frame's linear block, row-major
    np.testing.assert_allclose(A @ A.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(A) == pytest.approx(1.0, abs=1e-12)
    assert np.asarray(sim.q)[0, 2] < np.asarray(sim.rest_q)[0, 2]  # it went down with the bar


def test_dual_quaternion_blending_keeps_a_twisted_bar_whole():
    # examples/twist_dqs.json turned by half a turn in two steps: under dual-quaternion skinning the point map, the
    # displacements and the deformation gradients at the bar's middle are those of a rigid turn (det F = 1, the
    # corner at its radius); linear blending pinches the middle to the axis.
    scene = EXAMPLES / "twist_dqs.json"
    y, z = np.meshgrid(np.linspace(0.0125, 0.1875, 5), np.linspace(0.0125, 0.1875, 5))
    points = np.column_stack([np.full(y.size, 0.5125), y.ravel(), z.ravel()])
    dets = {}
    for blending in ("dual_quaternion", "linear"):
        sim = framesim.Simulation(framesim.load_scene(
            scene, ["analysis.steps=2", "boundary_conditions.1.ramp=2", f"model.blending={blending}"]))
        for _ in range(2):
            assert sim.step().ok()
        pm = sim.point_map(points)
        np.testing.assert_allclose(sim.displacements(points), pm.displacements(), atol=1e-14)
        dets[blending] = np.linalg.det(pm.deformation_gradients())
        radius = np.linalg.norm(pm.positions()[:, 1:] - 0.1, axis=1)
        rest_radius = np.linalg.norm(points[:, 1:] - 0.1, axis=1)
        if blending == "dual_quaternion":
            np.testing.assert_allclose(radius, rest_radius, rtol=0.02, atol=1e-12)
        else:
            assert radius.max() < 0.5 * rest_radius.max()
    np.testing.assert_allclose(dets["dual_quaternion"], 1.0, atol=0.02)
    assert dets["linear"].max() < 0.2
