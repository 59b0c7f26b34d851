#pragma once
// The `lumis` command's subcommands. Each returns the process exit code; errors go to stderr.
#include <span>

namespace lumis::cli {

int lightsCommand(std::span<char* const> args);
int cubemapCommand(std::span<char* const> args);
int shCommand(std::span<char* const> args);
int liveCommand(std::span<char* const> args);
int planesCommand(std::span<char* const> args);
int meshCommand(std::span<char* const> args);
int compareCommand(std::span<char* const> args);
int renderCommand(std::span<char* const> args); // needs the scene layer

} // namespace lumis::cli
