// Sweep specs: parsing, validation (before any run starts) and expansion into jobs.
// The YAML format is documented in docs/experiments.md.
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <system_error>

#include "articover/core/error.h"
#include "articover/core/numbers.h"
#include "articover/core/text.h"
#include "articover/core/yaml_reader.h"
#include "articover/experiments/auto_world.h"
#include "articover/experiments/external_planner.h"
#include "articover/experiments/run_options.h"
#include "articover/experiments/sweep.h"
#include "articover/planner/planner.h"
#include "articover/sim/generator.h"
#include "articover/sim/loader.h"

namespace articover::experiments {
namespace {

namespace fs = std::filesystem;

struct Ctx {
  std::string file;
  [[noreturn]] void Fail(const std::string& element, const std::string& problem,
                         const YAML::Node& at) const {
    throw InputError(file, element, problem + LineSuffix(YamlLine(at)));
  }
  [[noreturn]] void Fail(const std::string& element, const std::string& problem, int line) const {
    throw InputError(file, element, problem + LineSuffix(line));
  }
};

// Keys of a mapping in file order, with unknown keys rejected (did-you-mean).
std::vector<std::pair<std::string, YAML::Node>> Entries(const Ctx& c, const YAML::Node& map,
                                                        const std::string& path,
                                                        const std::vector<std::string>& known) {
  const StrictYamlMap m(map, path, c.file);
  if (!known.empty()) m.RejectUnknown(known);
  std::vector<std::pair<std::string, YAML::Node>> out;
  for (const std::string& key : m.keys()) out.push_back({key, m.at(key)});
  return out;
}

std::string Scalar(const Ctx& c, const YAML::Node& n, const std::string& el) {
  if (!n.IsScalar()) c.Fail(el, "expected a value, got " + DescribeYaml(n), n);
  return n.Scalar();
}

double Number(const Ctx& c, const YAML::Node& n, const std::string& el) {
  const std::string s = Scalar(c, n, el);
  const std::optional<double> v = ParseFinite(s);
  if (!v) c.Fail(el, "'" + s + "' is not a finite number", n);
  return *v;
}

int Integer(const Ctx& c, const YAML::Node& n, const std::string& el, int min_value) {
  const double v = Number(c, n, el);
  if (v != std::floor(v) || v < min_value || v > 1e9) {
    c.Fail(el, "expected an integer >= " + std::to_string(min_value) + ", got " + n.Scalar(), n);
  }
  return int(v);
}

uint64_t Seed(const Ctx& c, const YAML::Node& n, const std::string& el) {
  const std::string s = Scalar(c, n, el);
  if (s.empty() || s.size() > 20 ||
      !std::all_of(s.begin(), s.end(), [](unsigned char ch) { return std::isdigit(ch); })) {
    c.Fail(el, "'" + s + "' is not a non-negative integer seed", n);
  }
  uint64_t v = 0;
  for (char ch : s) {
    const uint64_t d = uint64_t(ch - '0');
    if (v > (UINT64_MAX - d) / 10) c.Fail(el, "'" + s + "' does not fit 64 bits", n);
    v = v * 10 + d;
  }
  return v;
}

bool Bool(const Ctx& c, const YAML::Node& n, const std::string& el) {
  std::string s = Scalar(c, n, el);
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char ch) { return std::tolower(ch); });
  if (s == "true" || s == "yes" || s == "on" || s == "1") return true;
  if (s == "false" || s == "no" || s == "off" || s == "0") return false;
  c.Fail(el, "'" + n.Scalar() + "' is not true or false", n);
}

// An override value: a scalar, or a list of scalars (openings) joined with ','.
std::string OverrideValue(const Ctx& c, const YAML::Node& n, const std::string& el) {
  if (n.IsScalar()) return n.Scalar();
  if (n.IsSequence() && n.size() > 0) {
    std::string s;
    for (const auto& v : n) s += (s.empty() ? "" : ",") + Scalar(c, v, el);
    return s;
  }
  c.Fail(el, "expected a value, got " + DescribeYaml(n), n);
}

// A key of params: or grid: is a parameter key (overrides.h) or a run option (run_options.h).
void CheckKey(const Ctx& c, const std::string& key, const std::string& el, const YAML::Node& at) {
  if (IsRunOptionKey(key)) return;
  try {
    CheckOverrideKey(key, el);
  } catch (const InputError& e) {
    c.Fail(e.element(), e.problem(), at);
  }
}

// A run option's value is checked where it is written (parameter values are checked per world).
void CheckValue(const Ctx& c, const std::string& key, const std::string& value,
                const std::string& el, const YAML::Node& at) {
  if (!IsRunOptionKey(key)) return;
  try {
    CheckRunOption(key, value, el);
  } catch (const InputError& e) {
    c.Fail(e.element(), e.problem(), at);
  }
}

std::vector<Override> Params(const Ctx& c, const YAML::Node& n, const std::string& path) {
  std::vector<Override> out;
  for (const auto& [key, value] : Entries(c, n, path, {})) {
    const std::string el = path + "." + key;
    CheckKey(c, key, el, value);
    out.push_back({key, OverrideValue(c, value, el)});
    CheckValue(c, key, out.back().value, el, value);
  }
  return out;
}

// The parameters of `ov` applied to a copy of `world` for each planner, as `articover run` does:
// the planner's stop rule (the run option `stop`, else its default) sets
// stop_on_negative_utility, which an explicit parameter may repeat but not contradict.
void CheckParameters(const std::vector<Override>& ov, const World& world,
                     const std::vector<std::string>& planners) {
  std::vector<Override> params;
  std::optional<StopRule> stop;
  for (const Override& o : ov) {
    if (o.key == "stop") stop = ParseStopRule(o.value, "stop");
    if (!IsRunOptionKey(o.key)) params.push_back(o);
  }
  std::vector<std::string> names = planners;
  if (names.empty()) names.push_back("");  // kind utility: the parameters alone
  for (const std::string& name : names) {
    World copy = world;
    planner::PlannerParams pp;
    const StopRule rule = stop ? *stop : DefaultStopRule(name);
    if (!name.empty()) pp.stop_on_negative_utility = rule.StopsOnNegativeUtility();
    ApplyOverrides(params, copy, pp, "");
    pp.Validate();
    if (!name.empty() && pp.stop_on_negative_utility != rule.StopsOnNegativeUtility()) {
      throw InputError("", "stop_on_negative_utility",
                       "contradicts the stop rule '" + rule.ToString() + "' of planner " + name +
                           " (only the rule 'utility' stops on U < 0)");
    }
  }
}

// "label" for a folder name: [A-Za-z0-9._-], the rest '_'.
std::string Sanitize(const std::string& s) {
  std::string t;
  for (unsigned char ch : s) {
    t.push_back(std::isalnum(ch) || ch == '.' || ch == '-' || ch == '_' || ch == '=' || ch == '+'
                    ? char(ch)
                    : '_');
  }
  return t;
}

// 64-bit FNV-1a: a short, stable fingerprint of a planner's text for its folder label.
uint64_t Fnv1a(const std::string& s) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char ch : s) h = (h ^ ch) * 1099511628211ULL;
  return h;
}

// The folder label of each planner of a spec, in order. Built-in names are their own label;
// an external planner's text (spaces, slashes, quotes) becomes [A-Za-z0-9._-], at most
// kMaxPlannerLabel characters (a long one keeps its start and a fingerprint of the whole), and
// distinct from every earlier label.
std::map<std::string, std::string> PlannerLabels(const std::vector<std::string>& planners) {
  constexpr size_t kMaxPlannerLabel = 48;
  std::map<std::string, std::string> out;
  std::set<std::string> used;
  for (const std::string& p : planners) {
    std::string label = p;
    char hash[20];
    std::snprintf(hash, sizeof hash, "%08llx", (unsigned long long)(Fnv1a(p) & 0xffffffffULL));
    if (planner::IsExternalPlannerName(p)) {
      label.clear();
      for (unsigned char ch : p) {
        label.push_back(std::isalnum(ch) || ch == '.' || ch == '-' || ch == '_' ? char(ch) : '_');
      }
      if (label.size() > kMaxPlannerLabel)
        label = label.substr(0, kMaxPlannerLabel - 9) + "-" + hash;
    }
    if (used.count(label)) label += std::string("-") + hash;
    const std::string base = label;
    for (int k = 2; used.count(label); ++k) label = base + "-" + std::to_string(k);
    used.insert(label);
    out[p] = label;
  }
  return out;
}

// Writes the generated kitchen of `seed` to out/worlds/LABEL/ once: a temporary directory
// renamed into place, so that concurrent shards never see a half-written world (the generator
// is deterministic, so whoever renames first wins with identical files).
fs::path WriteGenerated(const GeneratedWorld& g, const fs::path& out_dir,
                        const std::string& label) {
  const fs::path dir = out_dir / "worlds" / label;
  const fs::path yaml = dir / (g.kind + ".yaml");
  if (fs::exists(yaml)) return yaml;
  std::error_code ec;
  fs::create_directories(out_dir / "worlds", ec);
  if (ec) throw InputError((out_dir / "worlds").string(), "", "cannot create: " + ec.message());
  const fs::path tmp = out_dir / "worlds" / (".tmp-" + label + "-" + std::to_string(::getpid()));
  fs::remove_all(tmp, ec);
  WriteGeneratedWorld(g, tmp);
  fs::rename(tmp, dir, ec);
  if (ec) {
    fs::remove_all(tmp, ec);
    if (!fs::exists(yaml)) {
      throw InputError(dir.string(), "", "cannot write the generated world");
    }
  }
  return yaml;
}

const std::vector<std::string> kTopKeys = {
    "name", "description", "kind",        "worlds",    "planners", "seeds",  "params",
    "grid", "limits",      "observation", "snapshots", "objects",  "utility"};

const std::vector<std::string> kUtilityOptions = {
    "stride",         "open",     "resolution", "panorama_width", "integrator",    "method",
    "inside_opening", "ig_width", "ig_height",  "yaw_samples",    "pitch_samples", "roi_scope"};

// The top-level entries of a spec by key.
using TopKeys = std::map<std::string, YAML::Node>;

YAML::Node ParseSpecFile(const fs::path& file) {
  try {
    return YAML::LoadFile(file.string());
  } catch (const YAML::BadFile&) {
    throw InputError(file.string(), "", "cannot read the sweep spec");
  } catch (const YAML::Exception& e) {
    throw InputError(file.string(), "",
                     "YAML syntax error: " + e.msg + LineSuffix(e.mark.line + 1));
  }
}

// name: and kind:, and the keys that only the other kind uses rejected.
void ReadNameAndKind(const Ctx& c, TopKeys& top, SweepSpec& spec) {
  auto has = [&](const char* k) { return top.count(k) > 0; };
  if (has("name")) spec.name = Scalar(c, top["name"], "name");
  if (has("kind")) {
    spec.kind = Scalar(c, top["kind"], "kind");
    if (spec.kind != "run" && spec.kind != "utility") {
      c.Fail("kind", "'" + spec.kind + "' is not run or utility", top["kind"]);
    }
  }
  if (spec.kind == "utility") {
    for (const char* k :
         {"planners", "seeds", "params", "grid", "limits", "observation", "snapshots"}) {
      if (has(k)) c.Fail(k, "not used by kind: utility", top[k]);
    }
  } else {
    for (const char* k : {"objects", "utility"}) {
      if (has(k)) c.Fail(k, "only used by kind: utility", top[k]);
    }
  }
}

// The worlds of a spec in order, each label (made folder-safe) used once.
class WorldList {
 public:
  WorldList(const Ctx& c, SweepSpec& spec) : c_(c), spec_(spec) {}
  void Add(SweepWorld w, const std::string& el) {
    w.label = Sanitize(w.label);
    auto [it, fresh] = label_line_.emplace(w.label, w.line);
    if (!fresh) {
      c_.Fail(el,
              "world label '" + w.label + "' is used twice (also line " +
                  std::to_string(it->second) + "); give one a name:",
              w.line);
    }
    spec_.worlds.push_back(std::move(w));
  }

 private:
  const Ctx& c_;
  SweepSpec& spec_;
  std::map<std::string, int> label_line_;
};

// A world entry `generate: kitchen` with seed: or seeds:: one world per seed.
void ReadGeneratedWorlds(const Ctx& c, const YAML::Node& n, std::map<std::string, YAML::Node>& m,
                         const std::string& el, const std::vector<Override>& params,
                         WorldList& worlds) {
  const std::string kind = Scalar(c, m["generate"], el + ".generate");
  if (kind != "kitchen") {
    c.Fail(el + ".generate", "unknown generator '" + kind + "' (known: kitchen)", m["generate"]);
  }
  std::vector<std::pair<uint64_t, int>> seeds;
  if (m.count("seed") == m.count("seeds")) {
    c.Fail(el, "generate: needs exactly one of seed: or seeds:", n);
  }
  if (m.count("seed")) {
    seeds.push_back({Seed(c, m["seed"], el + ".seed"), YamlLine(m["seed"])});
  } else {
    const YAML::Node s = m["seeds"];
    if (!s.IsSequence() || s.size() == 0) {
      c.Fail(el + ".seeds", "expected a non-empty list of seeds, got " + DescribeYaml(s), s);
    }
    if (m.count("name")) c.Fail(el + ".name", "only with a single seed:", m["name"]);
    for (size_t k = 0; k < s.size(); ++k) {
      seeds.push_back({Seed(c, s[k], el + ".seeds[" + std::to_string(k) + "]"), YamlLine(s[k])});
    }
  }
  for (const auto& [seed, line] : seeds) {
    SweepWorld w;
    w.line = line;
    w.generated = true;
    w.generator_seed = seed;
    w.label =
        m.count("name") ? Scalar(c, m["name"], el + ".name") : kind + "-gen" + std::to_string(seed);
    w.params = params;
    worlds.Add(std::move(w), el);
  }
}

// One entry of worlds:: a file path, or a mapping with file: or generate:. Relative paths are
// relative to the spec's folder `base`.
void ReadWorldEntry(const Ctx& c, const YAML::Node& n, const std::string& el, const fs::path& base,
                    WorldList& worlds) {
  if (n.IsScalar()) {
    SweepWorld w;
    w.line = YamlLine(n);
    const fs::path p(n.Scalar());
    w.file = p.is_absolute() ? p : (base / p).lexically_normal();
    w.label = p.stem().string();
    worlds.Add(std::move(w), el);
    return;
  }
  std::map<std::string, YAML::Node> m;
  for (const auto& [key, value] :
       Entries(c, n, el, {"file", "generate", "seed", "seeds", "name", "params"})) {
    m[key] = value;
  }
  std::vector<Override> params;
  if (m.count("params")) params = Params(c, m["params"], el + ".params");
  if (m.count("file") == m.count("generate")) {
    c.Fail(el, "needs exactly one of file: or generate:", n);
  }
  if (!m.count("file")) {
    ReadGeneratedWorlds(c, n, m, el, params, worlds);
    return;
  }
  if (m.count("seed") || m.count("seeds")) c.Fail(el + ".seed", "only with generate:", n);
  SweepWorld w;
  w.line = YamlLine(n);
  const fs::path p(Scalar(c, m["file"], el + ".file"));
  w.file = p.is_absolute() ? p : (base / p).lexically_normal();
  w.label = m.count("name") ? Scalar(c, m["name"], el + ".name") : p.stem().string();
  w.params = params;
  worlds.Add(std::move(w), el);
}

void ReadWorlds(const Ctx& c, const YAML::Node& root, TopKeys& top, const fs::path& base,
                SweepSpec& spec) {
  if (!top.count("worlds")) {
    c.Fail("worlds", "missing (a list of world files or generator seeds)", root);
  }
  const YAML::Node wl = top["worlds"];
  if (!wl.IsSequence() || wl.size() == 0) {
    c.Fail("worlds", "expected a non-empty list, got " + DescribeYaml(wl), wl);
  }
  WorldList worlds(c, spec);
  for (size_t i = 0; i < wl.size(); ++i) {
    ReadWorldEntry(c, wl[i], "worlds[" + std::to_string(i) + "]", base, worlds);
  }
}

// planners:: built-in names or external planners (exec:, python:), each once.
void ReadPlanners(const Ctx& c, const YAML::Node& root, TopKeys& top, SweepSpec& spec) {
  if (!top.count("planners")) c.Fail("planners", "missing (a list of planner names)", root);
  const YAML::Node pl = top["planners"];
  if (!pl.IsSequence() || pl.size() == 0) {
    c.Fail("planners", "expected a non-empty list, got " + DescribeYaml(pl), pl);
  }
  const std::vector<std::string> known = planner::PlannerNames();
  for (size_t i = 0; i < pl.size(); ++i) {
    const std::string el = "planners[" + std::to_string(i) + "]";
    const std::string p = Scalar(c, pl[i], el);
    if (planner::IsExternalPlannerName(p)) {
      try {
        ParseExternalPlanner(p, el);
      } catch (const InputError& e) {
        c.Fail(el, e.problem(), pl[i]);
      }
    } else if (std::find(known.begin(), known.end(), p) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      const std::string near = DidYouMean(p, known);
      c.Fail(el,
             "unknown planner '" + p + "'" +
                 (near.empty() ? std::string() : " (did you mean " + near + "?)") +
                 "; known: " + list + ", or exec:COMMAND, python:MODULE:CLASS",
             pl[i]);
    }
    if (std::find(spec.planners.begin(), spec.planners.end(), p) != spec.planners.end()) {
      c.Fail(el, "planner '" + p + "' listed twice", pl[i]);
    }
    spec.planners.push_back(p);
  }
}

// seeds:: a list, or {first: S, count: N}; 1 when left out. No seed twice.
void ReadSeeds(const Ctx& c, TopKeys& top, SweepSpec& spec) {
  if (!top.count("seeds")) {
    spec.seeds = {1};
    return;
  }
  const YAML::Node s = top["seeds"];
  if (s.IsSequence()) {
    if (s.size() == 0) c.Fail("seeds", "empty list", s);
    for (size_t i = 0; i < s.size(); ++i) {
      spec.seeds.push_back(Seed(c, s[i], "seeds[" + std::to_string(i) + "]"));
    }
  } else if (s.IsMap()) {
    std::map<std::string, YAML::Node> m;
    for (const auto& [k, v] : Entries(c, s, "seeds", {"first", "count"})) m[k] = v;
    if (!m.count("count")) c.Fail("seeds.count", "missing", s);
    const uint64_t first = m.count("first") ? Seed(c, m["first"], "seeds.first") : 1;
    const int count = Integer(c, m["count"], "seeds.count", 1);
    for (int i = 0; i < count; ++i) spec.seeds.push_back(first + uint64_t(i));
  } else {
    c.Fail("seeds", "expected a list of seeds or {first: S, count: N}, got " + DescribeYaml(s), s);
  }
  std::set<uint64_t> uniq(spec.seeds.begin(), spec.seeds.end());
  if (uniq.size() != spec.seeds.size()) c.Fail("seeds", "a seed is listed twice", s);
}

// grid:: an axis per key with its non-empty list of values; no key also in params:.
void ReadGrid(const Ctx& c, const YAML::Node& g, SweepSpec& spec) {
  const auto entries = Entries(c, g, "grid", {});
  if (entries.empty()) c.Fail("grid", "empty grid (leave grid: out for a single point)", g);
  for (const auto& [key, values] : entries) {
    const std::string el = "grid." + key;
    CheckKey(c, key, el, values);
    SweepAxis axis{key, {}, YamlLine(values)};
    if (!values.IsSequence() || values.size() == 0) {
      c.Fail(el, "empty grid: expected a non-empty list of values, got " + DescribeYaml(values),
             values);
    }
    for (size_t i = 0; i < values.size(); ++i) {
      const std::string vel = el + "[" + std::to_string(i) + "]";
      axis.values.push_back(OverrideValue(c, values[i], vel));
      CheckValue(c, key, axis.values.back(), vel, values[i]);
    }
    for (const auto& p : spec.params) {
      if (p.key == key) c.Fail(el, "also set in params:", values);
    }
    spec.grid.push_back(std::move(axis));
  }
}

// limits:, observation: and snapshots:, the options every run of the sweep gets.
void ReadRunLimits(const Ctx& c, TopKeys& top, SweepSpec& spec) {
  if (top.count("limits")) {
    for (const auto& [k, v] :
         Entries(c, top["limits"], "limits", {"max_steps", "max_no_gain_steps", "max_wall_s"})) {
      if (k == "max_steps") spec.max_steps = Integer(c, v, "limits.max_steps", 0);
      if (k == "max_no_gain_steps") {
        spec.max_no_gain_steps = Integer(c, v, "limits.max_no_gain_steps", 0);
      }
      if (k == "max_wall_s") {
        spec.max_wall_s = Number(c, v, "limits.max_wall_s");
        if (spec.max_wall_s < 0) c.Fail("limits.max_wall_s", "must be >= 0", v);
      }
    }
  }
  if (top.count("observation")) {
    for (const auto& [k, v] :
         Entries(c, top["observation"], "observation", {"width_px", "height_px"})) {
      (k == "width_px" ? spec.obs_width : spec.obs_height) = Integer(c, v, "observation." + k, 1);
    }
  }
  if (top.count("snapshots")) spec.snapshots = Bool(c, top["snapshots"], "snapshots");
}

// The keys of kind run: planners, seeds, params, grid and the run limits.
void ReadRunKeys(const Ctx& c, const YAML::Node& root, TopKeys& top, SweepSpec& spec) {
  ReadPlanners(c, root, top, spec);
  ReadSeeds(c, top, spec);
  if (top.count("params")) spec.params = Params(c, top["params"], "params");
  if (top.count("grid")) ReadGrid(c, top["grid"], spec);
  ReadRunLimits(c, top, spec);
}

// The keys of kind utility: objects (all, or a list of names) and the options of
// `articover utility`.
void ReadUtilityKeys(const Ctx& c, TopKeys& top, SweepSpec& spec) {
  if (top.count("objects")) {
    const YAML::Node o = top["objects"];
    if (o.IsScalar() && o.Scalar() == "all") {
    } else if (o.IsSequence() && o.size() > 0) {
      for (size_t i = 0; i < o.size(); ++i) {
        spec.objects.push_back(Scalar(c, o[i], "objects[" + std::to_string(i) + "]"));
      }
    } else {
      c.Fail("objects", "expected all or a non-empty list of object names", o);
    }
  }
  if (top.count("utility")) {
    for (const auto& [k, v] : Entries(c, top["utility"], "utility", kUtilityOptions)) {
      spec.utility_options.push_back({k, Scalar(c, v, "utility." + k)});
    }
  }
}

// World i of the spec loads (a generated one is written first), every override applies to it
// with each planner, and a utility sweep's objects are in it.
void CheckWorld(const Ctx& c, SweepSpec& spec, size_t i, const fs::path& out_dir, TopKeys& top) {
  SweepWorld& w = spec.worlds[i];
  const std::string el = "worlds[" + std::to_string(i) + "]";
  if (w.generated) {
    try {
      w.file = WriteGenerated(GenerateKitchen(w.generator_seed), out_dir, w.label);
    } catch (const InputError& e) {
      c.Fail(el, std::string("generated world cannot be written: ") + e.what(), w.line);
    }
  }
  World world;
  try {
    // Resolved once here, so that the runs find automatic ROIs in the cache.
    world = ResolveWorld(LoadWorld(w.file), nullptr);
  } catch (const InputError& e) {
    c.Fail(el, "world '" + w.file.string() + "' fails to load: " + e.what(), w.line);
  }
  auto check = [&](const std::vector<Override>& ov, int line) {
    try {
      CheckParameters(ov, world, spec.planners);
    } catch (const InputError& e) {
      c.Fail(el, "parameters do not apply to world '" + w.label + "': " + e.what(), line);
    }
  };
  std::vector<Override> fixed = spec.params;
  fixed.insert(fixed.end(), w.params.begin(), w.params.end());
  check(fixed, w.line);
  for (const auto& axis : spec.grid) {
    for (const auto& v : axis.values) {
      std::vector<Override> ov = fixed;
      ov.push_back({axis.key, v});
      check(ov, axis.line);
    }
  }
  if (spec.kind != "utility") return;
  for (const auto& name : spec.objects) {
    if (world.FindObject(name) < 0) {
      std::string known;
      for (const auto& o : world.objects) known += (known.empty() ? "" : ", ") + o.name;
      c.Fail(
          "objects",
          "world '" + w.label + "' has no articulated object '" + name + "' (known: " + known + ")",
          top["objects"]);
    }
  }
  if (spec.objects.empty() && world.objects.empty()) {
    c.Fail(el, "world '" + w.label + "' has no articulated objects", w.line);
  }
}

}  // namespace

SweepSpec LoadSweepSpec(const fs::path& file, const fs::path& out_dir) {
  const Ctx c{file.string()};
  const YAML::Node root = ParseSpecFile(file);
  if (!root.IsMap()) c.Fail("", "a sweep spec is a mapping (name, worlds, planners, ...)", root);

  SweepSpec spec;
  spec.file = file;
  spec.name = file.stem().string();
  TopKeys top;
  for (const auto& [key, value] : Entries(c, root, "", kTopKeys)) top[key] = value;
  ReadNameAndKind(c, top, spec);
  ReadWorlds(c, root, top, fs::absolute(file).parent_path(), spec);
  if (spec.kind == "utility") {
    ReadUtilityKeys(c, top, spec);
  } else {
    ReadRunKeys(c, root, top, spec);
  }
  // Only now that the whole spec parsed: the worlds load, and every override applies to each.
  for (size_t i = 0; i < spec.worlds.size(); ++i) CheckWorld(c, spec, i, out_dir, top);
  return spec;
}

std::vector<SweepJob> ExpandSweep(const SweepSpec& spec) {
  std::vector<SweepJob> jobs;
  // Grid points in odometer order (last axis fastest).
  std::vector<std::vector<Override>> points(1);
  for (const auto& axis : spec.grid) {
    std::vector<std::vector<Override>> next;
    for (const auto& p : points) {
      for (const auto& v : axis.values) {
        auto q = p;
        q.push_back({axis.key, v});
        next.push_back(std::move(q));
      }
    }
    points = std::move(next);
  }
  auto point_label = [](const std::vector<Override>& p) {
    if (p.empty()) return std::string("default");
    std::string s;
    for (const auto& o : p) s += (s.empty() ? "" : "+") + o.key + "=" + o.value;
    return Sanitize(s);
  };
  const std::map<std::string, std::string> planner_label = PlannerLabels(spec.planners);
  for (const auto& w : spec.worlds) {
    std::vector<Override> fixed = spec.params;
    fixed.insert(fixed.end(), w.params.begin(), w.params.end());
    if (spec.kind == "utility") {
      std::vector<std::string> objects = spec.objects;
      if (objects.empty()) {
        const World world = ResolveWorld(LoadWorld(w.file), nullptr);
        for (const auto& o : world.objects) objects.push_back(o.name);
      }
      for (const auto& obj : objects) {
        SweepJob j;
        j.index = int(jobs.size());
        j.kind = "utility";
        j.world_label = w.label;
        j.world_file = w.file;
        j.object = obj;
        j.folder = w.label + "__utility__" + Sanitize(obj);
        j.args = {"utility", w.file.string(), "--object", obj, "--exhaustive"};
        for (const auto& [k, v] : spec.utility_options) {
          std::string flag = "--" + k;
          std::replace(flag.begin(), flag.end(), '_', '-');
          if (k == "inside_opening") {
            if (v == "true" || v == "yes" || v == "1") j.args.push_back(flag);
            continue;
          }
          j.args.push_back(flag);
          j.args.push_back(v);
        }
        jobs.push_back(std::move(j));
      }
      continue;
    }
    for (const auto& planner : spec.planners) {
      for (const auto& point : points) {
        for (uint64_t seed : spec.seeds) {
          SweepJob j;
          j.index = int(jobs.size());
          j.kind = "run";
          j.world_label = w.label;
          j.world_file = w.file;
          j.planner = planner;
          j.seed = seed;
          j.point = point;
          j.overrides = fixed;
          j.overrides.insert(j.overrides.end(), point.begin(), point.end());
          j.folder = w.label + "__" + planner_label.at(planner) + "__" + point_label(point) +
                     "__s" + std::to_string(seed);
          j.args = {"run",
                    w.file.string(),
                    "--planner",
                    planner,
                    "--seed",
                    std::to_string(seed),
                    "--max-steps",
                    std::to_string(spec.max_steps),
                    "--max-no-gain-steps",
                    std::to_string(spec.max_no_gain_steps),
                    "--quiet"};
          if (spec.max_wall_s > 0) {
            char buf[64];
            std::snprintf(buf, sizeof buf, "%.17g", spec.max_wall_s);
            j.args.insert(j.args.end(), {"--max-wall-s", buf});
          }
          if (spec.obs_width > 0)
            j.args.insert(j.args.end(), {"--obs-width", std::to_string(spec.obs_width)});
          if (spec.obs_height > 0) {
            j.args.insert(j.args.end(), {"--obs-height", std::to_string(spec.obs_height)});
          }
          if (spec.snapshots) j.args.push_back("--snapshots");
          for (const auto& o : j.overrides) {
            if (IsRunOptionKey(o.key)) {
              j.args.insert(j.args.end(), {RunOptionFlag(o.key), o.value});
            } else {
              j.args.insert(j.args.end(), {"--set", o.key + "=" + o.value});
            }
          }
          jobs.push_back(std::move(j));
        }
      }
    }
  }
  return jobs;
}

}  // namespace articover::experiments
