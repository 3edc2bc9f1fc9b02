#include "game/app/body_input.h"

#include <cstdio>
#include <cstdlib>

#include "game/app/vmc_listener.h"
#include "rhp/acquire/bvh.h"
#include "rhp/acquire/camera_capture.h"
#include "rhp/acquire/camera_model.h"

namespace rhp::app {

namespace {

constexpr const char* kForms = "camera:SRC[+SRC...]@cameras.yaml, vmc:PORT or bvh:FILE";

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::size_t at = 0;
  while (true) {
    const std::size_t next = s.find(sep, at);
    parts.push_back(s.substr(at, next - at));
    if (next == std::string::npos) return parts;
    at = next + 1;
  }
}

}  // namespace

Expected<std::unique_ptr<acquire::BodySource>> open_body_source(const std::string& spec,
                                                                std::function<std::int64_t()> clock_us) {
  const std::size_t colon = spec.find(':');
  if (colon == std::string::npos) return fail("input \"" + spec + "\": not one of " + kForms);
  const std::string kind = spec.substr(0, colon), arg = spec.substr(colon + 1);
  if (kind == "bvh") {
    auto clip = acquire::load_bvh(arg);
    if (!clip.ok()) return clip.error();
    return std::unique_ptr<acquire::BodySource>(
        std::make_unique<acquire::BvhSource>(std::move(clip).value(), std::move(clock_us), false));
  }
  if (kind == "vmc") {
    char* end = nullptr;
    const long port = std::strtol(arg.c_str(), &end, 10);
    if (arg.empty() || *end != '\0' || port < 1 || port > 65535)
      return fail("input \"" + spec + "\": the VMC port must be 1..65535");
    auto vmc = VmcListener::open(static_cast<int>(port));
    if (!vmc.ok()) return vmc.error();
    return std::unique_ptr<acquire::BodySource>(std::move(vmc).value());
  }
  if (kind == "camera") {
    const std::size_t at = arg.rfind('@');
    if (at == std::string::npos || at == 0 || at + 1 == arg.size())
      return fail("input \"" + spec + "\": cameras need their calibration: camera:SRC[+SRC...]@cameras.yaml");
    auto cams = acquire::load_cameras(arg.substr(at + 1));
    if (!cams.ok()) return cams.error();
    const std::vector<std::string> sources = split(arg.substr(0, at), '+');
    if (sources.size() != cams.value().size()) {
      return fail("input \"" + spec + "\": " + std::to_string(sources.size()) + " sources for " +
                  std::to_string(cams.value().size()) + " calibrated cameras");
    }
    auto frames = acquire::VideoFrames::open(sources, cams.value()[0].width, cams.value()[0].height);
    if (!frames.ok()) return frames.error();
    auto rig = acquire::CameraRig::create(std::move(cams).value());
    if (!rig.ok()) return rig.error();
    auto live = acquire::LiveCameraRig::start(std::move(frames).value(), std::move(rig).value(),
                                              std::move(clock_us), true);
    if (!live.ok()) return live.error();
    return std::unique_ptr<acquire::BodySource>(std::move(live).value());
  }
  return fail("input \"" + spec + "\": unknown kind \"" + kind + "\"; the forms are " + kForms);
}

std::vector<symbol::ViewTarget> screen_view(
    const std::vector<std::pair<symbol::ParticipantId, glm::vec2>>& pixels, int width, int height) {
  constexpr float kScreenW = 0.53f, kScreenH = 0.30f, kDistance = 0.65f;
  std::vector<symbol::ViewTarget> view;
  for (const auto& [who, px] : pixels) {
    // Screen right is the person's right, which is -X in the site frame.
    const glm::vec3 d(-(px.x / static_cast<float>(width) - 0.5f) * kScreenW,
                      -(px.y / static_cast<float>(height) - 0.5f) * kScreenH, kDistance);
    view.push_back(symbol::ViewTarget{who, glm::normalize(d)});
  }
  return view;
}

BodyInput BodyInput::over(std::vector<std::unique_ptr<acquire::BodySource>> sources,
                          const symbol::Situation* situation, const std::vector<symbol::ViewTarget>& view,
                          std::FILE* log) {
  BodyInput in;
  in.log_ = log;
  in.symbolizer_ = std::make_unique<symbol::Symbolizer>();
  std::vector<symbol::Recognized> none;
  in.symbolizer_->set_situation(situation, 0, none);
  if (Status st = in.symbolizer_->set_view(view); !st.ok() && log) {
    std::fprintf(log, "input: %s\n", st.error().message.c_str());
  }
  in.sources_ = std::move(sources);
  if (log && in.active()) std::fprintf(log, "input: %s\n", in.sources_[0]->name().c_str());
  return in;
}

BodyInput BodyInput::open(const std::vector<std::string>& specs, std::function<std::int64_t()> clock_us,
                          const symbol::Situation* situation, const std::vector<symbol::ViewTarget>& view,
                          std::FILE* log) {
  std::vector<std::unique_ptr<acquire::BodySource>> sources;
  int failures = 0;
  for (const std::string& spec : specs) {
    auto source = open_body_source(spec, clock_us);
    if (!source.ok()) {
      if (log) std::fprintf(log, "input: %s; left out\n", source.error().message.c_str());
      ++failures;
      continue;
    }
    sources.push_back(std::move(source).value());
  }
  BodyInput in = over(std::move(sources), situation, view, log);
  in.failures_ = failures;
  return in;
}

std::string BodyInput::source() const { return active() ? sources_[current_]->name() : std::string("none"); }

void BodyInput::poll(std::vector<symbol::Symbol>& out) {
  while (active()) {
    frames_.clear();
    const Status st = sources_[current_]->poll(frames_);
    edges_.clear();
    for (const body::BodyFrame& f : frames_) {
      symbolizer_->on_frame(f, edges_);
      last_us_ = f.timestamp_us;
    }
    if (st.ok()) {
      for (const auto& e : edges_) out.push_back(e.symbol);
      return;
    }
    // The source failed: what it held is let go, and the next one takes over.
    symbolizer_->release_all(last_us_, edges_);
    for (const auto& e : edges_) out.push_back(e.symbol);
    ++failures_;
    ++current_;
    if (log_) {
      std::fprintf(log_, "input: %s; %s\n", st.error().message.c_str(),
                   active() ? ("falling back to " + sources_[current_]->name()).c_str()
                            : "falling back to the keyboard and gamepad");
    }
  }
}

}  // namespace rhp::app
