#include "game/ui/hud.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <string>
#include <utility>

namespace game::ui {

namespace {

rhp::Error hud_error(const std::string& reason) { return rhp::fail("ui: cannot create the HUD: " + reason); }

// Makes `ctx` current for a scope and puts back whichever ImGui context was.
class CurrentImGui {
 public:
  explicit CurrentImGui(ImGuiContext* ctx) : previous_(ImGui::GetCurrentContext()) {
    ImGui::SetCurrentContext(ctx);
  }
  ~CurrentImGui() { ImGui::SetCurrentContext(previous_); }
  CurrentImGui(const CurrentImGui&) = delete;
  CurrentImGui& operator=(const CurrentImGui&) = delete;

 private:
  ImGuiContext* previous_;
};

HudRect current_window_rect(int height) {
  const ImVec2 p = ImGui::GetWindowPos(), s = ImGui::GetWindowSize();
  HudRect r{static_cast<int>(p.x), static_cast<int>(p.y), static_cast<int>(p.x + s.x + 0.5f),
            static_cast<int>(p.y + s.y + 0.5f)};
  r.y1 = std::min(r.y1, height);
  return r;
}

const ImVec4 kTitle{1.0f, 0.85f, 0.35f, 1.0f};
const ImVec4 kLocal{0.45f, 0.9f, 1.0f, 1.0f};
const ImVec4 kMuted{0.7f, 0.7f, 0.7f, 1.0f};
const ImVec4 kResult{0.5f, 1.0f, 0.5f, 1.0f};

constexpr ImGuiWindowFlags kPanel = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                                    ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing |
                                    ImGuiWindowFlags_NoNav | ImGuiWindowFlags_NoInputs |
                                    ImGuiWindowFlags_AlwaysAutoResize;

// ImGui::Text with a std::string, never read as a format string.
void text(const std::string& s) { ImGui::TextUnformatted(s.c_str(), s.c_str() + s.size()); }
void text(const ImVec4& color, const std::string& s) {
  ImGui::PushStyleColor(ImGuiCol_Text, color);
  text(s);
  ImGui::PopStyleColor();
}
void labelled(const char* label, const std::string& value) {
  if (value.empty()) return;
  text(kMuted, label);
  ImGui::SameLine();
  ImGui::PushTextWrapPos(0.0f);
  text(value);
  ImGui::PopTextWrapPos();
}

}  // namespace

struct Hud::State {
  ImGuiContext* imgui = nullptr;
  bool gl_ready = false;
  HudOptions options;
  HudLayout layout;

  ~State() {
    if (imgui == nullptr) return;
    CurrentImGui scope(imgui);
    if (gl_ready) ImGui_ImplOpenGL3_Shutdown();
    ImGui::DestroyContext(imgui);
    // DestroyContext cleared the current context if it was ours; CurrentImGui
    // then restores the previous one, which is not `imgui` unless it was current.
  }

  // One ImGui frame of the model; `render` false lays out only (see draw()).
  void frame(const HudModel& model, int width, int height, bool render);
};

rhp::Expected<Hud> Hud::create(const HudOptions& options) {
  if (glfwGetCurrentContext() == nullptr) {
    return hud_error("no current OpenGL context (create a game::render::Context first, on this thread)");
  }
  if (!(options.font_scale > 0.0f)) return hud_error("font_scale must be above 0");
  auto state = std::make_unique<State>();
  state->options = options;
  ImGuiContext* previous = ImGui::GetCurrentContext();
  state->imgui = ImGui::CreateContext();
  if (state->imgui == nullptr) return hud_error("ImGui::CreateContext failed");
  ImGui::SetCurrentContext(state->imgui);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // no imgui.ini next to the binary
  io.LogFilename = nullptr;
  io.FontGlobalScale = options.font_scale;
  ImGui::StyleColorsDark();
  ImGuiStyle& style = ImGui::GetStyle();
  style.WindowRounding = 6.0f;
  style.WindowBorderSize = 0.0f;
  state->gl_ready = ImGui_ImplOpenGL3_Init("#version 330 core");
  ImGui::SetCurrentContext(previous);
  if (!state->gl_ready) {
    return hud_error("ImGui's OpenGL 3 backend did not start (is an OpenGL 3.3 core context current?)");
  }
  return Hud(std::move(state));
}

Hud::Hud(std::unique_ptr<State> state) : state_(std::move(state)) {}
Hud::Hud(Hud&&) noexcept = default;
Hud& Hud::operator=(Hud&&) noexcept = default;
Hud::~Hud() = default;

const HudLayout& Hud::layout() const { return state_->layout; }

void Hud::State::frame(const HudModel& model, int width, int height, bool render) {
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
  io.DisplayFramebufferScale = ImVec2(1.0f, 1.0f);
  io.DeltaTime = 1.0f / 60.0f;  // nothing here animates; ImGui only needs it positive
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
  const float margin = 10.0f;
  const float panel_width = std::min(static_cast<float>(width) - 2 * margin, 420.0f * options.font_scale);

  // Status: top left.
  ImGui::SetNextWindowPos(ImVec2(margin, margin));
  ImGui::SetNextWindowSizeConstraints(ImVec2(panel_width, 0.0f),
                                      ImVec2(panel_width, static_cast<float>(height)));
  ImGui::SetNextWindowBgAlpha(options.background_alpha);
  if (ImGui::Begin("##hud_status", nullptr, kPanel)) {
    text(kTitle, model.title.empty() ? std::string("RHP") : model.title);
    labelled("Turn:", model.turn);
    labelled("Prompt:", model.prompt);
    labelled("Lesson:", model.lesson_step);
    labelled("Script:", model.script_line);
    if (!model.participants.empty()) {
      ImGui::Separator();
      if (ImGui::BeginTable("##participants", 4, ImGuiTableFlags_SizingStretchProp)) {
        ImGui::TableSetupColumn("Name");
        ImGui::TableSetupColumn("Pack");
        ImGui::TableSetupColumn("Last action");
        ImGui::TableSetupColumn("Score", ImGuiTableColumnFlags_WidthFixed);
        ImGui::TableHeadersRow();
        for (const HudParticipant& p : model.participants) {
          ImGui::TableNextRow();
          ImGui::TableNextColumn();
          const std::string name = (p.local ? "> " : "  ") + p.name + (p.aimed ? " *" : "");
          if (p.local) {
            text(kLocal, name);
          } else {
            text(name);
          }
          ImGui::TableNextColumn();
          text(kMuted, p.pack);
          ImGui::TableNextColumn();
          text(p.last_action.empty() ? std::string("-") : p.last_action);
          ImGui::TableNextColumn();
          text(std::to_string(p.score));
        }
        ImGui::EndTable();
      }
    }
    ImGui::Separator();
    labelled("Input:", model.input_source.empty() ? std::string("none") : model.input_source);
    if (!model.network.empty()) {
      ImGui::PushTextWrapPos(0.0f);
      labelled("Network:", model.network);
      ImGui::PopTextWrapPos();
    }
    layout.status = current_window_rect(height);
  }
  ImGui::End();

  // Feedback: bottom left, the newest lines.
  layout.feedback = {};
  if (!model.feedback.empty()) {
    ImGui::SetNextWindowPos(ImVec2(margin, static_cast<float>(height) - margin), ImGuiCond_Always,
                            ImVec2(0.0f, 1.0f));
    ImGui::SetNextWindowSizeConstraints(ImVec2(panel_width, 0.0f),
                                        ImVec2(panel_width, static_cast<float>(height)));
    ImGui::SetNextWindowBgAlpha(options.background_alpha);
    if (ImGui::Begin("##hud_feedback", nullptr, kPanel)) {
      const std::size_t n = model.feedback.size();
      const std::size_t first = n > kHudFeedbackLines ? n - kHudFeedbackLines : 0;
      ImGui::PushTextWrapPos(0.0f);
      for (std::size_t i = first; i < n; ++i)
        text(i + 1 == n ? ImVec4(1, 1, 1, 1) : kMuted, model.feedback[i]);
      ImGui::PopTextWrapPos();
      layout.feedback = current_window_rect(height);
    }
    ImGui::End();
  }

  // Result: centred, once finished.
  layout.result = {};
  if (!model.result.empty()) {
    ImGui::SetNextWindowPos(ImVec2(0.5f * static_cast<float>(width), 0.5f * static_cast<float>(height)),
                            ImGuiCond_Always, ImVec2(0.5f, 0.5f));
    ImGui::SetNextWindowBgAlpha(options.background_alpha);
    if (ImGui::Begin("##hud_result", nullptr, kPanel)) {
      ImGui::SetWindowFontScale(1.5f);  // the one thing to read when the game ends
      text(kResult, "Finished");
      text(model.result);
      layout.result = current_window_rect(height);
    }
    ImGui::End();
  }

  if (render) {
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  } else {
    ImGui::EndFrame();
  }
}

rhp::Status Hud::draw(const HudModel& model, int width, int height) {
  if (width < 1 || height < 1) {
    return rhp::fail("ui: HUD target size " + std::to_string(width) + "x" + std::to_string(height) +
                     " is empty");
  }
  CurrentImGui scope(state_->imgui);
  // Auto-sized panels take their size from the previous frame's contents (and a
  // new one is hidden for its first frame), so a layout-only pass first makes
  // every draw, a screenshot's single frame too, show this model complete.
  state_->frame(model, width, height, false);
  state_->frame(model, width, height, true);
  return {};
}

}  // namespace game::ui
