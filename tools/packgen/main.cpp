// rhp-packgen OUT_DIR — writes the bundled avatar figures
// OUT_DIR/{human,robot,fish}/<name>.glb (run with OUT_DIR=assets/avatars to
// refresh the committed files; tools/packgen/README.md).
#include <cstdio>
#include <string>

#include "tools/packgen/figures.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: rhp-packgen OUT_DIR\n  writes OUT_DIR/{human,robot,fish}/<name>.glb\n");
    return 2;
  }
  const rhp::Status s = rhp::packgen::write_figures(argv[1]);
  if (!s) {
    std::fprintf(stderr, "rhp-packgen: %s\n", s.error().message.c_str());
    return 1;
  }
  return 0;
}
