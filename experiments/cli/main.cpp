// articover: the command line. Exit codes: 0 success, 1 internal failure, 2 bad input
// (a one-line message naming file, element and problem), 3 unusable environment (no GL context)
// or an external planner that failed (planner::PlannerFailed).
#include <algorithm>
#include <cstdio>
#include <exception>

#include "articover/core/error.h"
#include "articover/experiments/build_info.h"
#include "articover/planner/planner.h"
#include "command.h"

int main(int argc, char** argv) {
  CLI::App app{"articover: GPU-accelerated next-best-view coverage of articulated scenes"};
  app.require_subcommand(1);
  app.set_version_flag("--version", [] {
    auto info = articover::GetBuildInfo();
    return "articover " + info.version + " (" + info.git_revision + ", " + info.build_type + ")";
  });
  auto& registry = articover::cli::Registry();
  std::sort(registry.begin(), registry.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  for (auto& cmd : registry) {
    CLI::App* sub = app.add_subcommand(cmd.name, cmd.help);
    cmd.setup(*sub);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "articover: %s\n", e.what());
    return 2;
  } catch (const articover::InputError& e) {
    std::fprintf(stderr, "articover: error: %s\n", e.what());
    return 2;
  } catch (const articover::planner::PlannerFailed& e) {
    std::fprintf(stderr, "articover: planner failed: %s\n", e.what());
    return 3;
  } catch (const articover::EnvironmentError& e) {
    std::fprintf(stderr, "articover: environment error: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "articover: failure: %s\n", e.what());
    return 1;
  }
  return 0;
}
