#pragma once
// Internal GL utilities of articover_gpu (never include from a public header).
//
//   gl::Check("gpu/costmap/jfa")       glGetError after a pass; throws EnvironmentError
//                                      "GL error GL_INVALID_OPERATION after gpu/costmap/jfa".
//                                      A no-op unless ARTICOVER_GL_CHECKS is defined (it is in
//                                      our builds); gl::CheckAlways checks regardless.
//   gl::Texture, Framebuffer, Buffer, VertexArray, Query, Renderbuffer, TransformFeedback
//                                      move-only RAII owners of one GL name each: X::Create()
//                                      generates the name, id() returns it, the destructor
//                                      deletes it. A few creators also allocate storage:
//                                      Texture::Create2D(GL_R32UI, w, h) (immutable storage,
//                                      GL_NEAREST, clamp to edge), Buffer::Create(target, bytes,
//                                      data, usage), Renderbuffer::Create(format, w, h),
//                                      Framebuffer::AttachColor/AttachDepth + CheckComplete.
//   gl::Program::Build({"jfa.vert", "jfa.frag"}, "#define STEP 4\n")
//                                      builds from the embedded shaders/ table. The stage comes
//                                      from the extension (.vert .frag .geom .comp). Lines
//                                      `#include "name.glsl"` are replaced by that table entry
//                                      (recursively; each file at most once per shader).
//                                      `defines` is inserted right after the `#version` line.
//                                      Compile/link failures throw EnvironmentError with the
//                                      FILE NAME and the driver's info log (one line). #line
//                                      directives keep line numbers right: source string 0 is
//                                      the file itself, 1.. the includes (legend in the error).
//   Program::Build(files, ProgramOptions{.defines=..., .xfb_varyings={"v_cell"}})
//                                      also sets transform-feedback varyings before linking.
//   program.Use(); program.Uniform("u_model") (cached location, -1 if absent);
//   program.Set("u_model", Eigen::Matrix4f) / Set(name, int|unsigned|float|Vector2f|3f|4f).
//   gl::AssembleShader(file, defines[, table]) gives the exact text Program compiles (used by
//                                      the glslangValidator test); Program::FromSources compiles
//                                      text given directly (tests of error reporting);
//                                      gl::CompileOnly compiles one stage without linking.
//   gl::GpuTimer t; t.Begin(); ...; double ms = t.EndMs();
//                                      GL_EXT_disjoint_timer_query when available (and not
//                                      disabled by ARTICOVER_GL_DISABLE=timer), else glFinish +
//                                      steady_clock. EndMs blocks. Timers must not nest.
// All calls need a current GlContext on the calling thread. The context has no surface, so the
// default framebuffer is incomplete: bind a complete FBO before ANY draw call (transform
// feedback with GL_RASTERIZER_DISCARD included), else GL_INVALID_FRAMEBUFFER_OPERATION.
#include <GLES3/gl32.h>

#include <Eigen/Core>
#include <chrono>
#include <map>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

namespace articover::gpu::gl {

/// name -> source (the EmbeddedShaders() table, or a table built from files in tests).
using ShaderTable = std::map<std::string, std::string_view>;

/// "GL_INVALID_OPERATION" etc.
const char* ErrorName(GLenum error);
/// Drains glGetError; throws EnvironmentError("GL error <NAME> after <pass>") if any was set.
void CheckAlways(const char* pass);
/// CheckAlways when ARTICOVER_GL_CHECKS is defined, else nothing.
inline void Check(const char* pass) {
#ifdef ARTICOVER_GL_CHECKS
  CheckAlways(pass);
#else
  (void)pass;
#endif
}

// ---- RAII names ------------------------------------------------------------------------------

/// Owner of one GL name; Traits has static Gen() -> GLuint and Delete(GLuint).
template <class Traits>
class Object {
 public:
  Object() = default;
  explicit Object(GLuint id) : id_(id) {}
  ~Object() { reset(); }
  Object(const Object&) = delete;
  Object& operator=(const Object&) = delete;
  Object(Object&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
  Object& operator=(Object&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, 0);
    }
    return *this;
  }
  GLuint id() const { return id_; }
  explicit operator bool() const { return id_ != 0; }
  void reset() {
    if (id_ != 0) Traits::Delete(id_);
    id_ = 0;
  }
  GLuint release() { return std::exchange(id_, 0); }

 protected:
  GLuint id_ = 0;
};

namespace traits {
struct Texture {
  static GLuint Gen();
  static void Delete(GLuint id);
};
struct Framebuffer {
  static GLuint Gen();
  static void Delete(GLuint id);
};
struct Buffer {
  static GLuint Gen();
  static void Delete(GLuint id);
};
struct VertexArray {
  static GLuint Gen();
  static void Delete(GLuint id);
};
struct Query {
  static GLuint Gen();
  static void Delete(GLuint id);
};
struct Renderbuffer {
  static GLuint Gen();
  static void Delete(GLuint id);
};
struct TransformFeedback {
  static GLuint Gen();
  static void Delete(GLuint id);
};
struct Program {
  static void Delete(GLuint id);
};
}  // namespace traits

class Texture : public Object<traits::Texture> {
 public:
  using Object::Object;
  static Texture Create();
  /// glTexStorage2D(levels) of GL_TEXTURE_2D, GL_NEAREST filtering (or `filter`), clamp to edge.
  /// Leaves the texture bound to GL_TEXTURE_2D on the active unit.
  static Texture Create2D(GLenum internal_format, GLsizei width, GLsizei height,
                          GLenum filter = GL_NEAREST, GLsizei levels = 1);
};

class Renderbuffer : public Object<traits::Renderbuffer> {
 public:
  using Object::Object;
  static Renderbuffer Create();
  /// glRenderbufferStorage (e.g. GL_DEPTH_COMPONENT24, GL_RGBA8).
  static Renderbuffer Create(GLenum internal_format, GLsizei width, GLsizei height);
};

class Framebuffer : public Object<traits::Framebuffer> {
 public:
  using Object::Object;
  static Framebuffer Create();
  /// Binds this framebuffer to GL_FRAMEBUFFER and attaches; leaves it bound.
  void AttachColor(const Texture& texture, int index = 0, int level = 0);
  void AttachColor(const Renderbuffer& rb, int index = 0);
  void AttachDepth(const Renderbuffer& rb);
  void AttachDepth(const Texture& texture);
  /// Binds it; throws EnvironmentError naming `what` and the status if incomplete.
  void CheckComplete(const char* what) const;
};

class Buffer : public Object<traits::Buffer> {
 public:
  using Object::Object;
  static Buffer Create();
  /// glBufferData on `target`; leaves the buffer bound to `target`.
  static Buffer Create(GLenum target, GLsizeiptr bytes, const void* data,
                       GLenum usage = GL_STATIC_DRAW);
};

class VertexArray : public Object<traits::VertexArray> {
 public:
  using Object::Object;
  static VertexArray Create();
};

class Query : public Object<traits::Query> {
 public:
  using Object::Object;
  static Query Create();
};

class TransformFeedback : public Object<traits::TransformFeedback> {
 public:
  using Object::Object;
  static TransformFeedback Create();
};

// ---- Shaders and programs ----------------------------------------------------------------

/// GL_VERTEX_SHADER etc. from ".vert .frag .geom .comp"; throws EnvironmentError otherwise.
GLenum StageFromFileName(std::string_view file);

/// The exact text Program::Build compiles for `file`: includes resolved from `table`, `defines`
/// inserted after the #version line, #line directives added. Throws EnvironmentError when the
/// file or an include is missing from the table or the #version line is not first.
std::string AssembleShader(const std::string& file, const std::string& defines,
                           const ShaderTable& table);
std::string AssembleShader(const std::string& file, const std::string& defines = "");
/// The same for source text not in the table (`name` is used in messages).
std::string AssembleSource(const std::string& name, std::string_view text,
                           const std::string& defines, const ShaderTable& table);

struct ProgramOptions {
  std::string defines;                    // e.g. "#define STEP 4\n" (newline added if missing)
  std::vector<std::string> xfb_varyings;  // glTransformFeedbackVaryings before linking
  GLenum xfb_mode = GL_INTERLEAVED_ATTRIBS;
  const ShaderTable* table = nullptr;  // where includes come from; nullptr = embedded
};

/// One shader given as text; `name` sets the stage by its extension and names it in errors.
struct ShaderSource {
  std::string name;
  std::string text;
};

/// Assembles (includes from `table`, nullptr = embedded) and compiles one stage through the
/// driver, then deletes it; throws EnvironmentError like Program::Build. For shader tests.
void CompileOnly(const std::string& name, std::string_view text, const std::string& defines = "",
                 const ShaderTable* table = nullptr);

class Program {
 public:
  Program() = default;
  static Program Build(std::vector<std::string> shader_files, std::string defines = "");
  static Program Build(std::vector<std::string> shader_files, const ProgramOptions& options);
  /// Text given directly (includes still come from the embedded table). For tests.
  static Program FromSources(std::vector<ShaderSource> sources, const ProgramOptions& options = {});

  GLuint id() const { return id_.id(); }
  explicit operator bool() const { return bool(id_); }
  const std::string& name() const { return name_; }  // "a.vert+a.frag"
  void Use() const;
  /// Cached glGetUniformLocation; -1 when the program has no such active uniform.
  GLint Uniform(const char* name) const;
  GLint Uniform(const std::string& name) const { return Uniform(name.c_str()); }
  GLint Attribute(const char* name) const;

  // Set a uniform of the program (it must be in use: call Use() first). Absent names are ignored.
  void Set(const char* name, int v) const;
  void Set(const char* name, unsigned v) const;
  void Set(const char* name, float v) const;
  void Set(const char* name, const Eigen::Vector2f& v) const;
  void Set(const char* name, const Eigen::Vector3f& v) const;
  void Set(const char* name, const Eigen::Vector4f& v) const;
  void Set(const char* name, const Eigen::Vector2i& v) const;
  void Set(const char* name, const Eigen::Matrix4f& m) const;  // column-major as Eigen stores it
  void Set(const char* name, const Eigen::Matrix3f& m) const;

 private:
  Object<traits::Program> id_;
  std::string name_;
  mutable std::unordered_map<std::string, GLint> uniforms_;
};

// ---- Timing -------------------------------------------------------------------------------

/// Times GPU work between Begin() and EndMs(). Uses GL_EXT_disjoint_timer_query when the
/// context has it (and ARTICOVER_GL_DISABLE does not list `timer`), else glFinish at both ends
/// and std::chrono::steady_clock. Not nestable (GL allows one GL_TIME_ELAPSED query at a time).
class GpuTimer {
 public:
  GpuTimer();                               // detects the extension
  explicit GpuTimer(bool use_timer_query);  // false forces the glFinish fallback
  ~GpuTimer();
  GpuTimer(const GpuTimer&) = delete;
  GpuTimer& operator=(const GpuTimer&) = delete;

  void Begin();
  /// Milliseconds of the work since Begin(); blocks until known. If the query reports a
  /// disjoint event, falls back to the (glFinish-synchronised) wall time of this interval.
  double EndMs();
  bool uses_timer_query() const { return query_ != 0; }

 private:
  GLuint query_ = 0;
  std::chrono::steady_clock::time_point start_;
};

/// True if the current context's extension list contains `name`.
bool HasExtension(const char* name);

/// Reads the w x h rectangle at (0, 0) of the bound read framebuffer's read buffer, a colour
/// attachment of a 32-bit integer format with `channels` (1, 2 or 4) channels, into `out`
/// (channels values per texel, rows bottom-up as glReadPixels gives them; resized), in one
/// glReadPixels: in the format with exactly those channels (GL_RED/RG/RGBA_INTEGER) when it is
/// the implementation's GL_IMPLEMENTATION_COLOR_READ_FORMAT (llvmpipe's for R32I and RG32I),
/// else as GL_RGBA_INTEGER, which ES 3 accepts for every integer format, into `scratch` and
/// compacted. `type` is GL_INT or GL_UNSIGNED_INT (the values are copied bit for bit).
void ReadIntegerPixels(int w, int h, int channels, GLenum type, std::vector<int32_t>* out,
                       std::vector<int32_t>* scratch);

/// True if the environment variable ARTICOVER_GL_DISABLE (comma list) contains `feature`
/// ("compute", "xfb", "geometry_image", "timer").
bool DisabledByEnv(std::string_view feature);

}  // namespace articover::gpu::gl
