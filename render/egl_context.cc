// The headless EGL context: the device platform on a non-software device when one works, else Mesa's
// surfaceless platform; every EGL call checked, its error reported in hex.
#include "render/egl_context.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <unistd.h>

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>

#include "render/gl_lock.h"

namespace alight::render {
namespace {

std::string Hex(unsigned value) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%04X", value);
  return buf;
}

std::string EglError(const char* what) { return std::string(what) + ": EGL error " + Hex(eglGetError()); }

bool HasExtension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
    const bool starts = p == list || p[-1] == ' ';
    const bool ends = p[n] == '\0' || p[n] == ' ';
    if (starts && ends) return true;
  }
  return false;
}

// EGL displays are per (platform, native display) singletons and eglTerminate is not reference
// counted: several contexts (threads) may share one display, so the last one out terminates it.
std::mutex display_mutex;
std::map<EGLDisplay, int> display_users;

// Initialises the display and counts its user under one lock, so that another thread's last release
// cannot terminate it between the two. False when eglInitialize fails (nothing counted).
bool AcquireDisplay(EGLDisplay dpy) {
  std::lock_guard<std::mutex> lock(display_mutex);
  EGLint major = 0, minor = 0;
  if (!eglInitialize(dpy, &major, &minor)) return false;
  ++display_users[dpy];
  return true;
}

void ReleaseDisplay(EGLDisplay dpy) {
  std::lock_guard<std::mutex> lock(display_mutex);
  auto it = display_users.find(dpy);
  if (it == display_users.end()) return;
  if (--it->second == 0) {
    display_users.erase(it);
    if (!eglTerminate(dpy)) std::fprintf(stderr, "alight::render: %s\n", EglError("eglTerminate").c_str());
  }
}

// One device the device platform offers, and why it is or is not preferred.
struct DeviceCandidate {
  EGLDeviceEXT device = nullptr;
  bool software = false;
  bool has_drm_file = false;
};

}  // namespace

std::mutex& GlMutex() {
  static std::mutex m;
  return m;
}

struct EglContext::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  bool display_acquired = false;
  std::string platform;
  std::string info;

  // Initialises display, then a 3.3 core context made current; on failure cleans up and returns the
  // error text (empty on success).
  std::string TryDisplay(EGLDisplay dpy) {
    if (dpy == EGL_NO_DISPLAY) return EglError("eglGetPlatformDisplay");
    if (!AcquireDisplay(dpy)) return EglError("eglInitialize");
    display = dpy;
    display_acquired = true;
    const std::string error = TryContext();
    if (!error.empty()) Release();
    return error;
  }

  std::string TryContext() {
    if (!eglBindAPI(EGL_OPENGL_API)) return EglError("eglBindAPI(EGL_OPENGL_API)");
    // Surface type 0: no window or pbuffer is needed, everything is drawn into an FBO.
    const EGLint config_attribs[] = {
        EGL_SURFACE_TYPE, 0, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8,
        EGL_NONE};
    EGLConfig config = nullptr;
    EGLint num_configs = 0;
    if (!eglChooseConfig(display, config_attribs, &config, 1, &num_configs)) return EglError("eglChooseConfig");
    if (num_configs < 1) return "eglChooseConfig: no config with EGL_OPENGL_BIT";
    const EGLint context_attribs[] = {
        EGL_CONTEXT_MAJOR_VERSION,           3,       EGL_CONTEXT_MINOR_VERSION, 3, EGL_CONTEXT_OPENGL_PROFILE_MASK,
        EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attribs);
    if (context == EGL_NO_CONTEXT) return EglError("eglCreateContext(OpenGL 3.3 core)");
    if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) return EglError("eglMakeCurrent");
    return "";
  }

  void Release() {
    if (display == EGL_NO_DISPLAY) return;
    if (context != EGL_NO_CONTEXT) {
      if (eglGetCurrentContext() == context && !eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT))
        std::fprintf(stderr, "alight::render: %s\n", EglError("eglMakeCurrent(none)").c_str());
      if (!eglDestroyContext(display, context))
        std::fprintf(stderr, "alight::render: %s\n", EglError("eglDestroyContext").c_str());
      context = EGL_NO_CONTEXT;
    }
    // The thread's own EGL state (its bound API and context) goes before the display may be terminated
    // (and Mesa's driver unloaded), or LeakSanitizer finds it, from an unknown module, at exit.
    eglReleaseThread();
    if (display_acquired) ReleaseDisplay(display);
    display_acquired = false;
    display = EGL_NO_DISPLAY;
  }

  // The device platform's devices, hardware (with a DRM node) first; software ones only when
  // allow_software (ALIGHT_EGL_PLATFORM=device).
  static std::vector<DeviceCandidate> Devices(bool allow_software, std::string* why_none) {
    std::vector<DeviceCandidate> out;
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!(HasExtension(client, "EGL_EXT_device_enumeration") || HasExtension(client, "EGL_EXT_device_base")) ||
        !HasExtension(client, "EGL_EXT_platform_device")) {
      *why_none = "device platform: no EGL_EXT_device_enumeration/EGL_EXT_platform_device";
      return out;
    }
    auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    auto query_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
    if (query_devices == nullptr || query_string == nullptr) {
      *why_none = "device platform: eglGetProcAddress(eglQueryDevicesEXT) failed";
      return out;
    }
    EGLint count = 0;
    if (!query_devices(0, nullptr, &count) || count <= 0) {
      *why_none = count <= 0 ? "device platform: no devices" : EglError("eglQueryDevicesEXT");
      return out;
    }
    std::vector<EGLDeviceEXT> devices(static_cast<size_t>(count));
    if (!query_devices(count, devices.data(), &count)) {
      *why_none = EglError("eglQueryDevicesEXT");
      return out;
    }
    devices.resize(static_cast<size_t>(count));
    for (EGLDeviceEXT device : devices) {
      DeviceCandidate c;
      c.device = device;
      const char* ext = query_string(device, EGL_EXTENSIONS);
      c.software = HasExtension(ext, "EGL_MESA_device_software");
      if (HasExtension(ext, "EGL_EXT_device_drm")) {
        const char* file = query_string(device, EGL_DRM_DEVICE_FILE_EXT);
        c.has_drm_file = file != nullptr && file[0] != '\0';
      }
      if (!c.software || allow_software) out.push_back(c);
    }
    // Stable: hardware with a DRM node, other hardware, then software.
    std::stable_sort(out.begin(), out.end(), [](const DeviceCandidate& a, const DeviceCandidate& b) {
      const int ra = a.software ? 2 : (a.has_drm_file ? 0 : 1), rb = b.software ? 2 : (b.has_drm_file ? 0 : 1);
      return ra < rb;
    });
    if (out.empty()) *why_none = "device platform: only software devices";
    return out;
  }
};

EglContext::EglContext() : impl_(std::make_unique<Impl>()) {
  // ALIGHT_EGL_PLATFORM: unset or "auto" (hardware device, else surfaceless), "device" (any device,
  // software included), "surfaceless".
  const char* env = std::getenv("ALIGHT_EGL_PLATFORM");
  const std::string choice = env != nullptr ? env : "auto";
  if (choice != "auto" && choice != "device" && choice != "surfaceless")
    throw std::runtime_error("ALIGHT_EGL_PLATFORM (" + choice + ") must be auto, device or surfaceless");

  const std::lock_guard<std::mutex> gl(GlMutex());
  std::vector<std::string> errors;
  bool ok = false;
  if (choice != "surfaceless") {
    std::string why_none;
    for (const DeviceCandidate& c : Impl::Devices(choice == "device", &why_none)) {
      std::string error = impl_->TryDisplay(eglGetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, c.device, nullptr));
      // A hardware device that a driver could only serve in software is no better than surfaceless.
      if (error.empty() && choice == "auto" && !c.software) {
        const GLubyte* renderer = glGetString(GL_RENDERER);
        const std::string name = renderer != nullptr ? reinterpret_cast<const char*>(renderer) : "";
        if (name.find("llvmpipe") != std::string::npos || name.find("softpipe") != std::string::npos) {
          impl_->Release();
          error = "the device renders in software (" + name + ")";
        }
      }
      if (error.empty()) {
        impl_->platform = "device";
        ok = true;
        break;
      }
      errors.push_back("device platform: " + error);
    }
    if (!why_none.empty()) errors.push_back(why_none);
  }
  if (!ok && choice != "device") {
    const std::string error =
        impl_->TryDisplay(eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr));
    if (error.empty()) {
      impl_->platform = "surfaceless";
      ok = true;
    } else {
      errors.push_back("surfaceless platform: " + error);
    }
  }
  if (!ok) {
    std::string message = "no headless OpenGL 3.3 core context";
    for (const auto& e : errors) message += "; " + e;
    throw std::runtime_error(message);
  }

  // What we got, for logs.
  auto gl_string = [](GLenum name) {
    const GLubyte* s = glGetString(name);
    return s != nullptr ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  auto egl_string = [this](EGLint name) {
    const char* s = eglQueryString(impl_->display, name);
    return s != nullptr ? std::string(s) : std::string("?");
  };
  std::ostringstream info;
  info << "GL_VENDOR: " << gl_string(GL_VENDOR) << "\n"
       << "GL_RENDERER: " << gl_string(GL_RENDERER) << "\n"
       << "GL_VERSION: " << gl_string(GL_VERSION) << "\n"
       << "EGL_VENDOR: " << egl_string(EGL_VENDOR) << "\n"
       << "EGL_VERSION: " << egl_string(EGL_VERSION) << "\n"
       << "EGL platform: " << impl_->platform << "\n";
  impl_->info = info.str();
  CheckGl("EglContext: glGetString");
}

EglContext::~EglContext() {
  const std::lock_guard<std::mutex> gl(GlMutex());
  impl_->Release();
}

const std::string& EglContext::platform() const { return impl_->platform; }

std::string EglContext::Info() const { return impl_->info; }

void EglContext::MakeCurrent() {
  if (eglGetCurrentContext() == impl_->context) return;
  if (!eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context))
    throw std::runtime_error(EglError("eglMakeCurrent"));
}

EglContext* ThreadEglContext() {
  if (gettid() == getpid()) {
    static EglContext* const main_context = new EglContext();
    return main_context;
  }
  thread_local std::unique_ptr<EglContext> own;
  if (!own) own = std::make_unique<EglContext>();
  return own.get();
}

void CheckGl(const char* what) {
  const GLenum error = glGetError();
  if (error == GL_NO_ERROR) return;
  // Drain any further flags so the next check starts clean.
  for (int i = 0; i < 16 && glGetError() != GL_NO_ERROR; ++i) {}
  throw std::runtime_error(std::string(what) + ": GL error " + Hex(error));
}

}  // namespace alight::render
