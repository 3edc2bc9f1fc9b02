// Arbitrary bytes as an avatar pack manifest (avatar.json): parse_manifest must
// return problems or a manifest, never crash, throw or read out of bounds, and
// a manifest it accepts names files inside the pack folder only.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string_view>

#include "game/present/avatar_pack.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  game::present::PackManifest manifest;
  const auto problems = game::present::parse_manifest(text, "fuzz/avatar.json", manifest);
  if (problems.empty()) {
    for (const std::string* file : {&manifest.figure, &manifest.motion_model}) {
      const std::filesystem::path path(*file);
      if (path.is_absolute()) std::abort();
      for (const auto& part : path)
        if (part == "..") std::abort();
    }
    if (manifest.name.empty()) std::abort();
  }
  return 0;
}
