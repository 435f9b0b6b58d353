// Scenario file parser: YAML -> engine::Scenario; the engine's Validate()s judge it, named by file, line and key.
#include "scenarios/scenario_file.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <string_view>
#include <system_error>

#include "common/csv.h"
#include "common/enum_names.h"
#include "common/input_error.h"
#include "scenarios/scenario_names.h"
#include "scenarios/vehicle_file.h"

namespace alight::scenarios {
namespace {

namespace fs = std::filesystem;
using engine::Scenario;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Join(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

// The node at a dotted path of the document ("carrier.truck.path.waypoints[1][0]"), if it is there.
std::optional<YAML::Node> NodeAt(const YAML::Node& n, std::string_view path) {
  if (!n.IsDefined()) return std::nullopt;
  if (path.empty()) return n;
  if (path[0] == '[') {
    const size_t close = path.find(']');
    if (close == std::string_view::npos || !n.IsSequence()) return std::nullopt;
    const size_t i = std::stoul(std::string(path.substr(1, close - 1)));
    if (i >= n.size()) return std::nullopt;
    return NodeAt(n[i], path.substr(close + 1));
  }
  if (path[0] == '.') path.remove_prefix(1);
  const std::string key(path.substr(0, path.find_first_of(".[")));
  if (!n.IsMap()) return std::nullopt;
  return NodeAt(n[key], path.substr(key.size()));
}

// Typed reads over a common::YamlReader. The rules of what is read are the engine's Validate()s, whose
// errors Check() reports at the field's line; what stays here is what the engine never sees (fov_deg,
// given focal lengths, a sea state code, the vehicle's drag, whole pixels) and which keys go together.
class Fields {
 public:
  Fields(common::YamlReader* r, const YAML::Node& doc) : r_(r), doc_(doc) {}
  common::YamlReader& r() { return *r_; }

  /// Reads map[key] into *v if present; checks lo <= v <= hi (or strict when open).
  void Num(const YAML::Node& map, const std::string& prefix, const std::string& key, double* v, double lo = -kInf,
           double hi = kInf, bool lo_open = false) {
    const YAML::Node n = map[key];
    if (!n) return;
    const std::string path = Join(prefix, key);
    *v = r_->Number(n, path);
    CheckRange(n, path, *v, lo, hi, lo_open);
  }
  void Int(const YAML::Node& map, const std::string& prefix, const std::string& key, int* v) {
    if (const YAML::Node n = map[key]) *v = r_->Integer(n, Join(prefix, key));
  }
  void Bool(const YAML::Node& map, const std::string& prefix, const std::string& key, bool* v) {
    const YAML::Node n = map[key];
    if (!n) return;
    const std::string s = r_->String(n, Join(prefix, key));
    if (s == "true")
      *v = true;
    else if (s == "false")
      *v = false;
    else
      r_->Fail(n, Join(prefix, key), s, "must be true or false");
  }
  template <int N>
  void Vec(const YAML::Node& map, const std::string& prefix, const std::string& key, Eigen::Matrix<double, N, 1>* v,
           double lo = -kInf, double hi = kInf) {
    const YAML::Node n = map[key];
    if (!n) return;
    const std::string path = Join(prefix, key);
    if (!n.IsSequence() || n.size() != N)
      r_->Fail(n, path, common::Describe(n), "must be a list of " + std::to_string(N) + " numbers");
    for (int i = 0; i < N; ++i) {
      const std::string p = path + "[" + std::to_string(i) + "]";
      (*v)[i] = r_->Number(n[i], p);
      CheckRange(n[i], p, (*v)[i], lo, hi, false);
    }
  }
  /// A [low, high] pair.
  void Pair(const YAML::Node& map, const std::string& prefix, const std::string& key, double* a, double* b) {
    Eigen::Vector2d v(*a, *b);
    Vec<2>(map, prefix, key, &v);
    *a = v[0];
    *b = v[1];
  }
  /// One of a table's names, read into its value (`fallback` when the key is absent).
  template <class Table, class E>
  E Choice(const YAML::Node& map, const std::string& prefix, const std::string& key, const Table& table, E fallback) {
    const YAML::Node n = map[key];
    if (!n) return fallback;
    const std::string s = r_->String(n, Join(prefix, key));
    if (const std::optional<E> v = common::FromName(table, s)) return *v;
    r_->Fail(n, Join(prefix, key), s, "must be one of " + common::ListedNames(table));
  }
  /// One of a list of strings (`fallback` when the key is absent).
  template <std::size_t N>
  std::string OneOf(const YAML::Node& map, const std::string& prefix, const std::string& key,
                    const std::array<std::string_view, N>& names, const std::string& fallback) {
    const YAML::Node n = map[key];
    if (!n) return fallback;
    const std::string s = r_->String(n, Join(prefix, key));
    if (std::find(names.begin(), names.end(), s) == names.end())
      r_->Fail(n, Join(prefix, key), s, "must be one of " + common::ListedNames(names));
    return s;
  }
  /// Fails unless lo <= v <= hi (lo < v when lo_open).
  void CheckRange(const YAML::Node& n, const std::string& path, double v, double lo, double hi, bool lo_open) {
    if (auto e = common::InRange(path, v, lo, hi, lo_open))
      r_->Fail(n, path, n.IsScalar() ? n.Scalar() : common::Describe(n), e->rule);
  }
  /// Fails with the error a Validate() found in the part under `prefix`, at its field's line; a
  /// field's own value shows as the file holds it (as written, or as drawn), the way reads show it.
  void Check(const std::string& prefix, const std::optional<common::FieldError>& e) {
    if (!e) return;
    const std::string path = Join(prefix, e->field);
    std::string value = e->value;
    if (const std::optional<YAML::Node> n = e->own_value ? NodeAt(doc_, path) : std::nullopt)
      value = n->IsScalar() ? n->Scalar() : common::Describe(*n);
    r_->FailAt(path, value, e->rule);
  }

 private:
  common::YamlReader* r_;
  YAML::Node doc_;
};

// Vehicle models already compiled for this scenario, by file: 64 UAVs of one type load it once.
using ModelCache = std::map<std::string, std::shared_ptr<const vehicles::MulticopterModel>>;

void ParseUav(Fields& f, const YAML::Node& n, const std::string& path, const fs::path& base, ModelCache* models,
              engine::UavSpec* u) {
  f.r().RequireMap(n, path, {"vehicle", "position", "velocity", "yaw_deg", "external_force", "start_time", "drag"});
  const YAML::Node v = f.r().Required(n, path, "vehicle");
  u->vehicle = f.r().String(v, Join(path, "vehicle"));
  const fs::path beside = base / u->vehicle;
  std::error_code ec;  // a name the OS rejects (too long, say) is no file
  const std::string file = fs::is_regular_file(beside, ec) ? beside.string() : ResolveVehiclePath(u->vehicle);
  if (!fs::is_regular_file(file, ec))
    f.r().Fail(v, Join(path, "vehicle"), u->vehicle,
               "is neither a vehicle file nor a shipped vehicle (paper-quad, t810-hexa)");
  auto& model = (*models)[file];
  if (!model) model = LoadVehicleModel(file);
  u->model = model;
  if (n["drag"]) {
    // The scenario's drag replaces the vehicle file's (so wind acts, and drag can be randomised).
    vehicles::MulticopterParams p = u->model->params;
    f.Vec<3>(n, path, "drag", &p.drag_linear, 0.0, 100.0);
    if (auto e = vehicles::Validate(p)) f.r().FailAt(Join(path, e->field), e->value, e->rule);
    u->model = std::make_shared<const vehicles::MulticopterModel>(vehicles::Compile(p));
  }
  f.Vec<3>(n, path, "position", &u->position);
  f.Vec<3>(n, path, "velocity", &u->velocity);
  f.Num(n, path, "yaw_deg", &u->yaw_deg);
  f.Vec<3>(n, path, "external_force", &u->external_force);
  f.Num(n, path, "start_time", &u->start_time);
  f.Check(path, engine::Validate(*u));
}

// A pad: one marker (`marker:`, the first format) or a layout of several (`dictionary:` and `markers:`).
void ParsePad(Fields& f, const YAML::Node& n, const std::string& path, engine::PadSpec* p) {
  f.r().RequireMap(n, path, {"size", "offset", "marker", "dictionary", "markers"});
  f.Num(n, path, "size", &p->size);
  f.Vec<2>(n, path, "offset", &p->offset);
  p->markers = {engine::MarkerSpec{0, 0.8 * p->size}};
  if (n["marker"] && (n["markers"] || n["dictionary"]))
    f.r().Fail(n["marker"], Join(path, "marker"), "a marker",
               "give either marker (one) or dictionary and markers (a layout), not both");
  if (const YAML::Node m = n["marker"]) {
    const std::string mp = Join(path, "marker");
    f.r().RequireMap(m, mp, {"dictionary", "id", "size"});
    p->dictionary = f.OneOf(m, mp, "dictionary", engine::kMarkerDictionaries, p->dictionary);
    f.Int(m, mp, "id", &p->markers[0].id);
    f.Num(m, mp, "size", &p->markers[0].size);
  }
  p->dictionary = f.OneOf(n, path, "dictionary", engine::kMarkerDictionaries, p->dictionary);
  if (const YAML::Node list = n["markers"]) {
    const std::string lp = Join(path, "markers");
    if (!list.IsSequence() || list.size() == 0)
      f.r().Fail(list, lp, common::Describe(list), "must be a list of markers ({id, size, offset})");
    p->markers.assign(list.size(), engine::MarkerSpec{});
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string mp = lp + "[" + std::to_string(i) + "]";
      f.r().RequireMap(list[i], mp, {"id", "size", "offset"});
      if (!list[i]["id"]) f.r().Fail(list[i], mp + ".id", "missing", "every marker needs its id");
      if (!list[i]["size"]) f.r().Fail(list[i], mp + ".size", "missing", "every marker needs its size [m]");
      f.Int(list[i], mp, "id", &p->markers[i].id);
      f.Num(list[i], mp, "size", &p->markers[i].size);
      f.Vec<2>(list[i], mp, "offset", &p->markers[i].offset);
    }
  }
}

void ParsePath(Fields& f, const YAML::Node& n, const std::string& path, vehicles::PathParams* p) {
  f.r().RequireMap(n, path, {"type", "start", "heading_deg", "radius", "waypoints", "spline"});
  p->kind = f.Choice(n, path, "type", kPathKindNames, vehicles::PathParams::Kind::kStraight);
  f.Vec<2>(n, path, "start", &p->start);
  f.Num(n, path, "heading_deg", &p->heading_deg);
  f.Num(n, path, "radius", &p->radius);
  f.Bool(n, path, "spline", &p->spline);
  if (const YAML::Node w = n["waypoints"]) {
    const std::string wp = Join(path, "waypoints");
    if (!w.IsSequence()) f.r().Fail(w, wp, common::Describe(w), "must be a list of [x, y] points");
    p->waypoints.clear();
    for (size_t i = 0; i < w.size(); ++i) {
      const std::string ip = wp + "[" + std::to_string(i) + "]";
      if (!w[i].IsSequence() || w[i].size() != 2) f.r().Fail(w[i], ip, common::Describe(w[i]), "must be [x, y]");
      Eigen::Vector2d q;
      for (int k = 0; k < 2; ++k) q[k] = f.r().Number(w[i][k], ip + "[" + std::to_string(k) + "]");
      p->waypoints.push_back(q);
    }
  }
}

void ParseTruck(Fields& f, const YAML::Node& n, const std::string& path, vehicles::TruckParams* t) {
  f.r().RequireMap(n, path, {"path", "speed", "vibration", "deck_height"});
  if (const YAML::Node p = n["path"]) ParsePath(f, p, Join(path, "path"), &t->path);
  f.Num(n, path, "deck_height", &t->deck_height);
  if (const YAML::Node s = n["speed"]) {
    const std::string sp = Join(path, "speed");
    f.r().RequireMap(s, sp, {"profile", "speed", "target_speed", "accel", "start_time", "drive_time", "stop_time"});
    t->speed.kind = f.Choice(s, sp, "profile", kSpeedProfileNames, vehicles::SpeedProfileParams::Kind::kConstant);
    f.Num(s, sp, "speed", &t->speed.speed);
    f.Num(s, sp, "target_speed", &t->speed.target_speed);
    f.Num(s, sp, "accel", &t->speed.accel);
    f.Num(s, sp, "start_time", &t->speed.start_time);
    f.Num(s, sp, "drive_time", &t->speed.drive_time);
    f.Num(s, sp, "stop_time", &t->speed.stop_time);
  }
  if (const YAML::Node v = n["vibration"]) {
    const std::string vp = Join(path, "vibration");
    f.r().RequireMap(v, vp, {"heave", "roll_deg", "pitch_deg", "frequency", "components", "reference_speed"});
    f.Num(v, vp, "heave", &t->vibration.heave_amplitude);
    f.Num(v, vp, "roll_deg", &t->vibration.roll_amplitude_deg);
    f.Num(v, vp, "pitch_deg", &t->vibration.pitch_amplitude_deg);
    f.Pair(v, vp, "frequency", &t->vibration.frequency_min, &t->vibration.frequency_max);
    f.Int(v, vp, "components", &t->vibration.components);
    f.Num(v, vp, "reference_speed", &t->vibration.reference_speed);
  }
}

// WMO sea state codes: middle of the code's significant height range and its modal period.
bool SeaStateCode(int code, double* hs, double* tp) {
  static const double kHs[] = {0.0, 0.05, 0.3, 0.88, 1.88, 3.25, 5.0, 7.5};
  static const double kTp[] = {0.0, 2.0, 4.8, 7.5, 8.8, 9.7, 12.4, 15.0};
  if (code < 1 || code > 7) return false;
  *hs = kHs[code];
  *tp = kTp[code];
  return true;
}

void ParseBoat(Fields& f, const YAML::Node& n, const std::string& path, vehicles::BoatParams* b) {
  f.r().RequireMap(
      n, path, {"start", "heading_deg", "speed", "sea", "deck_height", "length", "beam", "roll_gain", "pitch_gain"});
  f.Vec<2>(n, path, "start", &b->start);
  f.Num(n, path, "heading_deg", &b->heading_deg);
  f.Num(n, path, "speed", &b->speed);
  f.Num(n, path, "deck_height", &b->deck_height);
  f.Num(n, path, "length", &b->length);
  f.Num(n, path, "beam", &b->beam);
  f.Num(n, path, "roll_gain", &b->roll_gain);
  f.Num(n, path, "pitch_gain", &b->pitch_gain);
  if (const YAML::Node s = n["sea"]) {
    const std::string sp = Join(path, "sea");
    f.r().RequireMap(s, sp,
                     {"state", "significant_wave_height", "peak_period", "gamma", "direction_deg", "components"});
    if (const YAML::Node code = s["state"]) {
      const int c = f.r().Integer(code, Join(sp, "state"));
      if (!SeaStateCode(c, &b->sea.significant_wave_height, &b->sea.peak_period))
        f.r().Fail(code, Join(sp, "state"), code.Scalar(), "must be a WMO sea state code in [1, 7]");
    }
    f.Num(s, sp, "significant_wave_height", &b->sea.significant_wave_height);
    f.Num(s, sp, "peak_period", &b->sea.peak_period);
    f.Num(s, sp, "gamma", &b->sea.gamma);
    f.Num(s, sp, "direction_deg", &b->sea.direction_deg);
    f.Int(s, sp, "components", &b->sea.components);
  }
}

void ParseCarrier(Fields& f, const YAML::Node& n, engine::CarrierSpec* c) {
  const std::string path = "carrier";
  f.r().RequireMap(n, path, {"type", "deck", "pad", "position", "yaw_deg", "velocity", "truck", "boat"});
  if (!n["type"])
    f.r().Fail(n, "carrier.type", "missing", "is required (" + common::AllowedNames(kCarrierTypeNames) + ")");
  const CarrierType type = f.Choice(n, path, "type", kCarrierTypeNames, CarrierType::kPad);
  const bool truck = type == CarrierType::kTruck, boat = type == CarrierType::kBoat;
  c->kind = truck  ? engine::CarrierSpec::Kind::kTruck
            : boat ? engine::CarrierSpec::Kind::kBoat
                   : engine::CarrierSpec::Kind::kPad;
  auto only_for = [&](const char* key, bool allowed) {
    if (n[key] && !allowed)
      f.r().Fail(n[key], Join(path, key), common::Describe(n[key]),
                 "is not used by carrier type " + std::string(common::NameOf(kCarrierTypeNames, type)));
  };
  only_for("velocity", type == CarrierType::kMovingPad);
  only_for("position", !truck && !boat);
  only_for("yaw_deg", !truck && !boat);
  only_for("truck", truck);
  only_for("boat", boat);
  // Decks: a pad lies on the ground; trucks and boats carry theirs.
  c->deck_size = truck ? Eigen::Vector2d(6.0, 2.4) : boat ? Eigen::Vector2d(8.0, 6.0) : Eigen::Vector2d(2.0, 2.0);
  c->deck_thickness = truck ? 0.1 : boat ? 0.2 : 0.02;
  if (const YAML::Node d = n["deck"]) {
    f.r().RequireMap(d, "carrier.deck", {"size", "thickness"});
    f.Vec<2>(d, "carrier.deck", "size", &c->deck_size);
    f.Num(d, "carrier.deck", "thickness", &c->deck_thickness);
  }
  c->pad.size = std::min(1.0, std::min(c->deck_size[0], c->deck_size[1]));
  c->pad.markers = {engine::MarkerSpec{0, 0.8 * c->pad.size}};
  if (const YAML::Node p = n["pad"]) ParsePad(f, p, "carrier.pad", &c->pad);
  f.Vec<3>(n, path, "position", &c->pad_motion.position);
  f.Num(n, path, "yaw_deg", &c->pad_motion.yaw_deg);
  f.Vec<2>(n, path, "velocity", &c->pad_motion.velocity);
  if (const YAML::Node t = n["truck"]) ParseTruck(f, t, "carrier.truck", &c->truck);
  if (const YAML::Node b = n["boat"]) ParseBoat(f, b, "carrier.boat", &c->boat);
  // The carrier models' own rules come with it (accelerate needs target_speed >= speed, say): an
  // common::InputError here rather than std::invalid_argument in Episode.
  f.Check(path, engine::Validate(*c));
}

void ParseWind(Fields& f, const YAML::Node& n, engine::WindParams* w) {
  f.r().RequireMap(n, "wind", {"mean", "turbulence", "gusts", "random_gusts"});
  if (const YAML::Node m = n["mean"]) {
    f.r().RequireMap(m, "wind.mean",
                     {"speed", "direction_deg", "profile", "reference_height", "exponent", "roughness_length"});
    f.Num(m, "wind.mean", "speed", &w->mean.speed);
    f.Num(m, "wind.mean", "direction_deg", &w->mean.direction_deg);
    w->mean.profile = f.Choice(m, "wind.mean", "profile", kWindProfileNames, engine::MeanWindParams::Profile::kUniform);
    f.Num(m, "wind.mean", "reference_height", &w->mean.reference_height);
    f.Num(m, "wind.mean", "exponent", &w->mean.power_exponent);
    f.Num(m, "wind.mean", "roughness_length", &w->mean.roughness_length);
  }
  if (const YAML::Node t = n["turbulence"]) {
    using S = engine::TurbulenceSeverity;
    f.r().RequireMap(t, "wind.turbulence", {"severity", "w20", "airspeed_floor"});
    w->turbulence.severity = f.Choice(t, "wind.turbulence", "severity", kTurbulenceSeverityNames, S::kNone);
    f.Num(t, "wind.turbulence", "w20", &w->turbulence.w20);
    if (t["w20"] && w->turbulence.severity != S::kCustom)
      f.r().Fail(t["w20"], "wind.turbulence.w20", t["w20"].Scalar(), "needs severity: custom");
    if (w->turbulence.severity == S::kCustom && !t["w20"])
      f.r().Fail(t, "wind.turbulence.w20", "missing", "is required with severity: custom");
    f.Num(t, "wind.turbulence", "airspeed_floor", &w->turbulence.airspeed_floor);
  }
  if (const YAML::Node g = n["gusts"]) {
    if (!g.IsSequence())
      f.r().Fail(g, "wind.gusts", common::Describe(g), "must be a list of {start, duration, amplitude}");
    for (size_t i = 0; i < g.size(); ++i) {
      const std::string gp = "wind.gusts[" + std::to_string(i) + "]";
      f.r().RequireMap(g[i], gp, {"start", "duration", "amplitude"});
      engine::GustParams gust;
      f.r().Required(g[i], gp, "start");
      f.r().Required(g[i], gp, "duration");
      f.r().Required(g[i], gp, "amplitude");
      f.Num(g[i], gp, "start", &gust.start);
      f.Num(g[i], gp, "duration", &gust.duration);
      f.Vec<3>(g[i], gp, "amplitude", &gust.amplitude_W);
      w->gusts.push_back(gust);
    }
  }
  if (const YAML::Node r = n["random_gusts"]) {
    const std::string rp = "wind.random_gusts";
    f.r().RequireMap(r, rp, {"rate", "amplitude", "duration", "vertical_fraction"});
    f.Num(r, rp, "rate", &w->random_gusts.rate);
    f.Pair(r, rp, "amplitude", &w->random_gusts.amplitude_min, &w->random_gusts.amplitude_max);
    f.Pair(r, rp, "duration", &w->random_gusts.duration_min, &w->random_gusts.duration_max);
    f.Num(r, rp, "vertical_fraction", &w->random_gusts.vertical_fraction);
  }
  f.Check("wind", engine::Validate(*w));
}

void ParseTrackerError(Fields& f, const YAML::Node& n, const std::string& path, engine::TrackerErrorModel* m) {
  if (n.IsScalar() && n.Scalar() == "none") {
    *m = engine::TrackerErrorModel{};
    m->enabled = false;
    return;
  }
  if (!n.IsMap())
    f.r().Fail(n, path, common::Describe(n),
               "must be none or {base_px, size_px, angle_px, depth_px, depth_bias_px, depth_clip_px, miss_side_px, "
               "miss_rate}");
  f.r().RequireMap(
      n, path,
      {"base_px", "size_px", "angle_px", "depth_px", "depth_bias_px", "depth_clip_px", "miss_side_px", "miss_rate"});
  *m = engine::TrackerErrorModel{};
  f.Num(n, path, "base_px", &m->base_px);
  f.Num(n, path, "size_px", &m->size_px);
  f.Num(n, path, "angle_px", &m->angle_px);
  f.Num(n, path, "depth_px", &m->depth_px);
  f.Num(n, path, "depth_bias_px", &m->depth_bias_px);
  f.Num(n, path, "depth_clip_px", &m->depth_clip_px);
  for (const char* key : {"miss_side_px", "miss_rate"}) {
    const YAML::Node v = n[key];
    if (!v) continue;
    const std::string vp = path + "." + key;
    if (!v.IsSequence() || v.size() != 4) f.r().Fail(v, vp, common::Describe(v), "must be a list of 4 numbers");
    auto& out = std::string(key) == "miss_rate" ? m->miss_rate : m->miss_side_px;
    for (int i = 0; i < 4; ++i) out[i] = f.r().Number(v[i], vp + "[" + std::to_string(i) + "]");
  }
  f.Check(path, engine::Validate(*m));
}

void ParseCamera(Fields& f, const YAML::Node& n, engine::CameraSpec* c) {
  const std::string cp = "camera";
  f.r().RequireMap(n, cp,
                   {"resolution", "fov_deg", "intrinsics", "distortion", "rate", "latency", "pixel_noise", "dropout",
                    "offset", "tracker_error"});
  Eigen::Vector2d res(c->width, c->height);
  f.Vec<2>(n, cp, "resolution", &res);
  // Clamped into int range here; Validate rejects what is out of its range, then whole pixels are asked for.
  c->width = static_cast<int>(std::clamp(res[0], -1.0, 1e6));
  c->height = static_cast<int>(std::clamp(res[1], -1.0, 1e6));
  if (n["fov_deg"] && n["intrinsics"])
    f.r().Fail(n["intrinsics"], "camera.intrinsics", "a map", "conflicts with fov_deg: give one");
  double fov = 78.0;  // the paper's Logitech C920: 78 deg diagonal; used here as the horizontal field
  f.Num(n, cp, "fov_deg", &fov, 10, 170);
  c->fx = c->fy = (c->width / 2.0) / std::tan(fov * std::numbers::pi / 360.0);
  c->cx = (c->width - 1) / 2.0;
  c->cy = (c->height - 1) / 2.0;
  if (const YAML::Node k = n["intrinsics"]) {
    // Given focal lengths have a range of their own (one from fov_deg may be below 1 px on a tiny image).
    f.r().RequireMap(k, "camera.intrinsics", {"fx", "fy", "cx", "cy"});
    for (const char* key : {"fx", "fy", "cx", "cy"}) f.r().Required(k, "camera.intrinsics", key);
    f.Num(k, "camera.intrinsics", "fx", &c->fx, 1, 1e5, true);
    f.Num(k, "camera.intrinsics", "fy", &c->fy, 1, 1e5, true);
    f.Num(k, "camera.intrinsics", "cx", &c->cx);
    f.Num(k, "camera.intrinsics", "cy", &c->cy);
  }
  if (const YAML::Node d = n["distortion"]) {
    if (!d.IsSequence() || d.size() != 5)
      f.r().Fail(d, "camera.distortion", common::Describe(d), "must be [k1, k2, p1, p2, k3]");
    for (int i = 0; i < 5; ++i) c->distortion[i] = f.r().Number(d[i], "camera.distortion[" + std::to_string(i) + "]");
  }
  f.Num(n, cp, "rate", &c->rate);
  f.Num(n, cp, "latency", &c->latency);
  f.Num(n, cp, "pixel_noise", &c->pixel_noise);
  f.Num(n, cp, "dropout", &c->dropout);
  f.Vec<3>(n, cp, "offset", &c->offset_B);
  if (const YAML::Node m = n["tracker_error"]) ParseTrackerError(f, m, "camera.tracker_error", &c->tracker_error);
  f.Check(cp, engine::Validate(*c));
  if (res[0] != c->width || res[1] != c->height)
    f.r().FailAt("camera.resolution", common::Describe(n["resolution"]), "must be whole pixels");
}

void ParseAppearance(Fields& f, const YAML::Node& n, engine::AppearanceSpec* a) {
  const std::string ap = "appearance";
  f.r().RequireMap(n, ap, {"ground", "light", "sun_direction", "haze", "glare", "image_noise", "blur"});
  a->ground = f.OneOf(n, ap, "ground", engine::kGrounds, a->ground);
  f.Num(n, ap, "light", &a->light);
  f.Vec<3>(n, ap, "sun_direction", &a->sun_direction);
  f.Num(n, ap, "haze", &a->haze);
  f.Num(n, ap, "glare", &a->glare);
  f.Num(n, ap, "image_noise", &a->image_noise);
  f.Num(n, ap, "blur", &a->blur);
  f.Check(ap, engine::Validate(*a));
}

void ParseSensors(Fields& f, const YAML::Node& n, engine::SensorSpec* s) {
  f.r().RequireMap(n, "sensors", {"rangefinder", "velocity_noise", "rate_noise"});
  if (const YAML::Node r = n["rangefinder"]) {
    f.r().RequireMap(r, "sensors.rangefinder", {"min_range", "max_range", "noise"});
    f.Num(r, "sensors.rangefinder", "min_range", &s->rangefinder.min_range);
    f.Num(r, "sensors.rangefinder", "max_range", &s->rangefinder.max_range);
    f.Num(r, "sensors.rangefinder", "noise", &s->rangefinder.noise_std);
  }
  f.Num(n, "sensors", "velocity_noise", &s->velocity_noise);
  f.Num(n, "sensors", "rate_noise", &s->rate_noise);
  f.Check("sensors", engine::Validate(*s));
}

void ParseTask(Fields& f, const YAML::Node& n, engine::EpisodeSpec* e) {
  const std::string tp = "task";
  f.r().RequireMap(n, tp,
                   {"time_limit", "descent_rate", "pilot_rate", "max_tilt_deg", "end_on_target_lost", "blind_height",
                    "observation", "success", "normalisation"});
  f.Num(n, tp, "time_limit", &e->time_limit);
  f.Num(n, tp, "descent_rate", &e->descent_rate);
  f.Num(n, tp, "pilot_rate", &e->pilot_rate);
  f.Num(n, tp, "max_tilt_deg", &e->max_tilt_deg);
  f.Bool(n, tp, "end_on_target_lost", &e->end_on_target_lost);
  f.Num(n, tp, "blind_height", &e->blind_height);
  e->observation = f.Choice(n, tp, "observation", engine::kTaskObservationNames, e->observation);
  if (const YAML::Node s = n["success"]) {
    const std::string sp = "task.success";
    f.r().RequireMap(s, sp, {"radius", "max_vertical_speed", "max_horizontal_speed", "max_tilt_deg"});
    f.Num(s, sp, "radius", &e->success_radius);
    f.Num(s, sp, "max_vertical_speed", &e->max_vertical_speed);
    f.Num(s, sp, "max_horizontal_speed", &e->max_horizontal_speed);
    f.Num(s, sp, "max_tilt_deg", &e->max_tilt_at_touchdown_deg);
  }
  if (const YAML::Node s = n["normalisation"]) {
    const std::string sp = "task.normalisation";
    f.r().RequireMap(s, sp, {"height", "velocity", "rate", "angle_deg"});
    f.Num(s, sp, "height", &e->norm_height);
    f.Num(s, sp, "velocity", &e->norm_velocity);
    f.Num(s, sp, "rate", &e->norm_rate);
    f.Num(s, sp, "angle_deg", &e->norm_angle_deg);
  }
  f.Check(tp, engine::Validate(*e));
}

}  // namespace

engine::Scenario ParseScenario(const ConcreteScenario& c) {
  common::YamlReader reader(c.source, &c.origins);
  const YAML::Node& doc = c.tree;
  Fields f(&reader, doc);
  reader.RequireMap(
      doc, "",
      {"name", "description", "seed", "episode", "uavs", "carrier", "wind", "camera", "appearance", "sensors", "task"});
  Scenario s;
  s.seed = c.seed;
  s.episode = c.episode;
  s.name = reader.String(reader.Required(doc, "", "name"), "name");
  if (const YAML::Node d = doc["description"]) reader.String(d, "description");
  const fs::path base = fs::path(c.source).parent_path();
  const YAML::Node uavs = reader.Required(doc, "", "uavs");
  if (!uavs.IsSequence() || uavs.size() == 0 || uavs.size() > 64)
    reader.Fail(uavs, "uavs", common::Describe(uavs), "must be a list of 1 to 64 UAVs");
  ModelCache models;
  for (size_t i = 0; i < uavs.size(); ++i) {
    engine::UavSpec u;
    ParseUav(f, uavs[i], "uavs[" + std::to_string(i) + "]", base, &models, &u);
    s.uavs.push_back(std::move(u));
  }
  f.Check("", engine::ValidateUavs(s.uavs));  // each is valid: what is left is their spacing
  ParseCarrier(f, reader.Required(doc, "", "carrier"), &s.carrier);
  if (const YAML::Node w = doc["wind"]) ParseWind(f, w, &s.wind);
  if (const YAML::Node cam = doc["camera"])
    ParseCamera(f, cam, &s.camera);
  else
    ParseCamera(f, YAML::Node(YAML::NodeType::Map), &s.camera);
  if (const YAML::Node app = doc["appearance"]) ParseAppearance(f, app, &s.appearance);
  if (const YAML::Node sen = doc["sensors"]) ParseSensors(f, sen, &s.sensors);
  if (const YAML::Node t = doc["task"]) ParseTask(f, t, &s.episode_spec);
  return s;
}

std::uint64_t SpecEpisode(const ScenarioSpec& spec) {
  const YAML::Node e = spec.tree["episode"];
  if (!e) return 0;
  double v = -1;
  if (!e.IsScalar() || !common::ParseDouble(e.Scalar(), &v) || v < 0 || v != std::floor(v) || v > 9.0e15)
    throw common::InputError(spec.origins.at("episode").where + ": episode (" + common::Describe(e) +
                             ") must be an integer >= 0");
  return static_cast<std::uint64_t>(v);
}

engine::Scenario LoadScenario(const std::string& path, std::optional<std::uint64_t> seed,
                              std::optional<std::uint64_t> episode) {
  const ScenarioSpec spec = LoadScenarioSpec(path);
  return ParseScenario(Sample(spec, seed.value_or(spec.seed), episode.value_or(SpecEpisode(spec))));
}

CheckReport CheckScenario(const ScenarioSpec& spec, int random_draws) {
  CheckReport report;
  // Count distributions and the most options any choice has.
  int max_options = 1;
  std::function<void(const YAML::Node&)> count = [&](const YAML::Node& n) {
    if (IsDistribution(n)) {
      ++report.distributions;
      if (n["choice"] && n["choice"].IsSequence()) max_options = std::max<int>(max_options, n["choice"].size());
      if (n["choice"] && n["choice"].IsSequence())
        for (const auto& o : n["choice"]) count(o);
      return;
    }
    if (n.IsMap())
      for (const auto& kv : n) count(kv.second);
    if (n.IsSequence())
      for (const auto& e : n) count(e);
  };
  count(spec.tree);
  SpecEpisode(spec);
  ParseScenario(Sample(spec, spec.seed, 0, SampleMode::kLow));
  ParseScenario(Sample(spec, spec.seed, 0, SampleMode::kHigh));
  report.corners = 2;
  for (int i = 0; i < max_options; ++i, ++report.corners)
    ParseScenario(Sample(spec, spec.seed, 0, SampleMode::kPick, i));
  for (int e = 0; e < random_draws; ++e, ++report.random) ParseScenario(Sample(spec, spec.seed, e));
  return report;
}

engine::TrackerErrorModel LoadTrackerError(const std::string& path) {
  std::string text, why;
  if (!common::ReadYamlFile(path, &text, &why)) throw common::InputError(path + ": " + why);
  common::YamlReader reader(path);
  const YAML::Node doc = reader.Parse(text);
  reader.RequireMap(doc, "", {"made_by", "frames", "tracker_error"});
  Fields f(&reader, doc);
  engine::TrackerErrorModel m;
  ParseTrackerError(f, reader.Required(doc, "", "tracker_error"), "tracker_error", &m);
  return m;
}

}  // namespace alight::scenarios
