// Keeps the GL driver's shared objects mapped until exit. GLFW and Mesa dlclose
// the driver (llvmpipe, LLVM) when the last context goes; LeakSanitizer runs
// after that, cannot name the library of a driver-internal allocation any more,
// and so cannot match it against lsan.supp. Pinning the libraries loaded by one
// context (RTLD_NOLOAD | RTLD_NODELETE: nothing new is loaded) keeps their names
// in the reports; leak detection itself is untouched.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <link.h>

#include <string>
#include <vector>

#include "game/render/context.h"

namespace {

int collect(dl_phdr_info* info, size_t, void* data) {
  if (info->dlpi_name != nullptr && info->dlpi_name[0] != '\0') {
    static_cast<std::vector<std::string>*>(data)->emplace_back(info->dlpi_name);
  }
  return 0;
}

class PinGlDriver : public ::testing::Environment {
 public:
  void SetUp() override {
    rhp::Expected<game::render::Context> ctx = game::render::Context::create({.width = 16, .height = 16});
    if (!ctx.ok()) return;  // the tests themselves report it
    std::vector<std::string> loaded;
    dl_iterate_phdr(collect, &loaded);
    for (const std::string& path : loaded) dlopen(path.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
  }
};

[[maybe_unused]] ::testing::Environment* const kPin = ::testing::AddGlobalTestEnvironment(new PinGlDriver);

}  // namespace
