#pragma once
// The shaders/ directory read from disk at test time, as a gpu::gl::ShaderTable.
#include <string>
#include <vector>

#include "gl/gl.h"

namespace articover::test {

struct ShaderFiles {
  std::vector<std::string> names;           // every file, sorted
  std::vector<std::string> contents;        // same order
  gpu::gl::ShaderTable table;               // views into `contents`
  std::vector<std::string> stages() const;  // names that are not *.glsl includes
  bool Has(const std::string& name) const { return table.count(name) > 0; }
};

/// Reads ARTICOVER_SOURCE_DIR/shaders. Fails the calling test (ADD_FAILURE) when empty.
const ShaderFiles& LoadShaderFiles();

}  // namespace articover::test
