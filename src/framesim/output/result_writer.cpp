#include "framesim/output/result_writer.hpp"

#include <algorithm>
#include <map>
#include <system_error>

#include <Eigen/Geometry>

#include <fmt/format.h>

#include "framesim/constitutive/stress_measures.hpp"
#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/geometry/mesh_topology.hpp"
#include "framesim/io/atomic_file.hpp"
#include "framesim/io/mesh_reader.hpp"
#include "framesim/io/png_writer.hpp"
#include "framesim/io/surface_picture.hpp"
#include "framesim/io/vtu_writer.hpp"

namespace framesim::output {

namespace {

void make_directory(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw InputError(fmt::format("cannot create output directory '{}': {}", dir.string(), ec.message()));
}

/// A folder of the results inside the output folder `root`: created if needed, and never a link out of `root`.
void make_subdirectory(const std::filesystem::path& root, const std::filesystem::path& dir) {
  io::require_inside(root, dir);
  make_directory(dir);
}

/// probes.csv's first line: step, time, then x, y, z of each probe.
std::string probes_header(const scenefile::SimulationSpec& spec) {
  std::string header = "step,time";
  for (const scenefile::ProbeSpec& probe : spec.output.probes)
    header += fmt::format(",{0}_ux,{0}_uy,{0}_uz", probe.name);
  return header + '\n';
}

std::vector<Eigen::Vector3d> displacements(const std::vector<Eigen::Vector3d>& x, const kinematics::SkinningMap& map) {
  std::vector<Eigen::Vector3d> u(x.size());
  for (std::size_t p = 0; p < x.size(); ++p)
    u[p] = x[p] - map.rest_position(p);
  return u;
}

/// The displacements of `map`'s points at state q: the simulation's (its fine field with the relaxed stiffness),
/// else the frames' field through the map.
std::vector<Eigen::Vector3d> point_displacements(const simulation::Simulation& sim, const kinematics::SkinningMap& map,
                                                 const Eigen::VectorXd& q) {
  if (!sim.has_fine_field())
    return displacements(map.points(q), map);
  std::vector<Eigen::Vector3d> rest(map.point_count());
  for (std::size_t p = 0; p < rest.size(); ++p)
    rest[p] = map.rest_position(p);
  return sim.displacements_at(q, rest, [&](std::size_t p) {
    return fmt::format("{}: output point [{}, {}, {}] m", sim.scene().file.string(), rest[p].x(), rest[p].y(),
                       rest[p].z());
  });
}

/// Rest positions plus displacements.
std::vector<Eigen::Vector3d> deformed(const kinematics::SkinningMap& map, const std::vector<Eigen::Vector3d>& u) {
  std::vector<Eigen::Vector3d> x(u.size());
  for (std::size_t p = 0; p < u.size(); ++p)
    x[p] = map.rest_position(p) + u[p];
  return x;
}

std::vector<double> von_mises(const std::vector<Eigen::Matrix3d>& F,
                              const std::vector<constitutive::ConstitutiveLaw>& laws) {
  return constitutive::von_mises_stresses(F, laws);
}

} // namespace

ResultWriter::ResultWriter(const simulation::Simulation& simulation, std::filesystem::path directory,
                           std::span<const Written> continued)
    : m_sim(&simulation), m_dir(std::move(directory)) {
  make_directory(m_dir);
  const model::Precomputation& pre = simulation.precomputation();
  const scenefile::SimulationSpec& spec = simulation.spec();
  const auto law_of_voxel = [&](std::int64_t v) {
    const auto i = static_cast<std::size_t>(v);
    return constitutive::ConstitutiveLaw::from_youngs_modulus(spec.elasticity.law, pre.material.youngs_modulus[i],
                                                              pre.material.poisson_ratio[i]);
  };
  if (spec.output.surface) {
    m_surface = geometry::boundary_surface(pre.material.grid, pre.material.inside);
    std::vector<kinematics::PointInfluences> vertices;
    vertices.reserve(m_surface.vertices.size());
    for (const Eigen::Vector3d& v : m_surface.vertices)
      vertices.push_back(simulation.model().point_influences(v, "surface vertex"));
    m_vertex_map = simulation.skinning_map(vertices, kinematics::MapOrder::POINT);
    std::map<std::int64_t, std::int32_t> slot;
    std::vector<kinematics::PointInfluences> voxels;
    for (std::int64_t v : m_surface.quad_voxel) {
      const auto [it, added] = slot.try_emplace(v, static_cast<std::int32_t>(voxels.size()));
      if (added) {
        voxels.push_back(simulation.model().voxel_influences(v));
        m_face_laws.push_back(law_of_voxel(v));
      }
      m_quad_slot.push_back(it->second);
    }
    m_face_voxel_map = simulation.skinning_map(voxels, kinematics::MapOrder::DEFORMATION_GRADIENT);
    make_subdirectory(m_dir, m_dir / "surface");
    m_surface_pvd = std::make_unique<io::PvdWriter>(m_dir / "surface.pvd");
  }
  if (spec.output.frames && simulation.model().has_frame_axes()) { // mesh nodes have no axes
    make_subdirectory(m_dir, m_dir / "frames");
    m_frames_pvd = std::make_unique<io::PvdWriter>(m_dir / "frames.pvd");
  }
  if (spec.output.samples) {
    std::vector<kinematics::PointInfluences> points;
    for (const quadrature::Sample& s : simulation.model().samples().samples) {
      points.push_back({s.position, s.influences});
      m_sample_laws.push_back(
          constitutive::ConstitutiveLaw::from_youngs_modulus(spec.elasticity.law, s.youngs_modulus, s.poisson_ratio));
    }
    m_sample_map = simulation.skinning_map(points, kinematics::MapOrder::DEFORMATION_GRADIENT);
    make_subdirectory(m_dir, m_dir / "samples");
    m_samples_pvd = std::make_unique<io::PvdWriter>(m_dir / "samples.pvd");
  }
  for (const scenefile::OutputMeshSpec& mesh : spec.output.meshes) {
    m_meshes.emplace_back(simulation, *mesh.mesh, mesh.name, mesh.where);
    if (m_meshes.back().outside_vertices() > 0)
      logger().info("{}: {} of {} vertices lie outside the voxelised material (influences of the nearest inside "
                    "voxel, extrapolated)",
                    mesh.where, m_meshes.back().outside_vertices(), mesh.mesh->vertex_count());
    make_subdirectory(m_dir, m_dir / mesh.name);
    if (mesh.obj)
      make_subdirectory(m_dir, m_dir / (mesh.name + "_obj"));
    m_mesh_pvds.push_back(std::make_unique<io::PvdWriter>(m_dir / (mesh.name + ".pvd")));
  }
  if (simulation.contact() != nullptr) {
    make_subdirectory(m_dir, m_dir / "contact");
    make_subdirectory(m_dir, m_dir / "obstacles");
    m_contact_pvd = std::make_unique<io::PvdWriter>(m_dir / "contact.pvd");
    m_obstacles_pvd = std::make_unique<io::PvdWriter>(m_dir / "obstacles.pvd");
  }
  std::vector<kinematics::PointInfluences> probes;
  for (const scenefile::ProbeSpec& probe : spec.output.probes) {
    probes.push_back(simulation.model().point_influences(
        probe.point, fmt::format("{}: probe '{}'", simulation.scene().file.string(), probe.name)));
  }
  m_probe_map = simulation.skinning_map(probes, kinematics::MapOrder::POINT);
  if (!continued.empty()) {
    continue_probes(continued);
    for (const auto& [pvd, folder] : series())
      for (const Written& w : continued) {
        const auto file = m_dir / folder / fmt::format("{}_{:06d}.vtu", folder, w.step);
        if (!std::filesystem::is_regular_file(file))
          throw InputError(fmt::format("'{}': the run to continue wrote step {} of series '{}', but '{}' is missing",
                                       m_dir.string(), w.step, folder, file.string()));
        pvd->append(w.time, file);
      }
    for (const auto& [pvd, folder] : series())
      pvd->write();
    remove_later_steps(continued.back().step);
    m_last_written_step = continued.back().step;
    return;
  }
  const std::filesystem::path csv = m_dir / "probes.csv";
  m_probes.open(csv, io::OutputStream::Mode::TRUNCATE);
  m_probes << probes_header(spec);
  m_probes.flush();
}

std::vector<std::pair<io::PvdWriter*, std::string>> ResultWriter::series() const {
  std::vector<std::pair<io::PvdWriter*, std::string>> all;
  if (m_surface_pvd)
    all.emplace_back(m_surface_pvd.get(), "surface");
  if (m_frames_pvd)
    all.emplace_back(m_frames_pvd.get(), "frames");
  if (m_samples_pvd)
    all.emplace_back(m_samples_pvd.get(), "samples");
  for (std::size_t i = 0; i < m_meshes.size(); ++i)
    all.emplace_back(m_mesh_pvds[i].get(), m_meshes[i].name());
  if (m_contact_pvd) {
    all.emplace_back(m_contact_pvd.get(), "contact");
    all.emplace_back(m_obstacles_pvd.get(), "obstacles");
  }
  return all;
}

void ResultWriter::remove_later_steps(int last_step) const {
  // FOLDER/FOLDER_NNNNNN.vtu (and NAME_obj/NAME_NNNNNN.obj) of steps after `last_step`: written past the state the
  // run continues from, by the run that was stopped; the continued run writes its own.
  std::vector<std::pair<std::filesystem::path, std::string>> folders;
  for (const auto& [pvd, folder] : series())
    folders.emplace_back(m_dir / folder, folder + "_");
  for (const EmbeddedMesh& mesh : m_meshes)
    folders.emplace_back(m_dir / (mesh.name() + "_obj"), mesh.name() + "_");
  for (const auto& [folder, prefix] : folders) {
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
      const std::string name = entry.path().stem().string();
      if (!entry.is_regular_file() || !name.starts_with(prefix) || name.size() != prefix.size() + 6)
        continue;
      const std::string digits = name.substr(prefix.size());
      if (std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }) &&
          std::stoi(digits) > last_step)
        std::filesystem::remove(entry.path(), ec);
    }
  }
}

std::vector<ResultWriter::Written> ResultWriter::written_up_to(const std::filesystem::path& directory, int step) {
  const std::filesystem::path csv = directory / "probes.csv";
  std::ifstream in(csv);
  std::string row;
  if (!in || !std::getline(in, row))
    throw InputError(fmt::format("'{}': missing, so the run cannot be continued", csv.string()));
  std::vector<Written> written;
  while (std::getline(in, row)) {
    const std::size_t comma = row.find(',');
    Written w;
    try {
      w.step = std::stoi(row.substr(0, comma));
      w.time = std::stod(row.substr(comma + 1, row.find(',', comma + 1) - comma - 1));
    } catch (const std::exception&) {
      throw InputError(fmt::format("'{}': the row '{}' is not step,time,...", csv.string(), row));
    }
    if (w.step > step)
      break;
    written.push_back(w);
  }
  if (written.empty()) // step 0 is always written
    throw InputError(fmt::format("'{}': no rows up to step {}, the step of the checkpoint", csv.string(), step));
  return written;
}

void ResultWriter::continue_probes(std::span<const Written> continued) {
  // Keep the header and one row per continued write, in order; anything after them was written past the state
  // the run continues from.
  const std::filesystem::path csv = m_dir / "probes.csv";
  std::ifstream in(csv);
  std::string header;
  if (!in || !std::getline(in, header) || header + '\n' != probes_header(m_sim->spec()))
    throw InputError(fmt::format("'{}': cannot continue it: it is missing or its columns are not this scene's probes",
                                 csv.string()));
  std::string kept = header + '\n';
  std::string row;
  for (const Written& w : continued) {
    if (!std::getline(in, row) || row.substr(0, row.find(',')) != std::to_string(w.step))
      throw InputError(fmt::format("'{}': no row for step {}, which the run to continue wrote", csv.string(), w.step));
    kept += row + '\n';
  }
  in.close();
  {
    io::AtomicFile out(csv);
    out.stream() << kept;
    out.commit();
  }
  m_probes.open(csv, io::OutputStream::Mode::APPEND);
}

std::vector<Eigen::Vector3d> ResultWriter::probe_displacements() const {
  return point_displacements(*m_sim, m_probe_map, m_sim->q());
}

void ResultWriter::write() {
  const Eigen::VectorXd& q = m_sim->q();
  FRAMESIM_CHECK(q.allFinite(), "refusing to write a non-finite state at step {}", m_sim->step_index());
  const std::string stem = fmt::format("{:06d}", m_sim->step_index());
  if (m_surface_pvd) {
    const auto file = m_dir / "surface" / ("surface_" + stem + ".vtu");
    write_surface(q, file);
    m_surface_pvd->add(m_sim->time(), file);
  }
  if (m_frames_pvd) {
    const auto file = m_dir / "frames" / ("frames_" + stem + ".vtu");
    write_frames(q, file);
    m_frames_pvd->add(m_sim->time(), file);
  }
  if (m_samples_pvd) {
    const auto file = m_dir / "samples" / ("samples_" + stem + ".vtu");
    write_samples(q, file);
    m_samples_pvd->add(m_sim->time(), file);
  }
  for (std::size_t i = 0; i < m_meshes.size(); ++i)
    write_mesh(i, q, stem);
  if (m_contact_pvd)
    write_contact(q, stem);
  write_probes(q);
  m_last_written_step = m_sim->step_index();
}

void ResultWriter::write_contact(const Eigen::VectorXd& q, const std::string& stem) {
  const contact::ObstacleContactEnergy& contact = *m_sim->contact();
  const contact::ContactForces forces = contact.forces(q);
  const std::vector<Eigen::Vector3d> x = contact.points().map.points(q);
  std::vector<double> pressure(x.size());
  for (std::size_t p = 0; p < x.size(); ++p)
    pressure[p] = forces.normal[p].norm() / contact.points().areas[p];
  const std::vector<io::DataArray> point_data = {io::DataArray::vectors("normal_force [N]", forces.normal),
                                                 io::DataArray::vectors("friction_force [N]", forces.friction),
                                                 io::DataArray::scalars<double>("pressure [Pa]", pressure),
                                                 io::DataArray::scalars<double>("distance [m]", forces.distance),
                                                 io::DataArray::scalars<double>("area [m2]", contact.points().areas)};
  const auto points_file = m_dir / "contact" / ("contact_" + stem + ".vtu");
  io::write_vtu(x, point_data, points_file);
  m_contact_pvd->add(m_sim->time(), points_file);
  // Every obstacle's surface at this time, one mesh; planes as a square patch twice the object's size.
  const geometry::VoxelGrid& grid = m_sim->precomputation().material.grid;
  const double extent = (grid.spacing.array() * grid.dims.cast<double>().array()).matrix().norm();
  geometry::TriangleMesh all;
  std::vector<std::int32_t> index;
  const std::vector<contact::ObstacleContact>& obstacles = contact.obstacles();
  for (std::size_t o = 0; o < obstacles.size(); ++o) {
    const geometry::TriangleMesh mesh = obstacles[o].obstacle->surface(m_sim->time(), extent);
    const auto offset = static_cast<std::int32_t>(all.vertices.size());
    all.vertices.insert(all.vertices.end(), mesh.vertices.begin(), mesh.vertices.end());
    for (const auto& t : mesh.triangles) {
      all.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
      index.push_back(static_cast<std::int32_t>(o));
    }
  }
  const std::vector<io::DataArray> cell_data = {io::DataArray::scalars<std::int32_t>("obstacle", index)};
  const auto obstacles_file = m_dir / "obstacles" / ("obstacles_" + stem + ".vtu");
  io::write_vtu_triangles(all.vertices, all.triangles, {}, cell_data, obstacles_file);
  m_obstacles_pvd->add(m_sim->time(), obstacles_file);
}

void ResultWriter::write_mesh(std::size_t index, const Eigen::VectorXd& q, const std::string& stem) {
  const EmbeddedMesh& mesh = m_meshes[index];
  const geometry::TriangleMesh deformed = mesh.deformed(q);
  const std::vector<Eigen::Vector3d> normals = geometry::vertex_normals(deformed);
  std::vector<Eigen::Vector3d> u(deformed.vertex_count());
  for (std::size_t v = 0; v < u.size(); ++v)
    u[v] = deformed.vertices[v] - mesh.rest().vertices[v];
  const std::vector<io::DataArray> point_data = {io::DataArray::vectors("Normals", normals),
                                                 io::DataArray::vectors("displacement [m]", u)};
  const auto file = m_dir / mesh.name() / (mesh.name() + "_" + stem + ".vtu");
  io::write_vtu_triangles(deformed.vertices, deformed.triangles, point_data, {}, file);
  m_mesh_pvds[index]->add(m_sim->time(), file);
  if (m_sim->spec().output.meshes[index].obj)
    io::write_obj(deformed, m_dir / (mesh.name() + "_obj") / (mesh.name() + "_" + stem + ".obj"), normals);
}

void ResultWriter::write_surface(const Eigen::VectorXd& q, const std::filesystem::path& file) {
  const std::vector<Eigen::Vector3d> u = point_displacements(*m_sim, m_vertex_map, q);
  const std::vector<Eigen::Vector3d> x = deformed(m_vertex_map, u);
  const std::vector<double> voxel_stress = von_mises(m_face_voxel_map.deformation_gradients(q), m_face_laws);
  const material::MaterialImage& material = m_sim->precomputation().material;
  std::vector<double> stress(m_surface.size());
  std::vector<double> E(m_surface.size());
  std::vector<std::int32_t> label(m_surface.size());
  m_last_max_von_mises = 0.0;
  for (std::size_t f = 0; f < m_surface.size(); ++f) {
    stress[f] = voxel_stress[static_cast<std::size_t>(m_quad_slot[f])];
    const auto v = static_cast<std::size_t>(m_surface.quad_voxel[f]);
    E[f] = material.youngs_modulus[v];
    label[f] = material.label[v];
    m_last_max_von_mises = std::max(m_last_max_von_mises, stress[f]);
  }
  const std::vector<io::DataArray> point_data = {io::DataArray::vectors("displacement [m]", u)};
  const std::vector<io::DataArray> cell_data = {io::DataArray::scalars<double>("von_mises [Pa]", stress),
                                                io::DataArray::scalars<double>("youngs_modulus [Pa]", E),
                                                io::DataArray::scalars<std::int32_t>("material", label)};
  io::write_vtu_quads(x, m_surface.quads, point_data, cell_data, file);
}

void ResultWriter::write_frames(const Eigen::VectorXd& q, const std::filesystem::path& file) {
  const auto rest = m_sim->model().rest_positions();
  const int n = kinematics::dof_count(m_sim->model().frame_type());
  const int M = kinematics::monomial_count(m_sim->model().frame_type());
  const std::size_t count = rest.size();
  std::vector<Eigen::Vector3d> x(count), u(count);
  std::array<std::vector<Eigen::Vector3d>, 3> axes;
  for (auto& a : axes)
    a.resize(count);
  std::vector<std::int32_t> index(count);
  const std::vector<std::uint8_t> fixed = m_sim->fixed_frames();
  // 0: every DOF of the model's type, 1: affine, 2: rigid (placement::FrameMotion).
  std::vector<std::uint8_t> motion(count, 0);
  const std::vector<placement::FrameMotion> motions = m_sim->model().frame_motions();
  for (std::size_t i = 0; i < motions.size() && i < count; ++i)
    motion[i] = static_cast<std::uint8_t>(motions[i]);
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Index offset = static_cast<Eigen::Index>(i) * n;
    x[i] = q.segment<3>(offset);
    u[i] = x[i] - rest[i];
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r)
        axes[static_cast<std::size_t>(c)][i][r] = q[offset + 3 + r * M + c];
    index[i] = static_cast<std::int32_t>(i);
  }
  const std::vector<io::DataArray> data = {io::DataArray::scalars<std::int32_t>("frame", index),
                                           io::DataArray::vectors("displacement [m]", u),
                                           io::DataArray::vectors("axis_x", axes[0]),
                                           io::DataArray::vectors("axis_y", axes[1]),
                                           io::DataArray::vectors("axis_z", axes[2]),
                                           io::DataArray::scalars<std::uint8_t>("fixed", fixed),
                                           io::DataArray::scalars<std::uint8_t>("motion", motion)};
  io::write_vtu(x, data, file);
}

void ResultWriter::write_samples(const Eigen::VectorXd& q, const std::filesystem::path& file) {
  const std::vector<Eigen::Vector3d> x = m_sample_map.points(q);
  const std::vector<Eigen::Vector3d> u = displacements(x, m_sample_map);
  const std::vector<double> stress = von_mises(m_sample_map.deformation_gradients(q), m_sample_laws);
  const std::vector<double> energies = m_sim->sample_energies(q);
  const auto& samples = m_sim->model().samples().samples;
  std::vector<double> volume(samples.size()), E(samples.size()), psi(samples.size());
  for (std::size_t s = 0; s < samples.size(); ++s) {
    volume[s] = samples[s].volume;
    E[s] = samples[s].youngs_modulus;
    psi[s] = energies[s] / samples[s].volume;
  }
  const std::vector<io::DataArray> data = {
      io::DataArray::scalars<double>("von_mises [Pa]", stress), io::DataArray::vectors("displacement [m]", u),
      io::DataArray::scalars<double>("volume [m3]", volume), io::DataArray::scalars<double>("youngs_modulus [Pa]", E),
      io::DataArray::scalars<double>("energy_density [J/m3]", psi)};
  io::write_vtu(x, data, file);
}

void ResultWriter::write_probes(const Eigen::VectorXd& q) {
  const std::vector<Eigen::Vector3d> u = point_displacements(*m_sim, m_probe_map, q);
  // One whole row per write(2): a kill between two steps, or during one, never leaves half a row.
  std::string row = fmt::format("{},{:.17g}", m_sim->step_index(), m_sim->time());
  for (const Eigen::Vector3d& d : u)
    row += fmt::format(",{:.17g},{:.17g},{:.17g}", d.x(), d.y(), d.z());
  row += '\n';
  m_probes.write(row.data(), static_cast<std::streamsize>(row.size()));
  m_probes.flush();
  if (!m_probes)
    throw InputError(fmt::format("cannot write '{}'", (m_dir / "probes.csv").string()));
}

void ResultWriter::write_picture(const std::filesystem::path& file) const {
  if (!m_surface_pvd)
    return;
  const Eigen::VectorXd& q = m_sim->q();
  const std::vector<Eigen::Vector3d> x = deformed(m_vertex_map, point_displacements(*m_sim, m_vertex_map, q));
  std::vector<Eigen::Vector3d> rest(x.size());
  Eigen::Vector3d spread = Eigen::Vector3d::Zero();
  double max_u = 0.0;
  Eigen::AlignedBox3d box;
  for (std::size_t p = 0; p < x.size(); ++p) {
    rest[p] = m_vertex_map.rest_position(p);
    box.extend(rest[p]);
    const Eigen::Vector3d u = x[p] - rest[p];
    spread += u.cwiseAbs();
    max_u = std::max(max_u, u.norm());
  }
  const double size = box.isEmpty() ? 1.0 : box.sizes().maxCoeff();
  const double exaggeration = max_u > 0.0 && max_u < 0.02 * size ? 0.1 * size / max_u : 1.0;
  std::vector<Eigen::Vector3d> shown(x.size());
  for (std::size_t p = 0; p < x.size(); ++p)
    shown[p] = rest[p] + exaggeration * (x[p] - rest[p]);
  const std::vector<double> voxel_stress = von_mises(m_face_voxel_map.deformation_gradients(q), m_face_laws);
  std::vector<double> stress(m_surface.size());
  for (std::size_t f = 0; f < m_surface.size(); ++f)
    stress[f] = voxel_stress[static_cast<std::size_t>(m_quad_slot[f])];
  io::SurfacePictureOptions options;
  Eigen::Index axis = 0;
  spread.minCoeff(&axis);
  options.view_axis = static_cast<int>(axis);
  options.title = fmt::format("{}  step {}  t = {:g} s{}", m_sim->scene().name, m_sim->step_index(), m_sim->time(),
                              exaggeration != 1.0 ? fmt::format("  displacement x {:.3g}", exaggeration) : "");
  options.value_name = "von Mises [Pa]";
  io::write_png(io::surface_picture(shown, rest, m_surface.quads, stress, options), file);
}

} // namespace framesim::output
