// GlContext: headless GLES 3.2 through EGL (device platform, then Mesa surfaceless, then the
// default display). See articover/gpu/context.h.
#include "articover/gpu/context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES3/gl32.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "articover/core/error.h"
#include "gl/gl.h"

namespace articover::gpu {

namespace {

const char* EglErrorName(EGLint e) {
  switch (e) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CURRENT_SURFACE:
      return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_SURFACE:
      return "EGL_BAD_SURFACE";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    case EGL_BAD_NATIVE_PIXMAP:
      return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW:
      return "EGL_BAD_NATIVE_WINDOW";
    case EGL_CONTEXT_LOST:
      return "EGL_CONTEXT_LOST";
    default:
      return "EGL_UNKNOWN_ERROR";
  }
}

std::string EglError(const char* call) {
  return std::string(call) + " failed (" + EglErrorName(eglGetError()) + ")";
}

bool HasToken(const char* list, const char* token) {
  if (!list) return false;
  const size_t n = std::strlen(token);
  for (const char* p = list; (p = std::strstr(p, token)) != nullptr; p += n) {
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  }
  return false;
}

// EGL displays are process-wide singletons: two GlContexts on one display must not terminate
// it under each other. Reference-count initialisations per display.
std::mutex g_display_mutex;
std::map<EGLDisplay, int> g_display_refs;

void AcquireDisplay(EGLDisplay d) {
  std::lock_guard<std::mutex> lock(g_display_mutex);
  ++g_display_refs[d];
}
void ReleaseDisplay(EGLDisplay d) {
  std::lock_guard<std::mutex> lock(g_display_mutex);
  if (--g_display_refs[d] <= 0) {
    g_display_refs.erase(d);
    eglTerminate(d);
  }
}
void TerminateIfUnused(EGLDisplay d) {
  std::lock_guard<std::mutex> lock(g_display_mutex);
  if (g_display_refs.count(d) == 0) eglTerminate(d);
}

void GL_APIENTRY DebugCallback(GLenum source, GLenum type, GLuint id, GLenum severity,
                               GLsizei length, const GLchar* message, const void* user) {
  const char* sev = severity == GL_DEBUG_SEVERITY_HIGH     ? "high"
                    : severity == GL_DEBUG_SEVERITY_MEDIUM ? "medium"
                    : severity == GL_DEBUG_SEVERITY_LOW    ? "low"
                                                           : "note";
  std::fprintf(stderr, "articover: GL debug [%s] 0x%X: %s\n", sev, id, message);
}

}  // namespace

namespace {

struct EglState {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  EGLSurface surface = EGL_NO_SURFACE;
};

// Tries to make a GLES 3.2 context on an (uninitialised) display. On success fills impl and
// returns ""; on failure cleans up and returns why.
std::string TryDisplay(EGLDisplay display, const ContextOptions& options, EglState& impl) {
  if (display == EGL_NO_DISPLAY) return EglError("eglGetDisplay");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) return EglError("eglInitialize");
  auto fail = [&](std::string why) {
    TerminateIfUnused(display);
    return why;
  };
  if (!eglBindAPI(EGL_OPENGL_ES_API)) return fail(EglError("eglBindAPI(EGL_OPENGL_ES_API)"));
  const char* exts = eglQueryString(display, EGL_EXTENSIONS);
  const bool no_config =
      HasToken(exts, "EGL_KHR_no_config_context") || HasToken(exts, "EGL_MESA_configless_context");
  const bool surfaceless = HasToken(exts, "EGL_KHR_surfaceless_context");

  EGLConfig config = EGL_NO_CONFIG_KHR;
  if (!no_config || !surfaceless) {
    const EGLint attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_ES3_BIT, EGL_SURFACE_TYPE,
                              EGL_PBUFFER_BIT, EGL_NONE};
    EGLint n = 0;
    if (!eglChooseConfig(display, attribs, &config, 1, &n) || n < 1) {
      return fail("no GLES3 pbuffer config (" + std::string(EglErrorName(eglGetError())) + ")");
    }
  }
  std::vector<EGLint> ctx_attribs = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 2};
  if (options.debug_output) {
    ctx_attribs.push_back(EGL_CONTEXT_OPENGL_DEBUG);
    ctx_attribs.push_back(EGL_TRUE);
  }
  ctx_attribs.push_back(EGL_NONE);
  EGLContext ctx = eglCreateContext(display, config, EGL_NO_CONTEXT, ctx_attribs.data());
  if (ctx == EGL_NO_CONTEXT && options.debug_output) {
    // Some drivers refuse debug ES contexts; GL_KHR_debug still works on most of them.
    const EGLint plain[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 2, EGL_NONE};
    ctx = eglCreateContext(display, config, EGL_NO_CONTEXT, plain);
  }
  if (ctx == EGL_NO_CONTEXT) return fail(EglError("eglCreateContext(GLES 3.2)"));

  EGLSurface surface = EGL_NO_SURFACE;
  if (!surfaceless) {
    const EGLint pb[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
    surface = eglCreatePbufferSurface(display, config, pb);
    if (surface == EGL_NO_SURFACE) {
      std::string why = EglError("eglCreatePbufferSurface");
      eglDestroyContext(display, ctx);
      return fail(why);
    }
  }
  if (!eglMakeCurrent(display, surface, surface, ctx)) {
    std::string why = EglError("eglMakeCurrent");
    if (surface != EGL_NO_SURFACE) eglDestroySurface(display, surface);
    eglDestroyContext(display, ctx);
    return fail(why);
  }
  GLint gl_major = 0, gl_minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &gl_major);
  glGetIntegerv(GL_MINOR_VERSION, &gl_minor);
  if (gl_major * 10 + gl_minor < 32) {
    const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (surface != EGL_NO_SURFACE) eglDestroySurface(display, surface);
    eglDestroyContext(display, ctx);
    return fail(std::string("context is not GLES 3.2 (") + (version ? version : "?") + ")");
  }
  AcquireDisplay(display);
  impl.display = display;
  impl.context = ctx;
  impl.surface = surface;
  return "";
}

using GetPlatformDisplayFn = EGLDisplay (*)(EGLenum, void*, const EGLint*);

GetPlatformDisplayFn PlatformDisplayFn() {
  // eglGetPlatformDisplayEXT takes EGLint attributes, exactly what we pass (none).
  return reinterpret_cast<GetPlatformDisplayFn>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
}

std::string TryDevicePlatform(const ContextOptions& options, EglState& impl,
                              std::string& platform) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!HasToken(client, "EGL_EXT_platform_device") ||
      !(HasToken(client, "EGL_EXT_device_enumeration") ||
        HasToken(client, "EGL_EXT_device_base"))) {
    return "EGL_EXT_device_enumeration/EGL_EXT_platform_device not supported";
  }
  auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  GetPlatformDisplayFn get_display = PlatformDisplayFn();
  if (!query_devices || !get_display) return "eglQueryDevicesEXT/eglGetPlatformDisplayEXT missing";
  EGLDeviceEXT devices[32];
  EGLint n = 0;
  if (!query_devices(32, devices, &n) || n <= 0) return EglError("eglQueryDevicesEXT");
  if (options.device_index >= n) {
    return "device index " + std::to_string(options.device_index) + " out of range (" +
           std::to_string(n) + " EGL devices)";
  }
  std::string whys;
  // Which devices, in which order: the one asked for, else hardware devices before Mesa's
  // software device (EGL_MESA_device_software), so a GPU server does not pick llvmpipe.
  std::vector<int> order;
  if (options.device_index >= 0) {
    order.push_back(options.device_index);
  } else {
    auto query_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
        eglGetProcAddress("eglQueryDeviceStringEXT"));
    std::vector<int> software;
    for (int i = 0; i < n; ++i) {
      const char* dev_exts = query_string ? query_string(devices[i], EGL_EXTENSIONS) : nullptr;
      (HasToken(dev_exts, "EGL_MESA_device_software") ? software : order).push_back(i);
    }
    order.insert(order.end(), software.begin(), software.end());
  }
  for (int i : order) {
    EGLDisplay d = get_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
    std::string why = TryDisplay(d, options, impl);
    if (why.empty()) {
      platform = "device[" + std::to_string(i) + "/" + std::to_string(n) + "]";
      return "";
    }
    whys += (whys.empty() ? "" : "; ") + std::string("device ") + std::to_string(i) + ": " + why;
  }
  return whys;
}

std::string TrySurfaceless(const ContextOptions& options, EglState& impl) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!HasToken(client, "EGL_MESA_platform_surfaceless")) {
    return "EGL_MESA_platform_surfaceless not supported";
  }
  GetPlatformDisplayFn get_display = PlatformDisplayFn();
  if (!get_display) return "eglGetPlatformDisplayEXT missing";
  return TryDisplay(get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
                    options, impl);
}

std::string TryDefault(const ContextOptions& options, EglState& impl) {
  return TryDisplay(eglGetDisplay(EGL_DEFAULT_DISPLAY), options, impl);
}

int GetInt(GLenum e) {
  GLint v = 0;
  glGetIntegerv(e, &v);
  glGetError();  // a query an implementation does not know must not poison later checks
  return v;
}

std::string GetStr(GLenum e) {
  const char* s = reinterpret_cast<const char*>(glGetString(e));
  return s ? s : "";
}

Capabilities QueryCaps(const std::string& platform) {
  Capabilities c;
  c.platform = platform;
  c.major = GetInt(GL_MAJOR_VERSION);
  c.minor = GetInt(GL_MINOR_VERSION);
  c.vendor = GetStr(GL_VENDOR);
  c.renderer = GetStr(GL_RENDERER);
  c.version = GetStr(GL_VERSION);
  c.glsl_version = GetStr(GL_SHADING_LANGUAGE_VERSION);
  c.software = c.renderer.find("llvmpipe") != std::string::npos ||
               c.renderer.find("softpipe") != std::string::npos ||
               c.renderer.find("swrast") != std::string::npos;
  const int v = c.major * 10 + c.minor;
  c.max_texture_size = GetInt(GL_MAX_TEXTURE_SIZE);
  c.max_fragment_image_uniforms = v >= 31 ? GetInt(GL_MAX_FRAGMENT_IMAGE_UNIFORMS) : 0;
  c.compute = v >= 31 && GetInt(GL_MAX_COMPUTE_SHARED_MEMORY_SIZE) > 0;
  c.image_load_store = c.max_fragment_image_uniforms > 0;
  c.atomic_counters = v >= 31 && GetInt(GL_MAX_FRAGMENT_ATOMIC_COUNTERS) > 0 &&
                      GetInt(GL_MAX_ATOMIC_COUNTER_BUFFER_BINDINGS) > 0;
  c.geometry_shader = v >= 32 || gl::HasExtension("GL_EXT_geometry_shader") ||
                      gl::HasExtension("GL_OES_geometry_shader");
  c.max_geometry_image_uniforms = c.geometry_shader ? GetInt(GL_MAX_GEOMETRY_IMAGE_UNIFORMS) : 0;
  // Alg. 2 reads and writes the distance image from the geometry shader: texture units in the
  // geometry stage are mandatory in ES 3.2, image uniforms (the part devices lack) are not.
  c.geometry_image_access = c.geometry_shader && c.max_geometry_image_uniforms > 0;
  c.transform_feedback = GetInt(GL_MAX_TRANSFORM_FEEDBACK_INTERLEAVED_COMPONENTS) > 0;
  c.timer_query = gl::HasExtension("GL_EXT_disjoint_timer_query");

  // ARTICOVER_GL_DISABLE=compute,xfb,geometry_image,timer forces features off (tests of the
  // fallbacks). Unknown names are bad input: a typo must not silently test the wrong path.
  if (const char* env = std::getenv("ARTICOVER_GL_DISABLE")) {
    struct Flag {
      const char* name;
      bool* value;
    };
    const Flag flags[] = {{"compute", &c.compute},
                          {"xfb", &c.transform_feedback},
                          {"geometry_image", &c.geometry_image_access},
                          {"timer", &c.timer_query},
                          {"image_load_store", &c.image_load_store},
                          {"atomic_counters", &c.atomic_counters},
                          {"geometry_shader", &c.geometry_shader}};
    std::string list = env;
    size_t start = 0;
    while (start <= list.size()) {
      size_t comma = list.find(',', start);
      if (comma == std::string::npos) comma = list.size();
      std::string item = list.substr(start, comma - start);
      while (!item.empty() && item.front() == ' ') item.erase(item.begin());
      while (!item.empty() && item.back() == ' ') item.pop_back();
      start = comma + 1;
      if (item.empty()) continue;
      bool known = false;
      for (const Flag& f : flags) {
        if (item == f.name) {
          known = true;
          *f.value = false;
          if (std::find(c.forced_off.begin(), c.forced_off.end(), item) == c.forced_off.end()) {
            c.forced_off.push_back(item);
          }
        }
      }
      if (!known) {
        throw InputError("ARTICOVER_GL_DISABLE", item,
                         "unknown feature (expected compute, xfb, geometry_image, timer, "
                         "image_load_store, atomic_counters or geometry_shader)");
      }
    }
    if (!c.geometry_shader) c.geometry_image_access = false;
  }
  // ARTICOVER_GL_MAX_TEXTURE_SIZE=N lowers the texture-size limit every size check uses (tests
  // of the "too big for this context" errors on drivers whose real limit is larger).
  if (const char* env = std::getenv("ARTICOVER_GL_MAX_TEXTURE_SIZE")) {
    char* end = nullptr;
    const long n = std::strtol(env, &end, 10);
    if (end == env || *end != '\0' || n < 1) {
      throw InputError("ARTICOVER_GL_MAX_TEXTURE_SIZE", env, "expected a positive integer");
    }
    if (n < c.max_texture_size) {
      c.max_texture_size = int(n);
      c.forced_off.push_back("max_texture_size=" + std::to_string(n));
    }
  }
  return c;
}

}  // namespace

struct GlContext::Impl : EglState {
  Capabilities caps;
};

std::string Capabilities::Describe() const {
  std::string s = renderer + " | " + version + " | " + glsl_version + " | EGL " + platform;
  s += software ? " | software" : " | hardware";
  s += " | features:";
  auto feat = [&](bool on, const char* name) {
    if (on) s += std::string(" ") + name;
  };
  feat(compute, "compute");
  feat(image_load_store, "image_load_store");
  feat(atomic_counters, "atomic_counters");
  feat(geometry_shader, "geometry_shader");
  feat(transform_feedback, "xfb");
  feat(geometry_image_access, "geometry_image");
  feat(timer_query, "timer");
  s += " | max_texture " + std::to_string(max_texture_size);
  s += " | frag_images " + std::to_string(max_fragment_image_uniforms);
  s += " | geom_images " + std::to_string(max_geometry_image_uniforms);
  if (!forced_off.empty()) {
    s += " | forced off by ARTICOVER_GL_DISABLE:";
    for (const auto& f : forced_off) s += " " + f;
  }
  return s;
}

GlContext::GlContext() : impl_(std::make_unique<Impl>()) {}

GlContext::~GlContext() {
  if (!impl_ || impl_->display == EGL_NO_DISPLAY) return;
  if (eglGetCurrentContext() == impl_->context) {
    eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  if (impl_->surface != EGL_NO_SURFACE) eglDestroySurface(impl_->display, impl_->surface);
  eglDestroyContext(impl_->display, impl_->context);
  ReleaseDisplay(impl_->display);
}

std::unique_ptr<GlContext> GlContext::Create(const ContextOptions& options) {
  std::unique_ptr<GlContext> ctx(new GlContext());
  Impl& impl = *ctx->impl_;
  const std::string& p = options.platform;
  if (p != "auto" && p != "device" && p != "surfaceless" && p != "default") {
    throw InputError(
        "", "platform",
        "unknown EGL platform '" + p + "' (expected auto, device, surfaceless or default)");
  }
  std::string tried;
  std::string platform;
  auto attempt = [&](const char* name, auto&& fn) {
    if (!impl.display && (p == "auto" || p == name)) {
      std::string why = fn();
      if (why.empty()) {
        if (platform.empty()) platform = name;
      } else {
        tried += (tried.empty() ? "" : "; ") + std::string(name) + ": " + why;
      }
    }
  };
  attempt("device", [&] { return TryDevicePlatform(options, impl, platform); });
  // An explicit device index means that device: falling back to another platform could
  // silently run on a different GPU (or on llvmpipe).
  if (options.device_index < 0) {
    attempt("surfaceless", [&] { return TrySurfaceless(options, impl); });
    attempt("default", [&] { return TryDefault(options, impl); });
  }
  if (!impl.display) {
    throw EnvironmentError("no OpenGL ES 3.2 context through EGL (" + tried + ")");
  }
  impl.caps = QueryCaps(platform);
  if (options.debug_output) {
    if (impl.caps.major * 10 + impl.caps.minor >= 32 || gl::HasExtension("GL_KHR_debug")) {
      glEnable(GL_DEBUG_OUTPUT);
      glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
      glDebugMessageCallback(DebugCallback, nullptr);
      glGetError();
    }
  }
  return ctx;
}

const Capabilities& GlContext::caps() const { return impl_->caps; }

void GlContext::MakeCurrent() {
  if (!eglMakeCurrent(impl_->display, impl_->surface, impl_->surface, impl_->context)) {
    throw EnvironmentError(EglError("eglMakeCurrent"));
  }
}

void GlContext::Finish() { glFinish(); }

}  // namespace articover::gpu
