// Command scripts: both kinds, the command in force at a time, and messages for bad files.
#include <catch2/catch.hpp>

#include <numbers>
#include <sstream>

#include "common/input_error.h"
#include "engine/command_script.h"

using namespace alight;

namespace {
const vehicles::MulticopterModel& Quad() {
  static const vehicles::MulticopterModel m = vehicles::Compile(vehicles::MulticopterParams{});
  return m;
}
engine::CommandScript Parse(const std::string& text) {
  std::istringstream in(text);
  return engine::ParseCommandScript(in, "c.csv", Quad());
}
std::string Error(const std::string& text) {
  try {
    Parse(text);
  } catch (const common::InputError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST_CASE("motor-speed scripts hold each row until the next", "[engine]") {
  const auto s = Parse("# a comment\nt,rpm_1,rpm_2,rpm_3,rpm_4\n0,4000,4000,4000,4000\n0.5, 4500,4400,4500,4400\n");
  REQUIRE(s.kind == engine::CommandScript::Kind::kMotorSpeeds);
  CHECK(s.At(0.0).rpm_des[0] == 4000);
  CHECK(s.At(0.499).rpm_des[0] == 4000);
  CHECK(s.At(500 * 0.001).rpm_des[1] == 4400);
  CHECK(s.At(99.0).rpm_des[1] == 4400);
  CHECK(s.EndTime() == 0.5);
}

TEST_CASE("attitude scripts take degrees and any column order", "[engine]") {
  const auto s = Parse("t, climb_rate, yaw_deg, pitch_deg, roll_deg\n0, -0.5, 90, 5, -10\n");
  REQUIRE(s.kind == engine::CommandScript::Kind::kAttitude);
  const auto& a = s.At(0).attitude;
  CHECK(a.roll == Approx(-10 * std::numbers::pi / 180));
  CHECK(a.pitch == Approx(5 * std::numbers::pi / 180));
  CHECK(a.yaw == Approx(std::numbers::pi / 2));
  CHECK(a.climb_rate == -0.5);
}

TEST_CASE("bad command scripts get one line naming file, line, column, value and rule", "[engine]") {
  CHECK(Error("t,rpm_1,rpm_2,rpm_3,rpm_4\n0,4000,abc,4000,4000\n") == "c.csv:2: rpm_2 (abc) must be a finite number");
  CHECK(Error("t,rpm_1,rpm_2,rpm_3,rpm_4\n0,4000,4000,9000,4000\n") ==
        "c.csv:2: rpm_3 (9000) must be in [0, rpm_max 7800] of vehicle 'unnamed'");
  CHECK(Error("t,rpm_1,rpm_2,rpm_3,rpm_4\n0,1,1,1,1\n0,1,1,1,1\n") ==
        "c.csv:3: t (0) must be greater than the previous row's (0)");
  CHECK(Error("t,rpm_1,rpm_2,rpm_3,rpm_4,rpm_5\n") ==
        "c.csv:1: column 'rpm_5' is beyond the 4 rotors of vehicle 'unnamed'");
  CHECK(Error("t,rpm_1,rpm_2\n0,1,1\n") == "c.csv:1: header has 2 rpm_ columns, vehicle 'unnamed' has 4 rotors");
  CHECK(Error("t,roll_deg,pitch_deg,yaw_deg\n") ==
        "c.csv:1: header has no column 'climb_rate' (expected t with rpm_1..rpm_4, or t, roll_deg, pitch_deg, "
        "yaw_deg, climb_rate)");
  CHECK_THAT(Error("t,speed\n"), Catch::StartsWith("c.csv:1: column 'speed' unknown"));
  CHECK(Error("t,roll_deg,pitch_deg,yaw_deg,climb_rate\n0,45,0,0,0\n") ==
        "c.csv:2: roll_deg (45) must be within +-30 (controller.max_tilt_deg of vehicle 'unnamed')");
  CHECK(Error("t,roll_deg,pitch_deg,yaw_deg,climb_rate\n0,1,0,0\n") == "c.csv:2: row has 4 values, the header has 5");
  CHECK(Error("t,roll_deg,pitch_deg,yaw_deg,climb_rate\n0,nan,0,0,0\n") ==
        "c.csv:2: roll_deg (nan) must be a finite number");
  CHECK(Error("t,roll_deg,pitch_deg,yaw_deg,climb_rate\n") == "c.csv: no command rows after the header");
  CHECK_THAT(Error(""), Catch::StartsWith("c.csv: no header row"));
}

TEST_CASE("a missing script file is named", "[engine]") {
  CHECK_THROWS_WITH(engine::LoadCommandScript("/nonexistent/c.csv", Quad()),
                    "/nonexistent/c.csv: cannot open the command script");
}
