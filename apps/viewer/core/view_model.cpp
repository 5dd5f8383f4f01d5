#include "core/view_model.hpp"

#include <algorithm>
#include <cctype>
#include <set>

#include "framesim/pipeline/precompute.hpp"
#include <fmt/format.h>

namespace framesim::viewer {

std::unique_ptr<ViewModel> build_view_model(const std::filesystem::path& path,
                                            const std::vector<std::string>& overrides) {
  auto m = std::make_unique<ViewModel>();
  m->scene = scenefile::load_scene(path, overrides);
  m->pre = pipeline::precompute(m->scene);
  m->sim = std::make_unique<simulation::Simulation>(m->scene, m->pre);
  m->controller = std::make_unique<simulation::InteractiveController>(*m->sim);
  m->surface = std::make_unique<ViewSurface>(*m->sim);
  std::vector<kinematics::PointInfluences> points;
  for (const quadrature::Sample& s : m->sim->model().samples().samples)
    points.push_back({s.position, s.influences});
  m->sample_map = m->sim->skinning_map(points, kinematics::MapOrder::POINT);
  std::set<std::pair<std::int32_t, std::int32_t>> edges;
  for (const auto& t : m->surface->triangles())
    for (int e = 0; e < 3; ++e)
      edges.emplace(std::min(t[e], t[(e + 1) % 3]), std::max(t[e], t[(e + 1) % 3]));
  for (const auto& [a, b] : edges) {
    m->rest_edges.push_back(m->surface->rest_positions()[static_cast<std::size_t>(a)].cast<float>());
    m->rest_edges.push_back(m->surface->rest_positions()[static_cast<std::size_t>(b)].cast<float>());
  }
  return m;
}

std::vector<std::string> rebuild_overrides(const ViewModel& model, std::vector<std::string> base, int frames,
                                           const std::string& shape_type) {
  // /frames/count counts the automatic frames only: user frames and clamps' region frames come on top.
  const int total = static_cast<int>(model.sim->model().rest_positions().size());
  const int others = total - model.scene.placement.count;
  base.push_back(fmt::format("frames.count={}", std::max(0, frames - others)));
  base.push_back("shape_functions.type=" + shape_type);
  return base;
}

double default_drag_stiffness(const ViewModel& model) {
  double sum = 0.0;
  std::int64_t count = 0;
  for (std::size_t v = 0; v < model.pre.material.inside.size(); ++v)
    if (model.pre.material.inside[v] != 0) {
      sum += model.pre.material.youngs_modulus[v];
      ++count;
    }
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : model.surface->rest_positions())
    box.extend(p);
  return count == 0 ? 1.0 : 0.1 * sum / static_cast<double>(count) * box.diagonal().norm();
}

std::pair<std::string, double> ProgressSink::last() {
  const std::lock_guard lock(mutex_);
  return {m_text, m_fraction};
}

void ProgressSink::sink_it_(const spdlog::details::log_msg& message) {
  m_text.assign(message.payload.data(), message.payload.size());
  // The digits before the first '%' (the Progress reporter's "stage: NN% (i/n)").
  m_fraction = -1.0;
  const std::size_t percent = m_text.find('%');
  if (percent == std::string::npos)
    return;
  std::size_t first = percent;
  while (first > 0 && std::isdigit(static_cast<unsigned char>(m_text[first - 1])) != 0)
    --first;
  if (first < percent)
    m_fraction = std::stod(m_text.substr(first, percent - first)) / 100.0;
}

} // namespace framesim::viewer
