#pragma once
// Automatic ROIs and articulations (docs/world-format.md, "Automatic ROIs and articulations";
// docs/architecture.md): a loader records what a world file asks for (World::auto_request),
// ResolveWorld computes it into a resolved copy of the world, the one every command that needs
// ROIs works in.
//
// Found by rendering the coverable bound's views (bound.h: the lattice of camera poses over the
// reachable free cells, every object closed, each object opened, the pairs) with Alg. 4 commits
// on candidate surfaces: per link, its visual triangles (with `faces: up` those whose normal is
// within 30 degrees of +z in the closed configuration), in one texel atlas (roi_atlas.h).
//  - revealed: the candidate texels that no view sees with every object closed but some view
//    sees in a configuration with an object open (shelves, drawer bottoms, racks);
//  - visible: every candidate texel some view sees in some configuration.
// One ROI per link, named "auto/LINK"; an ROI under kMinAutoRoiAreaM2, or narrower on average
// than kMinAutoRoiWidthM, is dropped.
// `articulations: auto` keeps an object when its moving part is large enough to block a view
// (middle extent of its box at least kBlockingPartM) or when opening it reveals at least
// kMinRevealAreaM2 of ROI (automatic or marked); the other movable joints stay closed and are
// listed with their reason (World::auto_outcome).
//
// The result is deterministic (the same world and backend give the same ROIs byte for byte)
// and cached like the bound ($ARTICOVER_CACHE_DIR/auto_world/KEY/). The backend is GLES when a
// context with compute shaders is given, else the CPU ray caster; both decide visibility by
// the observation model of docs/observation.md and differ only along occlusion edges.
#include <string>
#include <vector>

#include "articover/core/world.h"
#include "articover/experiments/bound.h"

namespace articover::gpu {
class GlContext;
}

namespace articover::experiments {

/// `faces: up`: a triangle is a candidate when its normal's z component (closed configuration,
/// world frame) is at least cos 30 degrees: shelves, bottoms and racks are level, walls, fronts
/// and the undersides of things are not.
inline constexpr double kAutoRoiUpCos = 0.8660254037844387;
/// An automatic ROI smaller than this (a 10 cm square) is dropped: what remains of a link is
/// then a panel's edge or a sliver seen through a gap, not a surface to inspect.
inline constexpr double kMinAutoRoiAreaM2 = 0.01;
/// An automatic ROI narrower on average than this (its area over the longest side of its box) is
/// dropped: a panel's top edge (60 x 2 cm) revealed when a door opens is no surface to inspect.
inline constexpr double kMinAutoRoiWidthM = 0.03;
/// `articulations: auto`: an object whose opening reveals at least this much ROI is kept.
inline constexpr double kMinRevealAreaM2 = 0.01;
/// `articulations: auto`: an object whose moving part's box has a middle extent of at least
/// this is kept whatever it reveals: it can hide a 10 cm object from a view or block a path
/// (stove knobs, buttons and switches are smaller).
inline constexpr double kBlockingPartM = 0.10;

struct AutoWorldParams {
  BoundParams views;             // the lattice, heights, openings and observation model
  std::string backend = "auto";  // auto (gles with a compute-capable context, else cpu-raycast),
                                 // gles, cpu-raycast
  bool use_cache = true;
};

/// Whether resolving `world` renders anything (automatic ROIs, or automatic articulations
/// with a part too small to keep unseen); commands create a GL context for it first.
bool ResolutionRenders(const World& world);

/// The world with its automatic ROIs and articulations computed (from the cache when it holds
/// them), or a copy of `world` when it asks for nothing automatic or is resolved already. The
/// one step between LoadWorld and every command that needs ROIs. gl may be null: backend
/// "auto" then creates a context of its own when it renders, and takes the CPU backend when
/// none can be had. Throws InputError for bad params or a backend that cannot run (gles
/// without a context).
World ResolveWorld(const World& world, gpu::GlContext* gl, const AutoWorldParams& params);
/// The same with the default AutoWorldParams (an overload rather than a default argument:
/// GCC 12 warns about the temporary's vector at every call site).
World ResolveWorld(const World& world, gpu::GlContext* gl);

/// One line on what resolving found ("automatic ROIs (revealed, faces up): 1 ROI, 6353 texels,
/// by gles in 1.6 s; 2 movable joints left closed (articover info lists them)"); "" when the
/// world asks for nothing automatic.
std::string AutoWorldLine(const World& world);

/// The candidate surfaces of world.auto_request: one per link with candidate triangles, named
/// "auto/LINK", every atlas texel an ROI texel but those that a moving part lies right above
/// (within 5 cm, everything closed; parts moving the link itself do not count): a surface a part
/// rests on or slides over is revealed only because the part moved off it (the floor of a
/// carcass under its drawer, a runner, the rim of a box under its lid).
std::vector<RoiSurface> AutoRoiCandidates(const World& world);

/// Texels of world.rois hidden with every object closed and seen with some object open
/// (per ROI, mask layout), by the bound's views: what the recovery comparison of the automatic
/// ROIs (tests/auto_world, docs/world-format.md) measures on hand-made ROIs.
CoverageState RevealedTexels(const World& world, gpu::GlContext* gl, const AutoWorldParams& params);

/// The key of the cache entry (16 hex digits): the world, the request, params and backend.
std::string AutoWorldKey(const World& world, const AutoWorldParams& params,
                         const std::string& backend);

}  // namespace articover::experiments
