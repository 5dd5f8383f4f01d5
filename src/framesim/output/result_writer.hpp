#pragma once
/// The files `framesim run` writes: ParaView series of the deformed surface, the frames and the samples, and the
/// probe displacements as CSV.
#include <filesystem>
#include <fstream>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "framesim/constitutive/constitutive_law.hpp"
#include "framesim/geometry/boundary_surface.hpp"
#include "framesim/io/output_stream.hpp"
#include "framesim/io/pvd_writer.hpp"
#include "framesim/kinematics/dqs_map.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/output/embedded_mesh.hpp"
#include "framesim/simulation/simulation.hpp"

namespace framesim::output {

/// Writes the state of a simulation::Simulation at output steps into `directory` (docs/cli.md "run" lists the files):
///   surface.pvd + surface/surface_NNNNNN.vtu   the deformed boundary surface (quads on the voxel faces): point data
///                                               displacement; cell data von Mises stress, E, material label
///   frames.pvd + frames/frames_NNNNNN.vtu       frame origins with their axes (columns of A), displacement, fixed,
///                                              motion (0 model type, 1 affine, 2 rigid)
///   samples.pvd + samples/samples_NNNNNN.vtu   integration samples: displacement, volume, E, von Mises, ψ
///   NAME.pvd + NAME/NAME_NNNNNN.vtu            each embedded output mesh (output.meshes): its triangles carried by
///                                               the frames, point data Normals and displacement
///   NAME_obj/NAME_NNNNNN.obj                   the same as an OBJ sequence with vertex normals (output mesh "obj")
///   contact.pvd + contact/contact_NNNNNN.vtu   contact scenes: the collision points with point data normal_force,
///                                               friction_force (N), pressure (Pa), distance to the nearest obstacle
///                                               (m) and area (m²)
///   obstacles.pvd + obstacles/obstacles_NNNNNN.vtu  the obstacles' surfaces at that time, cell data obstacle index
///   probes.csv                                 step, time, then x, y, z displacement of every output.probes entry
///   deformed.png (write_picture)               the last state's surface coloured by von Mises stress
/// The series files are rewritten at every output, so they open in ParaView while a run is going on.
class ResultWriter {
public:
  /// A write(): the step index and time it wrote.
  struct Written {
    int step = 0;
    double time = 0.0;
  };

  /// Precomputes the surface and the maps of its vertices, its voxels, the samples and the probes. Creates
  /// `directory`. `simulation` must outlive this object. Throws InputError when the directory cannot be created
  /// or a probe lies outside the object.
  ///
  /// `continued`: the writes of an earlier run into `directory` that this one continues (`framesim run --resume`).
  /// Their files must be on disk; the series list them and go on after them, and probes.csv keeps their rows
  /// (rows of later steps, written after the state the run continues from, are dropped: the run writes them
  /// again). Empty: a new run, every series and probes.csv start empty.
  ResultWriter(const simulation::Simulation& simulation, std::filesystem::path directory,
               std::span<const Written> continued = {});

  /// Writes every enabled output for the simulation's current state (step index and time). Throws InputError
  /// when a file cannot be written, and InternalError (never writing it) when the state is not finite.
  void write();

  /// Writes `file` (PNG): the deformed surface of the current state seen along the axis the displacement varies
  /// least along, coloured by von Mises stress, over the grey rest shape; displacements below 2% of the object's
  /// size are exaggerated (the factor is in the title). Needs output.surface.
  void write_picture(const std::filesystem::path& file) const;

  /// Displacement of each probe at the current state, metres.
  [[nodiscard]] std::vector<Eigen::Vector3d> probe_displacements() const;
  /// Largest von Mises stress of the surface at the last write, pascals.
  [[nodiscard]] double last_max_von_mises() const { return m_last_max_von_mises; }
  /// The writes of the run in `directory` up to and including `step` (a checkpoint's step, written or not), read
  /// back from its probes.csv (one row per write, times printed to round-trip): what a run continued from that
  /// step's checkpoint passes as `continued`. Throws InputError naming the file when it is missing or empty.
  [[nodiscard]] static std::vector<Written> written_up_to(const std::filesystem::path& directory, int step);
  /// The step of the last write(), or of the last continued write; −1 before any.
  [[nodiscard]] int last_written_step() const { return m_last_written_step; }

private:
  /// Each .pvd series with the folder of its step files (FOLDER/FOLDER_NNNNNN.vtu).
  [[nodiscard]] std::vector<std::pair<io::PvdWriter*, std::string>> series() const;
  void continue_probes(std::span<const Written> continued);
  void remove_later_steps(int last_step) const;
  void write_surface(const Eigen::VectorXd& q, const std::filesystem::path& file);
  void write_frames(const Eigen::VectorXd& q, const std::filesystem::path& file);
  void write_samples(const Eigen::VectorXd& q, const std::filesystem::path& file);
  void write_probes(const Eigen::VectorXd& q);
  void write_mesh(std::size_t index, const Eigen::VectorXd& q, const std::string& stem);
  void write_contact(const Eigen::VectorXd& q, const std::string& stem);

  const simulation::Simulation* m_sim;
  std::filesystem::path m_dir;
  geometry::BoundarySurface m_surface;
  kinematics::SkinningMap m_vertex_map;                     ///< surface vertices (POINT)
  kinematics::SkinningMap m_face_voxel_map;                 ///< distinct voxels under the surface (F)
  std::vector<std::int32_t> m_quad_slot;                    ///< #quads index into m_face_voxel_map points
  std::vector<constitutive::ConstitutiveLaw> m_face_laws;   ///< per face voxel
  kinematics::SkinningMap m_sample_map;                     ///< sample centroids (F)
  std::vector<constitutive::ConstitutiveLaw> m_sample_laws; ///< per sample
  kinematics::SkinningMap m_probe_map;                      ///< probes (POINT)
  std::unique_ptr<io::PvdWriter> m_surface_pvd;
  std::unique_ptr<io::PvdWriter> m_frames_pvd;
  std::unique_ptr<io::PvdWriter> m_samples_pvd;
  std::vector<EmbeddedMesh> m_meshes;                      ///< output.meshes, in order
  std::vector<std::unique_ptr<io::PvdWriter>> m_mesh_pvds; ///< one series per mesh
  std::unique_ptr<io::PvdWriter> m_contact_pvd;            ///< collision points with their forces (contact scenes)
  std::unique_ptr<io::PvdWriter> m_obstacles_pvd;          ///< the obstacles' surfaces
  io::OutputStream m_probes;
  double m_last_max_von_mises = 0.0;
  int m_last_written_step = -1;
};

} // namespace framesim::output
