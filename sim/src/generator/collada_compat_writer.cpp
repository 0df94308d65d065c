// The cupboard world as a Collada 1.4.1 scene in the original implementation's conventions
// (worlds/compat_cupboard/README.md): the ROI quads textured with target.png, the floor, the
// reachable plane, the carcass, the door with its animated slide, the robot camera and the two
// panorama cameras at the opening's edges.
#include <zlib.h>

#include <array>
#include <sstream>

#include "articover/core/error.h"
#include "canonical.h"
#include "format.h"

namespace articover::gen {
namespace {

struct Mesh {
  std::vector<V3> P, N;
  std::vector<std::array<double, 2>> uv;
  std::vector<int> idx;
};

void PutU32(std::string& s, uint32_t v) {
  for (int sh = 24; sh >= 0; sh -= 8) s.push_back(char((v >> sh) & 0xFF));
}

void PngChunk(std::string& png, const char* tag, const std::string& data) {
  PutU32(png, uint32_t(data.size()));
  const std::string body = std::string(tag, 4) + data;
  png += body;
  PutU32(png, uint32_t(crc32(0L, reinterpret_cast<const Bytef*>(body.data()), uInt(body.size()))));
}

// 128 x 64 RGB: u in [0, .5] is the shelf quad, [.5, 1] the bottom quad; a 2-texel black margin
// around each half. Deflate at level 9, as the shipped file was written.
std::string TargetPng() {
  const int TW = 128, TH = 64;
  std::string raw;
  for (int y = 0; y < TH; ++y) {
    raw.push_back('\0');  // filter: none
    for (int x = 0; x < TW; ++x) {
      const int half = x % (TW / 2);
      const bool inside = 2 <= half && half < TW / 2 - 2 && 2 <= y && y < TH - 2;
      raw += inside ? std::string("\xff\0\0", 3) : std::string(3, '\0');
    }
  }
  uLongf n = compressBound(uLong(raw.size()));
  std::string z(n, '\0');
  ARTICOVER_CHECK(compress2(reinterpret_cast<Bytef*>(z.data()), &n,
                            reinterpret_cast<const Bytef*>(raw.data()), uLong(raw.size()),
                            9) == Z_OK);
  z.resize(n);
  std::string ihdr;
  PutU32(ihdr, TW);
  PutU32(ihdr, TH);
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);  // 8 bit, RGB, deflate, no filter, no interlace
  std::string png = "\x89PNG\r\n\x1a\n";
  PngChunk(png, "IHDR", ihdr);
  PngChunk(png, "IDAT", z);
  PngChunk(png, "IEND", "");
  return png;
}

V3 Add(const V3& a, const V3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }

// 12 triangles per box (outward, counter-clockwise), offset by `offset`.
void AddBox(Mesh& m, const V3& lo, const V3& hi) {
  const double x0 = lo[0], y0 = lo[1], z0 = lo[2], x1 = hi[0], y1 = hi[1], z1 = hi[2];
  const std::array<std::array<V3, 5>, 6> quads = {{
      {{{x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}, {x0, y1, z0}, {-1, 0, 0}}},
      {{{x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1}, {1, 0, 0}}},
      {{{x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}, {0, -1, 0}}},
      {{{x0, y1, z0}, {x0, y1, z1}, {x1, y1, z1}, {x1, y1, z0}, {0, 1, 0}}},
      {{{x0, y0, z0}, {x0, y1, z0}, {x1, y1, z0}, {x1, y0, z0}, {0, 0, -1}}},
      {{{x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}, {0, 0, 1}}},
  }};
  for (const auto& q : quads) {
    const int base = int(m.P.size());
    for (int k = 0; k < 4; ++k) {
      m.P.push_back(q[size_t(k)]);
      m.N.push_back(q[4]);
    }
    for (int d : {0, 1, 2, 0, 2, 3}) m.idx.push_back(base + d);
  }
}

// The boxes of a link (all axis aligned in it), moved by offset.
Mesh LinkMesh(const Model& m, const std::string& link, const V3& offset) {
  Mesh out;
  for (const auto& s : m.L(link).shapes) {
    ARTICOVER_CHECK(s.box);
    const V3 h = {s.size[0] * 0.5, s.size[1] * 0.5, s.size[2] * 0.5};
    const V3 lo = {s.center[0] - h[0], s.center[1] - h[1], s.center[2] - h[2]};
    const V3 hi = {s.center[0] + h[0], s.center[1] + h[1], s.center[2] + h[2]};
    AddBox(out, Add(lo, offset), Add(hi, offset));
  }
  return out;
}

std::string Join(const std::vector<V3>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) {
    if (i) s += ' ';
    s += Fv(v[i]);
  }
  return s;
}

// One <source> with its accessor; count: elements, stride: values per element.
void Source(std::ostringstream& o, const std::string& indent, const std::string& id,
            const std::string& values, size_t count, size_t stride, const char* params,
            const char* array = "float_array") {
  o << indent << "<source id=\"" << id << "\"><" << array << " id=\"" << id << "-array\" count=\""
    << count * stride << "\">" << values << "</" << array << ">\n"
    << indent << "  <technique_common><accessor source=\"#" << id << "-array\" count=\"" << count
    << "\" stride=\"" << stride << "\">" << params << "</accessor></technique_common></source>\n";
}

constexpr const char* kXyz =
    "<param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/><param name=\"Z\" "
    "type=\"float\"/>";

constexpr const char* kAuthoringTool = "articover generate";

void Geometry(std::ostringstream& o, const std::string& gid, const Mesh& m,
              const std::string& material) {
  o << "    <geometry id=\"" << gid << "-mesh\" name=\"" << gid << "\">\n      <mesh>\n";
  const std::string in = "        ";
  Source(o, in, gid + "-positions", Join(m.P), m.P.size(), 3, kXyz);
  Source(o, in, gid + "-normals", Join(m.N), m.N.size(), 3, kXyz);
  const bool uv = !m.uv.empty();
  if (uv) {
    std::string t;
    for (size_t i = 0; i < m.uv.size(); ++i) {
      if (i) t += ' ';
      t += Fmt(m.uv[i][0]) + ' ' + Fmt(m.uv[i][1]);
    }
    Source(o, in, gid + "-map", t, m.uv.size(), 2,
           "<param name=\"S\" type=\"float\"/><param name=\"T\" type=\"float\"/>");
  }
  o << "        <vertices id=\"" << gid << "-vertices\"><input semantic=\"POSITION\" source=\"#"
    << gid << "-positions\"/></vertices>\n"
    << "        <triangles material=\"" << material << "\" count=\"" << m.idx.size() / 3 << "\">\n"
    << "          <input semantic=\"VERTEX\" source=\"#" << gid << "-vertices\" offset=\"0\"/>\n"
    << "          <input semantic=\"NORMAL\" source=\"#" << gid << "-normals\" offset=\"1\"/>\n";
  if (uv) {
    o << "          <input semantic=\"TEXCOORD\" source=\"#" << gid
      << "-map\" offset=\"2\" set=\"0\"/>\n";
  }
  o << "          <p>";
  for (size_t i = 0; i < m.idx.size(); ++i) {
    const std::string v = std::to_string(m.idx[i]);
    o << (i ? " " : "") << v << " " << v << (uv ? " " + v : "");
  }
  o << "</p>\n        </triangles>\n      </mesh>\n    </geometry>\n";
}

// The ROI quads (in the world) textured with the two halves of target.png.
Mesh TargetMesh(const Model& cup, const V3& offset) {
  Mesh t;
  for (size_t k = 0; k < cup.rois.size(); ++k) {
    const Roi& r = cup.rois[k];
    const V3 c = Add(r.center, offset);
    const double hx = r.size[0] / 2, hy = r.size[1] / 2;
    const int base = int(t.P.size());
    t.P.push_back({c[0] - hx, c[1] - hy, c[2]});
    t.P.push_back({c[0] + hx, c[1] - hy, c[2]});
    t.P.push_back({c[0] + hx, c[1] + hy, c[2]});
    t.P.push_back({c[0] - hx, c[1] + hy, c[2]});
    const double u0 = 0.5 * double(k), u1 = 0.5 * double(k) + 0.5;
    t.uv.insert(t.uv.end(), {{u0, 0.0}, {u1, 0.0}, {u1, 1.0}, {u0, 1.0}});
    for (int i = 0; i < 4; ++i) t.N.push_back({0.0, 0.0, 1.0});
    for (int d : {0, 1, 2, 0, 2, 3}) t.idx.push_back(base + d);
  }
  return t;
}

void Geometries(std::ostringstream& o, const Model& cup, const V3& cab_offset, double h) {
  o << "  <library_geometries>\n";
  Geometry(o, "target", TargetMesh(cup, cab_offset), "roi-material");
  Mesh floor;
  AddBox(floor, {-1.8, -1.8, -0.02}, {1.8, 1.8, 0.0});
  Geometry(o, "floor", floor, "floor-material");
  Mesh plane;
  plane.P = {{-1.8, -1.8, h}, {1.8, -1.8, h}, {1.8, 1.8, h}, {-1.8, 1.8, h}};
  plane.N.assign(4, {0.0, 0.0, 1.0});
  plane.idx = {0, 1, 2, 0, 2, 3};
  Geometry(o, "Plane", plane, "plane-material");
  Geometry(o, "cupboard", LinkMesh(cup, "cupboard", cab_offset), "carcass-material");
  Geometry(o, "door", LinkMesh(cup, "sliding_door", {}), "front-material");  // door node frame
  o << "  </library_geometries>\n";
}

std::string Inst(const std::string& gid, const std::string& mat, const std::string& extra = "") {
  return "<instance_geometry url=\"#" + gid + "-mesh\" name=\"" + gid +
         "\"><bind_material><technique_common><instance_material symbol=\"" + mat +
         "\" target=\"#" + mat + "\">" + extra +
         "</instance_material></technique_common></bind_material></instance_geometry>";
}

std::string Node(const std::string& id, const std::string& body) {
  return "      <node id=\"" + id + "\" name=\"" + id + "\" type=\"NODE\">" + body + "</node>\n";
}

void Nodes(std::ostringstream& o, const Model& cup, const V3& cab_offset, double h, double D) {
  const std::string pano = "<instance_camera url=\"#pano-camera\"/>";
  o << Node("floor", Inst("floor", "floor-material"))
    << Node("Plane", Inst("Plane", "plane-material"))
    << Node("cupboard", Inst("cupboard", "carcass-material"));
  const double W = 0.8, xl = -W / 2 + T, az = 0.75;
  const double ay = -(GAP + T) - 0.01 - D / 2;
  o << "      <node id=\"door\" name=\"door\" type=\"NODE\"><translate sid=\"location\">"
    << Fv(cab_offset) << "</translate>" << Inst("door", "front-material")
    << "\n        <node id=\"Camera_002\" name=\"Camera_002\" type=\"NODE\"><translate "
       "sid=\"location\">"
    << Fv(V3{xl + GAP, -(GAP + T) - 0.01, az}) << "</translate>" << pano
    << "</node>\n      </node>\n";
  o << Node("Camera_001",
            "<translate sid=\"location\">" + Fv(V3{xl, ay, az}) + "</translate>" + pano);
  o << Node("target", Inst("target", "roi-material",
                           "<bind_vertex_input semantic=\"UVMap\" input_semantic=\"TEXCOORD\" "
                           "input_set=\"0\"/>"));
  // the robot camera at the initial pose, looking along +y (Collada cameras look down -Z)
  o << Node("Camera", "<translate sid=\"location\">" + Fv(V3{cup.start_x, cup.start_y, h}) +
                          "</translate><rotate sid=\"rotationX\">1 0 0 90</rotate>"
                          "<instance_camera url=\"#Camera-camera\"/>");
}

void Animation(std::ostringstream& o, const V3& cab_offset, double travel) {
  const std::vector<double> times = {0.0, 0.25, 0.5, 0.75, 1.0};
  std::vector<V3> keys;
  for (double t : times) keys.push_back(Add(cab_offset, {travel * t, 0.0, 0.0}));
  const std::string in = "      ", id = "door_location";
  o << "  <library_animations>\n    <animation id=\"" << id << "\" name=\"door\">\n";
  Source(o, in, id + "-input", Fv(times), times.size(), 1, "<param name=\"TIME\" type=\"float\"/>");
  Source(o, in, id + "-output", Join(keys), keys.size(), 3, kXyz);
  Source(o, in, id + "-interpolation", "LINEAR LINEAR LINEAR LINEAR LINEAR", times.size(), 1,
         "<param name=\"INTERPOLATION\" type=\"name\"/>", "Name_array");
  o << in << "<sampler id=\"" << id << "-sampler\"><input semantic=\"INPUT\" source=\"#" << id
    << "-input\"/><input semantic=\"OUTPUT\" source=\"#" << id
    << "-output\"/><input semantic=\"INTERPOLATION\" source=\"#" << id
    << "-interpolation\"/></sampler>\n"
    << in << "<channel source=\"#" << id << "-sampler\" target=\"door/location\"/>\n"
    << "    </animation>\n  </library_animations>\n";
}

std::string Camera(const std::string& id, const std::string& name, const std::string& xfov,
                   const std::string& aspect, const std::string& znear, const std::string& zfar) {
  return "    <camera id=\"" + id + "\" name=\"" + name +
         "\"><optics><technique_common><perspective><xfov sid=\"xfov\">" + xfov +
         "</xfov><aspect_ratio>" + aspect + "</aspect_ratio><znear sid=\"znear\">" + znear +
         "</znear><zfar sid=\"zfar\">" + zfar +
         "</zfar></perspective></technique_common></optics></camera>\n";
}

void Head(std::ostringstream& o, const std::string& header) {
  o << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<!-- " << header
    << ": the cupboard world in the original\n     implementation's Collada conventions (see "
       "README.md next to this file). -->\n"
    << "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
    << "  <asset><contributor><authoring_tool>" << kAuthoringTool
    << "</authoring_tool></contributor><created>2026-01-01T00:00:00</created>"
       "<modified>2026-01-01T00:00:00</modified><unit name=\"meter\" meter=\"1\"/>"
       "<up_axis>Z_UP</up_axis></asset>\n"
    << "  <library_cameras>\n"
    << Camera("Camera-camera", "Camera", "58", "1.333333", "0.05", "4")
    << Camera("pano-camera", "pano", "90", "1", "0.01", "10") << "  </library_cameras>\n"
    << "  <library_images>\n    <image id=\"target_png\" name=\"target_png\"><init_from>"
       "target.png</init_from></image>\n  </library_images>\n";
}

void Effects(std::ostringstream& o) {
  auto color = [](const std::string& c) {
    const auto& v = Colors().at(c);
    return "<color>" + Fv(std::vector<double>(v.begin(), v.end())) + "</color>";
  };
  const std::vector<std::pair<std::string, std::string>> effects = {
      {"carcass", color("carcass")},
      {"front", color("front")},
      {"floor", color("floor")},
      {"plane", "<color>0.2 0.8 0.3 1</color>"},
      {"roi", "<texture texture=\"roi-sampler\" texcoord=\"UVMap\"/>"}};
  o << "  <library_effects>\n";
  for (const auto& [name, diffuse] : effects) {
    o << "    <effect id=\"" << name << "-effect\"><profile_COMMON>\n";
    if (name == "roi") {
      o << "      <newparam sid=\"roi-surface\"><surface type=\"2D\"><init_from>target_png"
           "</init_from></surface></newparam>\n"
        << "      <newparam sid=\"roi-sampler\"><sampler2D><source>roi-surface</source>"
           "</sampler2D></newparam>\n";
    }
    o << "      <technique sid=\"common\"><lambert><diffuse>" << diffuse
      << "</diffuse></lambert></technique></profile_COMMON></effect>\n";
  }
  o << "  </library_effects>\n  <library_materials>\n";
  for (const auto& [name, diffuse] : effects) {
    o << "    <material id=\"" << name << "-material\" name=\"" << name
      << "\"><instance_effect url=\"#" << name << "-effect\"/></material>\n";
  }
  o << "  </library_materials>\n";
}

}  // namespace

std::vector<WorldFile> WriteCompatCupboard(const Model& cup, const std::string& header) {
  const double D = 0.4;
  const V3 cab_offset = {0.0, -D / 2, 0.0};  // the cupboard link's origin in the world
  ARTICOVER_CHECK(cup.reachable.size() == 1 && cup.reachable[0].height);
  const double h = *cup.reachable[0].height;
  std::ostringstream o;
  Head(o, header);
  Effects(o);
  Geometries(o, cup, cab_offset, h);
  Animation(o, cab_offset, cup.J("sliding_door_slide").upper);
  o << "  <library_visual_scenes>\n    <visual_scene id=\"Scene\" name=\"Scene\">\n";
  Nodes(o, cup, cab_offset, h, D);
  o << "    </visual_scene>\n  </library_visual_scenes>\n"
    << "  <scene><instance_visual_scene url=\"#Scene\"/></scene>\n</COLLADA>\n";
  return {{"cupboard.dae", o.str()}, {"target.png", TargetPng()}};
}

}  // namespace articover::gen
