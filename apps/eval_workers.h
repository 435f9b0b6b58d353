// Rendered evaluation over worker processes. Mesa's llvmpipe serves every EGL context of a process
// from one screen and one rasterizer (contexts on several threads queue behind each other there), and
// two threads rendering at once once ended a long evaluation inside its glReadPixels (a segmentation
// fault, found under ThreadSanitizer; docs/eval.md). So `alight eval --camera rendered --threads N`
// runs N processes (`alight eval-worker`, one thread and one Mesa each) that hand their trials back
// line by line; a worker that dies has its unfinished episodes flown again, once, by a new one.
#pragma once

#include <string>
#include <vector>

#include "learning/evaluator.h"

namespace alight::apps {

/// Flies the pilot (a MakePilotFactory spec) on the scenario's episodes (options.episode_list, else
/// options.episodes from options.first_episode) through the rendered camera, with `processing` [s]
/// added to the camera latency. options.threads > 1: that many worker processes (each with
/// LP_NUM_THREADS=0, llvmpipe drawing on the worker's own thread, unless the caller set it);
/// otherwise in this process. The trials come back in episode order, bit-identical to one thread's.
/// Throws std::runtime_error when a worker fails, or dies twice on the same episodes.
std::vector<learning::TrialResult> EvaluateRendered(const std::string& scenario, const std::string& pilot,
                                                    const learning::EvalOptions& options, double processing);

/// `alight eval-worker` (internal: what EvaluateRendered starts).
int RunEvalWorker(int argc, char** argv);

}  // namespace alight::apps
