// The shipped vehicles' default gains give well-damped steps (bounds documented in docs/vehicles.md).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "scenarios/vehicle_file.h"
#include "vehicles/flight_controller.h"
#include "vehicles/reference_sim.h"

using namespace alight;

namespace {

struct StepResponse {
  double overshoot = 0.0;  // [fraction of the step]
  double settle = 0.0;     // [s] last time outside +-5 % of the step
  double final = 0.0;      // [fraction]
};

// axis 0-2: roll, pitch, yaw step of `amount` [rad]; 3: climb-rate step [m/s].
StepResponse Step(const vehicles::MulticopterModel& m, int axis, double amount) {
  vehicles::ReferenceSimulator sim(m, {0, 0, 10}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {});
  vehicles::ControllerState state = vehicles::InitialControllerState(10.0);
  vehicles::AttitudeCommand c;
  (axis == 0 ? c.roll : axis == 1 ? c.pitch : axis == 2 ? c.yaw : c.climb_rate) = amount;
  StepResponse r;
  Eigen::VectorXd rpm;
  for (int k = 1; k <= 4000; ++k) {
    vehicles::ControllerMeasurement me{sim.euler(), sim.w_B(), sim.p_W().z(), sim.v_W().z()};
    vehicles::Mix(m, vehicles::ControllerStep(m, c, me, 0.001, &state), &rpm);
    sim.Step(rpm, 0.001);
    const double y = (axis < 3 ? sim.euler()[axis] : sim.v_W().z()) / amount;
    r.overshoot = std::max(r.overshoot, y - 1.0);
    if (std::abs(y - 1.0) > 0.05) r.settle = k * 0.001;
    r.final = y;
  }
  return r;
}

void CheckVehicle(const std::string& name, double settle_attitude, double settle_yaw, double settle_climb) {
  const auto m = scenarios::LoadVehicleModel(name);
  const double deg = std::numbers::pi / 180.0;
  const StepResponse roll = Step(*m, 0, 10 * deg), pitch = Step(*m, 1, 10 * deg);
  const StepResponse yaw = Step(*m, 2, 10 * deg), climb = Step(*m, 3, -1.0);
  for (const auto& [label, r, bound] :
       {std::tuple{"roll", roll, settle_attitude}, std::tuple{"pitch", pitch, settle_attitude},
        std::tuple{"yaw", yaw, settle_yaw}, std::tuple{"climb", climb, settle_climb}}) {
    INFO(name << " " << label << ": overshoot " << r.overshoot * 100 << " %, settles (5 %) in " << r.settle << " s");
    CHECK(r.overshoot < 0.05);
    CHECK(r.settle < bound);
    CHECK(r.final == Approx(1.0).margin(0.02));
  }
}

}  // namespace

TEST_CASE("paper-quad: 10 deg attitude steps and a 1 m/s descent step are well damped", "[scenarios]") {
  CheckVehicle("paper-quad", 0.5, 0.6, 0.8);
}

TEST_CASE("t810-hexa: 10 deg attitude steps and a 1 m/s descent step are well damped", "[scenarios]") {
  CheckVehicle("t810-hexa", 1.0, 1.3, 0.8);
}
