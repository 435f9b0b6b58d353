// PID attitude loop, climb-rate/altitude loop and mixer.
#include "vehicles/flight_controller.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace alight::vehicles {
namespace {

// PID on an angle error; the integral is bounded so that |ki * integral| <= i_limit.
double Pid(const PidGains& g, double error, double rate, double dt, double* integral) {
  *integral += error * dt;
  if (g.ki > 0.0) {
    const double bound = g.i_limit / g.ki;
    *integral = std::clamp(*integral, -bound, bound);
  }
  const double out = g.kp * error + g.ki * *integral - g.kd * rate;
  return g.out_limit > 0.0 ? std::clamp(out, -g.out_limit, g.out_limit) : out;
}

}  // namespace

double WrapAngle(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

ControllerState InitialControllerState(double z) {
  ControllerState s;
  s.z_ref = z;
  return s;
}

MotorDeltas ControllerStep(const MulticopterModel& model, const AttitudeCommand& command,
                           const ControllerMeasurement& m, double dt, ControllerState* s) {
  const ControllerParams& c = model.params.controller;
  const double max_tilt = c.max_tilt_deg * std::numbers::pi / 180.0;
  const double roll_des = std::clamp(command.roll, -max_tilt, max_tilt);
  const double pitch_des = std::clamp(command.pitch, -max_tilt, max_tilt);

  MotorDeltas d;
  d.roll = Pid(c.roll, roll_des - m.euler[0], m.w_B[0], dt, &s->angle_integral[0]);
  d.pitch = Pid(c.pitch, pitch_des - m.euler[1], m.w_B[1], dt, &s->angle_integral[1]);
  d.yaw = Pid(c.yaw, WrapAngle(command.yaw - m.euler[2]), m.w_B[2], dt, &s->angle_integral[2]);

  // Outer loop: climb-rate control while a rate is commanded; with a zero rate, hold the altitude
  // where the vehicle was when the rate went to zero.
  if (command.climb_rate != 0.0) s->z_ref = m.z;
  const double vz_des = command.climb_rate + c.altitude_kp * (s->z_ref - m.z);
  const double vz_error = vz_des - m.vz;
  s->climb_integral += vz_error * dt;
  if (c.climb_ki > 0.0) {
    const double bound = c.climb_i_limit / c.climb_ki;
    s->climb_integral = std::clamp(s->climb_integral, -bound, bound);
  }
  // Tilt compensation: thrust ~ w^2, so w_h / sqrt(cos phi cos theta) keeps the vertical thrust.
  const double tilt_cos = std::max(0.5, std::cos(m.euler[0]) * std::cos(m.euler[1]));
  d.force =
      model.hover_rpm * (1.0 / std::sqrt(tilt_cos) - 1.0) + c.climb_kp * vz_error + c.climb_ki * s->climb_integral;
  return d;
}

void Mix(const MulticopterModel& model, const MotorDeltas& d, Eigen::VectorXd* rpm) {
  const Eigen::Vector4d u(model.hover_rpm + d.force, d.roll, d.pitch, d.yaw);
  rpm->resize(model.RotorCount());
  rpm->noalias() = model.mixer * u;
  *rpm = rpm->cwiseMax(model.params.rpm_min).cwiseMin(model.params.rpm_max);
}

}  // namespace alight::vehicles
