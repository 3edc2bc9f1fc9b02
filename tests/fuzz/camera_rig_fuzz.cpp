// Fuzz target for the camera rig file parser (rhp/acquire/camera_model.h).
// Arbitrary bytes must be refused with a message or give at most kMaxCameras
// cameras with positive focal lengths and image sizes, which save and load
// back to the same numbers. Any mismatch aborts.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>

#include "rhp/acquire/camera_model.h"

namespace {

[[noreturn]] void mismatch(const char* what) {
  std::fprintf(stderr, "camera_rig_fuzz: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto rig = rhp::acquire::parse_cameras(text, "fuzz.yaml");
  if (!rig.ok()) {
    if (rig.error().message.rfind("fuzz.yaml: ", 0) != 0) mismatch("error does not name the source");
    return 0;
  }
  if (rig->empty() || rig->size() > rhp::acquire::kMaxCameras) mismatch("camera count out of bounds");
  for (const auto& c : *rig)
    if (!(c.fx > 0) || !(c.fy > 0) || c.width <= 0 || c.height <= 0) mismatch("accepted a bad camera");
  const std::string path =
      (std::filesystem::temp_directory_path() / ("camera_rig_fuzz_" + std::to_string(::getpid()) + ".yaml"))
          .string();
  if (!rhp::acquire::save_cameras(path, *rig).ok()) mismatch("an accepted rig does not save");
  auto again = rhp::acquire::load_cameras(path);
  std::filesystem::remove(path);
  if (!again.ok() || again->size() != rig->size()) mismatch("a saved rig does not load");
  for (std::size_t i = 0; i < rig->size(); ++i) {
    const auto &a = (*rig)[i], &b = (*again)[i];
    if (a.name != b.name || a.fx != b.fx || a.fy != b.fy || a.cx != b.cx || a.cy != b.cy ||
        a.distortion != b.distortion || a.translation != b.translation)
      mismatch("round trip changed a camera");
  }
  return 0;
}
