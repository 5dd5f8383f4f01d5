#!/usr/bin/env python3
"""Steps a dynamic scene and exports an animation of it, without the viewer.

Every --every steps (and at step 0 and the last step) the state is recorded: the ParaView series of
`framesim run` (framesim.ResultWriter: surface.pvd, frames.pvd, samples.pvd, and contact.pvd and obstacles.pvd in
contact scenes), and the object's boundary surface as a picture: the voxel faces on the boundary of the material
image, embedded in the frames (Simulation.embed_mesh), each face coloured by the von Mises stress of the voxel
under it (a PointMap of those voxels' centres). Writes into --output:

    surface.pvd, frames.pvd, ...   the ParaView series (open surface.pvd, Apply, play)
    png/frame_NNNNNN.png           one picture per recorded step (NNNNNN: the step)
    animation.gif                  the pictures as an animated GIF (matplotlib's PillowWriter)
    animation.json                 per recorded step: step, time, energies, Newton iterations

    PYTHONPATH=build/python /usr/bin/python3 python/examples/export_animation.py
    PYTHONPATH=build/python /usr/bin/python3 python/examples/export_animation.py --steps 20 --every 4

The default scene, examples/drop_on_ground.json, drops a soft block with a stiff core onto the ground (8 affine
frames, 1000 voxels, contact with friction): 60 steps of 5 ms.
"""

import argparse
import json
import time
from pathlib import Path

import numpy as np

import framesim

REPOSITORY = Path(__file__).resolve().parents[2]
DEFAULT_SCENE = REPOSITORY / "examples" / "drop_on_ground.json"


def boundary_faces(inside, origin, spacing):
    """The boundary of a voxel mask: the faces between an inside voxel and an outside one (or the grid's edge).

    inside: (nx, ny, nz) bool, indexed [i, j, k] = [x, y, z]. Returns (vertices (v, 3) m, quads (f, 4) vertex
    indices, counter-clockwise seen from outside, voxels (f, 3) the [i, j, k] of the inside voxel under each face).
    """
    dims = np.array(inside.shape)
    padded = np.zeros(dims + 2, dtype=bool)
    padded[1:-1, 1:-1, 1:-1] = inside
    corners = []  # per face: its 4 corner lattice points (i, j, k)
    voxels = []
    for axis in range(3):
        u, v = (axis + 1) % 3, (axis + 2) % 3  # (u, v, axis) is right-handed
        for side in (-1, 1):
            shifted = np.roll(padded, -side, axis=axis)
            ijk = np.argwhere(padded & ~shifted) - 1  # inside voxels with an outside neighbour on that side
            base = ijk.copy()
            base[:, axis] += 1 if side > 0 else 0
            du = np.zeros(3, dtype=int)
            dv = np.zeros(3, dtype=int)
            du[u] = 1
            dv[v] = 1
            quad = [base, base + du, base + du + dv, base + dv]  # counter-clockwise about +axis
            if side < 0:
                quad = quad[::-1]
            corners.append(np.stack(quad, axis=1))
            voxels.append(ijk)
    corners = np.concatenate(corners)
    lattice, quads = np.unique(corners.reshape(-1, 3), axis=0, return_inverse=True)
    vertices = np.asarray(origin) + lattice * np.asarray(spacing)
    return vertices, quads.reshape(-1, 4), np.concatenate(voxels)


class Recorder:
    """The boundary surface of a simulation, carried by its frames, and what it looked like at each record()."""

    def __init__(self, sim):
        material = sim.precomputation.material
        grid = material.grid
        self.rest, self.quads, voxels = boundary_faces(np.asarray(material.inside), grid.origin, grid.spacing)
        triangles = np.concatenate([self.quads[:, [0, 1, 2]], self.quads[:, [0, 2, 3]]])
        self.mesh = sim.embed_mesh(self.rest, triangles, name="boundary")
        # The von Mises stress of a face: that of the voxel under it, at its centre.
        self.face_points = sim.point_map(grid.origin + (voxels + 0.5) * grid.spacing)
        self.sim = sim
        self.positions, self.von_mises, self.records = [], [], []

    def record(self, reports):
        sim = self.sim
        self.positions.append(self.mesh.positions())  # the current state
        self.von_mises.append(self.face_points.von_mises())
        last = reports[-1] if reports else None
        self.records.append({
            "step": sim.step_index, "time": sim.time, "kinetic_energy": sim.kinetic_energy(),
            "elastic_energy": sim.elastic_energy(),
            "newton_iterations": sum(r.solve.iterations for r in reports),
            "min_contact_distance": None if last is None or not sim.has_contact else last.min_contact_distance,
            "min_z": float(self.positions[-1][:, 2].min()),
        })


def obstacle_planes(scene):
    """The scene's plane obstacles as (point, unit normal) pairs, for drawing."""
    planes = []
    for o in scene.document.get("contact", {}).get("obstacles", []):
        if o.get("type") == "plane":
            n = np.asarray(o["normal"], dtype=float)
            planes.append((np.asarray(o.get("point", [0.0, 0.0, 0.0]), dtype=float), n / np.linalg.norm(n)))
    return planes


def render(recorder, scene, output, fps):
    """png/frame_NNNNNN.png per record and animation.gif (when Pillow is there); returns the files written."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import animation, cm, colors
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    import importlib.util

    have_pillow = importlib.util.find_spec("PIL") is not None  # PillowWriter needs it

    all_positions = np.concatenate(recorder.positions)
    lo, hi = all_positions.min(axis=0), all_positions.max(axis=0)
    planes = obstacle_planes(scene)
    for p, n in planes:  # show the ground under the object: extend the box down to an axis-aligned plane
        axis = int(np.argmax(np.abs(n)))
        if np.isclose(abs(n[axis]), 1.0):
            lo[axis], hi[axis] = min(lo[axis], p[axis]), max(hi[axis], p[axis])
    centre, half = (lo + hi) / 2, (hi - lo).max() / 2 * 1.1
    vmax = max(float(np.max(np.concatenate(recorder.von_mises))), 1e-30)
    norm = colors.Normalize(vmin=0.0, vmax=vmax)
    cmap = plt.get_cmap("viridis")

    fig = plt.figure(figsize=(5.5, 5.0), dpi=100)
    ax = fig.add_subplot(projection="3d")
    fig.subplots_adjust(left=0.0, right=0.92, bottom=0.05, top=0.95)
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=20, azim=-60)
    for axis, label in enumerate(("x [m]", "y [m]", "z [m]")):
        getattr(ax, f"set_{'xyz'[axis]}lim")(centre[axis] - half, centre[axis] + half)
        getattr(ax, f"set_{'xyz'[axis]}label")(label)
    for p, n in planes:
        axis = int(np.argmax(np.abs(n)))
        if not np.isclose(abs(n[axis]), 1.0):
            continue  # only axis-aligned planes are drawn
        u, v = (axis + 1) % 3, (axis + 2) % 3
        square = np.tile(p, (4, 1))
        for c, (su, sv) in enumerate(((-1, -1), (1, -1), (1, 1), (-1, 1))):
            square[c, u] = centre[u] + su * half
            square[c, v] = centre[v] + sv * half
        ax.add_collection3d(Poly3DCollection([square], facecolors=(0.6, 0.6, 0.6, 0.35), edgecolors="none"))
    surface = Poly3DCollection(recorder.positions[0][recorder.quads], edgecolors=(0, 0, 0, 0.25), linewidths=0.3)
    ax.add_collection3d(surface)
    fig.colorbar(cm.ScalarMappable(norm=norm, cmap=cmap), ax=ax, shrink=0.6, pad=0.1, label="von Mises stress [Pa]")
    title = ax.set_title("")

    # Lambert shading from a light over the viewer's left shoulder (this matplotlib's Poly3DCollection has no
    # shading of its own), so the faces of the block read as a solid.
    light = np.array([-0.5, -1.0, 1.5])
    light /= np.linalg.norm(light)

    def draw(i):
        quads = recorder.positions[i][recorder.quads]  # (faces, 4, 3)
        normals = np.cross(quads[:, 2] - quads[:, 0], quads[:, 3] - quads[:, 1])
        normals /= np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-300)
        shade = 0.55 + 0.45 * np.clip(normals @ light, 0.0, 1.0)
        rgba = cmap(norm(recorder.von_mises[i]))
        rgba[:, :3] *= shade[:, None]
        surface.set_verts(quads)
        surface.set_facecolor(rgba)
        r = recorder.records[i]
        title.set_text(f"{scene.name}: step {r['step']}, t = {r['time']:.3f} s")

    png_dir = output / "png"
    png_dir.mkdir(parents=True, exist_ok=True)
    written = []
    gif = output / "animation.gif"
    writer = animation.PillowWriter(fps=fps) if have_pillow else None
    if writer is not None:
        with writer.saving(fig, str(gif), dpi=fig.dpi):
            for i in range(len(recorder.records)):
                draw(i)
                png = png_dir / f"frame_{recorder.records[i]['step']:06d}.png"
                fig.savefig(png)
                written.append(png)
                writer.grab_frame()
        written.append(gif)
    else:
        print("Pillow is not installed: PNG frames only, no animation.gif")
        for i in range(len(recorder.records)):
            draw(i)
            png = png_dir / f"frame_{recorder.records[i]['step']:06d}.png"
            fig.savefig(png)
            written.append(png)
    plt.close(fig)
    return written


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scene", type=Path, default=DEFAULT_SCENE, help="scene file (a dynamic analysis)")
    parser.add_argument("--steps", type=int, default=None, help="time steps to take (default: the scene's)")
    parser.add_argument("--every", type=int, default=5, help="record every this many steps (default 5)")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                        help="override a scene value, as framesim run --set (repeatable)")
    parser.add_argument("--fps", type=float, default=10.0, help="frames per second of the GIF (default 10)")
    parser.add_argument("--threads", type=int, default=0, help="worker threads (0: all cores)")
    parser.add_argument("--output", type=Path, default=Path("results/animation"), help="output directory")
    args = parser.parse_args(argv)
    if args.every < 1:
        parser.error(f"--every must be >= 1, got {args.every}")
    if args.steps is not None and args.steps < 0:
        parser.error(f"--steps must be >= 0, got {args.steps}")

    framesim.set_threads(args.threads)
    start = time.perf_counter()
    scene = framesim.load_scene(args.scene, args.overrides)
    if scene.analysis != "dynamic":
        raise SystemExit(f"{args.scene}: the analysis is {scene.analysis}; this example animates dynamic scenes")
    sim = framesim.Simulation(scene)
    steps = scene.steps if args.steps is None else args.steps
    args.output.mkdir(parents=True, exist_ok=True)
    writer = framesim.ResultWriter(sim, args.output)
    recorder = Recorder(sim)
    print(f"{scene.name}: {sim.frame_count} {sim.frame_type} frames, {len(recorder.quads)} surface faces, "
          f"{steps} steps of {scene.time_step:g} s, recorded every {args.every}  "
          f"(set-up {time.perf_counter() - start:.2f} s)")
    print(f"{'step':>5} {'t [s]':>7} {'kinetic [J]':>12} {'elastic [J]':>12} {'Newton':>6} {'min z [m]':>10}")

    def record(reports):
        writer.write()
        recorder.record(reports)
        r = recorder.records[-1]
        print(f"{r['step']:>5} {r['time']:>7.3f} {r['kinetic_energy']:>12.4g} {r['elastic_energy']:>12.4g} "
              f"{r['newton_iterations']:>6} {r['min_z']:>10.4g}")

    stepping = time.perf_counter()
    record([])
    while sim.step_index < steps:
        # run() raises framesim.SolverError (with the failed StepReport) when a step is not accepted.
        record(sim.run(min(args.every, steps - sim.step_index)))
    stepping = time.perf_counter() - stepping
    (args.output / "animation.json").write_text(json.dumps({"scene": str(args.scene), "name": scene.name,
                                                            "records": recorder.records}, indent=2) + "\n",
                                                encoding="utf-8")
    rendering = time.perf_counter()
    written = render(recorder, scene, args.output, args.fps)
    print(f"stepped and wrote the series in {stepping:.2f} s, drew {len(recorder.records)} pictures in "
          f"{time.perf_counter() - rendering:.2f} s")
    print(f"wrote {args.output}/surface.pvd (ParaView), {args.output}/png/*.png"
          + (f", {args.output}/animation.gif" if written and written[-1].suffix == ".gif" else ""))
    return recorder.records


if __name__ == "__main__":
    main()
