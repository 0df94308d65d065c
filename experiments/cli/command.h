#pragma once
// Subcommand registry of the `articover` executable. Each cli/cmd_NAME.cpp defines
//   static const articover::cli::Registrar kReg{"NAME", "one-line help", [](CLI::App& sub) {...}};
// where the lambda adds options and a callback to `sub`. Callbacks throw articover::InputError
// for bad input (exit code 2) and articover::EnvironmentError when no usable GPU context or
// similar exists (exit code 3).
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace articover::cli {

struct Command {
  std::string name;
  std::string help;
  std::function<void(CLI::App&)> setup;
};

inline std::vector<Command>& Registry() {
  static std::vector<Command> commands;
  return commands;
}

struct Registrar {
  Registrar(std::string name, std::string help, std::function<void(CLI::App&)> setup) {
    Registry().push_back({std::move(name), std::move(help), std::move(setup)});
  }
};

}  // namespace articover::cli
