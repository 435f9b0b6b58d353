// Vehicle file reader.
#include "scenarios/vehicle_file.h"

#include <cstdio>
#include <filesystem>
#include <system_error>

#include "common/input_error.h"
#include "common/yaml_reader.h"
#include "engine/flight_log.h"

namespace alight::scenarios {
namespace {

namespace v = alight::vehicles;

void ReadPid(common::YamlReader& r, const YAML::Node& map, const std::string& path, v::PidGains* g) {
  r.RequireMap(map, path, {"kp", "ki", "kd", "i_limit", "out_limit"});
  r.OptionalNumber(map, path, "kp", &g->kp);
  r.OptionalNumber(map, path, "ki", &g->ki);
  r.OptionalNumber(map, path, "kd", &g->kd);
  r.OptionalNumber(map, path, "i_limit", &g->i_limit);
  r.OptionalNumber(map, path, "out_limit", &g->out_limit);
}

void ReadController(common::YamlReader& r, const YAML::Node& map, v::ControllerParams* c) {
  r.RequireMap(map, "controller",
               {"roll", "pitch", "yaw", "climb_kp", "climb_ki", "climb_i_limit", "altitude_kp", "max_tilt_deg"});
  if (map["roll"]) ReadPid(r, map["roll"], "controller.roll", &c->roll);
  if (map["pitch"]) ReadPid(r, map["pitch"], "controller.pitch", &c->pitch);
  if (map["yaw"]) ReadPid(r, map["yaw"], "controller.yaw", &c->yaw);
  r.OptionalNumber(map, "controller", "climb_kp", &c->climb_kp);
  r.OptionalNumber(map, "controller", "climb_ki", &c->climb_ki);
  r.OptionalNumber(map, "controller", "climb_i_limit", &c->climb_i_limit);
  r.OptionalNumber(map, "controller", "altitude_kp", &c->altitude_kp);
  r.OptionalNumber(map, "controller", "max_tilt_deg", &c->max_tilt_deg);
}

}  // namespace

v::MulticopterParams ParseVehicle(const std::string& text, const std::string& source) {
  common::YamlReader r(source);
  const YAML::Node doc = r.Parse(text);
  r.RequireMap(doc, "",
               {"name", "frame", "mass", "arm_length", "inertia", "k_thrust", "k_moment", "motor_gain", "rpm_min",
                "rpm_max", "drag", "rotor_drag", "hub_height", "rotors", "controller"});
  v::MulticopterParams p;
  p.name = r.String(r.Required(doc, "", "name"), "name");
  const YAML::Node frame = r.Required(doc, "", "frame");
  const auto type = v::ParseFrameType(r.String(frame, "frame"));
  if (!type) r.Fail(frame, "frame", frame.Scalar(), "must be one of " + common::ListedNames(v::kFrameTypeNames));
  p.frame = *type;
  p.mass = r.Number(r.Required(doc, "", "mass"), "mass");
  p.arm_length = r.Number(r.Required(doc, "", "arm_length"), "arm_length");
  p.inertia = r.Vector3(r.Required(doc, "", "inertia"), "inertia");
  p.k_thrust = r.Number(r.Required(doc, "", "k_thrust"), "k_thrust");
  p.k_moment = r.Number(r.Required(doc, "", "k_moment"), "k_moment");
  p.motor_gain = r.Number(r.Required(doc, "", "motor_gain"), "motor_gain");
  p.rpm_min = r.Number(r.Required(doc, "", "rpm_min"), "rpm_min");
  p.rpm_max = r.Number(r.Required(doc, "", "rpm_max"), "rpm_max");
  if (const YAML::Node drag = doc["drag"]) {
    r.RequireMap(drag, "drag", {"linear"});
    if (drag["linear"]) p.drag_linear = r.Vector3(drag["linear"], "drag.linear");
  }
  r.OptionalNumber(doc, "", "rotor_drag", &p.rotor_drag);
  r.OptionalNumber(doc, "", "hub_height", &p.hub_height);
  if (const YAML::Node rotors = doc["rotors"]) {
    if (!rotors.IsSequence()) r.Fail(rotors, "rotors", common::Describe(rotors), "must be a list of {position, spin}");
    for (size_t i = 0; i < rotors.size(); ++i) {
      const std::string path = "rotors[" + std::to_string(i) + "]";
      r.RequireMap(rotors[i], path, {"position", "spin"});
      v::Rotor rotor;
      rotor.p_B = r.Vector3(r.Required(rotors[i], path, "position"), path + ".position");
      rotor.spin = r.Integer(r.Required(rotors[i], path, "spin"), path + ".spin");
      p.rotors.push_back(rotor);
    }
  } else if (p.frame == v::FrameType::kCustom) {
    r.Fail(frame, "rotors", "missing", "is required with frame: custom");
  }
  if (const YAML::Node c = doc["controller"]) ReadController(r, c, &p.controller);
  if (auto e = v::Validate(p)) r.FailAt(e->field, e->value, e->rule);
  return p;
}

namespace {

std::string Num(double v) {
  std::string s;
  engine::AppendNumber(&s, v);
  return s;
}

std::string Vec(const Eigen::Vector3d& v) {
  std::string s = "[";  // appended piece by piece (GCC 12 warns falsely on "[" + std::string)
  for (int i = 0; i < 3; ++i) {
    if (i) s += ", ";
    engine::AppendNumber(&s, v[i]);
  }
  return s + "]";
}

std::string Pid(const v::PidGains& g) {
  return "{kp: " + Num(g.kp) + ", ki: " + Num(g.ki) + ", kd: " + Num(g.kd) + ", i_limit: " + Num(g.i_limit) +
         ", out_limit: " + Num(g.out_limit) + "}";
}

// A YAML double-quoted string (names are free text).
std::string Quoted(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    if (static_cast<unsigned char>(ch) < 0x20) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", static_cast<unsigned char>(ch));
      out += hex;
      continue;
    }
    out += ch;
  }
  return out + "\"";
}

}  // namespace

std::string EmitVehicle(const v::MulticopterParams& p, const std::string& comment) {
  std::string y;
  size_t start = 0;
  while (!comment.empty() && start <= comment.size()) {
    const size_t end = std::min(comment.find('\n', start), comment.size());
    y += "# ";
    y.append(comment, start, end - start);
    y += '\n';
    start = end + 1;
  }
  y += "name: " + Quoted(p.name) + "\n";
  y += "frame: " + v::FrameTypeName(p.frame) + "\n";
  y += "mass: " + Num(p.mass) + "                # [kg]\n";
  y += "arm_length: " + Num(p.arm_length) + "          # [m]\n";
  y += "inertia: " + Vec(p.inertia) + "   # [kg m^2] Ixx, Iyy, Izz\n";
  y += "k_thrust: " + Num(p.k_thrust) + "      # [N/rpm^2]\n";
  y += "k_moment: " + Num(p.k_moment) + "      # [N m/rpm^2]\n";
  y += "motor_gain: " + Num(p.motor_gain) + "         # [1/s]\n";
  y += "rpm_min: " + Num(p.rpm_min) + "\n";
  y += "rpm_max: " + Num(p.rpm_max) + "\n";
  y += "drag: {linear: " + Vec(p.drag_linear) + "}   # [N/(m/s)] along B\n";
  if (p.rotor_drag != 0.0 || p.hub_height != 0.0) {
    y += "rotor_drag: " + Num(p.rotor_drag) + "    # [N/(rpm m/s)] in-plane force per rotor speed and airspeed\n";
    y += "hub_height: " + Num(p.hub_height) + "    # [m] hubs above the centre of mass\n";
  }
  if (p.frame == v::FrameType::kCustom) {
    y += "rotors:\n";
    for (const auto& r : p.rotors) y += "  - {position: " + Vec(r.p_B) + ", spin: " + std::to_string(r.spin) + "}\n";
  }
  const v::ControllerParams& c = p.controller;
  y += "controller:\n";
  y += "  roll: " + Pid(c.roll) + "\n";
  y += "  pitch: " + Pid(c.pitch) + "\n";
  y += "  yaw: " + Pid(c.yaw) + "\n";
  y += "  climb_kp: " + Num(c.climb_kp) + "\n";
  y += "  climb_ki: " + Num(c.climb_ki) + "\n";
  y += "  climb_i_limit: " + Num(c.climb_i_limit) + "\n";
  y += "  altitude_kp: " + Num(c.altitude_kp) + "\n";
  y += "  max_tilt_deg: " + Num(c.max_tilt_deg) + "\n";
  return y;
}

std::string ResolveVehiclePath(const std::string& path_or_name) {
  namespace fs = std::filesystem;
  std::error_code ec;  // a name the OS rejects (too long, say) is just not there
  if (fs::exists(path_or_name, ec)) return path_or_name;
  if (path_or_name.find('/') == std::string::npos) {
    const fs::path shipped = fs::path(ALIGHT_SOURCE_DIR) / "vehicles" / (path_or_name + ".yaml");
    if (fs::exists(shipped, ec)) return shipped.string();
  }
  return path_or_name;
}

v::MulticopterParams LoadVehicle(const std::string& path_or_name) {
  namespace fs = std::filesystem;
  const std::string path = ResolveVehiclePath(path_or_name);
  std::error_code ec;
  std::string text, why;
  if (!common::ReadYamlFile(path, &text, &why))
    throw common::InputError(path + ": cannot open the vehicle file (it " + why +
                             (fs::exists(path, ec) ? ")" : ", and no shipped vehicle has that name)"));
  return ParseVehicle(text, path);
}

std::shared_ptr<const v::MulticopterModel> LoadVehicleModel(const std::string& path_or_name) {
  return std::make_shared<const v::MulticopterModel>(v::Compile(LoadVehicle(path_or_name)));
}

}  // namespace alight::scenarios
