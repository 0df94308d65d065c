#include "gl/gl.h"

#include <EGL/egl.h>
#include <GLES2/gl2ext.h>

#include <cstdlib>
#include <cstring>
#include <set>
#include <sstream>

#include "articover/core/error.h"
#include "gl/shaders.h"

namespace articover::gpu::gl {

const char* ErrorName(GLenum error) {
  switch (error) {
    case GL_NO_ERROR:
      return "GL_NO_ERROR";
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    case GL_STACK_OVERFLOW:
      return "GL_STACK_OVERFLOW";
    case GL_STACK_UNDERFLOW:
      return "GL_STACK_UNDERFLOW";
    case GL_CONTEXT_LOST:
      return "GL_CONTEXT_LOST";
    default:
      return "GL_UNKNOWN_ERROR";
  }
}

void CheckAlways(const char* pass) {
  GLenum first = glGetError();
  if (first == GL_NO_ERROR) return;
  // Drain the remaining flags so the next check starts clean (bounded: a lost context can
  // report an error forever).
  for (int i = 0; i < 16 && glGetError() != GL_NO_ERROR; ++i) {
  }
  char code[32];
  std::snprintf(code, sizeof(code), " (0x%04X)", first);
  throw EnvironmentError(std::string("GL error ") + ErrorName(first) + code + " after " +
                         (pass ? pass : "?"));
}

// ---- RAII names ------------------------------------------------------------------------------

namespace traits {
GLuint Texture::Gen() {
  GLuint id = 0;
  glGenTextures(1, &id);
  return id;
}
void Texture::Delete(GLuint id) { glDeleteTextures(1, &id); }
GLuint Framebuffer::Gen() {
  GLuint id = 0;
  glGenFramebuffers(1, &id);
  return id;
}
void Framebuffer::Delete(GLuint id) { glDeleteFramebuffers(1, &id); }
GLuint Buffer::Gen() {
  GLuint id = 0;
  glGenBuffers(1, &id);
  return id;
}
void Buffer::Delete(GLuint id) { glDeleteBuffers(1, &id); }
GLuint VertexArray::Gen() {
  GLuint id = 0;
  glGenVertexArrays(1, &id);
  return id;
}
void VertexArray::Delete(GLuint id) { glDeleteVertexArrays(1, &id); }
GLuint Query::Gen() {
  GLuint id = 0;
  glGenQueries(1, &id);
  return id;
}
void Query::Delete(GLuint id) { glDeleteQueries(1, &id); }
GLuint Renderbuffer::Gen() {
  GLuint id = 0;
  glGenRenderbuffers(1, &id);
  return id;
}
void Renderbuffer::Delete(GLuint id) { glDeleteRenderbuffers(1, &id); }
GLuint TransformFeedback::Gen() {
  GLuint id = 0;
  glGenTransformFeedbacks(1, &id);
  return id;
}
void TransformFeedback::Delete(GLuint id) { glDeleteTransformFeedbacks(1, &id); }
void Program::Delete(GLuint id) { glDeleteProgram(id); }
}  // namespace traits

Texture Texture::Create() { return Texture(traits::Texture::Gen()); }

Texture Texture::Create2D(GLenum internal_format, GLsizei width, GLsizei height, GLenum filter,
                          GLsizei levels) {
  Texture t = Create();
  glBindTexture(GL_TEXTURE_2D, t.id());
  glTexStorage2D(GL_TEXTURE_2D, levels, internal_format, width, height);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GLint(filter));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER,
                  GLint(filter == GL_NEAREST || filter == GL_LINEAR ? filter : GL_LINEAR));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  Check("gl::Texture::Create2D");
  return t;
}

Renderbuffer Renderbuffer::Create() { return Renderbuffer(traits::Renderbuffer::Gen()); }

Renderbuffer Renderbuffer::Create(GLenum internal_format, GLsizei width, GLsizei height) {
  Renderbuffer r = Create();
  glBindRenderbuffer(GL_RENDERBUFFER, r.id());
  glRenderbufferStorage(GL_RENDERBUFFER, internal_format, width, height);
  Check("gl::Renderbuffer::Create");
  return r;
}

Framebuffer Framebuffer::Create() { return Framebuffer(traits::Framebuffer::Gen()); }

void Framebuffer::AttachColor(const Texture& texture, int index, int level) {
  glBindFramebuffer(GL_FRAMEBUFFER, id_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GLenum(GL_COLOR_ATTACHMENT0 + index), GL_TEXTURE_2D,
                         texture.id(), level);
}
void Framebuffer::AttachColor(const Renderbuffer& rb, int index) {
  glBindFramebuffer(GL_FRAMEBUFFER, id_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GLenum(GL_COLOR_ATTACHMENT0 + index), GL_RENDERBUFFER,
                            rb.id());
}
void Framebuffer::AttachDepth(const Renderbuffer& rb) {
  glBindFramebuffer(GL_FRAMEBUFFER, id_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, rb.id());
}
void Framebuffer::AttachDepth(const Texture& texture) {
  glBindFramebuffer(GL_FRAMEBUFFER, id_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, texture.id(), 0);
}
void Framebuffer::CheckComplete(const char* what) const {
  glBindFramebuffer(GL_FRAMEBUFFER, id_);
  GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    char code[16];
    std::snprintf(code, sizeof(code), "0x%04X", status);
    throw EnvironmentError(std::string("framebuffer of ") + what + " incomplete (status " + code +
                           ")");
  }
}

Buffer Buffer::Create() { return Buffer(traits::Buffer::Gen()); }

Buffer Buffer::Create(GLenum target, GLsizeiptr bytes, const void* data, GLenum usage) {
  Buffer b = Create();
  glBindBuffer(target, b.id());
  glBufferData(target, bytes, data, usage);
  Check("gl::Buffer::Create");
  return b;
}

VertexArray VertexArray::Create() { return VertexArray(traits::VertexArray::Gen()); }
Query Query::Create() { return Query(traits::Query::Gen()); }
TransformFeedback TransformFeedback::Create() {
  return TransformFeedback(traits::TransformFeedback::Gen());
}

// ---- Shader assembly -----------------------------------------------------------------------

GLenum StageFromFileName(std::string_view file) {
  auto ends = [&](std::string_view ext) {
    return file.size() >= ext.size() && file.substr(file.size() - ext.size()) == ext;
  };
  if (ends(".vert")) return GL_VERTEX_SHADER;
  if (ends(".frag")) return GL_FRAGMENT_SHADER;
  if (ends(".geom")) return GL_GEOMETRY_SHADER;
  if (ends(".comp")) return GL_COMPUTE_SHADER;
  throw EnvironmentError("shader " + std::string(file) +
                         ": unknown stage (expected .vert, .frag, .geom or .comp)");
}

namespace {

std::vector<std::string_view> SplitLines(std::string_view text) {
  std::vector<std::string_view> lines;
  size_t start = 0;
  while (start <= text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) {
      if (start < text.size()) lines.push_back(text.substr(start));
      break;
    }
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

std::string_view TrimLeft(std::string_view s) {
  size_t i = 0;
  while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
  return s.substr(i);
}

// `#include "name"` -> name; empty if the line is not an include.
std::string IncludeTarget(std::string_view line) {
  std::string_view s = TrimLeft(line);
  if (s.empty() || s[0] != '#') return {};
  s = TrimLeft(s.substr(1));
  if (s.substr(0, 7) != "include") return {};
  s = TrimLeft(s.substr(7));
  if (s.empty() || s[0] != '"') return {};
  size_t close = s.find('"', 1);
  if (close == std::string_view::npos) return {};
  return std::string(s.substr(1, close - 1));
}

bool IsVersionLine(std::string_view line) { return TrimLeft(line).substr(0, 8) == "#version"; }

struct Assembler {
  const ShaderTable& table;
  std::set<std::string> included;
  std::vector<std::string> legend;  // source string number -> file name
  std::ostringstream out;

  // Appends `lines` (source string `index`) starting at `first` (0-based).
  void Emit(const std::string& name, const std::vector<std::string_view>& lines, size_t first,
            int index) {
    for (size_t i = first; i < lines.size(); ++i) {
      std::string target = IncludeTarget(lines[i]);
      if (target.empty()) {
        if (index > 0 && IsVersionLine(lines[i])) {
          out << "\n";  // include files may carry a #version for editors; drop it
        } else {
          out << lines[i] << "\n";
        }
        continue;
      }
      if (included.count(target)) {
        out << "// (already included: " << target << ")\n";
        continue;
      }
      auto it = table.find(target);
      if (it == table.end()) {
        throw EnvironmentError("shader " + name + ": line " + std::to_string(i + 1) +
                               ": included file \"" + target + "\" not found in shaders/");
      }
      included.insert(target);
      int child = int(legend.size());
      legend.push_back(target);
      out << "#line 1 " << child << "\n";
      Emit(target, SplitLines(it->second), 0, child);
      out << "#line " << (i + 2) << " " << index << "\n";
    }
  }
};

std::string Assemble(const std::string& name, std::string_view text, const std::string& defines,
                     const ShaderTable& table, std::vector<std::string>* legend) {
  std::vector<std::string_view> lines = SplitLines(text);
  if (lines.empty() || !IsVersionLine(lines[0])) {
    throw EnvironmentError("shader " + name + ": the first line must be #version 320 es");
  }
  Assembler a{table, {}, {name}, {}};
  a.included.insert(name);
  a.out << lines[0] << "\n";
  if (!defines.empty()) {
    a.out << defines;
    if (defines.back() != '\n') a.out << "\n";
  }
  a.out << "#line 2 0\n";
  a.Emit(name, lines, 1, 0);
  if (legend) *legend = a.legend;
  return a.out.str();
}

std::string Legend(const std::vector<std::string>& legend) {
  std::string s = "[source strings:";
  for (size_t i = 0; i < legend.size(); ++i) s += " " + std::to_string(i) + "=" + legend[i];
  return s + "]";
}

std::string OneLine(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\0' || s.back() == ' ')) s.pop_back();
  std::string r;
  for (char c : s) {
    if (c == '\n') {
      r += " | ";
    } else if (c != '\r') {
      r += c;
    }
  }
  return r;
}

}  // namespace

std::string AssembleSource(const std::string& name, std::string_view text,
                           const std::string& defines, const ShaderTable& table) {
  return Assemble(name, text, defines, table, nullptr);
}

std::string AssembleShader(const std::string& file, const std::string& defines,
                           const ShaderTable& table) {
  auto it = table.find(file);
  if (it == table.end()) {
    throw EnvironmentError("shader " + file + ": not found in shaders/ (embedded table)");
  }
  return Assemble(file, it->second, defines, table, nullptr);
}

std::string AssembleShader(const std::string& file, const std::string& defines) {
  return AssembleShader(file, defines, detail::EmbeddedShaders());
}

// ---- Program --------------------------------------------------------------------------------

namespace {

GLuint CompileStage(const std::string& name, std::string_view text, const std::string& defines,
                    const ShaderTable* table) {
  std::vector<std::string> legend;
  const std::string src =
      Assemble(name, text, defines, table ? *table : detail::EmbeddedShaders(), &legend);
  const GLenum stage = StageFromFileName(name);
  GLuint shader = glCreateShader(stage);
  if (shader == 0) {
    throw EnvironmentError("shader " + name + ": glCreateShader failed (stage not supported?)");
  }
  const char* ptr = src.c_str();
  glShaderSource(shader, 1, &ptr, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint len = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &len);
    std::string log(size_t(std::max(len, 1)), '\0');
    glGetShaderInfoLog(shader, len, nullptr, log.data());
    glDeleteShader(shader);
    throw EnvironmentError("shader " + name + ": compile failed: " + OneLine(log) + " " +
                           Legend(legend));
  }
  return shader;
}

}  // namespace

void CompileOnly(const std::string& name, std::string_view text, const std::string& defines,
                 const ShaderTable* table) {
  glDeleteShader(CompileStage(name, text, defines, table));
}

Program Program::Build(std::vector<std::string> shader_files, std::string defines) {
  ProgramOptions options;
  options.defines = std::move(defines);
  return Build(std::move(shader_files), options);
}

Program Program::Build(std::vector<std::string> shader_files, const ProgramOptions& options) {
  std::vector<ShaderSource> sources;
  const ShaderTable& table = options.table ? *options.table : detail::EmbeddedShaders();
  for (const std::string& f : shader_files) {
    auto it = table.find(f);
    if (it == table.end()) {
      throw EnvironmentError("shader " + f + ": not found in shaders/ (embedded table)");
    }
    sources.push_back({f, std::string(it->second)});
  }
  return FromSources(std::move(sources), options);
}

Program Program::FromSources(std::vector<ShaderSource> sources, const ProgramOptions& options) {
  std::string name;
  for (const auto& s : sources) name += (name.empty() ? "" : "+") + s.name;
  std::vector<GLuint> shaders;
  try {
    for (const auto& s : sources) {
      shaders.push_back(CompileStage(s.name, s.text, options.defines, options.table));
    }
  } catch (...) {
    for (GLuint sh : shaders) glDeleteShader(sh);
    throw;
  }
  Program p;
  GLuint id = glCreateProgram();
  p.id_ = Object<traits::Program>(id);
  p.name_ = name;
  for (GLuint sh : shaders) glAttachShader(id, sh);
  if (!options.xfb_varyings.empty()) {
    std::vector<const char*> names;
    for (const auto& v : options.xfb_varyings) names.push_back(v.c_str());
    glTransformFeedbackVaryings(id, GLsizei(names.size()), names.data(), options.xfb_mode);
  }
  glLinkProgram(id);
  for (GLuint sh : shaders) {
    glDetachShader(id, sh);
    glDeleteShader(sh);
  }
  GLint ok = GL_FALSE;
  glGetProgramiv(id, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint len = 0;
    glGetProgramiv(id, GL_INFO_LOG_LENGTH, &len);
    std::string log(size_t(std::max(len, 1)), '\0');
    glGetProgramInfoLog(id, len, nullptr, log.data());
    throw EnvironmentError("program " + name + ": link failed: " + OneLine(log));
  }
  CheckAlways(("gl::Program build of " + name).c_str());
  return p;
}

void Program::Use() const { glUseProgram(id_.id()); }

GLint Program::Uniform(const char* name) const {
  auto it = uniforms_.find(name);
  if (it != uniforms_.end()) return it->second;
  GLint loc = glGetUniformLocation(id_.id(), name);
  uniforms_.emplace(name, loc);
  return loc;
}

GLint Program::Attribute(const char* name) const { return glGetAttribLocation(id_.id(), name); }

void Program::Set(const char* name, int v) const { glUniform1i(Uniform(name), v); }
void Program::Set(const char* name, unsigned v) const { glUniform1ui(Uniform(name), v); }
void Program::Set(const char* name, float v) const { glUniform1f(Uniform(name), v); }
void Program::Set(const char* name, const Eigen::Vector2f& v) const {
  glUniform2fv(Uniform(name), 1, v.data());
}
void Program::Set(const char* name, const Eigen::Vector3f& v) const {
  glUniform3fv(Uniform(name), 1, v.data());
}
void Program::Set(const char* name, const Eigen::Vector4f& v) const {
  glUniform4fv(Uniform(name), 1, v.data());
}
void Program::Set(const char* name, const Eigen::Vector2i& v) const {
  glUniform2iv(Uniform(name), 1, v.data());
}
void Program::Set(const char* name, const Eigen::Matrix4f& m) const {
  glUniformMatrix4fv(Uniform(name), 1, GL_FALSE, m.data());
}
void Program::Set(const char* name, const Eigen::Matrix3f& m) const {
  glUniformMatrix3fv(Uniform(name), 1, GL_FALSE, m.data());
}

// ---- Extensions, environment, timer --------------------------------------------------------

bool HasExtension(const char* name) {
  GLint n = 0;
  glGetIntegerv(GL_NUM_EXTENSIONS, &n);
  for (GLint i = 0; i < n; ++i) {
    const char* e = reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, GLuint(i)));
    if (e && std::strcmp(e, name) == 0) return true;
  }
  return false;
}

void ReadIntegerPixels(int w, int h, int channels, GLenum type, std::vector<int32_t>* out,
                       std::vector<int32_t>* scratch) {
  ARTICOVER_CHECK(channels == 1 || channels == 2 || channels == 4);
  ARTICOVER_CHECK(type == GL_INT || type == GL_UNSIGNED_INT);
  const GLenum exact = channels == 1   ? GL_RED_INTEGER
                       : channels == 2 ? GL_RG_INTEGER
                                       : GL_RGBA_INTEGER;
  GLint impl_format = 0, impl_type = 0;
  glGetIntegerv(GL_IMPLEMENTATION_COLOR_READ_FORMAT, &impl_format);
  glGetIntegerv(GL_IMPLEMENTATION_COLOR_READ_TYPE, &impl_type);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  const size_t n = static_cast<size_t>(w) * static_cast<size_t>(h);
  out->resize(n * static_cast<size_t>(channels));
  if (exact == GL_RGBA_INTEGER ||
      (static_cast<GLenum>(impl_format) == exact && static_cast<GLenum>(impl_type) == type)) {
    glReadPixels(0, 0, w, h, exact, type, out->data());
    return;
  }
  scratch->resize(4 * n);
  glReadPixels(0, 0, w, h, GL_RGBA_INTEGER, type, scratch->data());
  const int32_t* src = scratch->data();
  int32_t* dst = out->data();
  for (size_t i = 0; i < n; ++i) {
    for (int c = 0; c < channels; ++c)
      dst[i * size_t(channels) + size_t(c)] = src[4 * i + size_t(c)];
  }
}

bool DisabledByEnv(std::string_view feature) {
  const char* env = std::getenv("ARTICOVER_GL_DISABLE");
  if (!env) return false;
  std::string_view s(env);
  while (!s.empty()) {
    size_t comma = s.find(',');
    std::string_view item = s.substr(0, comma);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    if (item == feature) return true;
    if (comma == std::string_view::npos) break;
    s.remove_prefix(comma + 1);
  }
  return false;
}

namespace {
struct TimerFns {
  PFNGLBEGINQUERYEXTPROC begin = nullptr;
  PFNGLENDQUERYEXTPROC end = nullptr;
  PFNGLGETQUERYOBJECTUI64VEXTPROC get_u64 = nullptr;
  bool ok() const { return begin && end && get_u64; }
};
TimerFns LoadTimerFns() {
  TimerFns f;
  f.begin = reinterpret_cast<PFNGLBEGINQUERYEXTPROC>(eglGetProcAddress("glBeginQueryEXT"));
  f.end = reinterpret_cast<PFNGLENDQUERYEXTPROC>(eglGetProcAddress("glEndQueryEXT"));
  f.get_u64 = reinterpret_cast<PFNGLGETQUERYOBJECTUI64VEXTPROC>(
      eglGetProcAddress("glGetQueryObjectui64vEXT"));
  return f;
}
const TimerFns& Fns() {
  static const TimerFns f = LoadTimerFns();
  return f;
}
}  // namespace

GpuTimer::GpuTimer()
    : GpuTimer(!DisabledByEnv("timer") && HasExtension("GL_EXT_disjoint_timer_query")) {}

GpuTimer::GpuTimer(bool use_timer_query) {
  if (use_timer_query && Fns().ok()) {
    glGenQueries(1, &query_);
  }
}

GpuTimer::~GpuTimer() {
  if (query_) glDeleteQueries(1, &query_);
}

void GpuTimer::Begin() {
  if (query_) {
    GLint disjoint = 0;
    glGetIntegerv(GL_GPU_DISJOINT_EXT, &disjoint);  // reading resets the flag
    Fns().begin(GL_TIME_ELAPSED_EXT, query_);
  } else {
    glFinish();
  }
  start_ = std::chrono::steady_clock::now();
}

double GpuTimer::EndMs() {
  if (query_) {
    Fns().end(GL_TIME_ELAPSED_EXT);
    GLuint64 ns = 0;
    Fns().get_u64(query_, GL_QUERY_RESULT, &ns);  // blocks until available
    GLint disjoint = 0;
    glGetIntegerv(GL_GPU_DISJOINT_EXT, &disjoint);
    if (!disjoint) return double(ns) * 1e-6;
  }
  glFinish();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_)
      .count();
}

}  // namespace articover::gpu::gl
