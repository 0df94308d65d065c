#pragma once
// A headless OpenGL ES 3.2 context through EGL, without any window or display server.
// Platform order: the EGL device platform (EGL_EXT_device_enumeration + EGL_EXT_platform_device,
// the route NVIDIA headless drivers use), then Mesa's surfaceless platform, then the default
// display. One context per thread: a GlContext is current on the thread that created it (or
// the last one that called MakeCurrent). This header includes no EGL/GLES header.
#include <memory>
#include <string>
#include <vector>

namespace articover::gpu {

struct ContextOptions {
  int device_index = -1;          // EGL device to use (--gpu-device N); -1 = first that works
                                  // (hardware before software); >= 0: that device only, no
                                  // fallback to the other platforms
  std::string platform = "auto";  // "auto", "device", "surfaceless" or "default"
  bool debug_output = false;      // GL_KHR_debug messages to stderr
};

/// What the context can do; algorithms pick their fallbacks from this (the paper ran Alg. 3 on
/// devices without image access in geometry shaders). Forced off for tests and fallbacks by the
/// environment variable ARTICOVER_GL_DISABLE=compute,xfb,geometry_image,timer (comma list).
struct Capabilities {
  int major = 0, minor = 0;
  std::string vendor, renderer, version, glsl_version;
  std::string platform;           // which EGL platform gave the context
  bool software = false;          // llvmpipe / softpipe / swrast
  bool compute = false;           // GLES 3.1 compute shaders
  bool image_load_store = false;  // imageLoad/imageStore/imageAtomic* in fragment shaders
  bool atomic_counters = false;   // in fragment shaders
  bool geometry_shader = false;
  bool transform_feedback = false;
  bool geometry_image_access = false;  // texture/image access in geometry shaders (Alg. 2)
  bool timer_query = false;            // GL_EXT_disjoint_timer_query
  int max_texture_size = 0;
  int max_fragment_image_uniforms = 0;
  int max_geometry_image_uniforms = 0;
  std::vector<std::string> forced_off;  // features ARTICOVER_GL_DISABLE turned off
  std::string Describe() const;         // one line: renderer, version, features
};

class GlContext {
 public:
  /// Throws articover::EnvironmentError naming every platform tried and why it failed.
  static std::unique_ptr<GlContext> Create(const ContextOptions& options = {});
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  const Capabilities& caps() const;
  void MakeCurrent();
  /// glFinish: wait for every queued command (used before reading clocks).
  void Finish();

 private:
  GlContext();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace articover::gpu
