// validation.json, table.md / table.csv, centreline.csv and the error fields (error_slice.png, error.vti) of
// `framesim validate`; its line plots are drawn from these files by python/framesim/plot.py.
#include "validation_report.hpp"

#include "interrupt.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <tuple>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/io/png_writer.hpp"
#include "framesim/io/slice_image.hpp"
#include "framesim/io/vti_writer.hpp"
#include "framesim/quadrature/sample_mode.hpp"
#include "framesim/shape_functions/shape_function_options.hpp"
#include "json_output.hpp"

namespace framesim::cli {

namespace {

/// The probe whose error the tables call "tip": the one named "tip", else the first; -1 without probes.
int tip_probe(const validation::ModelComparison& c) {
  for (std::size_t i = 0; i < c.probes.size(); ++i)
    if (c.probes[i].name == "tip")
      return static_cast<int>(i);
  return c.probes.empty() ? -1 : 0;
}

double step_seconds(double solve_seconds, int steps) {
  return steps > 0 ? solve_seconds / steps : std::numeric_limits<double>::quiet_NaN();
}

constexpr const char* AXIS_NAMES = "xyz";

/// A quoted CSV field (RFC 4180: quotes doubled), for labels that hold JSON values: "samples={""mode"":""voxel""}".
std::string csv_text(const std::string& s) {
  std::string out = "\"";
  for (char c : s)
    out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + '"';
}

/// A CSV field: the number, or empty when not finite.
std::string csv_number(double v) {
  return std::isfinite(v) ? fmt::format("{:.9g}", v) : std::string();
}

/// A table number with 3 significant digits, "–" when not finite (a failed run's step time).
std::string g3(double v) {
  return std::isfinite(v) ? fmt::format("{:.3g}", v) : "–";
}

std::string percent(double v) {
  return std::isfinite(v) ? fmt::format("{:.3g}%", 100.0 * v) : "–";
}

/// A voxel size for tables: "0.1", or "0.07×0.05×0.05" when the voxels are not cubes.
std::string voxel_size_text(const Eigen::Vector3d& h) {
  if (h.x() == h.y() && h.y() == h.z())
    return fmt::format("{:g}", h.x());
  return fmt::format("{:g}×{:g}×{:g}", h.x(), h.y(), h.z());
}

/// The voxel size for validation.json: a number when the voxels are cubes, else [hx, hy, hz].
nlohmann::json voxel_size_json(const Eigen::Vector3d& h) {
  return h.x() == h.y() && h.y() == h.z() ? number(h.x()) : vector_json(h);
}

/// The tip probe's relative error, NaN without probes.
double tip_error(const validation::ModelComparison& c) {
  const int t = tip_probe(c);
  return t >= 0 ? c.probes[static_cast<std::size_t>(t)].relative_error() : std::numeric_limits<double>::quiet_NaN();
}

/// A run label for the error slice's title, without the JSON punctuation the picture font lacks:
/// samples={"mode":"elaston","target_per_frame":25} → samples: mode=elaston target_per_frame=25.
std::string plain_label(const std::string& label) {
  std::string out;
  for (std::size_t i = 0; i < label.size(); ++i) {
    const char c = label[i];
    if (c == '"' || c == '}' || c == ']')
      continue;
    if (c == '{' || c == '[') {
      if (!out.empty() && out.back() == '=')
        out.back() = ':';
      if (!out.empty() && out.back() != ' ')
        out += ' ';
      continue;
    }
    out += c == ':' ? '=' : (c == ',' ? ' ' : c);
  }
  return out;
}

/// The inside voxels on the line through the object's centre along its longest extent: (voxels, axis).
std::pair<std::vector<std::int64_t>, int> centre_line_voxels(const material::MaterialImage& m) {
  Eigen::Vector3i lo = m.grid.dims, hi = Eigen::Vector3i::Constant(-1);
  for (std::int64_t v = 0; v < m.grid.voxel_count(); ++v)
    if (m.inside[static_cast<std::size_t>(v)] != 0) {
      lo = lo.cwiseMin(m.grid.coords(v));
      hi = hi.cwiseMax(m.grid.coords(v));
    }
  const Eigen::Vector3d extent = (hi - lo + Eigen::Vector3i::Ones()).cast<double>().cwiseProduct(m.grid.spacing);
  int axis = 0;
  extent.maxCoeff(&axis);
  Eigen::Vector3i ijk = (lo + hi) / 2;
  std::vector<std::int64_t> out;
  for (int i = 0; i < m.grid.dims[axis]; ++i) {
    ijk[axis] = i;
    const std::int64_t v = m.grid.index(ijk);
    if (m.inside[static_cast<std::size_t>(v)] != 0)
      out.push_back(v);
  }
  return {out, axis};
}

} // namespace

ValidationReport::ValidationReport(const ValidateArguments& arguments, ModelRun fem)
    : m_arguments(&arguments), m_fem(std::move(fem)) {}

void ValidationReport::add(ModelRun run) {
  Row row;
  row.label = run.label;
  row.series = run.series;
  row.sweep = run.sweep;
  row.overrides = run.overrides;
  row.ok = run.ok;
  row.failure = run.failure;
  const simulation::Simulation& sim = *run.simulation;
  row.frames = sim.model().rest_positions().size();
  row.samples = sim.model().sample_count();
  row.integration_points = sim.integration_point_count();
  row.dofs = static_cast<long>(sim.dof_count());
  row.free_dofs = static_cast<long>(sim.free_dof_count());
  row.steps = run.steps;
  row.newton_iterations = run.newton_iterations;
  row.precompute_seconds = run.precompute_seconds;
  row.build_seconds = run.build_seconds;
  row.solve_seconds = run.solve_seconds;
  row.frame_type = std::string(kinematics::frame_type_name(sim.model().frame_type()));
  row.shape_functions = fmt::format("{}/{}", shape_functions::to_string(run.scene->shape_functions.kind),
                                    distance::to_string(run.scene->shape_functions.metric));
  row.sample_mode = std::string(quadrature::to_string(sim.model().sample_mode()));
  if (run.ok) {
    row.comparison = validation::compare_models(sim, *m_fem.simulation);
    const validation::ModelComparison& c = *row.comparison;
    const int tip = tip_probe(c);
    logger().info("{}: L2 error {}, max {}, tip {}, energy {} ({} frames, {} samples)", row.label, percent(c.l2_error),
                  percent(c.max_error),
                  tip >= 0 ? percent(c.probes[static_cast<std::size_t>(tip)].relative_error()) : "–",
                  percent(c.energy_error()), row.frames, row.samples);
  }
  m_rows.push_back(std::move(row));
}

void ValidationReport::add_fem_resolution(ModelRun run, std::string label, std::vector<std::string> overrides) {
  FemRow row;
  row.label = std::move(label);
  row.overrides = std::move(overrides);
  row.ok = run.ok;
  row.failure = run.failure;
  const simulation::Simulation& sim = *run.simulation;
  row.voxel_size = run.pre->material.grid.spacing;
  const scenefile::ModelSpec& model = run.scene->simulation.model;
  row.subdivision = model.subdivision;
  row.model = std::string(scenefile::model_kind_name(model.kind));
  if (model.kind == scenefile::ModelSpec::Kind::COMPOSITE_FEM) {
    row.coarsening = model.coarsening;
    row.condensation = model.condensed(run.scene->simulation.elasticity.law);
  }
  row.elements = sim.model().hex_mesh()->elements.size();
  row.nodes = sim.model().hex_mesh()->nodes.size();
  row.integration_points = sim.model().sample_count();
  row.dofs = static_cast<long>(sim.dof_count());
  row.free_dofs = static_cast<long>(sim.free_dof_count());
  row.steps = run.steps;
  row.newton_iterations = run.newton_iterations;
  row.precompute_seconds = run.precompute_seconds;
  row.build_seconds = run.build_seconds;
  row.solve_seconds = run.solve_seconds;
  if (run.ok) {
    row.comparison = validation::compare_models_across_grids(sim, *m_fem.simulation);
    const validation::ModelComparison& c = *row.comparison;
    logger().info("FEM {} (voxel {}, {} DOFs): L2 error {}, max {}, tip {}, energy {}", row.label,
                  voxel_size_text(row.voxel_size), row.dofs, percent(c.l2_error), percent(c.max_error),
                  percent(tip_error(c)), percent(c.energy_error()));
  }
  m_fem_rows.push_back(std::move(row));
}

void ValidationReport::set_interrupted(int signal, std::string during) {
  m_interrupt_signal = signal;
  m_interrupted_during = std::move(during);
}

nlohmann::json ValidationReport::json(double wall_seconds, const CentreLine& line) const {
  nlohmann::json j;
  j["scene"] = m_arguments->scene.string();
  j["overrides"] = m_arguments->overrides;
  j["sweep"] = m_arguments->sweep ? nlohmann::json(*m_arguments->sweep) : nlohmann::json(nullptr);
  j["series"] = m_arguments->series ? nlohmann::json(*m_arguments->series) : nlohmann::json(nullptr);
  j["result"] = m_interrupt_signal != 0 ? "interrupted" : "complete";
  if (m_interrupt_signal != 0)
    j["interrupted"] = {{"signal", signal_name(m_interrupt_signal)},
                        {"during", m_interrupted_during},
                        {"completed_runs", m_rows.size() + m_fem_rows.size()}};
  const simulation::Simulation& fem = *m_fem.simulation;
  const scenefile::ModelSpec& model = m_fem.scene->simulation.model;
  j["fem"] = {{"ok", m_fem.ok},
              {"failure", m_fem.failure},
              {"element", "hex20 (20-node serendipity)"},
              {"subdivision", model.subdivision},
              {"gauss_points", model.gauss_points},
              {"elements", fem.model().hex_mesh()->elements.size()},
              {"nodes", fem.model().hex_mesh()->nodes.size()},
              {"dofs", fem.dof_count()},
              {"free_dofs", fem.free_dof_count()},
              {"integration_points", fem.model().sample_count()},
              {"law", std::string(constitutive::to_string(m_fem.scene->simulation.elasticity.law))},
              {"precompute_seconds", m_fem.precompute_seconds},
              {"build_seconds", m_fem.build_seconds},
              {"solve_seconds", m_fem.solve_seconds},
              {"steps", m_fem.steps},
              {"newton_iterations", m_fem.newton_iterations},
              {"step_seconds", number(step_seconds(m_fem.solve_seconds, m_fem.steps))},
              {"elastic_energy", number(m_fem.ok ? fem.elastic().value(fem.q()) : NAN)}};
  nlohmann::json runs = nlohmann::json::array();
  for (const Row& r : m_rows) {
    nlohmann::json row = {{"label", r.label},
                          {"series", r.series},
                          {"sweep", r.sweep},
                          {"overrides", r.overrides},
                          {"ok", r.ok},
                          {"failure", r.failure},
                          {"frame_type", r.frame_type},
                          {"shape_functions", r.shape_functions},
                          {"sample_mode", r.sample_mode},
                          {"frames", r.frames},
                          {"samples", r.samples},
                          {"integration_points", r.integration_points},
                          {"dofs", r.dofs},
                          {"free_dofs", r.free_dofs},
                          {"steps", r.steps},
                          {"newton_iterations", r.newton_iterations},
                          {"precompute_seconds", r.precompute_seconds},
                          {"build_seconds", r.build_seconds},
                          {"solve_seconds", r.solve_seconds},
                          {"step_seconds", number(step_seconds(r.solve_seconds, r.steps))},
                          {"fem_step_time_ratio", number(step_seconds(m_fem.solve_seconds, m_fem.steps) /
                                                         step_seconds(r.solve_seconds, r.steps))}};
    if (r.comparison) {
      const validation::ModelComparison& c = *r.comparison;
      const int tip = tip_probe(c);
      row["l2_error"] = number(c.l2_error);
      row["max_error"] = number(c.max_error);
      row["max_displacement_fem"] = number(c.max_reference);
      row["tip_error"] = tip >= 0 ? number(c.probes[static_cast<std::size_t>(tip)].relative_error()) : nullptr;
      row["elastic_energy"] = number(c.energy_model);
      row["elastic_energy_fem"] = number(c.energy_reference);
      row["energy_error"] = number(c.energy_error());
      nlohmann::json probes = nlohmann::json::object();
      for (const validation::ProbeComparison& p : c.probes)
        probes[p.name] = {{"frames", vector_json(p.model)},
                          {"fem", vector_json(p.reference)},
                          {"relative_error", number(p.relative_error())}};
      row["probes"] = probes;
    }
    runs.push_back(row);
  }
  j["runs"] = runs;
  const double fem_step = step_seconds(m_fem.solve_seconds, m_fem.steps);
  nlohmann::json resolutions = nlohmann::json::array();
  for (const FemRow& r : m_fem_rows) {
    const double step = step_seconds(r.solve_seconds, r.steps);
    nlohmann::json row = {{"label", r.label},
                          {"overrides", r.overrides},
                          {"ok", r.ok},
                          {"failure", r.failure},
                          {"voxel_size", voxel_size_json(r.voxel_size)},
                          {"subdivision", r.subdivision},
                          {"model", r.model},
                          {"coarsening", r.coarsening},
                          {"condensation", r.condensation},
                          {"elements", r.elements},
                          {"nodes", r.nodes},
                          {"dofs", r.dofs},
                          {"free_dofs", r.free_dofs},
                          {"integration_points", r.integration_points},
                          {"steps", r.steps},
                          {"newton_iterations", r.newton_iterations},
                          {"precompute_seconds", r.precompute_seconds},
                          {"build_seconds", r.build_seconds},
                          {"solve_seconds", r.solve_seconds},
                          {"step_seconds", number(step)},
                          {"fem_step_time_ratio", number(fem_step / step)}};
    if (r.comparison) {
      const validation::ModelComparison& c = *r.comparison;
      row["l2_error"] = number(c.l2_error);
      row["max_error"] = number(c.max_error);
      row["tip_error"] = number(tip_error(c));
      row["elastic_energy"] = number(c.energy_model);
      row["energy_error"] = number(c.energy_error());
      nlohmann::json probes = nlohmann::json::object();
      for (const validation::ProbeComparison& p : c.probes)
        probes[p.name] = {{"coarse", vector_json(p.model)},
                          {"fem", vector_json(p.reference)},
                          {"relative_error", number(p.relative_error())}};
      row["probes"] = probes;
    }
    resolutions.push_back(row);
  }
  j["fem_resolutions"] = resolutions;
  j["centre_line"] = line.voxels.empty() ? nlohmann::json(nullptr)
                                         : nlohmann::json{{"file", "centreline.csv"},
                                                          {"axis", std::string(1, AXIS_NAMES[line.axis])},
                                                          {"component", std::string(1, AXIS_NAMES[line.component])},
                                                          {"points", line.voxels.size()}};
  j["wall_seconds"] = wall_seconds;
  return j;
}

void ValidationReport::write_tables(const std::filesystem::path& directory) const {
  const double fem_step = step_seconds(m_fem.solve_seconds, m_fem.steps);
  std::string md = fmt::format(
      "FEM: {} hex20 elements (subdivision {}), {} DOFs, {} Gauss points; precompute {:.3g} s, step {:.3g} s\n\n",
      m_fem.simulation->model().hex_mesh()->elements.size(), m_fem.scene->simulation.model.subdivision,
      m_fem.simulation->dof_count(), m_fem.simulation->model().sample_count(),
      m_fem.precompute_seconds + m_fem.build_seconds, fem_step);
  md +=
      "| run | frames | samples | DOFs | L2 error | max error | tip error | energy error | precompute [s] | step [s] | "
      "FEM step / step |\n| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  std::string csv = "label,series,sweep,ok,frames,samples,dofs,l2_error,max_error,tip_error,energy_error,"
                    "precompute_seconds,step_seconds,fem_step_seconds\n";
  for (const Row& r : m_rows) {
    const double step = step_seconds(r.solve_seconds, r.steps);
    double l2 = NAN, mx = NAN, tip = NAN, energy = NAN;
    if (r.comparison) {
      l2 = r.comparison->l2_error;
      mx = r.comparison->max_error;
      energy = r.comparison->energy_error();
      const int t = tip_probe(*r.comparison);
      if (t >= 0)
        tip = r.comparison->probes[static_cast<std::size_t>(t)].relative_error();
    }
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                      r.ok ? r.label : r.label + " (failed: " + r.failure + ")", r.frames, r.samples, r.dofs,
                      percent(l2), percent(mx), percent(tip), percent(energy),
                      g3(r.precompute_seconds + r.build_seconds), g3(step), g3(fem_step / step));
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", csv_text(r.label), csv_text(r.series),
                       csv_text(r.sweep), r.ok ? 1 : 0, r.frames, r.samples, r.dofs, csv_number(l2), csv_number(mx),
                       csv_number(tip), csv_number(energy), csv_number(r.precompute_seconds + r.build_seconds),
                       csv_number(step), csv_number(fem_step));
  }
  if (!m_fem_rows.empty()) {
    md += "\nCoarser FEMs against the FEM above (errors over its voxel centres):\n\n"
          "| FEM | model | voxel [m] | elements | DOFs | L2 error | max error | tip error | energy error | "
          "precompute [s] | step [s] | FEM step / step |\n"
          "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
    std::string fem_csv = "label,ok,voxel_x,voxel_y,voxel_z,elements,dofs,l2_error,max_error,tip_error,energy_error,"
                          "precompute_seconds,step_seconds,fem_step_seconds,model,coarsening,condensation\n";
    for (const FemRow& r : m_fem_rows) {
      const double step = step_seconds(r.solve_seconds, r.steps);
      double l2 = NAN, mx = NAN, tip = NAN, energy = NAN;
      if (r.comparison) {
        l2 = r.comparison->l2_error;
        mx = r.comparison->max_error;
        tip = tip_error(*r.comparison);
        energy = r.comparison->energy_error();
      }
      const std::string model = r.model == "composite_fem" ? fmt::format("composite, {}³ voxels, {}", r.coarsening,
                                                                         r.condensation ? "condensed" : "integrated")
                                                           : r.model;
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                        r.ok ? r.label : r.label + " (failed: " + r.failure + ")", model, voxel_size_text(r.voxel_size),
                        r.elements, r.dofs, percent(l2), percent(mx), percent(tip), percent(energy),
                        g3(r.precompute_seconds + r.build_seconds), g3(step), g3(fem_step / step));
      fem_csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", csv_text(r.label), r.ok ? 1 : 0,
                             csv_number(r.voxel_size.x()), csv_number(r.voxel_size.y()), csv_number(r.voxel_size.z()),
                             r.elements, r.dofs, csv_number(l2), csv_number(mx), csv_number(tip), csv_number(energy),
                             csv_number(r.precompute_seconds + r.build_seconds), csv_number(step), csv_number(fem_step),
                             r.model, r.coarsening, r.condensation ? 1 : 0);
    }
    write_text(directory / "fem_resolutions.csv", fem_csv);
  }
  write_text(directory / "table.md", md);
  write_text(directory / "table.csv", csv);
}

const ValidationReport::Row* ValidationReport::last_compared() const {
  const Row* last = nullptr;
  for (const Row& r : m_rows)
    if (r.comparison)
      last = &r;
  return last;
}

ValidationReport::CentreLine ValidationReport::centre_line() const {
  CentreLine out;
  const Row* last = last_compared();
  if (last == nullptr)
    return out;
  const material::MaterialImage& material = m_fem.pre->material;
  std::tie(out.voxels, out.axis) = centre_line_voxels(material);
  // The component the FEM moves most along the line (every compared run has the same voxels, in the same order).
  const validation::VoxelDisplacements& fem = last->comparison->reference;
  out.slots.assign(static_cast<std::size_t>(material.grid.voxel_count()), 0);
  for (std::size_t i = 0; i < fem.voxels.size(); ++i)
    out.slots[static_cast<std::size_t>(fem.voxels[i])] = i;
  Eigen::Vector3d largest = Eigen::Vector3d::Zero();
  for (std::int64_t v : out.voxels)
    largest = largest.cwiseMax(fem.u[out.slots[static_cast<std::size_t>(v)]].cwiseAbs());
  largest.maxCoeff(&out.component);
  return out;
}

void ValidationReport::write_centre_line(const std::filesystem::path& directory, const CentreLine& line) const {
  const Row* last = last_compared();
  if (last == nullptr)
    return;
  const geometry::VoxelGrid& grid = m_fem.pre->material.grid;
  std::string csv = "run,x,y,z,u_x,u_y,u_z\n";
  const auto rows = [&](const std::string& run, const std::vector<Eigen::Vector3d>& u) {
    for (std::int64_t v : line.voxels) {
      const Eigen::Vector3d c = grid.centre(v), d = u[line.slots[static_cast<std::size_t>(v)]];
      csv += fmt::format("{},{},{},{},{},{},{}\n", run, csv_number(c.x()), csv_number(c.y()), csv_number(c.z()),
                         csv_number(d.x()), csv_number(d.y()), csv_number(d.z()));
    }
  };
  rows("fem", last->comparison->reference.u);
  for (std::size_t i = 0; i < m_rows.size(); ++i)
    if (m_rows[i].comparison)
      rows(std::to_string(i), m_rows[i].comparison->model.u);
  write_text(directory / "centreline.csv", csv);
}

void ValidationReport::write_error_fields(const std::filesystem::path& directory) const {
  const Row* last = last_compared();
  if (last == nullptr)
    return;
  const material::MaterialImage& material = m_fem.pre->material;
  const validation::ModelComparison& reference = *last->comparison;
  const std::vector<Eigen::Vector3d>& u_fem = reference.reference.u;

  // Error map: the slice through the middle, normal to the axis the FEM moves least along.
  Eigen::Vector3d moved = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& u : u_fem)
    moved += u.cwiseAbs();
  int normal = 0;
  moved.minCoeff(&normal);
  io::SliceOptions options;
  options.axis = normal;
  options.min = 0.0;
  options.title = fmt::format("|u - u_FEM| / max |u_FEM|, {} ({} frames), slice normal to {}", plain_label(last->label),
                              last->frames, AXIS_NAMES[normal]);
  const io::SliceImage slice = io::render_slice(material.grid, reference.voxel_error, material.inside, options);
  io::write_png(slice.image, directory / "error_slice.png");

  // ParaView: both displacement fields and the error per voxel.
  const std::size_t voxels = static_cast<std::size_t>(material.grid.voxel_count());
  std::vector<Eigen::Vector3d> uf(voxels, Eigen::Vector3d::Zero()), ur(voxels, Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < reference.reference.voxels.size(); ++i) {
    uf[static_cast<std::size_t>(reference.model.voxels[i])] = reference.model.u[i];
    ur[static_cast<std::size_t>(reference.reference.voxels[i])] = reference.reference.u[i];
  }
  std::vector<double> error = reference.voxel_error;
  for (double& e : error)
    e = std::isfinite(e) ? e : 0.0;
  const std::vector<io::DataArray> cells = {io::DataArray::vectors("displacement_frames [m]", uf),
                                            io::DataArray::vectors("displacement_fem [m]", ur),
                                            io::DataArray::scalars<double>("relative_error", error),
                                            io::DataArray::scalars<std::uint8_t>("inside", material.inside)};
  io::write_vti(material.grid, cells, directory / "error.vti");
}

void ValidationReport::write(const std::filesystem::path& directory, double wall_seconds) const {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec)
    throw InputError(fmt::format("cannot create the output directory '{}': {}", directory.string(), ec.message()));
  const CentreLine line = centre_line();
  write_json(directory / "validation.json", json(wall_seconds, line));
  write_tables(directory);
  write_centre_line(directory, line);
  write_error_fields(directory);
  logger().info("validation report in {}; plots: python3 -m framesim.plot {} (the framesim Python package, "
                "matplotlib)",
                directory.string(), directory.string());
}

} // namespace framesim::cli
