// External planners over the articover-planner/1 protocol (external_planner.h,
// docs/external-planners.md): the child process, the messages, the queries and the action.
#include "articover/experiments/external_planner.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <thread>

#include <nlohmann/json.hpp>

#include "articover/core/error.h"
#include "articover/experiments/npy.h"
#include "articover/planner/toolkit.h"

extern char** environ;

#ifndef ARTICOVER_PYTHON_DIR
#define ARTICOVER_PYTHON_DIR ""
#endif

namespace articover::experiments {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

// A planner line longer than this without a newline is not an answer (and would exhaust memory).
constexpr size_t kMaxLineBytes = 64u << 20;
// How much of an offending line a failure message quotes.
constexpr size_t kQuoteChars = 200;

std::string Short(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// The line as a message may quote it: printable ASCII kept, other bytes as \xNN (the message
// goes into manifest.json, and JSON must be valid UTF-8), cut after kQuoteChars characters.
std::string Quoted(const std::string& line) {
  std::string q;
  for (unsigned char ch : line) {
    if (q.size() >= kQuoteChars) {
      q += "... (" + std::to_string(line.size()) + " bytes)";
      break;
    }
    if (ch >= 0x20 && ch < 0x7f) {
      q.push_back(char(ch));
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", ch);
      q += buf;
    }
  }
  return "'" + q + "'";
}

bool IsIdentifier(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  return std::all_of(s.begin(), s.end(),
                     [](unsigned char ch) { return std::isalnum(ch) || ch == '_'; });
}

bool IsDottedIdentifier(const std::string& s) {
  size_t start = 0;
  for (;;) {
    const size_t dot = s.find('.', start);
    if (!IsIdentifier(s.substr(start, dot - start))) return false;
    if (dot == std::string::npos) return true;
    start = dot + 1;
  }
}

// While alive, SIGPIPE is blocked in this thread, and a SIGPIPE that a write to the child's
// closed stdin raised is consumed: a dead planner must end the run, not kill articover.
class SigpipeGuard {
 public:
  SigpipeGuard() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &set_, &old_);
    sigset_t pending;
    sigpending(&pending);
    pending_before_ = sigismember(&pending, SIGPIPE) == 1;
  }
  ~SigpipeGuard() {
    sigset_t pending;
    sigpending(&pending);
    if (!pending_before_ && sigismember(&pending, SIGPIPE) == 1) {
      const timespec zero{0, 0};
      sigtimedwait(&set_, nullptr, &zero);
    }
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  SigpipeGuard(const SigpipeGuard&) = delete;
  SigpipeGuard& operator=(const SigpipeGuard&) = delete;

 private:
  sigset_t set_, old_;
  bool pending_before_ = false;
};

// One protocol line. Text that is not UTF-8 (a reason quoting a file name) is replaced rather
// than thrown over: the message must reach the planner.
std::string Line(const json& message) {
  return message.dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
}

// Milliseconds until `deadline` for poll(), at least 0.
int PollMs(Clock::time_point deadline) {
  const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now()).count();
  return int(std::clamp<long long>(left, 0, INT_MAX));
}

// A descriptor >= 3, so that the child's dup2 onto 0, 1, 2 cannot overwrite another of them.
int AboveStdio(int fd) {
  if (fd < 0 || fd > 2) return fd;
  const int moved = ::fcntl(fd, F_DUPFD_CLOEXEC, 3);
  ::close(fd);
  return moved;
}

enum class Io { kOk, kClosed, kTimeout, kTooLong };

// The child process: /bin/sh -c TEXT in its own process group (a Ctrl-C meant for articover,
// which finishes its step, must not kill the planner it still needs), stdin and stdout piped,
// killed with articover (PR_SET_PDEATHSIG) so that no planner outlives a killed run.
class Child {
 public:
  ~Child() {
    KillAndReap();
    CloseStdin();
    if (out_ >= 0) ::close(out_);
  }

  void Start(const ExternalCommand& cmd, const fs::path& err_path) {
    int in[2], out[2];
    if (::pipe2(in, O_CLOEXEC) != 0) throw std::runtime_error(std::strerror(errno));
    if (::pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error(std::strerror(errno));
    for (int* fd : {&in[0], &in[1], &out[0], &out[1]}) *fd = AboveStdio(*fd);
    int err = -1;
    if (!err_path.empty()) {
      err = AboveStdio(::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
      if (err < 0) {
        const std::string why = std::strerror(errno);
        for (int fd : {in[0], in[1], out[0], out[1]}) ::close(fd);
        throw InputError(err_path.string(), "", "cannot create the planner's stderr file: " + why);
      }
    }
    // Everything the child needs is made before fork: between fork and exec only
    // async-signal-safe calls are allowed (articover has GL threads).
    std::vector<std::string> env_s;
    for (char** e = environ; e && *e; ++e) {
      const std::string kv = *e;
      const std::string key = kv.substr(0, kv.find('='));
      const bool replaced = std::any_of(cmd.env.begin(), cmd.env.end(),
                                        [&](const auto& p) { return p.first == key; });
      if (!replaced) env_s.push_back(kv);
    }
    for (const auto& [k, v] : cmd.env) env_s.push_back(k + "=" + v);
    std::vector<char*> envp;
    for (std::string& s : env_s) envp.push_back(s.data());
    envp.push_back(nullptr);
    std::string sh = "/bin/sh", dash_c = "-c", text = cmd.shell;
    char* argv[] = {sh.data(), dash_c.data(), text.data(), nullptr};
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid == 0) ExecChild(in[0], out[1], err, parent, argv, envp.data());
    const int fork_errno = errno;
    ::close(in[0]);
    ::close(out[1]);
    if (err >= 0) ::close(err);
    if (pid < 0) {
      ::close(in[1]);
      ::close(out[0]);
      throw std::runtime_error(std::string("fork: ") + std::strerror(fork_errno));
    }
    ::setpgid(pid, pid);  // also in the child: whichever runs first
    pid_ = pid;
    in_ = in[1];
    out_ = out[0];
    ::fcntl(in_, F_SETFL, ::fcntl(in_, F_GETFL) | O_NONBLOCK);
    ::fcntl(out_, F_SETFL, ::fcntl(out_, F_GETFL) | O_NONBLOCK);
  }

  // Writes all of `text` before `deadline`.
  Io Write(const std::string& text, Clock::time_point deadline) {
    if (in_ < 0) return Io::kClosed;
    SigpipeGuard guard;
    size_t off = 0;
    while (off < text.size()) {
      const ssize_t n = ::write(in_, text.data() + off, text.size() - off);
      if (n > 0) {
        off += size_t(n);
      } else if (n < 0 && errno == EINTR) {
        continue;
      } else if (n < 0 && errno == EAGAIN) {
        pollfd p{in_, POLLOUT, 0};
        const int r = ::poll(&p, 1, PollMs(deadline));
        if (r == 0) return Io::kTimeout;
        if (r < 0 && errno != EINTR) return Io::kClosed;
      } else {
        return Io::kClosed;  // EPIPE: the child closed its stdin (or exited)
      }
    }
    return Io::kOk;
  }

  // The next line (without its '\n') before `deadline`; on kClosed, `line` holds what came
  // after the last newline.
  Io ReadLine(std::string* line, Clock::time_point deadline) {
    for (;;) {
      const size_t nl = buf_.find('\n', scanned_);
      if (nl != std::string::npos) {
        *line = buf_.substr(0, nl);
        buf_.erase(0, nl + 1);
        scanned_ = 0;
        return Io::kOk;
      }
      scanned_ = buf_.size();
      if (buf_.size() > kMaxLineBytes) {
        *line = buf_;
        return Io::kTooLong;
      }
      char chunk[1 << 16];
      const ssize_t n = out_ >= 0 ? ::read(out_, chunk, sizeof chunk) : 0;
      if (n > 0) {
        buf_.append(chunk, size_t(n));
      } else if (n == 0 || (errno != EINTR && errno != EAGAIN)) {
        *line = buf_;
        return Io::kClosed;
      } else if (errno == EAGAIN) {
        pollfd p{out_, POLLIN, 0};
        if (::poll(&p, 1, PollMs(deadline)) == 0) return Io::kTimeout;
      }
    }
  }

  void CloseStdin() {
    if (in_ >= 0) ::close(in_);
    in_ = -1;
  }

  // Waits up to `wait` for the child to exit, without reaping it (its process group id stays
  // taken until KillAndReap): how it ended, or "" while it runs.
  std::string WaitExit(std::chrono::milliseconds wait) {
    const auto until = Clock::now() + wait;
    while (pid_ > 0) {
      siginfo_t info{};
      if (::waitid(P_PID, id_t(pid_), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
          info.si_pid == pid_) {
        return Describe(info);
      }
      if (Clock::now() >= until) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return "";
  }

  // SIGKILL to the child's process group (what the shell started too), then reaped.
  void KillAndReap() {
    if (pid_ <= 0) return;
    ::kill(-pid_, SIGKILL);
    ::kill(pid_, SIGKILL);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
  }

  int pid() const { return pid_; }

 private:
  [[noreturn]] static void ExecChild(int in, int out, int err, pid_t parent, char** argv,
                                     char** envp) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // articover died before prctl took effect
    ::dup2(in, 0);
    ::dup2(out, 1);
    if (err >= 0) ::dup2(err, 2);
    // Nothing else of articover's (log files, the run folder's lock) reaches the planner.
    if (::close_range(3, ~0U, 0) != 0) {
      for (int fd = 3; fd < 4096; ++fd) ::close(fd);
    }
    // Ignored signals and the mask survive exec: give the planner the defaults.
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    ::sigaction(SIGPIPE, &dfl, nullptr);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::execve(argv[0], argv, envp);
    ::_exit(127);
  }

  // The shell that ran the command reports a command killed by signal N as status 128 + N.
  static std::string Describe(const siginfo_t& info) {
    const int n = info.si_status;
    if (info.si_code != CLD_EXITED) {
      return "was killed by signal " + std::to_string(n) + " (" + strsignal(n) + ")";
    }
    std::string s = "exited with status " + std::to_string(n);
    if (n > 128 && n - 128 < NSIG) {
      s += " (the shell's code for a command killed by signal " + std::to_string(n - 128) + ", " +
           strsignal(n - 128) + ")";
    }
    return s;
  }

  pid_t pid_ = -1;
  int in_ = -1, out_ = -1;
  std::string buf_;
  size_t scanned_ = 0;  // buf_ holds no newline before this
};

}  // namespace

ExternalCommand ParseExternalPlanner(const std::string& name, const std::string& element) {
  ExternalCommand c;
  if (name.starts_with("exec:")) {
    c.shell = name.substr(5);
    if (c.shell.find_first_not_of(" \t") == std::string::npos) {
      throw InputError("", element,
                       "'" + name + "' has no command (e.g. \"exec:python3 my_planner.py\")");
    }
    return c;
  }
  if (!name.starts_with("python:")) {
    throw InputError("", element, "'" + name + "' is not exec:COMMAND or python:MODULE:CLASS");
  }
  const std::string rest = name.substr(7);
  const size_t colon = rest.find(':');
  const std::string module = rest.substr(0, colon);
  const std::string cls = colon == std::string::npos ? "" : rest.substr(colon + 1);
  if (!IsDottedIdentifier(module) || !IsIdentifier(cls)) {
    throw InputError("", element,
                     "'" + name +
                         "' is not python:MODULE:CLASS with Python names (e.g. "
                         "python:my_planners:NearestObject)");
  }
  // Identifiers need no shell quoting; the interpreter is chosen by the environment.
  c.shell = "\"${ARTICOVER_PYTHON:-python3}\" -m articover.host " + module + ":" + cls;
  std::string path = ARTICOVER_PYTHON_DIR;
  std::error_code ec;
  const std::string cwd = fs::current_path(ec).string();
  if (!cwd.empty()) path += (path.empty() ? "" : ":") + cwd;
  const char* old = std::getenv("PYTHONPATH");
  if (old && *old) path += (path.empty() ? "" : ":") + std::string(old);
  c.env.emplace_back("PYTHONPATH", path);
  return c;
}

void CheckPlannerTimeout(double seconds, const std::string& option) {
  if (!(seconds > 0.0) || !std::isfinite(seconds)) {
    throw InputError("", option, "must be a finite number of seconds > 0, got " + Short(seconds));
  }
}

// ---- the protocol ----

struct ExternalPlanner::Impl {
  Impl(const std::string& spec, const World& w, gpu::GlContext* gl, const planner::PlannerParams& p,
       const ExternalPlannerOptions& o)
      : world(w), params(p), opt(o), spec(spec), name(spec), toolkit(w, gl, p) {}

  const World& world;
  planner::PlannerParams params;
  ExternalPlannerOptions opt;
  std::string spec;  // the --planner text
  ExternalCommand command;
  std::string name;  // the hello's name (the spec until then)
  planner::Toolkit toolkit;
  Child child;
  double z_min = 0.0, z_max = 0.0;  // the camera heights the mast reaches
  fs::path tmp;                     // the query files' folder (made at the first file)
  std::vector<fs::path> files;      // written since the last plan message
  int file_counter = 0;
  int step_index = 0;  // Plan calls so far (seeds OMPL like the built-in planners' counter)
  planner::LoopContext context;
  bool has_context = false;
  bool failed = false, ended = false;
  std::string failure;
  std::map<std::string, int> queries;  // this step's, by type
  double query_ms = 0.0;

  std::string StderrHint() const {
    return opt.out_dir.empty() ? ""
                               : " (its stderr: " + (opt.out_dir / "planner.err").string() + ")";
  }

  // Kills the child and throws PlannerFailed naming the planner, the problem and the line.
  [[noreturn]] void Fail(const std::string& problem, const std::string& line = "") {
    failure = "external planner '" + name + "' " + problem;
    if (!line.empty()) failure += ": " + Quoted(line);
    failed = true;
    child.KillAndReap();
    RemoveFiles();
    throw planner::PlannerFailed(failure);
  }

  // How the child ended when its pipes closed (it may take a moment to exit after that).
  std::string Ended() {
    const std::string how = child.WaitExit(std::chrono::milliseconds(2000));
    return how.empty() ? "closed its stdout" : how;
  }

  void Send(const json& message, const std::string& what) {
    const Io r = child.Write(Line(message), Deadline());
    if (r == Io::kTimeout) {
      Fail("did not read " + what + " within " + Short(opt.timeout_s) +
           " s (--planner-timeout-s); it was killed");
    }
    if (r != Io::kOk) Fail(Ended() + " before articover could send " + what + StderrHint());
  }

  // The next message: a JSON object with a string "type" (PlannerFailed otherwise).
  std::pair<json, std::string> Receive(const std::string& what) {
    std::string line;
    const Io r = child.ReadLine(&line, Deadline());
    if (r == Io::kTimeout) {
      Fail("did not answer " + what + " within " + Short(opt.timeout_s) +
           " s (--planner-timeout-s); it was killed");
    }
    if (r == Io::kTooLong) Fail("sent more than 64 MiB without a newline", line);
    if (r == Io::kClosed) {
      const std::string how = Ended();
      Fail(how + " instead of answering " + what + StderrHint() +
               (line.empty() ? "" : "; its unfinished last line"),
           line);
    }
    json msg;
    try {
      msg = json::parse(line);
    } catch (const json::exception&) {
      Fail("answered " + what + " with a line that is not JSON", line);
    }
    if (!msg.is_object() || !msg.contains("type") || !msg["type"].is_string()) {
      Fail("answered " + what +
               " with JSON that is not a message (an object with a string "
               "\"type\")",
           line);
    }
    return {std::move(msg), std::move(line)};
  }

  Clock::time_point Deadline() const {
    return Clock::now() + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>(std::min(opt.timeout_s, 1e9)));
  }

  void Start() {
    command = ParseExternalPlanner(spec);
    CheckPlannerTimeout(opt.timeout_s);
    fs::path err;
    if (!opt.out_dir.empty()) {
      std::error_code ec;
      fs::create_directories(opt.out_dir, ec);
      if (ec) throw InputError(opt.out_dir.string(), "--out", "cannot create: " + ec.message());
      err = opt.out_dir / "planner.err";
    }
    child.Start(command, err);
    CameraRange();
    Hello();
  }

  void CameraRange() {
    z_min = std::numeric_limits<double>::infinity();
    z_max = -z_min;
    for (const ReachableSurface& r : world.reachable) {
      if (r.kind != ReachableSurface::Kind::kPlane) continue;
      z_min = std::min(z_min, r.z_min);
      z_max = std::max(z_max, r.z_max);
    }
    if (!std::isfinite(z_min)) z_min = z_max = WorldState::Initial(world).camera_height_m;
  }

  void Hello() {
    json objects = json::array();
    for (size_t i = 0; i < world.objects.size(); ++i) {
      objects.push_back({{"name", world.objects[i].name}, {"index", i}});
    }
    const gpu::GridGeometry& g = toolkit.grid();
    const std::string path = opt.world_path.empty() ? world.source.string() : opt.world_path;
    std::error_code ec;
    const fs::path abs = path.empty() ? fs::path() : fs::absolute(path, ec);
    Send({{"type", "hello"},
          {"protocol", kPlannerProtocol},
          {"world", abs.string()},
          {"seed", params.seed},
          {"objects", objects},
          {"grid",
           {{"origin_m", {g.origin_m.x(), g.origin_m.y()}},
            {"resolution_m", g.resolution_m},
            {"width", g.width},
            {"height", g.height}}},
          {"camera", {{"z_min_m", z_min}, {"z_max_m", z_max}}}},
         "the hello");
    const auto [msg, line] = Receive("the hello");
    if (msg.at("type") != "hello") {
      Fail("answered the hello with a '" + msg.at("type").get<std::string>() + "' message", line);
    }
    const std::string n = msg.contains("name") && msg.at("name").is_string()
                              ? msg.at("name").get<std::string>()
                              : std::string();
    const bool ok =
        !n.empty() && n.size() <= 64 && std::all_of(n.begin(), n.end(), [](unsigned char ch) {
          return std::isalnum(ch) || ch == '-' || ch == '_' || ch == '.';
        });
    if (!ok) {
      Fail("answered the hello without a valid name (1 to 64 letters, digits, '-', '_', '.')",
           line);
    }
    name = n;
  }

  // ---- files of the queries ----

  std::string NewFile(const std::string& kind, int step) {
    if (tmp.empty()) {
      std::string pattern = (fs::temp_directory_path() / "articover-planner-XXXXXX").string();
      if (!::mkdtemp(pattern.data())) {
        throw std::runtime_error("cannot create a temporary folder for the planner's arrays: " +
                                 std::string(std::strerror(errno)));
      }
      tmp = pattern;
    }
    const fs::path f =
        tmp / (kind + "_" + std::to_string(step) + "_" + std::to_string(file_counter++) + ".npy");
    files.push_back(f);
    return f.string();
  }

  void RemoveFiles() {
    std::error_code ec;
    for (const fs::path& f : files) fs::remove(f, ec);
    files.clear();
  }

  // ---- messages and their fields ----

  json PlanMessage(const WorldState& state, const CoverageState& coverage, int step) const {
    json art = json::object();
    for (size_t j = 0; j < world.objects.size(); ++j)
      art[world.objects[j].name] = state.articulation[j];
    const double coc = context.coverage_of_coverable;
    return {{"type", "plan"},
            {"step", step},
            {"state",
             {{"articulation", art},
              {"base", {state.base.x, state.base.y, state.base.yaw}},
              {"camera_height_m", state.camera_height_m},
              {"sim_time_s", context.sim_time_s}}},
            {"coverage", coverage.Fraction(world)},
            {"coverage_of_coverable", std::isfinite(coc) ? json(coc) : json(nullptr)},
            {"observed_texels", coverage.ObservedTexels()},
            {"total_texels", world.TotalRoiTexels()}};
  }

  // The state's articulation with the message's {name: p} applied. InputError for an unknown
  // object or a p that is not a number (the toolkit checks the range).
  std::vector<double> ArticulationOf(const json& msg, const WorldState& state) const {
    std::vector<double> a = state.articulation;
    if (!msg.contains("articulation")) return a;
    const json& j = msg["articulation"];
    if (!j.is_object()) throw InputError("", "articulation", "must be an object {name: p}");
    for (auto it = j.begin(); it != j.end(); ++it) {
      const int k = world.FindObject(it.key());
      if (k < 0) {
        std::string known;
        for (const auto& o : world.objects) known += (known.empty() ? "" : ", ") + o.name;
        throw InputError("", "articulation",
                         "unknown object '" + it.key() + "' (known: " + known + ")");
      }
      if (!it.value().is_number()) {
        throw InputError("", "articulation." + it.key(), "p must be a number");
      }
      a[size_t(k)] = it.value().get<double>();
    }
    return a;
  }

  static planner::Viewpoint ViewpointOf(const json& v, const std::string& what) {
    const bool ok = v.is_array() && v.size() == 5 &&
                    std::all_of(v.begin(), v.end(), [](const json& x) { return x.is_number(); });
    if (!ok) {
      std::string got = v.dump();
      if (got.size() > 80) got = got.substr(0, 80) + "...";
      throw InputError("", what, "expected [x, y, z, yaw, pitch] (5 numbers), got " + got);
    }
    return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>(), v[3].get<double>(),
            v[4].get<double>()};
  }

  json Answer(const json& q, const std::string& type, const WorldState& state,
              const CoverageState& coverage, int step);
  planner::StepPlan Act(const json& msg, const std::string& line, const WorldState& state,
                        const CoverageState& coverage, int step);
  planner::StepPlan Plan(const WorldState& state, const CoverageState& coverage);
  void End(const std::string& status, const std::string& reason);
};

// The reply to one query; a query that cannot be answered gets an error reply.
json ExternalPlanner::Impl::Answer(const json& q, const std::string& type, const WorldState& state,
                                   const CoverageState& coverage, int step) {
  try {
    const std::vector<double> art = ArticulationOf(q, state);
    if (type == "info_gain") {
      const json& poses = q.value("poses", json());
      if (!poses.is_array()) throw InputError("", "poses", "must be a list of poses");
      std::vector<planner::Viewpoint> v;
      for (size_t i = 0; i < poses.size(); ++i) {
        v.push_back(ViewpointOf(poses[i], "poses[" + std::to_string(i) + "]"));
      }
      return {{"type", type}, {"gains", toolkit.InfoGain(state, coverage, art, v)}};
    }
    if (type == "observed") {
      json paths = json::array();
      for (size_t i = 0; i < world.rois.size(); ++i) {
        const RoiSurface& roi = world.rois[i];
        std::vector<uint8_t> m(roi.texel_mask.size(), 0);
        for (size_t k = 0; k < m.size(); ++k) m[k] = coverage.observed[i][k] && roi.texel_mask[k];
        paths.push_back(NewFile("observed" + std::to_string(i), step));
        WriteNpy(paths.back().get<std::string>(), m.data(), roi.texture_height, roi.texture_width);
      }
      return {{"type", type}, {"npy", paths}};
    }
    const std::string file = NewFile(type, step);
    if (type == "path_cost") {
      WriteNpy(file, toolkit.PathCost(state, art));
    } else if (type == "costmap") {
      WriteNpy(file, toolkit.Costmap(state, art));
    } else {
      WriteNpy(file, toolkit.UtilityMap(state, coverage, art));
    }
    return {{"type", type}, {"npy", file}};
  } catch (const planner::PlannerFailed&) {
    throw;
  } catch (const std::exception& e) {
    return {{"type", "error"}, {"message", type + ": " + e.what()}};
  }
}

// The action as the step the loop executes (invalid: PlannerFailed).
planner::StepPlan ExternalPlanner::Impl::Act(const json& msg, const std::string& line,
                                             const WorldState& state, const CoverageState& coverage,
                                             int step) {
  const std::string what = "gave an invalid action for step " + std::to_string(step);
  planner::Action action;
  try {
    action.articulation = ArticulationOf(msg, state);
    if (!msg.contains("viewpoint")) throw InputError("", "viewpoint", "missing");
    action.viewpoint = ViewpointOf(msg["viewpoint"], "viewpoint");
  } catch (const InputError& e) {
    Fail(what + " (" + e.what() + ")", line);
  }
  const double z = action.viewpoint.z_m;
  if (!(z >= z_min - 1e-6 && z <= z_max + 1e-6)) {
    Fail(what + " (viewpoint: camera height " + Short(z) + " m is outside the mast's range [" +
             Short(z_min) + ", " + Short(z_max) + "] m)",
         line);
  }
  const auto t0 = Clock::now();
  planner::StepPlan plan;
  try {
    plan = toolkit.PlanAction(state, coverage, action, step_index);
  } catch (const InputError& e) {
    Fail(what + " (" + e.what() + ")", line);
  }
  plan.timings_ms.emplace_back(
      "external/action", std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  return plan;
}

planner::StepPlan ExternalPlanner::Impl::Plan(const WorldState& state,
                                              const CoverageState& coverage) {
  if (failed) throw planner::PlannerFailed(failure);
  if (ended) throw planner::PlannerFailed("external planner '" + name + "' has ended");
  const auto t0 = Clock::now();
  RemoveFiles();  // the last step's arrays are valid until this plan message
  const int step = has_context ? context.step : step_index + 1;
  has_context = false;
  queries.clear();
  query_ms = 0.0;
  const std::string what = "the plan of step " + std::to_string(step);
  Send(PlanMessage(state, coverage, step), what);
  planner::StepPlan plan;
  for (;;) {
    const auto [msg, line] = Receive(what);
    const std::string type = msg.at("type").get<std::string>();
    if (type == "action") {
      plan = Act(msg, line, state, coverage, step);
      break;
    }
    if (type == "stop") {
      if (msg.contains("reason") && !msg["reason"].is_string()) {
        Fail("answered " + what + " with a stop whose reason is not a string", line);
      }
      plan.stop = true;
      plan.stop_reason = msg.value("reason", "");
      if (plan.stop_reason.empty()) plan.stop_reason = "the planner stopped";
      plan.step_index = step_index;
      plan.seed = params.seed;
      break;
    }
    if (type != "info_gain" && type != "path_cost" && type != "costmap" && type != "utility_map" &&
        type != "observed") {
      Fail("answered " + what + " with an unknown message type '" + type + "'", line);
    }
    const auto tq = Clock::now();
    const json reply = Answer(msg, type, state, coverage, step);
    query_ms += std::chrono::duration<double, std::milli>(Clock::now() - tq).count();
    ++queries[type];
    Send(reply, "the reply to its " + type + " query");
  }
  ++step_index;
  plan.planner = name;
  if (!queries.empty()) {
    std::string list;
    int n = 0;
    for (const auto& [t, k] : queries)
      list += (list.empty() ? "" : ", ") + t + " " + std::to_string(k), n += k;
    plan.events.push_back("external planner: " + std::to_string(n) + " quer" +
                          (n == 1 ? "y" : "ies") + " answered (" + list + ")");
  }
  const double total = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  plan.timings_ms.emplace_back("external/queries", query_ms);
  plan.timings_ms.emplace_back("plan/total", total);
  return plan;
}

void ExternalPlanner::Impl::End(const std::string& status, const std::string& reason) {
  if (ended) return;
  ended = true;
  if (!failed && child.pid() > 0) {
    // A planner that no longer reads is not waited for: end is a courtesy, not a question.
    const auto deadline = Clock::now() + std::chrono::seconds(5);
    child.Write(Line({{"type", "end"}, {"status", status}, {"reason", reason}}), deadline);
    child.CloseStdin();
    child.WaitExit(std::chrono::milliseconds(5000));
  }
  child.KillAndReap();
  RemoveFiles();
  std::error_code ec;
  if (!tmp.empty()) fs::remove_all(tmp, ec);
}

ExternalPlanner::ExternalPlanner(const std::string& name, const World& world, gpu::GlContext* gl,
                                 const planner::PlannerParams& params,
                                 const ExternalPlannerOptions& options)
    : impl_(std::make_unique<Impl>(name, world, gl, params, options)) {
  impl_->Start();
}

ExternalPlanner::~ExternalPlanner() {
  try {
    impl_->End("interrupted", "the planner was closed before the run ended");
  } catch (...) {  // a destructor must not throw; the child is killed by Child's destructor
  }
}

std::string ExternalPlanner::name() const { return impl_->name; }

planner::StepPlan ExternalPlanner::Plan(const WorldState& state, const CoverageState& coverage) {
  return impl_->Plan(state, coverage);
}

void ExternalPlanner::BeforePlan(const planner::LoopContext& context) {
  impl_->context = context;
  impl_->has_context = true;
}

void ExternalPlanner::OnRunEnd(const std::string& status, const std::string& reason) {
  try {
    impl_->End(status, reason);
  } catch (...) {  // the run has ended already; its status stands
  }
}

const std::string& ExternalPlanner::command() const { return impl_->command.shell; }

int ExternalPlanner::pid() const { return impl_->child.pid(); }

std::unique_ptr<planner::Planner> MakeRunPlanner(const std::string& name, const World& world,
                                                 gpu::GlContext* gl,
                                                 const planner::PlannerParams& params,
                                                 const ExternalPlannerOptions& options) {
  if (planner::IsExternalPlannerName(name)) {
    return std::make_unique<ExternalPlanner>(name, world, gl, params, options);
  }
  return planner::MakePlanner(name, world, gl, params);
}

}  // namespace articover::experiments
