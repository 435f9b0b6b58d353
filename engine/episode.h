// One episode of a concrete scenario: the Bullet world with its UAVs and carrier, wind, the oracle
// camera and the sensors, touchdown and the other ends. Its driver (guidance::RunEpisode, the
// learning environment, alight render) asks the pilots and then advances one pilot period at a time.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/enum_names.h"
#include "engine/flight_log.h"
#include "engine/frame_source.h"
#include "engine/observation.h"
#include "engine/scenario.h"
#include "engine/world.h"

namespace alight::engine {

/// kSeaContact: a UAV met the sea around a boat (the waves' surface, vehicles::SeaSurface).
enum class EndReason { kRunning, kTouchdown, kTargetLost, kGroundContact, kTimeLimit, kNonFinite, kSeaContact };
inline constexpr auto kEndReasonNames =
    std::to_array<common::EnumName<EndReason>>({{EndReason::kRunning, "running"},
                                                {EndReason::kTouchdown, "touchdown"},
                                                {EndReason::kTargetLost, "target_lost"},
                                                {EndReason::kGroundContact, "ground_contact"},
                                                {EndReason::kTimeLimit, "time_limit"},
                                                {EndReason::kNonFinite, "non_finite"},
                                                {EndReason::kSeaContact, "sea_contact"}});
std::string EndReasonName(EndReason reason);  ///< NameOf(kEndReasonNames, reason)

/// What touchdown (the first Bullet contact of the UAV with the deck) looked like.
struct Touchdown {
  double t = 0.0;                                    ///< [s]
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();  ///< [m] UAV centre from the pad centre, deck axes
  double distance = 0.0;                             ///< [m] |offset|
  double vertical_speed = 0.0;    ///< [m/s] closing speed along the deck normal (positive: descending onto it)
  double horizontal_speed = 0.0;  ///< [m/s] relative to the deck, in its plane
  double tilt_deg = 0.0;          ///< [deg] between the UAV's Z_B and the deck normal
  bool success = false;           ///< within the task's radius, speeds and tilt, target never lost
};

struct UavOutcome {
  EndReason reason = EndReason::kRunning;
  double t_end = 0.0;  ///< [s]
  std::string detail;  ///< e.g. the non-finite state's reason
  bool touched_down = false;
  Touchdown touchdown;
  bool target_ever_lost = false;  ///< the pad left the field of view while the UAV was active
  double total_reward = 0.0;      ///< sum of eq. (11) over pilot steps with the pad seen
  int pilot_steps = 0;
};

class Episode {
 public:
  /// Throws std::invalid_argument with the first rule the scenario breaks (Validate(const Scenario&)).
  explicit Episode(const Scenario& scenario);
  ~Episode();

  int UavCount() const;
  double time() const;
  bool Done() const;           ///< every UAV has ended
  bool Active(int uav) const;  ///< started and not ended
  const Scenario& scenario() const { return scenario_; }
  const UavOutcome& outcome(int uav) const { return outcomes_.at(uav); }

  /// The observation of `uav` now: samples the rangefinder and sensor noise (call at pilot steps).
  Observation Observe(int uav);
  /// Sets the command the inner loop follows until the next call; also records eq. (11)'s reward of
  /// the observation it answers.
  void SetAction(int uav, const PilotAction& action, const Observation& answered);
  /// One physics step (the world's dt): carrier, wind, camera, world, touchdown and ends.
  void StepPhysics();

  /// [steps] physics steps per pilot period: the task's pilot rate over the world's dt (at least 1).
  long long pilot_every() const;
  /// What a driver runs around each physics step of a pilot period (logs, video, metrics).
  struct StepHooks {
    std::function<void()> before_step;
    std::function<void()> after_step;
  };
  /// Steps the physics for one pilot period: pilot_every() steps, fewer when the episode is done or,
  /// with `watch` >= 0, when that UAV is no longer active. The pilots are asked before it.
  void AdvancePilotPeriod(int watch = -1, const StepHooks& hooks = {});

  /// Switches a UAV's camera from the `oracle` to a frame source (the `rendered` pipeline: renderer
  /// and tracker); nullptr switches back. The source must outlive the episode's use of it.
  void SetFrameSource(int uav, FrameSource* source);
  /// What a UAV's camera sees at time t, as a frame source is asked to draw it (gimbal position,
  /// heading, the deck's pose, the body velocity); the current state's at t = time().
  FrameRequest CameraRequest(int uav, double t) const;
  /// The true (noise-free) deviation of the pad centre from the image centre [px] at the newest frame
  /// (NaN when out of view): the oracle, for comparing a tracker with.
  Eigen::Vector2d TruePadPixel(int uav) const;

  /// Log columns after the standard flight-log ones, and their values for a UAV now.
  static std::vector<std::string> ExtraColumns();
  std::vector<double> ExtraValues(int uav) const;
  UavSnapshot Snapshot(int uav) const;
  /// The largest rotor count of the scenario's vehicles.
  int MaxRotors() const;
  /// The carrier's deck pose now.
  vehicles::CarrierPose CarrierNow() const;

 private:
  // The stages of StepPhysics, in order.
  void StartWaitingUavs();
  void RecordArrivalVelocities();
  void SampleWind();
  void MoveDeck();
  bool StepWorld();
  void TakeCameraFrame(int uav, double t);
  void JudgeEnd(int uav, double t);

  struct Impl;
  Scenario scenario_;
  std::vector<UavOutcome> outcomes_;
  std::unique_ptr<Impl> impl_;
};

/// The reward of equation (11) for normalised pad deviation d: 1 - ((dX/0.6667)^2 + (dY/0.5)^2).
double PaperReward(const Eigen::Vector2d& d_norm);

}  // namespace alight::engine
