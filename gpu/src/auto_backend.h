#pragma once
// The "auto" backend policy: which distance transform / shortest-path solver to run on this
// machine, with a reason string that runs log (costmap.json, experiment manifests).
// GL-free header (the CLI includes it).
//
// Policy (see ChooseDistanceBackend / ChoosePathBackend):
//  1. No GL context                    -> the CPU backend ("cpu-edt", "cpu-dial").
//  2. A software renderer (llvmpipe, softpipe, swrast: Capabilities::software) -> the CPU
//     backend without measuring: on llvmpipe a 9-tap JFA pass alone costs 2-4 ms at 256^2, the
//     whole flood 40-70x an exact CPU EDT; Bellman-Ford needs hundreds of such passes where
//     Dial's algorithm takes a few ms (docs/performance.md, "What `auto` picks").
//  3. A hardware GPU                   -> measure once per process: time each candidate on a
//     representative grid of the requested size (random 2 % obstacles for the EDT; a room-and-
//     door map for shortest paths), one warm-up then the minimum of 3 runs, each synchronised
//     (readback included, since the callers read the result back), pick the fastest, cache the
//     decision per (renderer, width, height, kind).
#include <string>
#include <vector>

namespace articover::gpu {

class GlContext;
struct Capabilities;

struct BackendChoice {
  std::string name;    // a name the factories accept
  std::string reason;  // one line, e.g. "software renderer (llvmpipe ...): CPU without measuring"
};

/// Rules 1-2 alone: the choice when the capabilities decide it (empty name when a measurement
/// is needed, i.e. on hardware). `caps` may be null (no context).
BackendChoice StaticDistanceChoice(const Capabilities* caps);
BackendChoice StaticPathChoice(const Capabilities* caps, const std::vector<std::string>& available);

/// The full policy for a width x height grid. max_distance_m > 0 (the inflation radius) lets
/// the bounded JFA compete instead of the full one. Thread-safe cache.
BackendChoice ChooseDistanceBackend(GlContext* ctx, int width, int height, double max_distance_m);

/// `available`: the solver names to choose among (e.g. {"cpu-dial", "gles-bf-flags",
/// "gles-bf-xfb", "gles-bf-tiles"}); names the factory does not know, or that fail to construct
/// on this context, are skipped (and said so in the reason). inflation_weight as in
/// MakeEdgeWeights.
BackendChoice ChoosePathBackend(GlContext* ctx, int width, int height,
                                const std::vector<std::string>& available,
                                double inflation_weight = 1.0);

/// Resolves what a user asked for: "auto" (the policy above), "cpu" ("cpu-edt" / "cpu-dial"),
/// "gles" ("gles-jfa-bounded" when max_distance_m > 0 else "gles-jfa" / "gles-bf-flags"), or a
/// specific name (returned as is, reason "requested").
BackendChoice ResolveDistanceBackend(const std::string& requested, GlContext* ctx, int width,
                                     int height, double max_distance_m);
BackendChoice ResolvePathBackend(const std::string& requested, GlContext* ctx, int width,
                                 int height, const std::vector<std::string>& available,
                                 double inflation_weight = 1.0);

}  // namespace articover::gpu
