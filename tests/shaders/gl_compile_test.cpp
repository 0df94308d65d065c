// Every shader stage in shaders/ compiled by the real driver (llvmpipe in CI), and every
// program the naming convention pairs linked: foo.vert + foo.frag (+ foo.geom when present),
// or a stage that names its partners on a line `// link-with: a.vert b.geom` (shaders/README.md).
#include <gtest/gtest.h>

#include <set>
#include <sstream>

#include "articover/gpu/context.h"
#include "shader_files.h"

namespace articover::test {
namespace {

std::string Base(const std::string& n) { return n.substr(0, n.rfind('.')); }
std::string Ext(const std::string& n) { return n.substr(n.rfind('.')); }

std::vector<std::string> LinkWith(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto k = line.find("// link-with:");
    if (k == std::string::npos) continue;
    std::istringstream names(line.substr(k + 13));
    std::string n;
    while (names >> n) out.push_back(n);
  }
  return out;
}

TEST(ShadersGl, EveryStageCompiles) {
  auto ctx = gpu::GlContext::Create();
  std::printf("renderer: %s\n", ctx->caps().renderer.c_str());
  const ShaderFiles& files = LoadShaderFiles();
  int compiled = 0;
  for (const std::string& name : files.stages()) {
    SCOPED_TRACE(name);
    try {
      gpu::gl::CompileOnly(name, files.table.at(name), "", &files.table);
      ++compiled;
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
    }
  }
  std::printf("compiled %d shader stages\n", compiled);
}

TEST(ShadersGl, PairedProgramsLink) {
  auto ctx = gpu::GlContext::Create();
  const ShaderFiles& files = LoadShaderFiles();
  std::set<std::vector<std::string>> programs;
  for (const std::string& name : files.stages()) {
    std::vector<std::string> p;
    const std::string ext = Ext(name);
    if (ext == ".comp") {
      p = {name};
    } else if (ext == ".frag" && files.Has(Base(name) + ".vert")) {
      p = {Base(name) + ".vert", name};
      if (files.Has(Base(name) + ".geom")) p.push_back(Base(name) + ".geom");
    }
    std::vector<std::string> extra = LinkWith(std::string(files.table.at(name)));
    if (!extra.empty()) {
      p = {name};
      for (const auto& e : extra) {
        EXPECT_TRUE(files.Has(e)) << name << ": link-with names a missing shader " << e;
        if (files.Has(e)) p.push_back(e);
      }
    }
    if (p.empty()) continue;
    std::sort(p.begin(), p.end());
    programs.insert(p);
  }
  int linked = 0;
  for (const auto& p : programs) {
    std::string label;
    for (const auto& s : p) label += s + " ";
    SCOPED_TRACE(label);
    try {
      gpu::gl::ProgramOptions o;
      o.table = &files.table;
      gpu::gl::Program prog = gpu::gl::Program::Build(p, o);
      EXPECT_TRUE(prog);
      ++linked;
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
    }
  }
  std::printf("linked %d programs\n", linked);
  EXPECT_GT(linked, 0);
}

}  // namespace
}  // namespace articover::test
