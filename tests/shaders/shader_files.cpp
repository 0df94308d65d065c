#include "shader_files.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace articover::test {

std::vector<std::string> ShaderFiles::stages() const {
  std::vector<std::string> out;
  for (const auto& n : names) {
    if (n.size() < 5 || n.substr(n.size() - 5) != ".glsl") out.push_back(n);
  }
  return out;
}

const ShaderFiles& LoadShaderFiles() {
  static const ShaderFiles files = [] {
    ShaderFiles f;
    const std::filesystem::path dir = std::filesystem::path(ARTICOVER_SOURCE_DIR) / "shaders";
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      const std::string ext = e.path().extension().string();
      if (ext == ".glsl" || ext == ".vert" || ext == ".frag" || ext == ".geom" || ext == ".comp") {
        f.names.push_back(e.path().filename().string());
      }
    }
    std::sort(f.names.begin(), f.names.end());
    f.contents.reserve(f.names.size());  // views below must stay valid
    for (const auto& n : f.names) {
      std::ifstream in(dir / n, std::ios::binary);
      std::ostringstream ss;
      ss << in.rdbuf();
      f.contents.push_back(ss.str());
    }
    for (size_t i = 0; i < f.names.size(); ++i) f.table[f.names[i]] = f.contents[i];
    return f;
  }();
  if (files.stages().empty()) ADD_FAILURE() << "no shaders found in " << ARTICOVER_SOURCE_DIR;
  return files;
}

}  // namespace articover::test
