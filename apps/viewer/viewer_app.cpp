// run_viewer(): the window, its main loop, mouse and keyboard, and the headless screenshot / record modes.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <future>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <epoxy/gl.h>
#include <fmt/format.h>
#include <imgui.h>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include "core/orbit_camera.hpp"
#include "core/real_time_pacer.hpp"
#include "core/simulation_worker.hpp"
#include "core/surface_picking.hpp"
#include "core/view_model.hpp"
#include "core/view_surface.hpp"
#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/core/subprocess.hpp"
#include "framesim/geometry/mesh_topology.hpp"
#include "framesim/io/colormap.hpp"
#include "framesim/io/png_writer.hpp"
#include "framesim/kinematics/frame_type.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/scenefile/scene.hpp"
#include "scene_renderer.hpp"
#include "viewer_options.hpp"
#include "viewer_panel.hpp"

namespace framesim::viewer {

namespace {

/// Set by SIGINT / SIGTERM: the main loop ends as if the window were closed (records and the MP4 are finished).
volatile std::sig_atomic_t g_interrupted = 0;

extern "C" void on_interrupt(int /*signal*/) {
  g_interrupted = 1;
}

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

Eigen::Vector3f to_colour(io::Rgb c) {
  return Eigen::Vector3f(c.r, c.g, c.b) / 255.0F;
}

/// Per-vertex colours of `values` for `field`, and the legend's range (finite values only; NaN grey).
std::vector<Eigen::Vector3f> colours_of(ColourField field, const std::vector<double>& values, LegendRange& range) {
  std::vector<Eigen::Vector3f> out(values.size(), Eigen::Vector3f(0.86F, 0.62F, 0.47F));
  if (field == ColourField::NONE)
    return out;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values)
    if (std::isfinite(v) && (field != ColourField::YOUNGS_MODULUS || v > 0.0)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (!std::isfinite(lo))
    lo = hi = 0.0;
  range = {lo, hi, field == ColourField::YOUNGS_MODULUS};
  if (field == ColourField::FRAME_WEIGHT)
    range = {0.0, 1.0, false};
  if (field == ColourField::VON_MISES)
    range.lo = 0.0;
  for (std::size_t v = 0; v < values.size(); ++v) {
    if (!std::isfinite(values[v]))
      out[v] = Eigen::Vector3f::Constant(0.5F);
    else if (field == ColourField::VORONOI)
      out[v] = to_colour(io::categorical(static_cast<std::int64_t>(values[v])));
    else
      out[v] = to_colour(io::viridis(io::normalise(values[v], range.lo, range.hi, range.log_scale)));
  }
  return out;
}

/// The frames' axes (t + A e_k · length, red / green / blue), for affine and quadratic frames.
/// The wireframe of every contact obstacle at `time` (planes as a patch of half-size `extent`), in slate blue.
void obstacle_edges(const simulation::Simulation& sim, double time, double extent, Lines& lines) {
  if (sim.contact() == nullptr)
    return;
  for (const contact::ObstacleContact& o : sim.contact()->obstacles()) {
    const geometry::TriangleMesh mesh = o.obstacle->surface(time, extent);
    for (const auto& t : mesh.triangles)
      for (int e = 0; e < 3; ++e) {
        lines.points.push_back(mesh.vertices[static_cast<std::size_t>(t[e])].cast<float>());
        lines.points.push_back(mesh.vertices[static_cast<std::size_t>(t[(e + 1) % 3])].cast<float>());
        lines.colours.insert(lines.colours.end(), 2, Eigen::Vector3f(0.35F, 0.45F, 0.65F));
      }
  }
}

void frame_axes(const simulation::Simulation& sim, const Eigen::VectorXd& q, float length, Lines& lines) {
  const kinematics::FrameType type = sim.model().frame_type();
  const int M = kinematics::monomial_count(type);
  if (M == 0)
    return;
  const int n = kinematics::dof_count(type);
  const Eigen::Vector3f axis_colours[3] = {{0.85F, 0.15F, 0.1F}, {0.1F, 0.6F, 0.1F}, {0.15F, 0.25F, 0.85F}};
  // Rigid frames (bones) are drawn with axes twice as long and a box of their axes around the origin.
  const std::vector<placement::FrameMotion> motions = sim.model().frame_motions();
  for (std::size_t i = 0; i < sim.model().rest_positions().size(); ++i) {
    const Eigen::Index o = static_cast<Eigen::Index>(i) * n;
    const Eigen::Vector3f t = q.segment<3>(o).cast<float>();
    const bool rigid = i < motions.size() && motions[i] == placement::FrameMotion::RIGID;
    const float scale = rigid ? 2.0F * length : length;
    std::array<Eigen::Vector3f, 3> columns;
    for (int k = 0; k < 3; ++k) {
      for (int r = 0; r < 3; ++r)
        columns[static_cast<std::size_t>(k)][r] = static_cast<float>(q[o + 3 + r * M + k]);
      lines.points.push_back(t);
      lines.points.push_back(t + scale * columns[static_cast<std::size_t>(k)]);
      lines.colours.push_back(axis_colours[k]);
      lines.colours.push_back(axis_colours[k]);
    }
    if (!rigid)
      continue;
    // The square spanned by each pair of half-length axes, in grey.
    const float half = 0.5F * scale;
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3f u = half * columns[static_cast<std::size_t>(a)];
      const Eigen::Vector3f v = half * columns[static_cast<std::size_t>((a + 1) % 3)];
      const Eigen::Vector3f corners[4] = {t + u, t + u + v, t + v, t};
      for (int e = 0; e < 4; ++e) {
        lines.points.push_back(corners[e]);
        lines.points.push_back(corners[(e + 1) % 4]);
        lines.colours.insert(lines.colours.end(), 2, Eigen::Vector3f(0.8F, 0.8F, 0.8F));
      }
    }
  }
}

std::string describe(const ViewModel& m) {
  return fmt::format("{}: {} frames, {} samples, {} ({} triangles)", m.scene.file.filename().string(),
                     m.sim->model().rest_positions().size(), m.sim->model().samples().size(), m.surface->source(),
                     m.surface->triangles().size());
}

bool ffmpeg_available() {
  return core::find_program("ffmpeg").has_value();
}

/// The grab in progress: where on the surface it was taken.
struct Grab {
  bool active = false;
  SurfaceHit hit;
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero(); ///< deformed position when grabbed (the drag plane)
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
};

class Viewer {
public:
  explicit Viewer(const ViewerOptions& options);
  ~Viewer();
  Viewer(const Viewer&) = delete;
  Viewer& operator=(const Viewer&) = delete;
  int run();

private:
  void install(std::unique_ptr<ViewModel> model);
  void update_geometry(const WorkerSnapshot& snapshot, bool force);
  void handle_mouse(int width, int height);
  void handle_keys();
  void apply(const PanelActions& actions);
  void start_rebuild();
  void poll_rebuild();
  void save(const std::filesystem::path& file);

  ViewerOptions m_options;
  GLFWwindow* m_window = nullptr;
  std::unique_ptr<SceneRenderer> m_renderer;
  std::unique_ptr<ViewModel> m_model;
  std::unique_ptr<SimulationWorker> m_worker;
  OrbitCamera m_camera;
  PanelState m_panel;
  LegendRange m_range;
  geometry::TriangleMesh m_shown; ///< the surface as drawn: the model's triangles on the snapshot's positions
  Grab m_grab;
  bool m_orbiting = false, m_panning = false;
  Eigen::Vector2d m_last_mouse = Eigen::Vector2d::Zero();
  std::uint64_t m_shown_version = 0;
  PanelState m_shown_panel;
  RateCounter m_fps;
  std::future<std::unique_ptr<ViewModel>> m_rebuild;
  std::shared_ptr<ProgressSink> m_progress;
  std::string m_rebuild_error;
  bool m_installed = false; ///< a model was installed before (a rebuild keeps the panel's live settings)
  spdlog::level::level_enum m_log_level = spdlog::level::info; ///< the library logger's level before a rebuild
};

Viewer::Viewer(const ViewerOptions& options) : m_options(options) {
  // The scene first: a bad scene, or a --drag point outside the object, is reported before any window opens.
  std::unique_ptr<ViewModel> model = build_view_model(options.scene, options.overrides);
  if (options.drag) // InputError (exit 2) when the point is not in the object
    (void)model->sim->model().point_influences(options.drag->point, "--drag point");
  glfwSetErrorCallback([](int code, const char* text) { logger().debug("GLFW error {}: {}", code, text); });
  if (glfwInit() == GLFW_FALSE)
    throw std::runtime_error("cannot initialise GLFW: no display? (headless: run under xvfb-run -a)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  if (options.headless())
    glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
  m_window = glfwCreateWindow(options.width, options.height, "framesim-view", nullptr, nullptr);
  if (m_window == nullptr) {
    glfwTerminate();
    throw std::runtime_error("cannot open an OpenGL 3.3 core window: no display or no OpenGL 3.3 driver "
                             "(headless: run under xvfb-run -a)");
  }
  glfwMakeContextCurrent(m_window);
  glfwSwapInterval(options.headless() ? 0 : 1);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr; // no imgui.ini next to the user's files
  ImGui::StyleColorsLight();
  ImGui_ImplGlfw_InitForOpenGL(m_window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  m_renderer = std::make_unique<SceneRenderer>();
  m_panel.colour = options.colour;
  m_panel.frame = options.frame;
  m_panel.show_frames = options.show_frames;
  m_panel.show_samples = options.show_samples;
  m_panel.show_rest = options.show_rest;
  install(std::move(model));
  m_panel.drag_stiffness = default_drag_stiffness(*m_model);
}

Viewer::~Viewer() {
  m_worker.reset(); // joins the worker before the simulation goes
  if (m_rebuild.valid())
    m_rebuild.wait();
  set_logger(nullptr);
  m_renderer.reset();
  if (m_window != nullptr) {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(m_window);
    glfwTerminate();
  }
}

void Viewer::install(std::unique_ptr<ViewModel> model) {
  m_worker.reset();
  m_grab = {};
  m_model = std::move(model);
  // Before the worker owns the simulation: the first model starts from the scene's settings (and
  // --newton-iterations), a rebuilt one keeps what the panel had.
  if (m_installed) {
    m_model->controller->set_live_settings(m_panel.live);
  } else if (m_options.newton_iterations >= 0) {
    simulation::LiveSettings live = m_model->controller->live_settings();
    live.newton_iterations = m_options.newton_iterations;
    m_model->controller->set_live_settings(live);
  }
  m_installed = true;
  m_panel.live = m_model->controller->live_settings();
  m_worker = std::make_unique<SimulationWorker>(*m_model->controller, !m_options.headless());
  m_panel.frame_count = static_cast<int>(m_model->sim->model().rest_positions().size());
  m_panel.frame = std::clamp(m_panel.frame, 0, std::max(0, m_panel.frame_count - 1));
  m_renderer->set_triangles(m_model->surface->triangles());
  m_shown.triangles = m_model->surface->triangles();
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : m_model->surface->rest_positions())
    box.extend(p);
  m_camera.fit(box);
  update_geometry(m_worker->snapshot(), true);
  if (m_options.play && !m_options.headless())
    m_worker->set_playing(true);
}

void Viewer::update_geometry(const WorkerSnapshot& snapshot, bool force) {
  const bool display_changed = m_panel.colour != m_shown_panel.colour || m_panel.frame != m_shown_panel.frame ||
                               m_panel.show_frames != m_shown_panel.show_frames ||
                               m_panel.show_samples != m_shown_panel.show_samples ||
                               m_panel.show_rest != m_shown_panel.show_rest;
  if (!force && !display_changed && snapshot.version == m_shown_version && !m_grab.active)
    return;
  const ViewModel& m = *m_model;
  if (force || snapshot.version != m_shown_version || display_changed) {
    m_shown.vertices = m.surface->positions(snapshot.q);
    const std::vector<double> values = m.surface->field(m_panel.colour, snapshot.q, m_panel.frame);
    m_renderer->set_surface(m_shown.vertices, geometry::vertex_normals(m_shown),
                            colours_of(m_panel.colour, values, m_range));
  }
  Lines lines;
  if (m_panel.show_rest) {
    lines.points = m.rest_edges;
    lines.colours.assign(lines.points.size(), Eigen::Vector3f(0.55F, 0.55F, 0.6F));
  }
  if (m_panel.show_frames)
    frame_axes(*m.sim, snapshot.q, static_cast<float>(0.05 * m_camera.distance()), lines);
  obstacle_edges(*m.sim, snapshot.time, m_camera.distance(), lines);
  Lines points;
  if (m_grab.active) {
    const Eigen::Vector3d grabbed = interpolate(m_grab.hit, m_shown.vertices, m_shown.triangles);
    lines.points.push_back(grabbed.cast<float>());
    lines.points.push_back(m_grab.target.cast<float>());
    lines.colours.insert(lines.colours.end(), 2, Eigen::Vector3f(0.95F, 0.45F, 0.0F));
    points.points.push_back(m_grab.target.cast<float>());
    points.colours.emplace_back(0.95F, 0.45F, 0.0F);
  }
  if (m_panel.show_samples)
    for (const Eigen::Vector3d& p : m.sample_map.points(snapshot.q)) {
      points.points.push_back(p.cast<float>());
      points.colours.emplace_back(0.1F, 0.1F, 0.1F);
    }
  m_renderer->set_lines(lines);
  m_renderer->set_points(points);
  m_shown_version = snapshot.version;
  m_shown_panel = m_panel;
}

void Viewer::handle_mouse(int width, int height) {
  const ImGuiIO& io = ImGui::GetIO();
  const Eigen::Vector2d mouse(io.MousePos.x, io.MousePos.y);
  int window_width = 0, window_height = 0;
  glfwGetWindowSize(m_window, &window_width, &window_height);
  const double aspect = static_cast<double>(width) / std::max(1, height);
  const auto ndc = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2d(2.0 * p.x() / std::max(1, window_width) - 1.0,
                           1.0 - 2.0 * p.y() / std::max(1, window_height));
  };
  const Eigen::Vector2d delta = mouse - m_last_mouse;
  m_last_mouse = mouse;
  if (!io.WantCaptureMouse) {
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left) && !io.KeyShift) {
      const Eigen::Vector2d p = ndc(mouse);
      const OrbitCamera::Ray ray = m_camera.ray(p.x(), p.y(), aspect);
      if (const auto hit = pick_surface(ray, m_shown.vertices, m_shown.triangles)) {
        m_grab.active = true;
        m_grab.hit = *hit;
        m_grab.anchor = hit->point;
        m_grab.target = hit->point;
        const Eigen::Vector3d rest =
            interpolate(*hit, m_model->surface->rest_positions(), m_model->surface->triangles());
        m_worker->grab(rest, hit->point, m_panel.drag_stiffness);
      } else {
        m_orbiting = true;
      }
    }
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Right) || (ImGui::IsMouseClicked(ImGuiMouseButton_Left) && io.KeyShift))
      m_panning = true;
    if (io.MouseWheel != 0.0F)
      m_camera.zoom(std::pow(0.9, io.MouseWheel));
  }
  if (m_grab.active && delta.squaredNorm() > 0.0) {
    const Eigen::Vector2d p = ndc(mouse);
    m_grab.target = m_camera.view_plane_point(m_grab.anchor, p.x(), p.y(), aspect);
    m_worker->move_grab(m_grab.target);
  }
  if (m_orbiting)
    m_camera.orbit(-0.008 * delta.x(), 0.008 * delta.y());
  if (m_panning)
    m_camera.pan(-delta.x() / std::max(1, window_height), delta.y() / std::max(1, window_height));
  if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    if (m_grab.active)
      m_worker->release();
    m_grab.active = false;
    m_orbiting = false;
    if (!ImGui::IsMouseDown(ImGuiMouseButton_Right))
      m_panning = false;
  }
}

void Viewer::handle_keys() {
  if (ImGui::GetIO().WantCaptureKeyboard)
    return;
  PanelActions actions;
  actions.toggle_play = ImGui::IsKeyPressed(GLFW_KEY_SPACE, false);
  actions.step = ImGui::IsKeyPressed(GLFW_KEY_S, false);
  actions.reset_view = ImGui::IsKeyPressed(GLFW_KEY_R, false);
  apply(actions);
}

void Viewer::apply(const PanelActions& actions) {
  if (actions.toggle_play)
    m_worker->set_playing(!m_worker->snapshot().playing);
  if (actions.step)
    m_worker->single_step();
  if (actions.reset)
    m_worker->reset();
  if (actions.reset_view)
    m_camera.reset();
  if (actions.live_changed)
    m_worker->set_live_settings(m_panel.live);
  if (actions.drag_stiffness_changed)
    m_worker->set_grab_stiffness(m_panel.drag_stiffness);
  if (actions.rebuild)
    start_rebuild();
}

void Viewer::start_rebuild() {
  if (m_rebuild.valid())
    return;
  const int type = std::clamp(m_panel.shape_type, 0, static_cast<int>(SHAPE_FUNCTION_TYPES.size()) - 1);
  const std::vector<std::string> overrides = rebuild_overrides(*m_model, m_options.overrides, m_panel.frame_count,
                                                               SHAPE_FUNCTION_TYPES[static_cast<std::size_t>(type)]);
  m_progress = std::make_shared<ProgressSink>();
  auto logger = std::make_shared<spdlog::logger>(
      "framesim", spdlog::sinks_init_list{std::make_shared<spdlog::sinks::stderr_color_sink_mt>(), m_progress});
  m_log_level = framesim::logger().level();
  logger->set_level(m_log_level);
  set_logger(logger);
  m_rebuild_error.clear();
  const std::filesystem::path path = m_options.scene;
  m_rebuild = std::async(std::launch::async, [path, overrides] { return build_view_model(path, overrides); });
}

void Viewer::poll_rebuild() {
  if (!m_rebuild.valid() || m_rebuild.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
    return;
  m_progress.reset();
  set_logger(nullptr);
  logger().set_level(m_log_level);
  try {
    std::unique_ptr<ViewModel> model = m_rebuild.get();
    install(std::move(model));
    logger().info("rebuilt: {}", describe(*m_model));
  } catch (const std::exception& e) {
    m_rebuild_error = e.what();
    logger().error("rebuild failed: {}", m_rebuild_error);
  }
}

void Viewer::save(const std::filesystem::path& file) {
  if (file.has_parent_path())
    std::filesystem::create_directories(file.parent_path());
  io::write_png(m_renderer->read_pixels(), file);
}

int Viewer::run() {
  if (m_options.drag) {
    const Eigen::Vector3d& p = m_options.drag->point;
    m_worker->grab(p, p + m_options.drag->offset, m_panel.drag_stiffness);
  }
  if (!m_options.record.empty())
    std::filesystem::create_directories(m_options.record);
  int frame = 0;
  const double start = now_seconds();
  const int start_step = m_worker->snapshot().step;
  double next_frame = start;
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  while (glfwWindowShouldClose(m_window) == GLFW_FALSE && g_interrupted == 0) {
    glfwPollEvents();
    if (m_options.rebuild && frame == m_options.rebuild->at_frame) {
      m_panel.frame_count = m_options.rebuild->frames;
      m_panel.shape_type = m_options.rebuild->shape_type;
      start_rebuild();
    }
    if (m_options.headless() && m_rebuild.valid())
      m_rebuild.wait(); // headless runs are deterministic: the rebuilt model is used from the next frame
    poll_rebuild();
    if (m_options.headless())
      m_worker->advance(m_options.steps_per_frame);
    const WorkerSnapshot snapshot = m_worker->snapshot();
    int width = 0, height = 0;
    glfwGetFramebufferSize(m_window, &width, &height);
    width = std::max(width, 1);
    height = std::max(height, 1);

    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    handle_mouse(width, height);
    handle_keys();
    apply(draw_panel(m_panel, static_cast<int>(m_model->sim->model().rest_positions().size()), snapshot.playing,
                     m_rebuild.valid()));
    update_geometry(snapshot, false);
    draw_legend(m_panel.colour, m_range, m_panel.frame);
    Readout readout;
    const double now = now_seconds();
    m_fps.tick(now);
    readout.render_fps = m_fps.rate(now);
    readout.snapshot = snapshot;
    readout.model = describe(*m_model);
    if (m_progress) {
      auto [text, fraction] = m_progress->last();
      readout.progress = "rebuilding: " + text;
      readout.progress_fraction = fraction;
    }
    readout.rebuild_error = m_rebuild_error;
    draw_readout(readout);
    ImGui::Render();

    m_renderer->begin(width, height);
    const double aspect = static_cast<double>(width) / height;
    m_renderer->draw(m_camera.view(), m_camera.projection(aspect), m_camera.eye().cast<float>(), m_panel.wireframe);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    m_renderer->present(width, height);
    ++frame;
    if (!m_options.record.empty())
      save(m_options.record / fmt::format("frame_{:06d}.png", frame - 1));
    if (m_options.frames > 0 && frame >= m_options.frames) {
      if (!m_options.screenshot.empty())
        save(m_options.screenshot);
      break;
    }
    glfwSwapBuffers(m_window);
    if (!m_options.headless() && m_options.max_fps > 0) {
      // A software renderer (llvmpipe) draws on the CPU cores the simulation needs: no more frames than asked.
      next_frame = std::max(next_frame + 1.0 / m_options.max_fps, now_seconds() - 0.1);
      const double wait = next_frame - now_seconds();
      if (wait > 0.0)
        std::this_thread::sleep_for(std::chrono::duration<double>(wait));
    }
  }
  const WorkerSnapshot last = m_worker->snapshot();
  const double wall = std::max(now_seconds() - start, 1e-9);
  const int steps = last.step - start_step;
  logger().info("{} frames in {:.2f} s ({:.1f} fps), {} simulation steps ({:.1f} steps/s), t = {:.4g} s{}", frame, wall,
                frame / wall, steps, steps / wall, last.time,
                m_options.headless()
                    ? ""
                    : (last.keeping_up ? ", real time" : fmt::format(", slower than real time ({:.2f}x)", last.speed)));
  if (!m_options.record.empty() && frame > 0 && ffmpeg_available()) {
    // An argument vector, no shell: the record folder's name is passed as it is, whatever characters it holds.
    const std::vector<std::string> command = {"ffmpeg",
                                              "-y",
                                              "-loglevel",
                                              "error",
                                              "-framerate",
                                              "30",
                                              "-i",
                                              (m_options.record / "frame_%06d.png").string(),
                                              "-pix_fmt",
                                              "yuv420p",
                                              "-vf",
                                              "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                              (m_options.record / "movie.mp4").string()};
    if (core::run_program(command) != 0)
      logger().warn("ffmpeg could not write {}/movie.mp4", m_options.record.string());
  }
  if (!last.error.empty()) {
    logger().error("{}", last.error);
    return 4;
  }
  return 0;
}

} // namespace

int run_viewer(const ViewerOptions& options) {
  Viewer viewer(options);
  return viewer.run();
}

} // namespace framesim::viewer
