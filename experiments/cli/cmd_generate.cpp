// articover generate KIND --seed S --out DIR: writes a generated world (DIR/KIND.urdf and
// DIR/KIND.yaml), loads it back and checks it, and prints what it contains. KIND: kitchen.
// articover generate KIND --canonical --out DIR: writes the shipped world KIND (the files under
// worlds/KIND/, byte for byte), checks its model and loads it back. KIND: cupboard, kitchen,
// office, compat_cupboard, apartment.
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "articover/core/error.h"
#include "articover/sim/generator.h"
#include "articover/sim/loader.h"
#include "command.h"

namespace articover::cli::cmd_generate {

using articover::InputError;

struct GenerateArgs {
  std::string kind;
  std::string seed = "0";
  std::string out;
  bool verbose = false;
  bool canonical = false;
  bool seed_given = false;
};

// A seed is any integer that fits 64 bits: 0 .. 2^64-1, or a negative number down to -2^63,
// taken modulo 2^64 (two's complement), so every int64 and uint64 seed is accepted.
uint64_t ParseSeed(const std::string& text) {
  const bool neg = !text.empty() && text[0] == '-';
  const std::string digits = neg ? text.substr(1) : text;
  if (digits.empty() || digits.size() > 20) {
    throw InputError("", "--seed", "'" + text + "' is not an integer that fits 64 bits");
  }
  uint64_t v = 0;
  for (char c : digits) {
    if (!std::isdigit(static_cast<unsigned char>(c))) {
      throw InputError("", "--seed", "'" + text + "' is not an integer");
    }
    const uint64_t d = uint64_t(c - '0');
    if (v > (std::numeric_limits<uint64_t>::max() - d) / 10) {
      throw InputError("", "--seed", "'" + text + "' does not fit 64 bits");
    }
    v = v * 10 + d;
  }
  if (neg) {
    if (v > (uint64_t(1) << 63)) throw InputError("", "--seed", "'" + text + "' is below -2^63");
    v = ~v + 1;
  }
  return v;
}

std::string Joined(const std::vector<std::string>& v, const std::string& sep) {
  std::string all;
  for (const auto& p : v) all += (all.empty() ? "" : sep) + p;
  return all;
}

// The shipped world KIND: written, its model checked, the written world loaded back.
void RunCanonical(const GenerateArgs& a) {
  const std::vector<articover::WorldFile> files = articover::GenerateCanonicalWorld(a.kind);
  articover::WriteWorldFiles(files, a.out);
  for (const auto& f : files) std::printf("wrote %s/%s\n", a.out.c_str(), f.name.c_str());
  const std::vector<std::string> problems = articover::CheckCanonicalWorld(a.kind);
  if (!problems.empty()) {
    throw std::runtime_error("shipped world " + a.kind +
                             " fails its checks: " + Joined(problems, "; "));
  }
  const std::filesystem::path first = std::filesystem::path(a.out) / files.front().name;
  const articover::World world = articover::LoadWorld(first);
  std::printf("loaded %s: %zu links, %zu articulated objects, %zu ROIs\n", first.string().c_str(),
              world.links.size(), world.objects.size(), world.rois.size());
  std::printf(
      "checks passed: closed parts clear, every object opens fully on its own, required "
      "blocking pairs block, start pose free\n");
}

void Run(const GenerateArgs& a) {
  if (a.out.empty()) throw InputError("", "--out", "empty directory name");
  if (a.canonical) {
    if (a.seed_given) {
      throw InputError("", "--canonical",
                       "cannot be combined with --seed: the shipped worlds are fixed (drop "
                       "--seed, or drop --canonical for a seeded kitchen)");
    }
    RunCanonical(a);
    return;
  }
  if (a.kind != "kitchen") {
    throw InputError("", "kind",
                     "unknown seeded world kind '" + a.kind +
                         "' (known: kitchen; the shipped worlds " +
                         Joined(articover::CanonicalWorlds(), ", ") + " need --canonical)");
  }
  if (!a.seed_given)
    throw InputError("", "--seed", "required (or --canonical for a shipped world)");
  const uint64_t seed = ParseSeed(a.seed);
  const articover::GeneratedWorld g = articover::GenerateKitchen(seed);
  articover::WriteGeneratedWorld(g, a.out);
  const std::filesystem::path yaml = std::filesystem::path(a.out) / (g.kind + ".yaml");
  const articover::World world = articover::LoadWorld(yaml);
  const std::vector<std::string> problems = articover::ValidateLoadedWorld(g, world);

  std::printf("generated %s, seed %llu, layout %s, room %.2f m x %.2f m (%d layout%s rejected)\n",
              g.kind.c_str(), static_cast<unsigned long long>(seed), g.layout.c_str(), g.room_x_m,
              g.room_y_m, g.attempt, g.attempt == 1 ? "" : "s");
  if (a.verbose) {
    for (int attempt = 0; attempt < g.attempt; ++attempt) {
      for (const auto& p : articover::CheckGeneratedKitchen(seed, attempt)) {
        std::printf("  rejected attempt %d: %s\n", attempt, p.c_str());
      }
    }
  }
  std::printf("wrote %s/%s.urdf and %s\n", a.out.c_str(), g.kind.c_str(), yaml.string().c_str());
  std::printf("\nmodules (%zu)\n", g.modules.size());
  for (const auto& m : g.modules) {
    std::printf("  %-16s %-14s %.2f m", m.name.c_str(), m.type.c_str(), m.width_m);
    if (!m.objects.empty()) {
      std::printf("  objects:");
      for (const auto& o : m.objects) std::printf(" %s", o.c_str());
    }
    if (!m.rois.empty()) std::printf("  ROIs: %zu", m.rois.size());
    std::printf("\n");
  }
  std::map<std::string, int> kinds;
  for (const auto& k : g.object_kinds) ++kinds[k];
  std::printf("\narticulated objects: %zu (", g.objects.size());
  bool first = true;
  for (const auto& [k, n] : kinds) {
    std::printf("%s%d %s", first ? "" : ", ", n, k.c_str());
    first = false;
  }
  std::printf(")\n");
  std::printf("ROIs: %zu (%d inside containers, %zu in plain view), %lld texels\n",
              world.rois.size(), g.container_rois, g.rois.size() - size_t(g.container_rois),
              static_cast<long long>(world.TotalRoiTexels()));
  for (const auto& r : world.rois) {
    std::printf("  %-28s link %-16s %lld texels\n", r.name.c_str(),
                world.links[r.link].name.c_str(), static_cast<long long>(r.texel_count));
  }
  std::printf("robot start (%.2f, %.2f), yaw %.0f deg\n", g.initial_pose.x, g.initial_pose.y,
              g.initial_pose.yaw * 180.0 / std::numbers::pi);
  if (!problems.empty()) {
    throw std::runtime_error("generated world fails its checks: " + Joined(problems, "; "));
  }
  std::printf(
      "checks passed: loads, every ROI has texels, start pose free, closed parts clear, "
      "every object opens fully on its own\n");
}

const articover::cli::Registrar kReg{
    "generate",
    "write a seeded random world (kitchen) or a shipped world (--canonical) as URDF + world YAML",
    [](CLI::App& sub) {
      auto a = std::make_shared<GenerateArgs>();
      sub.add_option("kind", a->kind,
                     "what to generate: kitchen (seeded); with --canonical: cupboard, kitchen, "
                     "office, compat_cupboard or apartment")
          ->required();
      CLI::Option* seed = sub.add_option(
          "--seed", a->seed,
          "random seed: an integer that fits 64 bits (negative: modulo 2^64); same seed, same "
          "bytes; required unless --canonical");
      sub.add_flag("--canonical", a->canonical,
                   "write the shipped world KIND, byte for byte the files under worlds/KIND/");
      sub.add_option("--out", a->out, "output directory (created; KIND.urdf and KIND.yaml)")
          ->required();
      sub.add_flag("--verbose", a->verbose, "also print why rejected layouts were rejected");
      sub.callback([a, seed] {
        a->seed_given = seed->count() > 0;
        Run(*a);
      });
    }};

}  // namespace articover::cli::cmd_generate
