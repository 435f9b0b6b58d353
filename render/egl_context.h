// A headless OpenGL 3.3 core context through EGL: the EGL device platform where a GPU driver offers
// one, else Mesa's surfaceless platform (llvmpipe on CPU-only machines). No display, no window.
#pragma once

#include <memory>
#include <string>

namespace alight::render {

class EglContext {
 public:
  /// Creates and makes current a context on this thread; throws std::runtime_error naming the EGL
  /// call and its error code (hex) when it cannot.
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  /// "device" or "surfaceless".
  const std::string& platform() const;
  /// GL_VENDOR, GL_RENDERER, GL_VERSION and the EGL vendor/version, one per line.
  std::string Info() const;
  void MakeCurrent();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// This thread's context, made on its first call here and current from then on. The main thread's
/// lives until the process ends (terminating the display at exit unloads Mesa's driver, and
/// LeakSanitizer then reports its per-thread state from an unknown module); other threads' go with
/// their threads.
EglContext* ThreadEglContext();

/// Throws std::runtime_error "WHAT: GL error 0xNNNN" if glGetError reports one.
void CheckGl(const char* what);

}  // namespace alight::render
