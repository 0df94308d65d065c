// Sweep execution: job folders, child processes, resume, shards, runs.csv, the Slurm script.
#include "articover/experiments/sweep.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "articover/core/error.h"
#include "articover/experiments/run_log.h"
#include "json_file.h"

namespace articover::experiments {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

volatile sig_atomic_t g_stop = 0;
void SweepStopSignal(int sig) { g_stop = sig; }

// WriteFileAtomic with a temporary name of our own: shards sharing an out dir rewrite runs.csv
// concurrently, and a shared ".tmp" name would let one rename the other's half-written file.
void WriteShared(const fs::path& path, const std::string& content) {
  const fs::path tmp = path.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << content;
    f.flush();
    if (!f) throw InputError(tmp.string(), "", "cannot write");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw InputError(path.string(), "", "rename failed: " + ec.message());
}

json ReadJson(const fs::path& p) { return detail::ReadJsonOrNull(p); }

// True when some process holds the folder's lock (a job is running in it).
bool LockHeld(const fs::path& folder) {
  const int fd = ::open((folder / ".lock").c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = ::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);
  return held;
}

// Waits (up to timeout) until nobody holds the folder's lock: after a killed sweep its children
// may take a moment to die (PR_SET_PDEATHSIG), and a folder must not be deleted under them.
bool WaitLockFree(const fs::path& folder, double timeout_s) {
  const auto t0 = Clock::now();
  while (LockHeld(folder)) {
    if (std::chrono::duration<double>(Clock::now() - t0).count() > timeout_s) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) {
    if (ch == '\'') {
      q += "'\\''";
    } else {
      q.push_back(ch);
    }
  }
  return q + "'";
}

json JobJson(const SweepSpec& spec, const SweepJob& j) {
  json params = json::object(), point = json::object();
  for (const auto& o : j.overrides) params[o.key] = o.value;
  for (const auto& o : j.point) point[o.key] = o.value;
  json r = {{"index", j.index},
            {"kind", j.kind},
            {"folder", j.folder},
            {"world", j.world_label},
            {"world_file", j.world_file.string()},
            {"planner", j.planner},
            {"seed", j.seed},
            {"object", j.object},
            {"params", params},
            {"point", point},
            {"args", j.args},
            {"sweep", spec.name},
            {"spec_file", fs::absolute(spec.file).string()}};
  if (j.overrides.empty()) r["params"] = json::object();
  return r;
}

// The keys of every override of the jobs, in first-appearance order (runs.csv columns).
std::vector<std::string> ParamColumns(const std::vector<SweepJob>& jobs) {
  std::vector<std::string> keys;
  for (const auto& j : jobs) {
    for (const auto& o : j.overrides) {
      if (std::find(keys.begin(), keys.end(), o.key) == keys.end()) keys.push_back(o.key);
    }
  }
  return keys;
}

void WriteRunsCsv(const fs::path& out, const std::vector<SweepJob>& jobs) {
  const std::vector<std::string> keys = ParamColumns(jobs);
  std::vector<std::string> header = {"index",      "kind",    "status", "folder", "world",
                                     "world_file", "planner", "seed",   "object"};
  for (const auto& k : keys) header.push_back(k);
  std::string csv = CsvRow(header) + "\n";
  for (const auto& j : jobs) {
    std::vector<std::string> row = {std::to_string(j.index),
                                    j.kind,
                                    JobFolderStatus(out / j.folder),
                                    j.folder,
                                    j.world_label,
                                    j.world_file.string(),
                                    j.planner,
                                    j.kind == "run" ? std::to_string(j.seed) : "",
                                    j.object};
    for (const auto& k : keys) {
      std::string v;
      for (const auto& o : j.overrides) {
        if (o.key == k) v = o.value;
      }
      row.push_back(v);
    }
    csv += CsvRow(row) + "\n";
  }
  WriteShared(out / "runs.csv", csv);
}

struct Running {
  const SweepJob* job = nullptr;
  Clock::time_point start;
};

// fork + exec of `exe args... --out folder`, stdout/stderr to folder/articover.log. The child
// inherits the folder's lock (held until it exits) and dies with the sweep (PR_SET_PDEATHSIG),
// so that a killed sweep leaves no orphan writing into a folder that --resume will delete.
pid_t Launch(const fs::path& exe, const SweepJob& job, const fs::path& folder) {
  const int lock = ::open((folder / ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  if (lock < 0) throw InputError((folder / ".lock").string(), "", std::strerror(errno));
  if (::flock(lock, LOCK_EX | LOCK_NB) != 0) {
    ::close(lock);
    throw InputError(folder.string(), "", "another process is running this job");
  }
  const int log =
      ::open((folder / "articover.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log < 0) {
    ::close(lock);
    throw InputError((folder / "articover.log").string(), "", std::strerror(errno));
  }
  std::vector<std::string> args = {exe.string()};
  args.insert(args.end(), job.args.begin(), job.args.end());
  args.push_back("--out");
  args.push_back(folder.string());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the sweep died between fork and prctl
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, 0);
    ::dup2(log, 1);
    ::dup2(log, 2);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::execv(argv[0], argv.data());
    std::fprintf(stderr, "exec %s failed: %s\n", argv[0], std::strerror(errno));
    ::_exit(127);
  }
  ::close(log);
  ::close(lock);  // the child holds it now
  return pid;
}

}  // namespace

std::pair<int, int> ParseShard(const std::string& text) {
  const size_t slash = text.find('/');
  int i = -1, n = -1;
  try {
    size_t a = 0, b = 0;
    if (slash != std::string::npos) {
      i = std::stoi(text.substr(0, slash), &a);
      n = std::stoi(text.substr(slash + 1), &b);
      if (a != slash || b != text.size() - slash - 1) i = -1;
    }
  } catch (const std::exception&) {
    i = -1;
  }
  if (i < 0 || n < 1 || i >= n) {
    throw InputError("", "--shard", "'" + text + "' is not i/N with 0 <= i < N");
  }
  return {i, n};
}

std::string JobFolderStatus(const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return "missing";
  if (fs::exists(folder / "FINISHED", ec)) return "finished";
  if (LockHeld(folder)) return "running";
  const json m = ReadJson(folder / "manifest.json");
  if (m.is_object() && m.contains("status") && m["status"].is_string()) {
    const std::string s = m["status"];
    if (s == "failed" || s == "interrupted" || s == "planner_failed") return s;
  }
  const json e = ReadJson(folder / "sweep_exit.json");
  if (e.is_object()) {
    const int code = e.value("exit_code", 0);
    // Ended by a stop signal before the run's own handlers were installed (no manifest yet).
    if (code == 128 + SIGINT || code == 128 + SIGTERM) return "interrupted";
    if (code != 0) return "failed";
  }
  return "unfinished";
}

SweepSummary RunSweep(const SweepSpec& spec, const std::vector<SweepJob>& jobs,
                      const SweepOptions& o) {
  const fs::path out = o.out_dir;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw InputError(out.string(), "--out", "cannot create the directory: " + ec.message());

  std::vector<const SweepJob*> slice;
  for (const auto& j : jobs) {
    if (j.index % o.shard_count == o.shard_index) slice.push_back(&j);
  }
  SweepSummary sum;
  sum.total = int(slice.size());

  // Decide what to do with existing folders before anything runs.
  std::vector<const SweepJob*> todo;
  for (const SweepJob* j : slice) {
    const fs::path folder = out / j->folder;
    if (!fs::exists(folder)) {
      todo.push_back(j);
      continue;
    }
    if (!o.resume) {
      throw InputError(out.string(), "--out",
                       "already holds job folder '" + j->folder +
                           "' of this sweep; use --resume to continue it, or another directory");
    }
    if (fs::exists(folder / "FINISHED")) {
      ++sum.skipped;
      continue;
    }
    if (!WaitLockFree(folder, 30.0)) {
      throw InputError(folder.string(), "--resume",
                       "another process still runs this job (its lock is held)");
    }
    fs::remove_all(folder, ec);  // unfinished: redo from scratch
    if (ec) throw InputError(folder.string(), "", "cannot remove: " + ec.message());
    todo.push_back(j);
  }

  json sj = {{"name", spec.name},
             {"kind", spec.kind},
             {"spec_file", fs::absolute(spec.file).string()},
             {"jobs", json::array()}};
  for (const auto& j : jobs) sj["jobs"].push_back(JobJson(spec, j));
  WriteShared(out / "sweep.json", sj.dump(2) + "\n");
  WriteRunsCsv(out, jobs);

  struct sigaction sa {};
  sa.sa_handler = SweepStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: waitpid returns EINTR
  struct sigaction old_int {
  }, old_term{};
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  g_stop = 0;

  std::map<pid_t, Running> running;
  size_t next = 0;
  bool forwarded = false;
  int done = sum.skipped;
  const int jobs_n = std::max(1, o.jobs);
  while (next < todo.size() || !running.empty()) {
    while (!g_stop && next < todo.size() && int(running.size()) < jobs_n) {
      const SweepJob& j = *todo[next++];
      const fs::path folder = out / j.folder;
      fs::create_directories(folder, ec);
      if (ec) throw InputError(folder.string(), "", "cannot create: " + ec.message());
      WriteShared(folder / "sweep_run.json", JobJson(spec, j).dump(2) + "\n");
      running[Launch(o.executable, j, folder)] = {&j, Clock::now()};
    }
    if (g_stop && !forwarded) {
      // Ask the runs to stop after their current step (status "interrupted").
      for (const auto& [pid, r] : running) ::kill(pid, SIGTERM);
      forwarded = true;
      sum.interrupted = true;
    }
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("waitpid failed: ") + std::strerror(errno));
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const SweepJob& j = *it->second.job;
    const double wall = std::chrono::duration<double>(Clock::now() - it->second.start).count();
    running.erase(it);
    const fs::path folder = out / j.folder;
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    WriteShared(folder / "sweep_exit.json",
                json({{"exit_code", code}, {"wall_s", wall}}).dump() + "\n");
    if (j.kind == "utility" && code == 0 && fs::exists(folder / "comparison.json")) {
      WriteFileAtomic(folder / "FINISHED", "finished\n");
    }
    const bool ok = code == 0 && fs::exists(folder / "FINISHED");
    ++done;
    if (ok) {
      ++sum.finished;
    } else if (!g_stop) {
      ++sum.failed;
      sum.failed_folders.push_back(j.folder);
    }
    if (o.progress) {
      std::printf("[%d/%d] %-11s %s (%.1f s)%s\n", done, sum.total,
                  ok ? "finished" : (g_stop ? "interrupted" : "FAILED"), j.folder.c_str(), wall,
                  ok || g_stop ? ""
                               : ("  exit " + std::to_string(code) +
                                  ", log: " + (folder / "articover.log").string())
                                     .c_str());
      std::fflush(stdout);
    }
    WriteRunsCsv(out, jobs);
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  WriteRunsCsv(out, jobs);
  return sum;
}

std::string SlurmScript(const SweepSpec& spec, const SweepOptions& o, int shards, int total_jobs) {
  const std::string exe = fs::absolute(o.executable).string();
  const std::string spec_file = fs::absolute(spec.file).string();
  const std::string out = fs::absolute(o.out_dir).string();
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Generated by `articover sweep " << spec.file.string() << " --emit slurm`: sweep '"
    << spec.name << "', " << total_jobs << " jobs in " << shards << " shards.\n"
    << "# Submit with: sbatch " << ShellQuote(out + "/sweep.slurm")
    << "   (array task i runs shard i/" << shards << ")\n"
    << "# A task that is requeued or rerun resumes its shard (--resume). Merge with:\n"
    << "#   articover report " << ShellQuote(out) << "\n"
    << "#SBATCH --job-name=articover-" << spec.name << "\n"
    << "#SBATCH --array=0-" << (shards - 1) << "\n"
    << "#SBATCH --cpus-per-task=" << std::max(1, o.jobs) << "\n"
    << "#SBATCH --output=" << out << "/slurm/%A_%a.log\n"
    << "set -euo pipefail\n"
    << "ARTICOVER=\"${ARTICOVER:-" << exe << "}\"\n"
    << "exec \"$ARTICOVER\" sweep " << ShellQuote(spec_file) << " --shard \"${SLURM_ARRAY_TASK_ID}/"
    << shards << "\" --jobs " << std::max(1, o.jobs) << " --resume --out " << ShellQuote(out)
    << "\n";
  return s.str();
}

}  // namespace articover::experiments
