// Offline ESSL 3.20 validation of every shader stage in shaders/, assembled exactly as
// gpu::gl::Program assembles it (includes resolved, #line added) with NO defines: a shader that
// needs a define carries a default under #ifndef (shaders/README.md).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "shader_files.h"

namespace articover::test {
namespace {

struct CmdResult {
  int status;
  std::string output;
};

CmdResult RunCommand(const std::string& cmd) {
  CmdResult r{-1, ""};
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  std::array<char, 512> buf;
  while (fgets(buf.data(), int(buf.size()), p)) r.output += buf.data();
  r.status = pclose(p);
  return r;
}

TEST(Shaders, GlslangValidatorIsInstalled) {
  const std::string tool = ARTICOVER_GLSLANG_VALIDATOR;
  ASSERT_FALSE(tool.empty() || tool.find("NOTFOUND") != std::string::npos)
      << "glslangValidator not found at configure time (apt-get install glslang-tools)";
  EXPECT_EQ(RunCommand("'" + tool + "' --version").status, 0);
}

TEST(Shaders, EveryStageValidatesAsEssl320) {
  const std::string tool = ARTICOVER_GLSLANG_VALIDATOR;
  ASSERT_FALSE(tool.empty() || tool.find("NOTFOUND") != std::string::npos);
  const ShaderFiles& files = LoadShaderFiles();
  const auto dir =
      std::filesystem::temp_directory_path() / ("articover_glslang_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> paths;
  for (const std::string& name : files.stages()) {
    SCOPED_TRACE(name);
    std::string text;
    try {
      text = gpu::gl::AssembleShader(name, "", files.table);
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
      continue;
    }
    ASSERT_EQ(text.rfind("#version 320 es", 0), 0u) << name << " must start with #version 320 es";
    // Keep the file name: glslangValidator takes the stage from the extension.
    const auto path = dir / name;
    std::ofstream(path) << text;
    paths.push_back(path);
  }
  // One validator process for all files (each is its own compilation unit; fast), and only if
  // that fails one per file, so that each failure names its shader.
  std::string all;
  for (const auto& p : paths) all += " '" + p.string() + "'";
  if (!paths.empty() && RunCommand("'" + tool + "'" + all).status != 0) {
    for (const auto& p : paths) {
      const std::string stage = p.extension().string().substr(1);
      CmdResult r = RunCommand("'" + tool + "' -S " + stage + " '" + p.string() + "'");
      EXPECT_EQ(r.status, 0) << p.filename() << " fails ESSL 3.20 validation:\n" << r.output;
    }
  }
  const int checked = int(paths.size());
  std::filesystem::remove_all(dir);
  std::printf("validated %d shader stages\n", checked);
  EXPECT_GT(checked, 0);
}

TEST(Shaders, BrokenShaderIsRejected) {
  // The validator must be able to fail: an implicit int -> float conversion is not ESSL.
  const std::string tool = ARTICOVER_GLSLANG_VALIDATOR;
  const auto path = std::filesystem::temp_directory_path() /
                    ("articover_broken_" + std::to_string(::getpid()) + ".frag");
  std::ofstream(path) << "#version 320 es\nprecision highp float;\nout vec4 o;\n"
                         "void main() { float x = 1; o = vec4(x); }\n";
  CmdResult r = RunCommand("'" + tool + "' -S frag '" + path.string() + "'");
  std::filesystem::remove(path);
  EXPECT_NE(r.status, 0) << r.output;
}

}  // namespace
}  // namespace articover::test
