// `articover bench ...` runs `articover-bench bench ...` beside this executable (as git runs
// git-NAME): the benchmark harness and its library are a separate executable, so that `make run`
// builds the command line without them. Every argument, the exit status and the output are the
// harness's own.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "articover/core/error.h"
#include "command.h"

namespace articover::cli {
namespace cmd_bench_forward {

namespace fs = std::filesystem;

fs::path Harness() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw EnvironmentError("cannot resolve /proc/self/exe: " + ec.message());
  return self.parent_path() / "articover-bench";
}

[[noreturn]] void Exec(const std::vector<std::string>& args) {
  const fs::path harness = Harness();
  std::error_code ec;
  if (!fs::is_regular_file(harness, ec)) {
    throw EnvironmentError("articover bench runs " + harness.string() +
                           ", which is not built: `make build` builds it (or `cmake --build "
                           "BUILD --target articover-bench`)");
  }
  std::vector<std::string> argv = {harness.string(), "bench"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> c_argv;
  for (std::string& a : argv) c_argv.push_back(a.data());
  c_argv.push_back(nullptr);
  ::execv(harness.c_str(), c_argv.data());
  throw EnvironmentError("cannot run " + harness.string() + ": " + std::strerror(errno));
}

const Registrar kReg{
    "bench",
    "Table II on this machine (Alg. 1-6), NBV step, closed-loop kitchen run, peak memory "
    "(docs/performance.md; runs articover-bench)",
    [](CLI::App& sub) {
      // Everything after `bench`, --help included, goes to the harness unparsed.
      sub.prefix_command();
      sub.set_help_flag();
      sub.callback([&sub] { Exec(sub.remaining()); });
    }};

}  // namespace cmd_bench_forward
}  // namespace articover::cli
