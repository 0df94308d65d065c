#pragma once
// Helpers of the tests that run the articover CLI as a child process (closed loop, resume,
// fallbacks, sweeps): files in and out, fork + exec with stdout/stderr to files, wait.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "articover/core/error.h"

namespace articover::testing {

namespace fs = std::filesystem;

inline std::string Slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

inline void WriteText(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

/// fork + exec of `program args`, stdout/stderr to log_dir/NAME.out / NAME.err; env additions.
inline pid_t Spawn(const std::string& program, const std::vector<std::string>& args,
                   const fs::path& log_dir, const std::string& name,
                   const std::map<std::string, std::string>& env = {}) {
  fs::create_directories(log_dir);
  std::vector<std::string> argv_s{program};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int out = ::open((log_dir / (name + ".out")).c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open((log_dir / (name + ".err")).c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(out, 1);
    ::dup2(err, 2);
    for (const auto& [k, v] : env) ::setenv(k.c_str(), v.c_str(), 1);
    std::vector<char*> argv;
    for (auto& s : argv_s) argv.push_back(s.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

/// The child's exit code, or 128 + the signal that ended it.
inline int Wait(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

#ifdef ARTICOVER_CLI
/// Runs the articover CLI to completion; returns the exit code.
inline int Cli(const std::vector<std::string>& args, const fs::path& log_dir,
               const std::string& name, const std::map<std::string, std::string>& env = {}) {
  return Wait(Spawn(ARTICOVER_CLI, args, log_dir, name, env));
}
#endif

/// The directories FreshDir made in this process.
inline std::vector<fs::path>& FreshDirs() {
  static std::vector<fs::path> dirs;
  return dirs;
}

/// At exit: removes FreshDirs() when every test of the process passed; a failing run keeps them
/// for inspection (their paths are in the failure messages).
inline void RemoveFreshDirsIfAllPassed() {
  const ::testing::UnitTest* u = ::testing::UnitTest::GetInstance();
  if (u == nullptr || !u->Passed()) return;
  std::error_code ec;
  for (const fs::path& d : FreshDirs()) fs::remove_all(d, ec);
}

/// A fresh directory temp/articover_NAME_PID (removed first), removed again at exit if all
/// tests passed.
inline fs::path FreshDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("articover_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  // FreshDirs() is constructed before the handler is registered, so it outlives the handler.
  std::vector<fs::path>& dirs = FreshDirs();
  static const bool registered = std::atexit(RemoveFreshDirsIfAllPassed) == 0;
  (void)registered;
  dirs.push_back(d);
  return d;
}

/// The message of the InputError that f throws; "" when it throws none.
inline std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace articover::testing
