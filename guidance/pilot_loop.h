// The pilot loop: every pilot period, ask each active UAV's pilot for its command, then advance the
// episode one pilot period. RunEpisode flies a whole episode this way (simulate, eval); the
// learning environment and alight render use the same two steps with their own hooks.
#pragma once

#include <functional>
#include <vector>

#include "engine/episode.h"
#include "engine/flight_log.h"
#include "guidance/pilot.h"

namespace alight::guidance {

/// Called at every pilot step with what the pilot saw and did (trajectories, video, metrics).
using PilotStepObserver = std::function<void(int uav, const Observation& seen, const PilotAction& action)>;

/// Observes each active UAV, in order, and sets what its pilot answers; a nullptr pilot leaves that
/// UAV's command as its driver set it (the learner's UAV in the training environment).
void AskPilots(engine::Episode* episode, const std::vector<Pilot*>& pilots,
               const PilotStepObserver& observer = nullptr);

/// Runs an episode to its end with one pilot per UAV, each asked at the task's pilot rate; appends a
/// row per UAV every `log_every` physics steps to `log` when given (and one at the end), and tells
/// `observer` of each pilot step.
void RunEpisode(engine::Episode* episode, const std::vector<Pilot*>& pilots, engine::FlightLogWriter* log,
                int log_every = 1, const PilotStepObserver& observer = nullptr);

}  // namespace alight::guidance
