// rhp — the one command. It is the only place that wires the modules together;
// each subcommand lives in its own file. Later issues add play, host, join...
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "game/app/commands.h"

namespace {

void print_usage(std::FILE* to) {
  std::fprintf(to,
               "usage: rhp <command> [options]\n"
               "\n"
               "commands:\n"
               "  demo     headless demo of the avatar runtime: planned actions and motions\n"
               "  bench    benchmarks (rhp bench runtime --avatars 1000 [--json])\n"
               "  pack     avatar packs: rhp pack check DIR|FILE.glb\n"
               "  render   draw a scene to a PNG or a window (rhp render --scene classroom --screenshot out.png)\n"
               "  help     this text\n"
               "\n"
               "Run `rhp <command> --help` for its options.\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    print_usage(stderr);
    return 2;
  }
  const std::string_view command = argv[1];
  std::vector<std::string> args(argv + 2, argv + argc);
  if (command == "demo") return rhp::app::run_demo(args);
  if (command == "bench") return rhp::app::run_bench(args);
  if (command == "pack") return rhp::app::run_pack(args);
  if (command == "render") return rhp::app::run_render(args);
  if (command == "help" || command == "--help" || command == "-h") {
    print_usage(stdout);
    return 0;
  }
  std::fprintf(stderr, "rhp: unknown command '%s'\n\n", argv[1]);
  print_usage(stderr);
  return 2;
}
