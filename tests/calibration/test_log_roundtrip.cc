// An alight flight log, written by the simulator, reads back through the CSV reader as the flight
// that wrote it (what calibrate and replay rely on).
#include <catch2/catch.hpp>

#include <filesystem>
#include <numbers>

#include "calibration/excitation.h"
#include "common/input_error.h"
#include "logs/csv_log.h"

using namespace alight;
namespace fs = std::filesystem;

TEST_CASE("an alight log reads back as the flight that wrote it", "[calibration]") {
  const fs::path dir = fs::temp_directory_path() / "alight_test_csv_log";
  fs::create_directories(dir);
  calibration::ExcitationOptions o;
  o.duration = 0.5;
  o.noise_gyro = 0.01;
  o.csv_path = (dir / "flight.csv").string();
  const auto model = std::make_shared<const vehicles::MulticopterModel>(vehicles::Compile({}));
  const logs::FlightData flown = calibration::SimulateExcitationFlight(model, o);
  const logs::FlightData read = logs::ReadCsvLog(o.csv_path, logs::LogConfig{});
  REQUIRE(read.size() == flown.size());
  CHECK(read.rotors == 4);
  CHECK(read.command_kind == logs::CommandKind::kRpm);
  REQUIRE(read.acc_B.size() == read.size());
  for (size_t k = 0; k < read.size(); k += 97) {
    CHECK(read.t[k] == flown.t[k]);
    CHECK(read.p_W[k] == flown.p_W[k]);
    CHECK(read.w_B[k] == flown.w_B[k]);
    CHECK(read.acc_B[k] == flown.acc_B[k]);
    CHECK(read.rpm[k] == flown.rpm[k]);
    CHECK(read.q_WB[k].coeffs().isApprox(flown.q_WB[k].coeffs(), 1e-15));
  }
  // Commands move to the row where they were issued.
  CHECK(read.command[10] == flown.command[10]);
  CHECK(std::isnan(read.command.back()[0]));
  fs::remove_all(dir);
}
