// Validate() of a scenario's parts: the scenario file's rules (docs/scenario-format.md) on the engine
// structs, fields named by the file's keys.
#include "engine/scenario.h"

#include <algorithm>
#include <cmath>

#include "engine/appearance.h"

namespace alight::engine {
namespace {

using common::EachInRange;
using common::FieldError;
using common::FormatValue;
using common::InRange;
using Error = std::optional<FieldError>;

constexpr std::size_t kMaxUavs = 64;
constexpr std::size_t kMaxMarkers = 16;
constexpr double kMinMarkerSidePxForModel = 12.0;  // [px] the model's size term is given at this side
constexpr double kMinArcRadius = 5.0;              // [m]
constexpr double kMinWaypointSpacing = 0.1;        // [m]

// The error with its field put under `prefix` ("carrier", "pad.size" -> "carrier.pad.size").
Error Under(const std::string& prefix, Error e) {
  if (e) e->field = prefix + "." + e->field;
  return e;
}

std::string Point(const Eigen::Vector3d& p) {
  return FormatValue(p.x()) + ", " + FormatValue(p.y()) + ", " + FormatValue(p.z());
}

Error ValidatePath(const vehicles::PathParams& p) {
  using Kind = vehicles::PathParams::Kind;
  if (auto e = EachInRange("path.start", p.start, -1e5, 1e5)) return e;
  if (auto e = InRange("path.heading_deg", p.heading_deg, -360, 360)) return e;
  if (auto e = InRange("path.radius", p.radius, -1e5, 1e5)) return e;
  if (p.kind == Kind::kArc && std::abs(p.radius) < kMinArcRadius)
    return FieldError{"path.radius", FormatValue(p.radius), "must be at least 5 m in magnitude"};
  for (std::size_t i = 0; i < p.waypoints.size(); ++i) {
    const std::string wp = "path.waypoints[" + std::to_string(i) + "]";
    const Eigen::Vector2d& w = p.waypoints[i];
    if (auto e = EachInRange(wp, w, -1e5, 1e5)) return e;
    if (i > 0 && (w - p.waypoints[i - 1]).norm() < kMinWaypointSpacing)
      return FieldError{wp, FormatValue(w.x()) + ", " + FormatValue(w.y()),
                        "must be at least 0.1 m from the previous waypoint", true};
  }
  if (p.kind == Kind::kPolyline && p.waypoints.size() < 2)
    return FieldError{"path.waypoints", std::to_string(p.waypoints.size()) + " points", "a polyline needs at least 2"};
  return std::nullopt;
}

Error ValidateTruck(const vehicles::TruckParams& t) {
  if (auto e = ValidatePath(t.path)) return e;
  if (auto e = InRange("deck_height", t.deck_height, 0.0, 10.0)) return e;
  const vehicles::SpeedProfileParams& s = t.speed;
  if (auto e = InRange("speed.speed", s.speed, 0, 60)) return e;
  if (auto e = InRange("speed.target_speed", s.target_speed, 0, 60)) return e;
  if (auto e = InRange("speed.accel", s.accel, 0, 20, true)) return e;
  if (auto e = InRange("speed.start_time", s.start_time, 0, 1e5)) return e;
  if (auto e = InRange("speed.drive_time", s.drive_time, 0, 1e5, true)) return e;
  if (auto e = InRange("speed.stop_time", s.stop_time, 0, 1e5)) return e;
  const vehicles::VibrationParams& v = t.vibration;
  if (auto e = InRange("vibration.heave", v.heave_amplitude, 0, 0.5)) return e;
  if (auto e = InRange("vibration.roll_deg", v.roll_amplitude_deg, 0, 10)) return e;
  if (auto e = InRange("vibration.pitch_deg", v.pitch_amplitude_deg, 0, 10)) return e;
  if (auto e = common::OrderedRange("vibration.frequency", v.frequency_min, v.frequency_max, 0.1, 50)) return e;
  if (auto e = common::IntegerInRange("vibration.components", v.components, 1, 32)) return e;
  if (auto e = InRange("vibration.reference_speed", v.reference_speed, 0, 60, true)) return e;
  return vehicles::Validate(t);
}

Error ValidateBoat(const vehicles::BoatParams& b) {
  if (auto e = EachInRange("start", b.start, -1e5, 1e5)) return e;
  if (auto e = InRange("heading_deg", b.heading_deg, -360, 360)) return e;
  if (auto e = InRange("speed", b.speed, 0, 30)) return e;
  if (auto e = InRange("deck_height", b.deck_height, 0, 30)) return e;
  if (auto e = InRange("length", b.length, 1, 400)) return e;
  if (auto e = InRange("beam", b.beam, 1, 100)) return e;
  if (auto e = InRange("roll_gain", b.roll_gain, 0, 5)) return e;
  if (auto e = InRange("pitch_gain", b.pitch_gain, 0, 5)) return e;
  const vehicles::SeaStateParams& s = b.sea;
  if (auto e = InRange("sea.significant_wave_height", s.significant_wave_height, 0, 15)) return e;
  if (auto e = InRange("sea.peak_period", s.peak_period, 1, 25)) return e;
  if (auto e = InRange("sea.gamma", s.gamma, 1, 7)) return e;
  if (auto e = InRange("sea.direction_deg", s.direction_deg, -360, 360)) return e;
  if (auto e = common::IntegerInRange("sea.components", s.components, 1, 256)) return e;
  return vehicles::Validate(b);
}

Error ValidatePadMotion(const vehicles::PadMotionParams& p) {
  if (auto e = EachInRange("position", p.position, -1e5, 1e5)) return e;
  if (auto e = InRange("yaw_deg", p.yaw_deg, -360, 360)) return e;
  if (auto e = EachInRange("velocity", p.velocity, -30, 30)) return e;
  return vehicles::Validate(p);
}

// The rules of one marker (named "marker.*" for a single-marker pad, "markers[i].*" otherwise).
Error ValidateMarker(const PadSpec& p, int i, int max_id) {
  const MarkerSpec& m = p.markers[i];
  const std::string name = p.markers.size() == 1 ? "marker" : "markers[" + std::to_string(i) + "]";
  if (auto e = common::IntegerInRange(name + ".id", m.id, 0, max_id)) return e;
  if (auto e = InRange(name + ".size", m.size, 0.01, p.size)) return e;
  if (auto e = EachInRange(name + ".offset", m.offset, -p.size, p.size)) return e;
  const double field = p.size / 2 - p.RingWidth();  // the white field inside the ring
  if (std::abs(m.offset.x()) + m.size / 2 > field + 1e-9 || std::abs(m.offset.y()) + m.size / 2 > field + 1e-9)
    return FieldError{
        name,
        "size " + FormatValue(m.size) + " at [" + FormatValue(m.offset.x()) + ", " + FormatValue(m.offset.y()) + "]",
        "must lie inside the pad's white field (" + FormatValue(2 * field) + " m square inside the ring)"};
  const double cells = MarkerBits(p.dictionary) + 2.0;
  for (int j = 0; j < i; ++j) {
    const MarkerSpec& o = p.markers[j];
    if (o.id == m.id) return FieldError{name + ".id", std::to_string(m.id), "must differ from the other markers' ids"};
    // Apart (quiet zones of one cell included), or the smaller with its quiet zone on the larger's cells.
    const MarkerSpec& small = o.size < m.size ? o : m;
    const MarkerSpec& big = o.size < m.size ? m : o;
    const Eigen::Vector2d d = (m.offset - o.offset).cwiseAbs();
    const double apart = (m.size + o.size) / 2 + big.size / cells;
    const double reach = (small.offset - big.offset).cwiseAbs().maxCoeff() + small.size / 2 * (1 + 2 / cells);
    if (d.maxCoeff() >= apart - 1e-9 || reach <= big.size / 2 * (1 - 2 / cells) + 1e-9) continue;
    return FieldError{
        name,
        "size " + FormatValue(m.size) + " at [" + FormatValue(m.offset.x()) + ", " + FormatValue(m.offset.y()) + "]",
        "overlaps marker " + std::to_string(o.id) +
            ": markers must lie apart (with a one-cell quiet zone each) or nested, the smaller with "
            "its quiet zone inside the larger's black border"};
  }
  return std::nullopt;
}

}  // namespace

std::optional<FieldError> Validate(const PadSpec& p) {
  if (auto e = InRange("size", p.size, 0.05, 50, true)) return e;
  if (auto e = EachInRange("offset", p.offset, -50, 50)) return e;
  const int max_id = MaxMarkerId(p.dictionary);
  const std::string dictionary = p.markers.size() == 1 ? "marker.dictionary" : "dictionary";
  if (max_id < 0)
    return FieldError{dictionary, p.dictionary, "must be one of " + common::ListedNames(kMarkerDictionaries), true};
  if (p.markers.empty() || p.markers.size() > kMaxMarkers)
    return FieldError{"markers", std::to_string(p.markers.size()) + " markers",
                      "must list 1 to " + std::to_string(kMaxMarkers) + " markers"};
  for (int i = 0; i < static_cast<int>(p.markers.size()); ++i)
    if (auto e = ValidateMarker(p, i, max_id)) return e;
  return std::nullopt;
}

double PadSpec::SmallestMarker() const {
  double s = markers.empty() ? 0.0 : markers[0].size;
  for (const MarkerSpec& m : markers) s = std::min(s, m.size);
  return s;
}

double PadSpec::LargestMarker() const {
  double s = 0.0;
  for (const MarkerSpec& m : markers) s = std::max(s, m.size);
  return s;
}

std::array<Eigen::Vector2d, 4> PadSpec::MarkerCorners(int i) const {
  const MarkerSpec& m = markers.at(i);
  const double h = m.size / 2;
  return {m.offset + Eigen::Vector2d(-h, h), m.offset + Eigen::Vector2d(h, h), m.offset + Eigen::Vector2d(h, -h),
          m.offset + Eigen::Vector2d(-h, -h)};
}

TrackerErrorModel ShippedTrackerError() {
  // models/tracker_error.yaml (alight tracker fit; how it was made: docs/tracker.md). Keep in step:
  // tests/scenarios/test_tracker_error.cc compares the two.
  TrackerErrorModel m;
  m.base_px = 0.0592;
  m.size_px = 0.1937;
  m.angle_px = 0.0;
  m.depth_px = 0.1376;
  m.depth_bias_px = 0.0570;
  m.depth_clip_px = 1.8676;
  m.miss_rate = {0.9583, 0.6356, 0.0157, 0.0007};
  return m;
}

int MarkerBits(std::string_view dictionary) {
  if (MaxMarkerId(dictionary) < 0) return -1;
  if (dictionary == "DICT_ARUCO_ORIGINAL") return 5;
  return dictionary[5] - '0';  // "DICT_4X4_50"
}

int MaxMarkerId(std::string_view dictionary) {
  if (std::find(kMarkerDictionaries.begin(), kMarkerDictionaries.end(), dictionary) == kMarkerDictionaries.end())
    return -1;
  if (dictionary == "DICT_ARUCO_ORIGINAL") return 1023;
  const std::string_view size = dictionary.substr(dictionary.rfind('_') + 1);  // "DICT_4X4_250": 250 markers
  return size == "50" ? 49 : size == "100" ? 99 : 249;
}

std::optional<FieldError> Validate(const UavSpec& u) {
  if (!u.model) return FieldError{"vehicle", u.vehicle, "has no vehicle model"};
  if (auto e = EachInRange("position", u.position, -1e4, 1e4)) return e;
  if (u.position.z() <= 0.0)
    return FieldError{"position[2]", FormatValue(u.position.z()), "must be > 0 (height above the pad)"};
  if (auto e = EachInRange("velocity", u.velocity, -50, 50)) return e;
  if (auto e = InRange("yaw_deg", u.yaw_deg, -360, 360)) return e;
  if (auto e = EachInRange("external_force", u.external_force, -1e3, 1e3)) return e;
  return InRange("start_time", u.start_time, 0, 1e5);
}

std::optional<FieldError> ValidateUavs(const std::vector<UavSpec>& uavs) {
  if (uavs.empty() || uavs.size() > kMaxUavs)
    return FieldError{"uavs", std::to_string(uavs.size()) + " UAVs", "must be a list of 1 to 64 UAVs"};
  auto name = [](std::size_t i) { return "uavs[" + std::to_string(i) + "]"; };
  for (std::size_t i = 0; i < uavs.size(); ++i)
    if (auto e = Under(name(i), Validate(uavs[i]))) return e;
  // Bodies that overlap at the start are thrown apart by the contact solver (a runaway state): keep
  // the spheres around their collision boxes (arm_length x arm_length x 0.3 arm_length) apart.
  auto reach = [](const UavSpec& u) { return 1.45 * u.model->params.arm_length; };
  for (std::size_t j = 1; j < uavs.size(); ++j)
    for (std::size_t i = 0; i < j; ++i)
      if (const double gap = reach(uavs[i]) + reach(uavs[j]); (uavs[j].position - uavs[i].position).norm() < gap)
        return FieldError{
            name(j) + ".position", Point(uavs[j].position),
            "is within " + FormatValue(gap) + " m of " + name(i) + ".position (the two would start inside each other)"};
  return std::nullopt;
}

std::optional<FieldError> Validate(const CarrierSpec& c) {
  if (auto e = EachInRange("deck.size", c.deck_size, 0.2, 500)) return e;
  if (auto e = InRange("deck.thickness", c.deck_thickness, 0.01, 5, true)) return e;
  if (auto e = Under("pad", Validate(c.pad))) return e;
  const double half_pad = c.pad.size / 2;
  if (std::abs(c.pad.offset[0]) + half_pad > c.deck_size[0] / 2 + 1e-9 ||
      std::abs(c.pad.offset[1]) + half_pad > c.deck_size[1] / 2 + 1e-9)
    return FieldError{
        "pad", "size " + FormatValue(c.pad.size),
        "must fit on the deck (" + FormatValue(c.deck_size[0]) + " x " + FormatValue(c.deck_size[1]) + " m)"};
  switch (c.kind) {
    case CarrierSpec::Kind::kPad: return ValidatePadMotion(c.pad_motion);
    case CarrierSpec::Kind::kTruck: return Under("truck", ValidateTruck(c.truck));
    case CarrierSpec::Kind::kBoat: return Under("boat", ValidateBoat(c.boat));
  }
  return FieldError{"kind", std::to_string(static_cast<int>(c.kind)), "is not a carrier kind"};
}

double TrackerErrorModel::Sigma(double side_px, double tan_view) const {
  if (!enabled) return 0.0;
  const double s = size_px * kMinMarkerSidePxForModel / std::max(side_px, 1.0), a = angle_px * tan_view;
  return std::sqrt(base_px * base_px + s * s + a * a);
}

double TrackerErrorModel::DepthSigma(double z, double side_px, double px_sigma) const {
  const double side_error = enabled && depth_px > 0.0 ? depth_px : std::sqrt(2.0) * std::max(px_sigma, 0.05);
  return z * side_error / std::max(side_px, 1.0);
}

double TrackerErrorModel::DepthBias(double z, double side_px, double white) const {
  if (!enabled) return 0.0;
  return z * (depth_bias_px + depth_clip_px * ClipShare(white)) / std::max(side_px, 1.0);
}

double TrackerErrorModel::MissRate(double side_px) const {
  if (!enabled) return 0.0;
  double rate = 0.0;
  for (size_t k = 0; k < miss_side_px.size(); ++k)
    if (side_px >= miss_side_px[k]) rate = miss_rate[k];
  return rate;
}

std::optional<FieldError> Validate(const TrackerErrorModel& m) {
  if (auto e = InRange("base_px", m.base_px, 0, 100)) return e;
  if (auto e = InRange("size_px", m.size_px, 0, 100)) return e;
  if (auto e = InRange("angle_px", m.angle_px, 0, 100)) return e;
  if (auto e = InRange("depth_px", m.depth_px, 0, 100)) return e;
  if (auto e = InRange("depth_bias_px", m.depth_bias_px, -100, 100)) return e;
  if (auto e = InRange("depth_clip_px", m.depth_clip_px, 0, 100)) return e;
  if (auto e = EachInRange("miss_rate", m.miss_rate, 0, 1)) return e;
  return std::nullopt;
}

std::optional<FieldError> Validate(const CameraSpec& c) {
  if (auto e = InRange("resolution[0]", c.width, 16, 8192)) return e;
  if (auto e = InRange("resolution[1]", c.height, 16, 8192)) return e;
  if (auto e = common::Positive("intrinsics.fx", c.fx)) return e;
  if (auto e = common::Positive("intrinsics.fy", c.fy)) return e;
  if (auto e = InRange("intrinsics.cx", c.cx, 0, c.width)) return e;
  if (auto e = InRange("intrinsics.cy", c.cy, 0, c.height)) return e;
  if (auto e = EachInRange("distortion", c.distortion, -2, 2)) return e;
  if (auto e = InRange("rate", c.rate, 1, 1000)) return e;
  if (auto e = InRange("latency", c.latency, 0, 2)) return e;
  if (auto e = InRange("pixel_noise", c.pixel_noise, 0, 100)) return e;
  if (auto e = InRange("dropout", c.dropout, 0, 1)) return e;
  if (auto e = Under("tracker_error", Validate(c.tracker_error))) return e;
  return EachInRange("offset", c.offset_B, -5, 5);
}

std::optional<FieldError> Validate(const AppearanceSpec& a) {
  if (std::find(kGrounds.begin(), kGrounds.end(), a.ground) == kGrounds.end())
    return FieldError{"ground", a.ground, "must be one of " + common::ListedNames(kGrounds), true};
  if (auto e = InRange("light", a.light, 0.05, 3)) return e;
  if (auto e = EachInRange("sun_direction", a.sun_direction, -1, 1)) return e;
  if (a.sun_direction.z() <= 0)
    return FieldError{"sun_direction[2]", FormatValue(a.sun_direction.z()), "must be > 0 (the sun above the horizon)"};
  if (auto e = InRange("haze", a.haze, 0, 1)) return e;
  if (auto e = InRange("glare", a.glare, 0, 1)) return e;
  if (auto e = InRange("image_noise", a.image_noise, 0, 64)) return e;
  return InRange("blur", a.blur, 0, 10);
}

std::optional<FieldError> Validate(const SensorSpec& s) {
  const RangefinderParams& r = s.rangefinder;
  if (auto e = InRange("rangefinder.min_range", r.min_range, 0, 10)) return e;
  if (auto e = InRange("rangefinder.max_range", r.max_range, 0.5, 1000)) return e;
  if (auto e = InRange("rangefinder.noise", r.noise_std, 0, 5)) return e;
  if (r.min_range >= r.max_range)
    return FieldError{"rangefinder.min_range", FormatValue(r.min_range), "must be < max_range"};
  if (auto e = InRange("velocity_noise", s.velocity_noise, 0, 10)) return e;
  return InRange("rate_noise", s.rate_noise, 0, 10);
}

std::optional<FieldError> Validate(const EpisodeSpec& t) {
  if (auto e = InRange("time_limit", t.time_limit, 0.1, 3600)) return e;
  if (auto e = InRange("descent_rate", t.descent_rate, 0, 5)) return e;
  if (auto e = InRange("pilot_rate", t.pilot_rate, 1, 1000)) return e;
  if (auto e = InRange("max_tilt_deg", t.max_tilt_deg, 1, 45)) return e;
  if (auto e = InRange("blind_height", t.blind_height, 0, 100)) return e;
  if (common::NameOf(kTaskObservationNames, t.observation) == "?")
    return FieldError{"observation", std::to_string(static_cast<int>(t.observation)),
                      "must be " + common::AllowedNames(kTaskObservationNames)};
  if (auto e = InRange("success.radius", t.success_radius, 0.01, 100, true)) return e;
  if (auto e = InRange("success.max_vertical_speed", t.max_vertical_speed, 0.01, 20, true)) return e;
  if (auto e = InRange("success.max_horizontal_speed", t.max_horizontal_speed, 0.01, 20, true)) return e;
  if (auto e = InRange("success.max_tilt_deg", t.max_tilt_at_touchdown_deg, 0.1, 90, true)) return e;
  if (auto e = InRange("normalisation.height", t.norm_height, 0.1, 1000, true)) return e;
  if (auto e = InRange("normalisation.velocity", t.norm_velocity, 0.1, 100, true)) return e;
  if (auto e = InRange("normalisation.rate", t.norm_rate, 0.1, 100, true)) return e;
  return InRange("normalisation.angle_deg", t.norm_angle_deg, 1, 90);
}

std::optional<FieldError> Validate(const Scenario& s) {
  if (auto e = ValidateUavs(s.uavs)) return e;
  if (auto e = Under("carrier", Validate(s.carrier))) return e;
  if (auto e = Under("wind", Validate(s.wind))) return e;
  if (auto e = Under("camera", Validate(s.camera))) return e;
  if (auto e = Under("appearance", Validate(s.appearance))) return e;
  if (auto e = Under("sensors", Validate(s.sensors))) return e;
  return Under("task", Validate(s.episode_spec));
}

}  // namespace alight::engine
