#pragma once
// Compares a loaded world with the generator model its files were written from: the geometry of
// every placed object (visuals and collisions apart, closed and with each articulated object
// opened on its own) lands where the model has it, so a file's frames, up axis, scale, floor
// placement and joint axes are all as its convention says.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "articover/core/world.h"
#include "generator/checks.h"
#include "generator/conventions.h"
#include "generator/model.h"

namespace articover::test {

/// Bounds of the loaded geometry on `link` (visuals or collisions) in the world, at `s`.
inline AlignedBox3 LoadedBounds(const World& w, int link, const WorldState& s, bool visual) {
  const std::vector<Iso3> X_WL = LinkPoses(w, s);
  AlignedBox3 box;
  for (const Geometry& g : w.geometries) {
    if (g.link != link || (visual ? !g.visual : !g.collision)) continue;
    for (const Vec3f& p : w.meshes[g.mesh].positions) box.extend(X_WL[g.link] * p.cast<double>());
  }
  return box;
}

/// Bounds of the loaded geometry of every link named `name` or `name/...`, at `s`.
inline AlignedBox3 LoadedObjectBounds(const World& w, const std::string& name, const WorldState& s,
                                      bool visual) {
  AlignedBox3 box;
  for (size_t l = 0; l < w.links.size(); ++l) {
    const std::string& n = w.links[l].name;
    if (n == name || n.rfind(name + "/", 0) == 0) box.extend(LoadedBounds(w, int(l), s, visual));
  }
  return box;
}

/// Bounds of the model's shapes on the links named `name` or `name/...` (only_link >= 0: that
/// link's), with the model's objects at p.
inline AlignedBox3 ModelBoundsOf(const gen::Model& m, const std::string& name,
                                 const std::map<std::string, double>& p, int only_link = -1) {
  AlignedBox3 box;
  for (const gen::Obb& b : gen::WorldBoxes(m, p, only_link)) {
    const std::string& n = m.links[size_t(b.link)].name;
    if (n == name || n.rfind(name + "/", 0) == 0) {
      box.extend(b.lo);
      box.extend(b.hi);
    }
  }
  return box;
}

inline void ExpectNear(const AlignedBox3& got, const AlignedBox3& want, double tol,
                       const std::string& what) {
  ASSERT_FALSE(got.isEmpty()) << what << ": nothing loaded";
  EXPECT_LT((got.min() - want.min()).cwiseAbs().maxCoeff(), tol)
      << what << ": min " << got.min().transpose() << ", model " << want.min().transpose();
  EXPECT_LT((got.max() - want.max()).cwiseAbs().maxCoeff(), tol)
      << what << ": max " << got.max().transpose() << ", model " << want.max().transpose();
}

/// The loaded articulated object that drives the model object `object` (NAME/objname) of the
/// object NAME written as `written`; -1 (and a failure) when there is none.
inline int LoadedObject(const World& w, const std::string& name, const std::string& object,
                        const gen::WrittenObject& written) {
  const std::string joint = name + "/" + written.joint_of.at(object.substr(name.size() + 1));
  for (size_t k = 0; k < w.objects.size(); ++k) {
    if (w.joints[size_t(w.objects[k].joint)].name == joint) return int(k);
  }
  ADD_FAILURE() << "no articulated object drives " << joint;
  return -1;
}

/// Expects the object NAME (placed in `scene` by gen::PlaceObject, loaded into `w` from the
/// files `written`) to hold the model's geometry: all of it closed, and each moving link closed
/// and fully open.
inline void ExpectLandsLikeTheModel(const gen::Model& scene, const World& w,
                                    const std::string& name, const gen::WrittenObject& written,
                                    double tol = 1e-4) {
  const WorldState closed = WorldState::Initial(w);
  for (bool visual : {true, false}) {
    ExpectNear(LoadedObjectBounds(w, name, closed, visual), ModelBoundsOf(scene, name, {}), tol,
               name + (visual ? " visuals" : " collisions"));
  }
  for (const gen::Obj& o : scene.objects) {
    if (o.name.rfind(name + "/", 0) != 0) continue;
    const int k = LoadedObject(w, name, o.name, written);
    if (k < 0) continue;
    const int child = w.joints[size_t(w.objects[size_t(k)].joint)].child_link;
    for (double p : {0.0, 1.0}) {
      WorldState s = closed;
      s.articulation[size_t(k)] = p;
      const AlignedBox3 want = ModelBoundsOf(scene, name, {{o.name, p}}, scene.by_name.at(o.link));
      for (bool visual : {true, false}) {
        ExpectNear(
            LoadedBounds(w, child, s, visual), want, tol,
            o.name + (visual ? " visuals" : " collisions") + " at p = " + std::to_string(int(p)));
      }
    }
  }
}

}  // namespace articover::test
