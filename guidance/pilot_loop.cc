// The pilot loop over an episode.
#include "guidance/pilot_loop.h"

#include <stdexcept>

namespace alight::guidance {

void AskPilots(engine::Episode* ep, const std::vector<Pilot*>& pilots, const PilotStepObserver& observer) {
  if (static_cast<int>(pilots.size()) != ep->UavCount())
    throw std::invalid_argument("the pilot loop needs one pilot (or nullptr) per UAV");
  for (int i = 0; i < ep->UavCount(); ++i) {
    if (pilots[i] == nullptr || !ep->Active(i)) continue;
    const Observation o = ep->Observe(i);
    const PilotAction a = pilots[i]->Act(o);
    ep->SetAction(i, a, o);
    if (observer) observer(i, o, a);
  }
}

void RunEpisode(engine::Episode* ep, const std::vector<Pilot*>& pilots, engine::FlightLogWriter* log, int log_every,
                const PilotStepObserver& observer) {
  if (static_cast<int>(pilots.size()) != ep->UavCount())
    throw std::invalid_argument("RunEpisode: one pilot per UAV is needed");
  auto write = [&] {
    if (log)
      for (int i = 0; i < ep->UavCount(); ++i) log->Append(ep->time(), ep->Snapshot(i), ep->ExtraValues(i));
  };
  long long step = 0;
  engine::Episode::StepHooks hooks;
  hooks.before_step = [&] {
    if (step++ % log_every == 0) write();
  };
  while (!ep->Done()) {
    AskPilots(ep, pilots, observer);
    ep->AdvancePilotPeriod(-1, hooks);
  }
  write();
}

}  // namespace alight::guidance
