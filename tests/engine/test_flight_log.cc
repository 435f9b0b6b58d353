// Flight logs: columns, exact numbers, and the write-then-rename contract.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "common/csv.h"
#include "engine/flight_log.h"

using namespace alight;
namespace fs = std::filesystem;

TEST_CASE("the log has the columns docs/flight-log.md lists", "[engine]") {
  const auto c = engine::FlightLogColumns(4);
  const std::vector<std::string> head = {"t",  "x",  "y",    "z",     "vx",  "vy", "vz", "qw", "qx",
                                         "qy", "qz", "roll", "pitch", "yaw", "p",  "q",  "r",  "rpm_1"};
  CHECK(std::vector<std::string>(c.begin(), c.begin() + head.size()) == head);
  CHECK(c.back() == "rpm_cmd_4");
  CHECK(c.size() == 17 + 8);
}

TEST_CASE("numbers are written so that they read back exactly", "[engine]") {
  for (double v : {0.1, 1.0 / 3.0, -4479.906037125444, 6.11e-8, 0.0}) {
    std::string s;
    engine::AppendNumber(&s, v);
    double back = 0;
    REQUIRE(common::ParseDouble(s, &back));
    CHECK(back == v);
  }
}

TEST_CASE("the log appears only when committed, and never half-written", "[engine]") {
  const fs::path dir = fs::temp_directory_path() / "alight_test_flight_log";
  fs::create_directories(dir);
  const std::string path = (dir / "log.csv").string();
  fs::remove(path);
  engine::UavSnapshot s;
  s.p_W = {1, 2, 3};
  s.v_W.setZero();
  s.q_WB.setIdentity();
  s.euler.setZero();
  s.w_B.setZero();
  s.rpm = Eigen::VectorXd::Constant(4, 4000);
  s.rpm_cmd = s.rpm;
  {
    engine::FlightLogWriter w(path, 4);
    w.Append(0.0, s);
    CHECK_FALSE(fs::exists(path));
    // Destroyed without Commit (a failed run): no file, no temporary left.
  }
  CHECK_FALSE(fs::exists(path));
  CHECK_FALSE(fs::exists(path + ".tmp"));
  {
    engine::FlightLogWriter w(path, 4);
    w.Append(0.0, s);
    w.Commit();
  }
  REQUIRE(fs::exists(path));
  CHECK_FALSE(fs::exists(path + ".tmp"));
  std::ifstream in(path);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  CHECK(header.rfind("t,x,y,z,", 0) == 0);
  CHECK(row.rfind("0,1,2,3,0,0,0,1,0,0,0,", 0) == 0);
  fs::remove_all(dir);
}

TEST_CASE("a log that cannot be opened is named", "[engine]") {
  CHECK_THROWS_WITH(engine::FlightLogWriter("/nonexistent/dir/log.csv", 4),
                    Catch::StartsWith("/nonexistent/dir/log.csv: cannot open for writing"));
}
