#pragma once
/// What the viewer shows of one scene: the scene, its precomputation, the simulation, the displayed surface, and the
/// maps of the overlays; built from a file (with overrides), again when the panel asks for other frames.
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <spdlog/sinks/base_sink.h>

#include "core/view_surface.hpp"
#include "framesim/kinematics/dqs_map.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/simulation/interactive_controller.hpp"
#include "framesim/simulation/simulation.hpp"

namespace framesim::viewer {

/// Not movable (the simulation points into the scene and the precomputation): held by unique_ptr.
struct ViewModel {
  scenefile::Scene scene;
  model::Precomputation pre;
  std::unique_ptr<simulation::Simulation> sim;
  /// The viewer's live settings and grab on `sim`.
  std::unique_ptr<simulation::InteractiveController> controller;
  std::unique_ptr<ViewSurface> surface;
  kinematics::SkinningMap sample_map;      ///< POINT map of the integration samples (the samples overlay)
  std::vector<Eigen::Vector3f> rest_edges; ///< pairs of points: the rest surface's edges (the rest-shape overlay)
};

/// Loads `path` with `overrides` (scenefile::load_scene), precomputes and builds everything. Throws InputError.
std::unique_ptr<ViewModel> build_view_model(const std::filesystem::path& path,
                                            const std::vector<std::string>& overrides);

/// The overrides that rebuild `model` with `frames` frames in all (user frames and clamps' region frames
/// included, as the readout counts them; at least those) and the shape functions `shape_type` ("voronoi",
/// "shepard" or "hat"), added to `base`.
std::vector<std::string> rebuild_overrides(const ViewModel& model, std::vector<std::string> base, int frames,
                                           const std::string& shape_type);

/// A drag stiffness that moves the object visibly without tearing it: 0.1 · mean E of the inside voxels · the
/// object's bounding diagonal, N/m (about a tenth of the object's own stiffness at its scale).
double default_drag_stiffness(const ViewModel& model);

/// A log sink that keeps the last message and the percentage in it ("voronoi weights: 40% (2/5)" → 0.4; −1 when
/// the message has none): the rebuild's progress bar.
class ProgressSink final : public spdlog::sinks::base_sink<std::mutex> {
public:
  [[nodiscard]] std::pair<std::string, double> last();

protected:
  void sink_it_(const spdlog::details::log_msg& message) override;
  void flush_() override {}

private:
  std::string m_text;
  double m_fraction = -1.0;
};

} // namespace framesim::viewer
