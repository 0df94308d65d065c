#pragma once
// Helpers for the sim tests: a temporary folder that tiny inline worlds are written to, and an
// assertion on InputError messages.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "articover/core/error.h"
#include "articover/sim/loader.h"

namespace articover::test {

class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("articover_sim_test_" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

  /// Writes `text` to path()/rel (creating folders) and returns the full path.
  std::filesystem::path Write(const std::string& rel, const std::string& text) const {
    const std::filesystem::path p = path_ / rel;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

 private:
  std::filesystem::path path_;
};

/// Runs `f`, expects an InputError whose message contains every string in `parts`, and checks
/// the message is one line.
inline void ExpectInputError(const std::function<void()>& f,
                             const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    for (const std::string& p : parts) {
      EXPECT_NE(msg.find(p), std::string::npos) << "message lacks '" << p << "': " << msg;
    }
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected an InputError, got: " << e.what();
  }
}

/// A URDF document around the given body.
inline std::string Urdf(const std::string& body, const std::string& name = "test_robot") {
  return "<?xml version=\"1.0\"?>\n<robot name=\"" + name + "\">\n" + body + "\n</robot>\n";
}

/// A one-triangle-per-face Collada file: `geometry_xml` lists <geometry> elements, `nodes_xml`
/// the visual scene's nodes; up axis and extra libraries as given.
inline std::string Collada(const std::string& up_axis, const std::string& geometries,
                           const std::string& nodes, const std::string& extra_libraries = "") {
  return "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
         "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
         "<asset><unit name=\"meter\" meter=\"1\"/><up_axis>" +
         up_axis + "</up_axis></asset>\n" + extra_libraries + "<library_geometries>\n" +
         geometries +
         "</library_geometries>\n"
         "<library_visual_scenes><visual_scene id=\"Scene\" name=\"Scene\">\n" +
         nodes +
         "</visual_scene></library_visual_scenes>\n"
         "<scene><instance_visual_scene url=\"#Scene\"/></scene>\n</COLLADA>\n";
}

/// A Collada <geometry> with the given positions (x y z ...) and triangle indices; optional uvs
/// (u v ...) indexed like the positions, and a material symbol.
inline std::string ColladaGeometry(const std::string& id, const std::vector<double>& xyz,
                                   const std::vector<int>& tris, const std::vector<double>& uv = {},
                                   const std::string& material = "") {
  // Appended piecewise: "literal" + std::string&& trips GCC 12's -Wrestrict false positive.
  auto join = [](const auto& v) {
    std::string s;
    for (const auto& x : v) {
      if (!s.empty()) s += ' ';
      s += std::to_string(x);
    }
    return s;
  };
  std::string g = "<geometry id=\"" + id + "\" name=\"" + id + "\"><mesh>\n";
  g += "<source id=\"" + id + "-pos\"><float_array id=\"" + id + "-pos-array\" count=\"" +
       std::to_string(xyz.size()) + "\">" + join(xyz) +
       "</float_array><technique_common><accessor source=\"#" + id + "-pos-array\" count=\"" +
       std::to_string(xyz.size() / 3) +
       "\" stride=\"3\"><param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
       "<param name=\"Z\" type=\"float\"/></accessor></technique_common></source>\n";
  if (!uv.empty()) {
    g += "<source id=\"" + id + "-uv\"><float_array id=\"" + id + "-uv-array\" count=\"" +
         std::to_string(uv.size()) + "\">" + join(uv) +
         "</float_array><technique_common><accessor source=\"#" + id + "-uv-array\" count=\"" +
         std::to_string(uv.size() / 2) +
         "\" stride=\"2\"><param name=\"S\" type=\"float\"/><param name=\"T\" type=\"float\"/>"
         "</accessor></technique_common></source>\n";
  }
  g += "<vertices id=\"" + id + "-vtx\"><input semantic=\"POSITION\" source=\"#" + id +
       "-pos\"/></vertices>\n";
  g += "<triangles count=\"" + std::to_string(tris.size() / 3) + "\"" +
       (material.empty() ? "" : " material=\"" + material + "\"") +
       "><input semantic=\"VERTEX\" source=\"#" + id + "-vtx\" offset=\"0\"/>";
  std::string p;
  if (!uv.empty()) {
    g += "<input semantic=\"TEXCOORD\" source=\"#" + id + "-uv\" offset=\"1\" set=\"0\"/>";
    for (int i : tris) {
      if (!p.empty()) p += ' ';
      p += std::to_string(i);
      p += ' ';
      p += std::to_string(i);
    }
  } else {
    p = join(tris);
  }
  g += "<p>";
  g += p;
  g += "</p></triangles>\n</mesh></geometry>\n";
  return g;
}

/// Deterministic mutations of a valid input (byte flips, deletions, duplications, hostile
/// tokens): loading each must either succeed or throw InputError, never crash or throw anything
/// else. Returns how many mutants loaded.
inline int LoadMutants(const TempDir& dir, const std::string& name, const std::string& text,
                       int count, unsigned seed, const LoadOptions& options = {}) {
  std::mt19937 rng(seed);
  const std::vector<std::string> tokens = {
      "nan", "inf", "-1", "0", "1e308", "-1e308", "\"", "<",   ">",          "/>",
      "[",   "]",   "{",  "}", ":",     "\n",     " ",  "../", "package://", "999999999999",
      "-0",  "\t- "};
  int loaded = 0;
  for (int i = 0; i < count; ++i) {
    std::string m = text;
    const int edits = 1 + static_cast<int>(rng() % 3);
    for (int e = 0; e < edits && !m.empty(); ++e) {
      const size_t pos = rng() % m.size();
      const size_t len = 1 + rng() % std::min<size_t>(16, m.size() - pos);
      switch (rng() % 4) {
        case 0:
          m[pos] = static_cast<char>(rng() % 256);
          break;
        case 1:
          m.erase(pos, len);
          break;
        case 2:
          m.insert(pos, m.substr(pos, len));
          break;
        default:
          m.insert(pos, tokens[rng() % tokens.size()]);
      }
    }
    const auto path = dir.Write(name, m);
    try {
      LoadWorld(path, options);
      ++loaded;
    } catch (const InputError& err) {
      const std::string msg = err.what();
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    } catch (const std::exception& err) {
      ADD_FAILURE() << "mutant " << i << " threw a non-InputError: " << err.what() << "\n" << m;
    }
  }
  return loaded;
}

}  // namespace articover::test
