// CSV logs other than alight's own through the column map, and the messages for bad files.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <numbers>

#include "common/input_error.h"
#include "logs/csv_log.h"
#include "logs/log_info.h"

using namespace alight;
namespace fs = std::filesystem;

TEST_CASE("a PX4-style CSV loads through the column map: NED/FRD, ms, degrees, rad/s", "[logs]") {
  logs::LogConfig c;
  c.columns.defaults = false;
  c.columns.t = "time_ms";
  c.columns.position = {"n", "e", "d"};
  c.columns.velocity = {"vn", "ve", "vd"};
  c.columns.quaternion = {"q0", "q1", "q2", "q3"};
  c.columns.rates = {"gx", "gy", "gz"};
  c.columns.acc = {"ax", "ay", "az"};
  c.columns.rpm = {"w1", "w2"};
  c.units.time_scale = 1e-3;
  c.units.angle_scale = std::numbers::pi / 180.0;
  c.units.rpm_scale = 60.0 / (2.0 * std::numbers::pi);
  c.units.frame = logs::LogFrame::kNedFrd;
  c.command.issued_previous_row = false;
  const std::string text =
      "time_ms,n,e,d,vn,ve,vd,q0,q1,q2,q3,gx,gy,gz,ax,ay,az,w1,w2\n"
      "1000,1,2,-10,0.5,0,0,1,0,0,0,10,20,30,0,0,-9.81,100,200\n"
      "1010,1,2,-10,0.5,0,0,1,0,0,0,10,20,30,0,0,-9.81,100,200\n";
  const logs::FlightData d = logs::ParseCsvLog(text, "px4.csv", c);
  REQUIRE(d.size() == 2);
  CHECK(d.t[1] == Approx(0.01));
  CHECK(d.p_W[0].isApprox(Eigen::Vector3d(2, 1, 10)));  // east, north, up
  CHECK(d.v_W[0].isApprox(Eigen::Vector3d(0, 0.5, 0)));
  CHECK(d.acc_B[0].isApprox(Eigen::Vector3d(0, 0, 9.81)));
  const double deg = std::numbers::pi / 180.0;
  CHECK(d.w_B[0].isApprox(Eigen::Vector3d(10 * deg, -20 * deg, -30 * deg)));
  CHECK(d.rpm[0][1] == Approx(200 * 60 / (2 * std::numbers::pi)));
  // Level in NED (identity FRD->NED) is level in W with the nose north: yaw +90 deg from east.
  const Eigen::Vector3d nose = d.q_WB[0] * Eigen::Vector3d::UnitX();
  CHECK(nose.isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));
  CHECK((d.q_WB[0] * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
}

TEST_CASE("bad CSV logs are named by file, line and column", "[logs]") {
  const logs::LogConfig c;
  const std::string head = "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,roll,pitch,yaw,p,q,r,rpm_1,rpm_cmd_1\n";
  const std::string row = "0,0,0,10,0,0,0,1,0,0,0,0,0,0,0,0,0,4000,4000\n";
  CHECK_THROWS_WITH(logs::ParseCsvLog("", "a.csv", c), Catch::Contains("a.csv:1: header"));
  CHECK_THROWS_WITH(logs::ParseCsvLog("t,x,y,z\n0,1,2,3\n", "a.csv", c),
                    Catch::Contains("a.csv:1: column 'vx' (from log.columns.velocity[0]) is not in the header"));
  CHECK_THROWS_WITH(logs::ParseCsvLog(head + row + "0.001,0,0,10,0,0,0,1,0,0,0,0,0,0,zz,0,0,4000,4000\n", "a.csv", c),
                    Catch::Contains("a.csv:3: column 'p' (zz) must be a number"));
  CHECK_THROWS_WITH(logs::ParseCsvLog(head + row + "0.001,0\n", "a.csv", c),
                    Catch::Contains("a.csv:3: row (2 fields) must have as many fields as the header (19)"));
  CHECK_THROWS_WITH(logs::ParseCsvLog(head + row + row, "a.csv", c),
                    Catch::Contains("a.csv:3: column 't' (0) must increase"));
  CHECK_THROWS_WITH(logs::ParseCsvLog("t,x,y,z,vx,vy,vz,qw,qx,qy,qz,p,q,r\n", "a.csv", c),
                    Catch::Contains("motor columns"));
  CHECK_THROWS_WITH(logs::ReadCsvLog("/nonexistent/log.csv", c), Catch::Contains("does not exist"));
}

TEST_CASE("PWM commands map to [0, 1] by the PWM range, normalised ones outside [0, 1] are named", "[logs]") {
  logs::LogConfig c;
  c.command.issued_previous_row = false;
  const std::string head = "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,p,q,r,rpm_cmd_1,rpm_cmd_2\n";
  const std::string rows = "0,0,0,10,0,0,0,1,0,0,0,0,0,0,1250,1900\n0.01,0,0,10,0,0,0,1,0,0,0,0,0,0,1000,900\n";
  c.command.kind = logs::CommandKind::kPwm;
  c.command.pwm_range = {1000.0, 2000.0};
  const logs::FlightData d = logs::ParseCsvLog(head + rows, "pwm.csv", c);
  CHECK(d.command_kind == logs::CommandKind::kNormalised);
  CHECK(d.command[0][0] == Approx(0.25));
  CHECK(d.command[0][1] == Approx(0.9));
  CHECK(d.command[1][1] == Approx(-0.1));  // a disarmed output below the range: the fit drops it as saturated
  c.command.kind = logs::CommandKind::kNormalised;
  CHECK_THROWS_WITH(logs::ParseCsvLog(head + rows, "pwm.csv", c),
                    Catch::Contains("pwm.csv:2: column 'rpm_cmd_1' (1250) must be in [0, 1] for log.command.kind "
                                    "normalised (PWM in us? set kind: pwm"));
  c.command.kind = logs::CommandKind::kPwm;
  CHECK_THROWS_WITH(logs::ParseCsvLog(head + "0,0,0,10,0,0,0,1,0,0,0,0,0,0,1250,-5\n", "pwm.csv", c),
                    Catch::Contains("pwm.csv:2: column 'rpm_cmd_2' (-5) must be a pulse width in [0, 4000] us"));
}

TEST_CASE("log info through a column map lists the channels calibration can use, and as many columns as it counts",
          "[logs]") {
  const fs::path path = fs::temp_directory_path() / "alight_test_log_info_pwm.csv";
  {
    std::ofstream out(path);
    out << "timestamp,vn,ve,vd,q0,q1,q2,q3,gx,gy,gz,m1,m2,m3,m4\n";
    for (int k = 0; k < 50; ++k) out << 1000 * k << ",1,0,0,1,0,0,0,0,0,0,1500,1500,1500,1500\n";
  }
  logs::LogConfig c;
  c.columns.defaults = false;
  c.columns.t = "timestamp";
  c.columns.position = {"", "", ""};
  c.columns.velocity = {"vn", "ve", "vd"};
  c.columns.quaternion = {"q0", "q1", "q2", "q3"};
  c.columns.rates = {"gx", "gy", "gz"};
  c.columns.acc = {"", "", ""};
  c.columns.command = {"m1", "m2", "m3", "m4"};
  c.units.time_scale = 1e-6;
  c.units.frame = logs::LogFrame::kNedFrd;
  c.command.kind = logs::CommandKind::kPwm;
  c.command.issued_previous_row = false;
  const logs::LogSummary s = logs::SummariseCsvLog(path.string(), c, "px4.yaml");
  const std::string text = logs::FormatLogSummary(s);
  INFO(text);
  CHECK(s.rows == 50);
  CHECK(s.rotors == 4);
  CHECK_THAT(text, Catch::Contains("through the column map of px4.yaml"));
  CHECK_THAT(text, Catch::Contains("columns (15): timestamp, vn,"));
  CHECK_THAT(text,
             Catch::Contains("command    yes") && Catch::Contains("m1,m2,m3,m4 [pwm 1000..2000 us, map 0, 1, 0]"));
  CHECK_THAT(text, Catch::Contains("p_W        no"));
  CHECK_THAT(text, Catch::Contains("v_W        yes") && Catch::Contains("vn,ve,vd (NED/FRD, converted)"));
  CHECK_THAT(text, Catch::Contains("motor lag (motor_gain): no rpm, so the fit has commands only"));
  fs::remove(path);
}
