// Rotor drag in the fit: known-answer recovery from alight's own flight with rotor drag at hubs above
// the centre of mass (fast flight), the same log fitted without rotor drag flagged as model error,
// and the robust covariance's coverage of the truth over seeded noisy logs.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>

#include "calibration/excitation.h"
#include "calibration/fit.h"
#include "calibration/fit_report.h"
#include "tests/calibration/fixtures.h"

using namespace alight;
using calibration::ParameterNames;

namespace {

/// The paper quad (Izz under Ixx + Iyy) with body drag and rotor drag at hubs 1 cm above the centre
/// of mass: k_D sum(w) / m = 0.11 1/s at hover, of the size Faessler et al. (2018) measured.
std::shared_ptr<const vehicles::MulticopterModel> DragTruth() {
  vehicles::MulticopterParams p;
  p.name = "rotor-drag-truth";
  p.inertia[2] = 5.4e-4;
  p.drag_linear = {0.02, 0.02, 0.05};
  p.rotor_drag = 3.0e-6;
  p.hub_height = 0.01;
  return std::make_shared<const vehicles::MulticopterModel>(vehicles::Compile(p));
}

/// test_fit.cc's sensor noise, with slow pitch and roll swings to reach a few m/s.
calibration::ExcitationOptions FastNoisy(double duration, std::uint64_t seed = 1) {
  calibration::ExcitationOptions o = alight_test::Noisy(duration);
  o.seed = seed;
  o.cruise_deg = 12.0;
  return o;
}

/// The truth of every parameter the tests fit, in ParameterId order.
std::array<double, calibration::kParameterCount> TruthValues(const vehicles::MulticopterParams& t) {
  std::array<double, calibration::kParameterCount> v{};
  v[calibration::kKThrust] = t.k_thrust;
  v[calibration::kKMoment] = t.k_moment;
  for (int a = 0; a < 3; ++a) v[calibration::kInertiaX + a] = t.inertia[a];
  for (int a = 0; a < 3; ++a) v[calibration::kDragX + a] = t.drag_linear[a];
  v[calibration::kRotorDrag] = t.rotor_drag;
  v[calibration::kHubHeight] = t.hub_height;
  v[calibration::kMotorGain] = t.motor_gain;
  return v;
}

/// 30-40 % off, rotor drag and hub height included.
vehicles::MulticopterParams DragStart(const vehicles::MulticopterParams& t) {
  vehicles::MulticopterParams p = t;
  p.name = "perturbed";
  p.k_thrust *= 1.3;
  p.k_moment *= 0.65;
  p.inertia = t.inertia.cwiseProduct(Eigen::Vector3d(0.7, 1.3, 0.75));
  p.motor_gain *= 0.6;
  p.drag_linear = t.drag_linear * 1.35;
  p.rotor_drag *= 0.65;
  p.hub_height *= 1.35;
  return p;
}

double RelError(double fitted, double truth) { return std::abs(fitted - truth) / std::abs(truth); }

double MaxAirSpeed(const logs::FlightData& d) {
  double top = 0.0;
  for (size_t k = 0; k < d.size(); ++k)
    top = std::max(top, (d.q_WB[k].toRotationMatrix().transpose() * d.v_W[k]).head<2>().norm());
  return top;
}

void Print(const char* what, const calibration::FitResult& r, const vehicles::MulticopterParams& t) {
  std::printf("%s: usable %d (%s), %d iterations, %.3f s total\n", what, int(r.usable), r.why.c_str(), r.iterations,
              r.total_seconds);
  const auto truth = TruthValues(t);
  for (int id : r.free) {
    const auto& p = r.parameters[id];
    std::printf("  %-11s error %7.3f %%, std %.3g %%, robust %.3g %%, halves %.4g / %.4g%s\n", ParameterNames()[id],
                100 * RelError(p.value, truth[id]), 100 * p.std / std::abs(p.value),
                100 * p.robust_std / std::abs(p.value), p.slow, p.fast, p.model_error ? "  MODEL ERROR" : "");
  }
  for (const auto& s : r.residuals)
    std::printf("  rms %s: %.4g -> %.4g %s\n", s.name.c_str(), s.rms_before, s.rms_after, s.unit.c_str());
  for (const auto& w : r.warnings) std::printf("  warning: %s\n", w.c_str());
}

calibration::CalibrationConfig DragConfig(bool rotor_drag) {
  calibration::CalibrationConfig c = calibration::DefaultCalibrationConfig();
  for (int id : {calibration::kDragX, calibration::kDragY, calibration::kDragZ}) c.parameters[id].fit = true;
  c.parameters[calibration::kRotorDrag].fit = rotor_drag;
  c.parameters[calibration::kHubHeight].fit = rotor_drag;
  if (!rotor_drag) c.parameters[calibration::kRotorDrag].initial = 0.0;
  return c;
}

}  // namespace

TEST_CASE("the fit recovers rotor drag and the vehicle from a fast flight with rotor drag", "[calibration]") {
  const auto truth = DragTruth();
  const logs::FlightData log = calibration::SimulateExcitationFlight(truth, FastNoisy(30.0));
  const double top = MaxAirSpeed(log);
  INFO("air speed up to " << top << " m/s");
  REQUIRE(top > 4.0);  // fast enough for the rotor drag to matter
  const auto& t = truth->params;
  const calibration::FitResult r = calibration::Fit(log, DragStart(t), DragConfig(true));
  Print("rotor drag in the model", r, t);
  INFO(r.why << " / " << r.termination);
  REQUIRE(r.usable);
  CHECK(RelError(r.vehicle.k_thrust, t.k_thrust) < 0.02);
  CHECK(RelError(r.vehicle.k_moment, t.k_moment) < 0.02);
  for (int a = 0; a < 3; ++a) CHECK(RelError(r.vehicle.inertia[a], t.inertia[a]) < 0.05);
  CHECK(RelError(r.vehicle.rotor_drag, t.rotor_drag) < 0.05);
  CHECK(RelError(r.vehicle.motor_gain, t.motor_gain) < 0.05);
  CHECK(r.model_error.empty());  // the right model: the halves agree

  SECTION("the same log fitted without rotor drag is flagged as model error") {
    const calibration::FitResult w = calibration::Fit(log, DragStart(t), DragConfig(false));
    Print("no rotor drag in the model", w, t);
    CHECK_FALSE(w.model_error.empty());
    CHECK(w.model_error_family == "angular_acceleration");  // the H-force's moment is what the model lacks
    for (const char* name : {"inertia_x", "inertia_y"})
      CHECK(std::find(w.model_error.begin(), w.model_error.end(), name) != w.model_error.end());
    // The stated uncertainty no longer claims a fraction of a per cent on a 60-80 % error.
    for (int a = 0; a < 2; ++a) {
      const auto& p = w.parameters[calibration::kInertiaX + a];
      CHECK(p.StatedStd() > 0.1 * p.value);
    }
    bool warned = false;
    for (const auto& s : w.warnings) warned = warned || s.find("model error suspected") != std::string::npos;
    CHECK(warned);
  }
}

TEST_CASE("commands alone (no measured speeds) recover the rotor drag too", "[calibration]") {
  // Most PX4 logs have no rotor speeds: the command windows carry the rotor drag terms per sample and
  // weigh them with the speeds the motor model predicts.
  const auto truth = DragTruth();
  logs::FlightData log = calibration::SimulateExcitationFlight(truth, FastNoisy(20.0));
  log.rpm.clear();
  const auto& t = truth->params;
  const calibration::FitResult r = calibration::Fit(log, DragStart(t), DragConfig(true));
  Print("commands only, rotor drag in the model", r, t);
  INFO(r.why << " / " << r.termination);
  REQUIRE(r.usable);
  REQUIRE(r.residual_families == std::vector<std::string>{"command_windows"});
  CHECK(RelError(r.vehicle.k_thrust, t.k_thrust) < 0.02);
  CHECK(RelError(r.vehicle.k_moment, t.k_moment) < 0.02);
  for (int a = 0; a < 3; ++a) CHECK(RelError(r.vehicle.inertia[a], t.inertia[a]) < 0.05);
  CHECK(RelError(r.vehicle.rotor_drag, t.rotor_drag) < 0.05);
  CHECK(RelError(r.vehicle.motor_gain, t.motor_gain) < 0.05);
}

TEST_CASE("a near-hover flight says it cannot tell rotor drag from body drag", "[calibration]") {
  const auto truth = DragTruth();
  calibration::ExcitationOptions o = FastNoisy(20.0);
  o.cruise_deg = 0.0;  // a gentle multisine alone: a few cm/s
  o.tilt_deg = 2.0;
  const calibration::FitResult r =
      calibration::Fit(calibration::SimulateExcitationFlight(truth, o), DragStart(truth->params), DragConfig(true));
  Print("slow flight", r, truth->params);
  bool said = false;
  for (const auto& w : r.warnings) said = said || w.find("too low to separate the rotor drag") != std::string::npos;
  CHECK(said);
}

TEST_CASE("a fit from far off with a large rotor drag stays finite and Ceres stays quiet", "[calibration]") {
  // The failure: a larger rotor drag and a start far from it drove residuals to -inf/NaN and
  // Ceres printed pages. Mass and inertia are bounded away from 0 and every functor refuses a
  // non-finite residual, so the solve only ever sees finite values.
  vehicles::MulticopterParams p = DragTruth()->params;
  p.rotor_drag = 8.0e-6;
  const auto truth = std::make_shared<const vehicles::MulticopterModel>(vehicles::Compile(p));
  const logs::FlightData log = calibration::SimulateExcitationFlight(truth, FastNoisy(10.0));
  vehicles::MulticopterParams start = DragStart(p);
  start.inertia *= 0.05;
  start.rotor_drag = 1e-4;  // 12x the truth
  calibration::CalibrationConfig c = DragConfig(true);
  for (int id : {calibration::kInertiaX, calibration::kInertiaY, calibration::kInertiaZ}) c.parameters[id].lower = 0.0;
  const calibration::FitResult r = calibration::Fit(log, start, c);
  Print("large rotor drag, far start", r, p);
  for (int id : r.free) CHECK(std::isfinite(r.parameters[id].value));
  for (const auto& s : r.residuals) CHECK(std::isfinite(s.rms_after));
  for (const auto& w : r.warnings) CHECK(w.rfind("Ceres logged", 0) != 0);
}

TEST_CASE("the robust covariance covers the truth over seeded noisy logs", "[calibration]") {
  const auto truth = DragTruth();
  const auto& t = truth->params;
  const auto value = TruthValues(t);
  // Over 8 logs x 11 free parameters, how often the error is within k of each std: a Gaussian std
  // covers 95.4 % at 2 and 99.7 % at 3; one half the true size covers 68 % and 87 %.
  int pairs = 0, ceres_3 = 0, robust_3 = 0, stated_2 = 0, stated_3 = 0, flagged = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const calibration::FitResult r = calibration::Fit(
        calibration::SimulateExcitationFlight(truth, FastNoisy(12.0, seed)), DragStart(t), DragConfig(true));
    REQUIRE(r.usable);
    flagged += !r.model_error.empty();  // the right model: a false alarm
    for (int id : r.free) {
      const auto& p = r.parameters[id];
      const double err = std::abs(p.value - value[id]);
      ++pairs;
      ceres_3 += err <= 3 * p.std;
      robust_3 += err <= 3 * p.robust_std;
      stated_2 += err <= 2 * p.StatedStd();
      stated_3 += err <= 3 * p.StatedStd();
    }
  }
  std::printf(
      "coverage of the truth over %d fitted parameters: within 3 std %d (Ceres), %d (robust); within 2 / 3 "
      "stated std %d / %d; model error flagged in %d of 8 logs of the right model\n",
      pairs, ceres_3, robust_3, stated_2, stated_3, flagged);
  CHECK(robust_3 >= 0.95 * pairs);
  CHECK(stated_2 >= 0.85 * pairs);
  CHECK(stated_3 >= 0.95 * pairs);
  CHECK(flagged <= 1);
}

TEST_CASE("the report states the robust and the halves' uncertainty and links its plots relative to itself",
          "[calibration]") {
  namespace fs = std::filesystem;
  const auto truth = DragTruth();
  const logs::FlightData log = calibration::SimulateExcitationFlight(truth, FastNoisy(8.0));
  const calibration::FitResult r = calibration::Fit(log, DragStart(truth->params), DragConfig(true));
  const fs::path dir = fs::temp_directory_path() / "alight_test_report";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string stem = (dir / "fitted").string();
  const calibration::ReportFiles files =
      calibration::WriteReport(r, {"log.csv", "v.yaml", "", stem + ".yaml"}, stem, true);
  std::ifstream md_in(files.markdown), json_in(files.json);
  const std::string md((std::istreambuf_iterator<char>(md_in)), {}),
      json((std::istreambuf_iterator<char>(json_in)), {});
  CHECK(md.find("robust std") != std::string::npos);
  CHECK(md.find("slow half") != std::string::npos);
  CHECK(json.find("\"robust_std\": ") != std::string::npos);
  CHECK(json.find("\"uncertainty\": {\"robust_window\": 1") != std::string::npos);
  if (!files.plots.empty()) {  // gnuplot installed
    CHECK(md.find("](fitted.plots/specific_force_z.png)") != std::string::npos);
    CHECK(md.find("](/") == std::string::npos);  // no absolute link
  }
  fs::remove_all(dir);
}
