#include "viewer_panel.hpp"

#include <cmath>

#include <fmt/format.h>
#include <imgui.h>

#include "core/rebuild_script.hpp"
#include "framesim/io/colormap.hpp"

namespace framesim::viewer {

namespace {

/// A slider over [lo, hi] on a log scale for a double (ImGui's float sliders, converted).
bool log_slider(const char* label, double& value, double lo, double hi, const char* format) {
  float v = static_cast<float>(value);
  if (!ImGui::SliderFloat(label, &v, static_cast<float>(lo), static_cast<float>(hi), format,
                          ImGuiSliderFlags_Logarithmic))
    return false;
  value = v;
  return true;
}

bool slider(const char* label, double& value, double lo, double hi, const char* format) {
  float v = static_cast<float>(value);
  if (!ImGui::SliderFloat(label, &v, static_cast<float>(lo), static_cast<float>(hi), format))
    return false;
  value = v;
  return true;
}

ImU32 colour_u32(io::Rgb c) {
  return IM_COL32(c.r, c.g, c.b, 255);
}

} // namespace

PanelActions draw_panel(PanelState& state, int frames, bool playing, bool rebuilding) {
  PanelActions actions;
  const ImGuiViewport* viewport = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(viewport->WorkPos.x + viewport->WorkSize.x - 370.0F, viewport->WorkPos.y + 10.0F),
                          ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(360.0F, 0.0F), ImGuiCond_FirstUseEver);
  ImGui::Begin("framesim");
  if (ImGui::Button(playing ? "Pause" : "Play"))
    actions.toggle_play = true;
  ImGui::SameLine();
  if (ImGui::Button("Step"))
    actions.step = true;
  ImGui::SameLine();
  if (ImGui::Button("Reset"))
    actions.reset = true;
  ImGui::SameLine();
  if (ImGui::Button("Reset view"))
    actions.reset_view = true;

  if (ImGui::CollapsingHeader("Simulation", ImGuiTreeNodeFlags_DefaultOpen)) {
    actions.live_changed |= log_slider("time step [s]", state.live.time_step, 1e-4, 0.1, "%.4g");
    actions.live_changed |= slider("mass damping [1/s]", state.live.mass_damping, 0.0, 50.0, "%.3g");
    actions.live_changed |= slider("gravity ×", state.live.gravity_scale, -2.0, 4.0, "%.2f");
    actions.live_changed |= log_slider("stiffness ×", state.live.stiffness_scale, 0.01, 100.0, "%.3g");
    actions.live_changed |= ImGui::SliderInt("Newton its/step", &state.live.newton_iterations, 0, 10,
                                             state.live.newton_iterations == 0 ? "as the scene says" : "%d");
    actions.drag_stiffness_changed |= log_slider("drag stiffness [N/m]", state.drag_stiffness, 1e-2, 1e9, "%.3g");
  }
  if (ImGui::CollapsingHeader("Display", ImGuiTreeNodeFlags_DefaultOpen)) {
    const ColourField fields[] = {ColourField::NONE, ColourField::YOUNGS_MODULUS, ColourField::VON_MISES,
                                  ColourField::FRAME_WEIGHT, ColourField::VORONOI};
    if (ImGui::BeginCombo("colour", std::string(to_string(state.colour)).c_str())) {
      for (ColourField f : fields)
        if (ImGui::Selectable(std::string(to_string(f)).c_str(), f == state.colour))
          state.colour = f;
      ImGui::EndCombo();
    }
    if (state.colour == ColourField::FRAME_WEIGHT)
      ImGui::SliderInt("frame", &state.frame, 0, std::max(0, frames - 1));
    ImGui::Checkbox("frames", &state.show_frames);
    ImGui::SameLine();
    ImGui::Checkbox("samples", &state.show_samples);
    ImGui::SameLine();
    ImGui::Checkbox("rest shape", &state.show_rest);
    ImGui::Checkbox("wireframe surface", &state.wireframe);
  }
  if (ImGui::CollapsingHeader("Model")) {
    ImGui::BeginDisabled(rebuilding);
    ImGui::InputInt("frames", &state.frame_count);
    state.frame_count = std::clamp(state.frame_count, 1, 2000);
    ImGui::Combo("shape functions", &state.shape_type, SHAPE_FUNCTION_TYPES.data(),
                 static_cast<int>(SHAPE_FUNCTION_TYPES.size()));
    if (ImGui::Button("Rebuild (precompute again)"))
      actions.rebuild = true;
    ImGui::EndDisabled();
  }
  ImGui::TextDisabled("left drag: pull the object / orbit");
  ImGui::TextDisabled("right or shift-left drag: pan; wheel: zoom");
  ImGui::TextDisabled("space: play/pause, s: step, r: reset view");
  ImGui::End();
  return actions;
}

void draw_legend(ColourField field, const LegendRange& range, int frame) {
  if (field == ColourField::NONE)
    return;
  const ImGuiViewport* viewport = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(viewport->WorkPos.x + 10.0F, viewport->WorkPos.y + viewport->WorkSize.y - 90.0F),
                          ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.8F);
  ImGui::Begin("legend", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove |
                   ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav);
  if (field == ColourField::FRAME_WEIGHT)
    ImGui::Text("weight of frame %d", frame);
  else
    ImGui::TextUnformatted(std::string(to_string(field)).c_str());
  if (is_categorical(field)) {
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const ImVec2 p = ImGui::GetCursorScreenPos();
    for (int i = 0; i < 10; ++i)
      draw->AddRectFilled(ImVec2(p.x + 24.0F * static_cast<float>(i), p.y),
                          ImVec2(p.x + 24.0F * static_cast<float>(i + 1), p.y + 16.0F), colour_u32(io::categorical(i)));
    ImGui::Dummy(ImVec2(240.0F, 18.0F));
    ImGui::TextUnformatted("one colour per frame's cell");
  } else {
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const ImVec2 p = ImGui::GetCursorScreenPos();
    constexpr int STEPS = 32;
    constexpr float WIDTH = 240.0F;
    for (int i = 0; i < STEPS; ++i) {
      const float x0 = p.x + WIDTH * static_cast<float>(i) / STEPS;
      const float x1 = p.x + WIDTH * static_cast<float>(i + 1) / STEPS;
      draw->AddRectFilled(ImVec2(x0, p.y), ImVec2(x1 + 0.5F, p.y + 16.0F),
                          colour_u32(io::viridis((static_cast<double>(i) + 0.5) / STEPS)));
    }
    ImGui::Dummy(ImVec2(WIDTH, 18.0F));
    const std::string lo = fmt::format("{:.3g}", range.lo), hi = fmt::format("{:.3g}", range.hi);
    ImGui::TextUnformatted(lo.c_str());
    ImGui::SameLine(WIDTH - ImGui::CalcTextSize(hi.c_str()).x + 8.0F);
    ImGui::TextUnformatted(hi.c_str());
    if (range.log_scale)
      ImGui::TextDisabled("log scale");
  }
  ImGui::End();
}

void draw_readout(const Readout& readout) {
  const ImGuiViewport* viewport = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(viewport->WorkPos.x + 10.0F, viewport->WorkPos.y + 10.0F), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.8F);
  ImGui::Begin("readout", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove |
                   ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav);
  const WorkerSnapshot& s = readout.snapshot;
  ImGui::TextUnformatted(readout.model.c_str());
  ImGui::Text("render %.0f fps   simulation %.0f steps/s", readout.render_fps, s.steps_per_second);
  ImGui::Text("t = %.3f s, step %d", s.time, s.step);
  if (s.has_report)
    ImGui::Text("Newton: %d iteration%s, |g| %.2e", s.last.solve.iterations, s.last.solve.iterations == 1 ? "" : "s",
                s.last.solve.gradient_norm);
  if (s.playing) {
    if (s.keeping_up)
      ImGui::TextColored(ImVec4(0.1F, 0.55F, 0.1F, 1.0F), "real time");
    else
      ImGui::TextColored(ImVec4(0.8F, 0.4F, 0.0F, 1.0F), "slower than real time: %.2fx", s.speed);
  } else {
    ImGui::TextDisabled("paused");
  }
  if (!s.error.empty())
    ImGui::TextColored(ImVec4(0.8F, 0.1F, 0.1F, 1.0F), "%s", s.error.c_str());
  if (!readout.progress.empty()) {
    ImGui::TextUnformatted(readout.progress.c_str());
    if (readout.progress_fraction >= 0.0)
      ImGui::ProgressBar(static_cast<float>(readout.progress_fraction), ImVec2(240.0F, 0.0F));
  }
  if (!readout.rebuild_error.empty())
    ImGui::TextColored(ImVec4(0.8F, 0.1F, 0.1F, 1.0F), "rebuild failed: %s", readout.rebuild_error.c_str());
  ImGui::End();
}

} // namespace framesim::viewer
