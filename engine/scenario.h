// A concrete scenario in engine terms: everything one episode needs, plain values only (no
// distributions). scenarios/ fills it from a YAML file; engine/episode.* runs it. Validate() beside
// each struct holds its rules (the scenario file's ranges), so a scenario built in C++ is checked too.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "common/enum_names.h"
#include "common/field_error.h"
#include "engine/wind.h"
#include "engine/world.h"
#include "vehicles/carrier_motion.h"
#include "vehicles/multicopter.h"

namespace alight::engine {

/// One UAV of the episode.
struct UavSpec {
  std::string vehicle;  ///< the vehicle file as named in the scenario
  std::shared_ptr<const vehicles::MulticopterModel> model;
  Eigen::Vector3d position = {0.0, 0.0, 10.0};         ///< [m] start, relative to the pad centre at t = 0 (W axes)
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< [m/s] start velocity in W
  double yaw_deg = 0.0;                                ///< [deg] start heading, held by the outer loop
  Eigen::Vector3d external_force =
      Eigen::Vector3d::Zero();  ///< [N] constant force in W (the paper's "small external forces")
  double start_time = 0.0;      ///< [s] the UAV holds its start position until then (e.g. to land one after another)
};

/// One ArUco marker of the pad: its id, its side and its centre from the pad centre (pad axes, those of
/// the deck). Every marker is drawn with a white quiet zone of one cell around it.
struct MarkerSpec {
  int id = 0;
  double size = 0.8;                                 ///< [m] side of the marker (its black border included)
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();  ///< [m] its centre from the pad centre
};

/// The landing pad on the deck: a square with an orange ring, a white field and one or more ArUco
/// markers (drawn by the renderer; the tracker takes the pad's pose from every whole marker). A
/// marker may lie beside the others or nested inside a larger one (on its cells: a small marker at the
/// centre keeps the pad measurable down to touchdown, docs/scenario-format.md).
struct PadSpec {
  double size = 1.0;                                 ///< [m] side of the pad
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();  ///< [m] pad centre from the deck centre, deck axes
  std::string dictionary = "DICT_4X4_50";            ///< OpenCV ArUco dictionary, one of kMarkerDictionaries
  std::vector<MarkerSpec> markers = {MarkerSpec{}};  ///< at least one; the largest is drawn first
  /// [m] the smallest and the largest marker's side.
  double SmallestMarker() const;
  double LargestMarker() const;
  /// [m] width of the orange ring at the pad's edge: 0.3 x (size - the largest marker's side).
  double RingWidth() const { return 0.3 * (size - LargestMarker()); }
  /// [m] marker i's corners in pad axes, in ArUco's order: the marker image's top-left, top-right,
  /// bottom-right, bottom-left (its top toward +Y of the pad, its left toward -X).
  std::array<Eigen::Vector2d, 4> MarkerCorners(int i) const;
};

/// The ArUco dictionaries a pad's marker may use, by OpenCV name.
inline constexpr std::array<std::string_view, 9> kMarkerDictionaries{
    "DICT_4X4_50", "DICT_4X4_100", "DICT_4X4_250", "DICT_5X5_50",        "DICT_5X5_100",
    "DICT_6X6_50", "DICT_6X6_250", "DICT_7X7_50",  "DICT_ARUCO_ORIGINAL"};
/// The largest marker id of a dictionary of kMarkerDictionaries (its size - 1), -1 for other names.
int MaxMarkerId(std::string_view dictionary);
/// Bits per side of a dictionary's markers (4 for DICT_4X4_*, 5 for DICT_ARUCO_ORIGINAL), -1 for other
/// names. A marker is that many cells plus a one-cell black border on each side.
int MarkerBits(std::string_view dictionary);

/// What the UAVs land on.
struct CarrierSpec {
  enum class Kind { kPad, kTruck, kBoat };
  Kind kind = Kind::kPad;
  vehicles::PadMotionParams pad_motion;  ///< kPad: fixed, or the paper's moving target
  vehicles::TruckParams truck;
  vehicles::BoatParams boat;
  Eigen::Vector2d deck_size = {2.0, 2.0};  ///< [m] length (along X_C) and width of the deck
  double deck_thickness = 0.1;             ///< [m]; a pad (kPad) lies on the ground, its top this high
  PadSpec pad;
};

/// The oracle's model of the rendered tracker's error, fitted to rendered flights by `alight tracker
/// fit` (docs/tracker.md; the shipped fit: models/tracker_error.yaml, whose numbers
/// ShippedTrackerError() holds; the side bins below are the fit's). A marker fix's pixel error per axis has sigma^2 =
/// base^2 + (size x 12 px / side)^2 + (angle x tan(view angle))^2, side the largest whole marker's shortest side [px],
/// view the angle of the pad off the optical axis; the tracker misses a marker the visibility rule counts as readable
/// in miss_rate[k] of the frames whose side is in [miss_side_px[k], miss_side_px[k + 1]).
struct TrackerErrorModel {
  bool enabled = true;    ///< false (`tracker_error: none`): the configured pixel noise only
  double base_px = 0.0;   ///< [px]
  double size_px = 0.0;   ///< [px] at a 12 px marker
  double angle_px = 0.0;  ///< [px] per unit tan(view angle)
  /// [px] lower edges of the side bins: 1 px wide near the rule's 12 px floor, where the tracker's
  /// reading of a 4x4 marker goes from none to all (docs/tracker.md), then everything from 16 px up.
  std::array<double, 4> miss_side_px = {12, 13, 14, 16};
  std::array<double, 4> miss_rate = {0, 0, 0, 0};  ///< [-] per bin
  /// [px] the marker pose's depth error as an error of the marker's side: sigma_z = z depth_px / side
  /// (depth from the apparent size). 0 (a model file without it): z sqrt(2) max(sigma, 0.05) / side, a
  /// side's two edges each to the fix's pixel sigma. The pose's lateral error follows it along the ray.
  double depth_px = 0.0;
  /// [px] the side's mean error (read short: the depth long), depth_bias_px + depth_clip_px x the
  /// pad white's share above the 8-bit clip (engine::ClipShare of engine::WhiteLevel, which the
  /// oracle computes from the scenario's appearance): a clipped edge reads toward its dark side, so
  /// bright light shrinks the marker. depth_px is then the scatter about it. 0 and 0 (a model file
  /// without them): none.
  double depth_bias_px = 0.0;
  double depth_clip_px = 0.0;
  /// Where the oracle draws this error from (set by an evaluation, never read from a file). 0: with the
  /// configured pixel noise, one Gaussian of their combined sigma from the camera's draws. k >= 1:
  /// apart from it, from its own stream k (the error, the depth error, the misses), while the pixel
  /// noise and the dropouts keep the camera's draws, as a frame source's fix has them
  /// (OracleCamera::TakeProcessedFrame): `bench vision`'s oracle against itself under other draws.
  int stream = 0;
  double Sigma(double side_px, double tan_view) const;  ///< [px]
  double MissRate(double side_px) const;
  /// [m] sigma_z of a marker pose at depth z [m] from a marker side_px [px] a side, whose fix has the
  /// pixel sigma px_sigma [px].
  double DepthSigma(double z, double side_px, double px_sigma) const;
  /// [m] the mean depth error of that pose when the pad's white is at grey level white (1: 255):
  /// z (depth_bias_px + depth_clip_px ClipShare(white)) / side.
  double DepthBias(double z, double side_px, double white) const;
};
/// The shipped fit (models/tracker_error.yaml), the default of every camera.
TrackerErrorModel ShippedTrackerError();

/// The gimbaled down-looking camera (paper Figs. 3-4): Z of the camera stays along -Z_W, the top of
/// the image points along the nose's heading. OpenCV pinhole with Brown-Conrady distortion.
struct CameraSpec {
  int width = 640, height = 480;                            ///< [px]
  double fx = 0, fy = 0, cx = 0, cy = 0;                    ///< [px] (from the field of view when not given)
  std::array<double, 5> distortion = {0, 0, 0, 0, 0};       ///< k1, k2, p1, p2, k3
  double rate = 30.0;                                       ///< [Hz] frames per second
  double latency = 0.05;                                    ///< [s] from exposure to the pilot
  double pixel_noise = 0.0;                                 ///< [px] Gaussian, per axis
  double dropout = 0.0;                                     ///< [-] probability that a frame yields no detection
  Eigen::Vector3d offset_B = Eigen::Vector3d::Zero();       ///< [m] gimbal centre in B
  TrackerErrorModel tracker_error = ShippedTrackerError();  ///< the oracle's error beyond pixel_noise
};

/// How the rendered pipeline's images look (randomisable, for domain randomisation); of it the oracle
/// reads the pad white's grey level only (engine::WhiteLevel: the tracker error model's depth bias).
struct AppearanceSpec {
  std::string ground = "grass";                     ///< one of kGrounds
  double light = 1.0;                               ///< [-] light intensity, 0.3 (dusk) to 1.5 (bright sun)
  Eigen::Vector3d sun_direction = {0.3, 0.2, 1.0};  ///< toward the sun, W (normalised)
  double haze = 0.0;                                ///< [-] 0 clear to 1 thick
  double glare = 0.0;                               ///< [-] 0 none to 1 strong
  double image_noise = 0.0;                         ///< [grey levels] Gaussian noise std on the 8-bit image
  double blur = 0.0;                                ///< [px] Gaussian blur sigma
};

/// The grounds the renderer draws under the carrier (AppearanceSpec::ground).
inline constexpr std::array<std::string_view, 3> kGrounds{"grass", "asphalt", "water"};

/// Other sensors.
struct SensorSpec {
  RangefinderParams rangefinder;
  double velocity_noise = 0.0;  ///< [m/s] Gaussian on body velocity u, v
  double rate_noise = 0.0;      ///< [rad/s] Gaussian on p, q
};

/// Which observation vector the task's pilot sees: the paper's (eq. 9), `extended` for moving decks
/// (adds the pad's image-plane rate and the previous action), or `estimated` (the extended vector with
/// the pad filter's relative velocity of the deck in place of the image-plane rate); docs/training.md.
enum class TaskObservation { kPaper, kExtended, kEstimated };
inline constexpr auto kTaskObservationNames =
    std::to_array<common::EnumName<TaskObservation>>({{TaskObservation::kPaper, "paper"},
                                                      {TaskObservation::kExtended, "extended"},
                                                      {TaskObservation::kEstimated, "estimated"}});

/// Touchdown criteria (for success in evaluation) and how the episode is flown and ended.
struct EpisodeSpec {
  double time_limit = 60.0;        ///< [s]
  double descent_rate = 0.5;       ///< [m/s] the outer loop's constant descent
  double pilot_rate = 20.0;        ///< [Hz]
  double max_tilt_deg = 20.0;      ///< [deg] the pilot's normalised action 1 maps to this roll or pitch
  bool end_on_target_lost = true;  ///< the paper's termination: the pad leaves the field of view
  double blind_height = 1.0;       ///< [m] below this height above the pad, losing it from view ends nothing (the final
                                   ///< blind descent; the paper cut its AI pilot at 1.5 m)
  TaskObservation observation = TaskObservation::kPaper;  ///< paper (eq. 9), extended or estimated
  double success_radius = 0.5;                            ///< [m] touchdown within this of the pad centre
  double max_vertical_speed = 1.0;                        ///< [m/s] relative to the deck at touchdown
  double max_horizontal_speed = 1.0;                      ///< [m/s]
  double max_tilt_at_touchdown_deg = 15.0;
  // Normalisation of the paper's observation (eq. 9) to [-1, 1].
  double norm_height = 10.0;     ///< [m]
  double norm_velocity = 5.0;    ///< [m/s]
  double norm_rate = 3.0;        ///< [rad/s]
  double norm_angle_deg = 30.0;  ///< [deg]
};

struct Scenario {
  std::string name;
  std::uint64_t seed = 0;
  std::uint64_t episode = 0;
  std::vector<UavSpec> uavs;
  CarrierSpec carrier;
  WindParams wind;
  CameraSpec camera;
  AppearanceSpec appearance;
  SensorSpec sensors;
  EpisodeSpec episode_spec;
};

// The rules of each part, as the scenario file states them (docs/scenario-format.md): the first one
// broken, its field named by the file's keys relative to the part's own key ("mean.speed" for wind,
// "success.radius" for the task), or nullopt.
std::optional<common::FieldError> Validate(const UavSpec& uav);
/// 1 to 64 UAVs, each valid, none starting inside another (1.45 arm lengths apart); fields "uavs[i]...".
std::optional<common::FieldError> ValidateUavs(const std::vector<UavSpec>& uavs);
/// The deck, the pad and its marker, and the motion of the carrier's kind (its model's rules included).
std::optional<common::FieldError> Validate(const PadSpec& pad);
std::optional<common::FieldError> Validate(const CarrierSpec& carrier);
std::optional<common::FieldError> Validate(const TrackerErrorModel& model);
std::optional<common::FieldError> Validate(const CameraSpec& camera);
std::optional<common::FieldError> Validate(const AppearanceSpec& appearance);
std::optional<common::FieldError> Validate(const SensorSpec& sensors);
std::optional<common::FieldError> Validate(const EpisodeSpec& task);
/// Every part, fields named from the top ("wind.mean.speed", "task.time_limit"); Episode throws on it.
std::optional<common::FieldError> Validate(const Scenario& scenario);

}  // namespace alight::engine
