// The rendered cameras as an episode hook, for `alight eval --camera rendered` and `alight train
// --camera rendered`: every UAV of the episode sees through the EGL renderer and the pad tracker.
#pragma once

#include <memory>

#include "engine/episode.h"
#include "engine/scenario.h"

namespace alight::apps {

/// A hook that attaches a RenderedSource (the episode's appearance) to every UAV of an episode,
/// adding the fixed processing time [s] to the camera latency (so runs are reproducible). One EGL
/// context per calling thread (a context is current on one thread), made on its first call there.
/// Sets OpenCV to one thread (cv::setNumThreads(1)): the callers run one episode per thread.
std::function<std::shared_ptr<void>(engine::Episode&, const engine::Scenario&)> RenderedCameras(double processing);

}  // namespace alight::apps
