#include "collada_compat.h"

#include <assimp/anim.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "articover/core/image.h"
#include "articover/sim/roi_atlas.h"
#include "mesh_import.h"

namespace articover::detail {

namespace fs = std::filesystem;

namespace {

const aiNodeAnim* FindChannel(const aiScene* scene, const std::string& node) {
  for (unsigned a = 0; a < scene->mNumAnimations; ++a) {
    const aiAnimation* anim = scene->mAnimations[a];
    for (unsigned c = 0; c < anim->mNumChannels; ++c) {
      if (anim->mChannels[c]->mNodeName.C_Str() == node) return anim->mChannels[c];
    }
  }
  return nullptr;
}

// Key values differ beyond float noise (decomposed matrix keys are not bit-identical).
constexpr double kKeyTolerance = 1e-5;
double Distance(const aiVector3D& a, const aiVector3D& b) { return (a - b).Length(); }
double Distance(const aiQuaternion& a, const aiQuaternion& b) {
  const double dot = std::abs(a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z);
  // 0 for the same rotation (q and -q alike); ~angle^2/8, so scale to compare like lengths.
  return std::sqrt(8.0 * (1.0 - std::min(1.0, dot)));
}
template <typename Key>
bool Varies(const Key* keys, unsigned n) {
  for (unsigned i = 1; i < n; ++i) {
    if (Distance(keys[i].mValue, keys[0].mValue) > kKeyTolerance) return true;
  }
  return false;
}

// True if the channel moves the node (more than one distinct value in some key list).
bool Moves(const aiNodeAnim* ch) {
  return ch && (Varies(ch->mPositionKeys, ch->mNumPositionKeys) ||
                Varies(ch->mRotationKeys, ch->mNumRotationKeys) ||
                Varies(ch->mScalingKeys, ch->mNumScalingKeys));
}

Vec3 PositionAt(const aiNodeAnim* ch, double t, const Vec3& fallback) {
  const unsigned n = ch->mNumPositionKeys;
  if (n == 0) return fallback;
  const aiVectorKey* k = ch->mPositionKeys;
  auto v = [](const aiVector3D& a) { return Vec3(a.x, a.y, a.z); };
  if (t <= k[0].mTime) return v(k[0].mValue);
  for (unsigned i = 1; i < n; ++i) {
    if (t <= k[i].mTime) {
      const double span = k[i].mTime - k[i - 1].mTime;
      const double s = span > 0 ? (t - k[i - 1].mTime) / span : 1.0;
      return (1 - s) * v(k[i - 1].mValue) + s * v(k[i].mValue);
    }
  }
  return v(k[n - 1].mValue);
}

Eigen::Quaterniond RotationAt(const aiNodeAnim* ch, double t, const Eigen::Quaterniond& fallback) {
  const unsigned n = ch->mNumRotationKeys;
  if (n == 0) return fallback;
  const aiQuatKey* k = ch->mRotationKeys;
  auto q = [](const aiQuaternion& a) {
    return Eigen::Quaterniond(a.w, a.x, a.y, a.z).normalized();
  };
  if (t <= k[0].mTime) return q(k[0].mValue);
  for (unsigned i = 1; i < n; ++i) {
    if (t <= k[i].mTime) {
      const double span = k[i].mTime - k[i - 1].mTime;
      const double s = span > 0 ? (t - k[i - 1].mTime) / span : 1.0;
      return q(k[i - 1].mValue).slerp(s, q(k[i].mValue));
    }
  }
  return q(k[n - 1].mValue);
}

// Splits a similarity transform A = s * R (uniform scale, proper rotation); false otherwise.
bool SplitUniformScale(const Eigen::Matrix3d& A, double& s, Eigen::Matrix3d& R) {
  const double det = A.determinant();
  if (!(det > 0)) return false;
  s = std::cbrt(det);
  R = A / s;
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-4;
}

struct Frame {
  const aiNode* node;
  int link;
  Eigen::Affine3d X_LN;  // node frame in its link frame (may scale)
};

// The sorted, distinct key times of a channel's position and rotation keys.
std::vector<double> KeyTimes(const aiNodeAnim* ch) {
  std::vector<double> times;
  for (unsigned k = 0; k < ch->mNumPositionKeys; ++k) times.push_back(ch->mPositionKeys[k].mTime);
  for (unsigned k = 0; k < ch->mNumRotationKeys; ++k) times.push_back(ch->mRotationKeys[k].mTime);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

// An ROI from a mesh's PNG texture: red texels are the region of interest.
RoiSurface TexturedRoi(const TriangleMesh& mesh, const fs::path& tex, LoadContext& ctx,
                       const std::string& file, const std::string& el) {
  RoiSurface roi;
  const Image img = LoadPng(tex, kMaxTextureSide, file, el + ".texture");
  roi.mesh = mesh;
  roi.texture_width = img.width;
  roi.texture_height = img.height;
  roi.texel_mask.assign(size_t(img.width) * img.height, 0);
  // uv v = 0 is the image's bottom row (Collada/OpenGL); mask row j covers
  // v in [j/H, (j+1)/H), i.e. PNG row H-1-j.
  for (int j = 0; j < img.height; ++j) {
    const uint8_t* row = &img.rgba[size_t(img.height - 1 - j) * img.width * 4];
    for (int i = 0; i < img.width; ++i) {
      const uint8_t* px = row + 4 * i;
      const bool red = px[0] > 127 && px[1] < 77 && px[2] < 77;
      roi.texel_mask[size_t(j) * img.width + i] = red ? 1 : 0;
    }
  }
  roi.texel_count = std::count(roi.texel_mask.begin(), roi.texel_mask.end(), uint8_t{1});
  roi.area_m2 = mesh.area_m2();
  roi.texels_per_m = roi.area_m2 > 0 ? std::sqrt(double(roi.texel_count) / roi.area_m2) : 0.0;
  for (const Vec2f& uv : mesh.uvs) {
    if (uv.x() < -1e-4f || uv.x() > 1.0001f || uv.y() < -1e-4f || uv.y() > 1.0001f) {
      ctx.Warn(file + ": " + el + ": uvs outside [0,1] (texture wrapping is not modelled)");
      break;
    }
  }
  if (roi.texel_count == 0) {
    ctx.Warn(file + ": " + el + ": the ROI texture has no red texels");
  }
  return roi;
}

// The World of one compat-mode scene, built by a depth-first walk over its nodes.
class CompatSceneReader {
 public:
  CompatSceneReader(const fs::path& path, LoadContext& ctx, const aiScene* scene)
      : path_(path), file_(path.string()), ctx_(ctx), scene_(scene) {}

  World Read() {
    w_.source = path_;
    w_.name = path_.stem().string();
    w_.links.push_back(NamedLink("world"));
    std::vector<Frame> stack{
        {scene_->mRootNode, 0, SceneToZUp(path_) * ToEigen(scene_->mRootNode->mTransformation)}};
    while (!stack.empty()) {
      Frame f = stack.back();
      stack.pop_back();
      VisitNode(f, stack);
    }
    AddReachable();
    w_.grid.inscribed_radius_m = w_.robot.footprint_radius_m;
    return std::move(w_);
  }

 private:
  struct PlaneMesh {
    int link;
    TriangleMesh mesh;
  };

  double TexelsPerM() const {
    return ctx_.options.texels_per_m > 0 ? ctx_.options.texels_per_m : 100.0;
  }

  void VisitNode(const Frame& f, std::vector<Frame>& stack) {
    const std::string name = f.node->mName.C_Str();
    const std::string el = "node[" + name + "]";
    if (!f.X_LN.matrix().allFinite()) throw InputError(file_, el, "NaN or infinite transform");
    for (unsigned i = 0; i < f.node->mNumMeshes; ++i) AddNodeMesh(f, i, name, el);
    if (name == "Camera_001" || name == "Camera_002") {
      PanoramaAnchor a;
      a.name = name;
      a.link = f.link;
      a.position_in_link = f.X_LN.translation();
      w_.panorama_anchors.push_back(a);
    }
    if (name == "Camera") ReadCamera(name);
    // Children: animated ones start a link with a keyframed joint.
    for (unsigned c = 0; c < f.node->mNumChildren; ++c) {
      const aiNode* child = f.node->mChildren[c];
      const aiNodeAnim* ch = FindChannel(scene_, child->mName.C_Str());
      if (!Moves(ch)) {
        stack.push_back({child, f.link, f.X_LN * ToEigen(child->mTransformation)});
        continue;
      }
      stack.push_back(AddKeyframedChild(f, child, ch));
    }
  }

  void AddNodeMesh(const Frame& f, unsigned i, const std::string& name, const std::string& el) {
    if (f.node->mMeshes[i] >= scene_->mNumMeshes) return;
    const aiMesh* am = scene_->mMeshes[f.node->mMeshes[i]];
    TriangleMesh mesh = ConvertMesh(scene_, am, f.X_LN, path_, ctx_, file_, el);
    if (mesh.indices.empty()) return;
    const std::string mname = name + (f.node->mNumMeshes > 1 ? "/" + std::to_string(i) : "");
    mesh.name = mname;
    if (name == "Plane") {
      planes_.push_back({f.link, std::move(mesh)});
      return;  // the reachable surface is not scene geometry
    }
    if (StartsWithNoCase(name, "target")) {
      RoiSurface roi = Roi(mesh, el);
      roi.name = mname;
      roi.link = f.link;
      w_.rois.push_back(std::move(roi));
    }
    Geometry g;
    g.link = f.link;
    g.mesh = static_cast<int>(w_.meshes.size());
    if (name == "floor") g.role = GeometryRole::kFloor;
    if (name == "FloorProjection") {
      g.role = GeometryRole::kVisualOnly;
      g.collision = false;
    }
    w_.geometries.push_back(g);
    w_.meshes.push_back(std::move(mesh));
  }

  RoiSurface Roi(const TriangleMesh& mesh, const std::string& el) {
    const fs::path tex = mesh.material.texture;
    const std::string ext = Lower(tex.extension().string());
    if (!tex.empty() && ext == ".png" && mesh.uvs.size() == mesh.positions.size()) {
      return TexturedRoi(mesh, tex, ctx_, file_, el);
    }
    const double d = TexelsPerM();
    ctx_.Warn(file_ + ": " + el + ": no PNG texture with uvs; using an automatic atlas at " +
              std::to_string(d) + " texels/m");
    try {
      return BuildRoiAtlas(mesh, d);
    } catch (const std::invalid_argument& e) {
      throw InputError(file_, el, e.what());
    }
  }

  void ReadCamera(const std::string& name) {
    for (unsigned c = 0; c < scene_->mNumCameras; ++c) {
      const aiCamera* cam = scene_->mCameras[c];
      if (cam->mName.C_Str() != name) continue;
      // assimp's Collada importer stores the full xfov in mHorizontalFOV (radians).
      if (cam->mHorizontalFOV > 0 && cam->mHorizontalFOV < 3.14) {
        w_.robot.camera.fov_h_rad = cam->mHorizontalFOV;
      }
      if (cam->mAspect > 0.05 && cam->mAspect < 20) {
        w_.robot.camera.height =
            std::max(1, static_cast<int>(std::lround(w_.robot.camera.width / cam->mAspect)));
      }
    }
  }

  // A link with a keyframed joint (and its articulated object) for an animated child; returns
  // the child's frame in the new link.
  Frame AddKeyframedChild(const Frame& f, const aiNode* child, const aiNodeAnim* ch) {
    const std::string cname = child->mName.C_Str();
    const std::string cel = "node[" + cname + "]";
    double s = 1;
    Eigen::Matrix3d R_P;
    if (!SplitUniformScale(f.X_LN.linear(), s, R_P)) {
      throw InputError(file_, cel,
                       "animated node under a non-uniform or mirroring scale is not supported");
    }
    if (Varies(ch->mScalingKeys, ch->mNumScalingKeys)) {
      throw InputError(file_, cel,
                       "scale animation is not supported (translation and rotation are)");
    }
    // Static parts of the node transform fill channels without keys.
    aiVector3D st, sp;
    aiQuaternion sr;
    child->mTransformation.Decompose(st, sr, sp);
    Vec3 scale(sp.x, sp.y, sp.z);
    if (ch->mNumScalingKeys > 0) {
      const aiVector3D& k = ch->mScalingKeys[0].mValue;
      scale = Vec3(k.x, k.y, k.z);
    }
    const std::vector<double> times = KeyTimes(ch);
    const double t0 = times.front(), t1 = times.back();
    if (!(std::isfinite(t0) && std::isfinite(t1))) throw InputError(file_, cel, "NaN key time");

    Joint joint;
    std::string lname = cname;
    for (int k = 2; link_names_.count(lname); ++k) lname = cname + "_" + std::to_string(k);
    link_names_.insert(lname);
    joint.name = lname;
    joint.type = JointType::kKeyframed;
    joint.parent_link = f.link;
    joint.child_link = static_cast<int>(w_.links.size());
    joint.X_PJ.linear() = R_P;
    joint.X_PJ.translation() = f.X_LN.translation();
    joint.lower = 0.0;
    joint.upper = 1.0;
    const Vec3 static_t(st.x, st.y, st.z);
    const Eigen::Quaterniond static_r(sr.w, sr.x, sr.y, sr.z);
    for (double t : times) {
      Keyframe kf;
      kf.t = t1 > t0 ? (t - t0) / (t1 - t0) : 0.0;
      kf.X_JC.linear() = RotationAt(ch, t, static_r).toRotationMatrix();
      kf.X_JC.translation() = s * PositionAt(ch, t, static_t);
      if (!kf.X_JC.matrix().allFinite()) throw InputError(file_, cel, "NaN or infinite key");
      joint.keyframes.push_back(kf);
    }
    AddKeyframedObject(lname, joint);
    return {child, joint.child_link, Eigen::Affine3d(Eigen::Scaling(s * scale))};
  }

  void AddKeyframedObject(const std::string& lname, const Joint& joint) {
    Link link = NamedLink(lname);
    link.parent_joint = static_cast<int>(w_.joints.size());
    w_.links.push_back(link);
    w_.joints.push_back(joint);
    ArticulatedObject o;
    o.name = lname;
    o.joint = link.parent_joint;
    o.q_closed = 0.0;
    o.q_open = 1.0;
    o.kind = "keyframed";
    w_.objects.push_back(o);
  }

  void AddReachable() {
    if (planes_.empty()) {
      ctx_.Warn(file_ + ": no 'Plane' node; the reachable surface is the default floor area");
      w_.reachable.push_back(DefaultReachable(w_));
      return;
    }
    const std::vector<Iso3> X_WL = LinkPoses(w_, WorldState::Initial(w_));
    AlignedBox3 box;
    for (const PlaneMesh& p : planes_) {
      for (const Vec3f& v : p.mesh.positions) box.extend(X_WL[p.link] * v.cast<double>());
    }
    ReachableSurface r;
    r.name = "Plane";
    r.region = AlignedBox2(box.min().head<2>(), box.max().head<2>());
    r.z_min = r.z_max = box.center().z();
    w_.reachable.push_back(r);
  }

  const fs::path& path_;
  const std::string file_;
  LoadContext& ctx_;
  const aiScene* scene_;
  World w_;
  std::vector<PlaneMesh> planes_;
  std::set<std::string> link_names_{"world"};
};

}  // namespace

World LoadColladaCompat(const fs::path& path, LoadContext& ctx) {
  AddRoot(ctx.allowed_roots, NormalAbsolute(path).parent_path());
  Assimp::Importer importer;
  const aiScene* scene = ReadScene(importer, path, path.string(), "scene");
  World w = CompatSceneReader(path, ctx, scene).Read();
  // A scene with a 'Plane' keeps the original's start; one without gets the default floor and
  // the default start in front of its largest object.
  if (w.reachable.size() == 1 && w.reachable[0].name == "default_floor_area") {
    w.robot.initial_pose = DefaultStart(w);
  }
  return w;
}

World LoadBareMesh(const fs::path& path, LoadContext& ctx) {
  const std::string file = path.string();
  AddRoot(ctx.allowed_roots, NormalAbsolute(path).parent_path());
  World w;
  w.source = path;
  w.name = path.stem().string();
  w.links.push_back(NamedLink("world"));
  for (TriangleMesh& m : ImportMeshFile(path, Eigen::Affine3d::Identity(), ctx, file, "mesh")) {
    Geometry g;
    g.link = 0;
    g.mesh = static_cast<int>(w.meshes.size());
    w.geometries.push_back(g);
    w.meshes.push_back(std::move(m));
  }
  w.reachable.push_back(DefaultReachable(w));
  w.grid.inscribed_radius_m = w.robot.footprint_radius_m;
  w.robot.initial_pose = DefaultStart(w);
  return w;
}

}  // namespace articover::detail
