// rhp — the one command. It is the only place that wires the modules together;
// the command line is in cli.cpp, each subcommand in its own file.
#include "game/app/commands.h"

int main(int argc, char** argv) { return rhp::app::run_cli(argc, argv); }
