// rhp — the one command: wires the modules together. Subcommands are added by
// the issues that bring them.
#include <cstdio>
#include <string_view>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: rhp <command> ...\n");
    return 2;
  }
  (void)argv;
  return 0;
}
