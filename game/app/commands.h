// game::app — the subcommands of `rhp`. Each returns the process exit code:
// 0 success, 1 a run-time failure (message printed), 2 a usage error.
#pragma once

#include <string>
#include <vector>

namespace rhp::app {

int run_demo(const std::vector<std::string>& args);
int run_bench(const std::vector<std::string>& args);
int run_pack(const std::vector<std::string>& args);
int run_render(const std::vector<std::string>& args);
int run_render_bench(const std::vector<std::string>& args);

// Where the default assets are: $RHP_ASSETS, else the source tree's assets/.
std::string asset_dir();

}  // namespace rhp::app
