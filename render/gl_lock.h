// The process's one lock around OpenGL and EGL calls. Mesa's llvmpipe serves every context of a
// process from one screen, and two threads inside it at once have crashed it (a segmentation fault in
// glReadPixels, found under ThreadSanitizer; docs/eval.md). Renderers and EGL contexts take this lock
// around their GL and EGL calls (not around their CPU work), so threads that each own a context can
// share a process safely; rendered evaluation on several cores uses processes instead
// (apps/eval_workers.h), which is also faster.
#pragma once

#include <mutex>

namespace alight::render {

std::mutex& GlMutex();

}  // namespace alight::render
