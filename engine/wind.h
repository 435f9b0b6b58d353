// Wind at a UAV: mean wind with an altitude profile, Dryden turbulence per MIL-F-8785C at low
// altitude, and discrete "1 - cosine" gusts. Pure (Eigen only, no Bullet); equations in docs/wind.md.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "common/field_error.h"
#include "common/random.h"

namespace alight::engine {

/// Mean wind: `speed` at `reference_height`, scaled with height by the profile.
struct MeanWindParams {
  enum class Profile { kUniform, kPowerLaw, kLogarithmic };
  double speed = 0.0;          ///< [m/s] at reference_height
  double direction_deg = 0.0;  ///< [deg] direction the air moves TOWARD, from +X_W toward +Y_W (0: blows east)
  Profile profile = Profile::kUniform;
  double reference_height = 6.096;    ///< [m] (20 ft)
  double power_exponent = 1.0 / 7.0;  ///< [-] kPowerLaw: speed * (h / h_ref)^exponent
  double roughness_length = 0.03;     ///< [m] kLogarithmic: speed * ln(h / z0) / ln(h_ref / z0)
};

/// MIL-F-8785C turbulence intensity classes at low altitude, by the wind speed at 20 ft (W20):
/// light 15 kt, moderate 30 kt, severe 45 kt; kCustom uses `w20`.
enum class TurbulenceSeverity { kNone, kLight, kModerate, kSevere, kCustom };

struct TurbulenceParams {
  TurbulenceSeverity severity = TurbulenceSeverity::kNone;
  double w20 = 0.0;             ///< [m/s] wind speed at 20 ft, for kCustom
  double airspeed_floor = 1.0;  ///< [m/s] the turbulence is carried past the UAV at max(airspeed, floor)
  double min_height = 3.0;      ///< [m] heights below this use this (L_w = h vanishes at the ground)
};

/// A discrete gust: v(t) = A/2 (1 - cos(2 pi (t - start) / duration)) for start <= t <= start + duration.
struct GustParams {
  double start = 0.0;                                     ///< [s]
  double duration = 1.0;                                  ///< [s] full length; the peak is at its middle
  Eigen::Vector3d amplitude_W = Eigen::Vector3d::Zero();  ///< [m/s] peak air velocity, W
};

/// Gusts drawn at random: a Poisson process of `rate`, horizontal direction uniform, magnitude and
/// duration uniform in their ranges, vertical part `vertical_fraction` of the magnitude (random sign).
struct RandomGustParams {
  double rate = 0.0;               ///< [1/s] mean gusts per second; 0: none
  double amplitude_min = 1.0;      ///< [m/s]
  double amplitude_max = 3.0;      ///< [m/s]
  double duration_min = 0.5;       ///< [s]
  double duration_max = 2.0;       ///< [s]
  double vertical_fraction = 0.0;  ///< [-] in [0, 1]
};

struct WindParams {
  MeanWindParams mean;
  TurbulenceParams turbulence;
  std::vector<GustParams> gusts;  ///< scheduled
  RandomGustParams random_gusts;
};

/// The scenario file's rules for the wind (docs/scenario-format.md): the first one broken, its field
/// named by the file's keys under `wind` ("mean.speed", "gusts[0].duration"), or nullopt. WindModel
/// itself accepts more (any finite speed, say) and checks its own preconditions.
std::optional<common::FieldError> Validate(const WindParams& wind);

/// Dryden scale lengths and intensities at a height (MIL-F-8785C low altitude, h < 1000 ft).
struct DrydenScales {
  double sigma_u = 0.0, sigma_v = 0.0, sigma_w = 0.0;  ///< [m/s]
  double L_u = 0.0, L_v = 0.0, L_w = 0.0;              ///< [m]
};

/// W20 [m/s] of a severity class (kNone: 0; kCustom: not defined, returns -1).
double W20ForSeverity(TurbulenceSeverity severity);
/// The low-altitude scales at height h [m] (clamped to [min_height, 304.8 m]) for W20 [m/s].
DrydenScales DrydenLowAltitude(double height, double w20, double min_height = 3.0);
/// One-sided PSD [(m/s)^2/(rad/s)] of the Dryden u, v and w components at
/// temporal frequency omega [rad/s] for airspeed V [m/s] (the |H(j omega)|^2 the filters realise;
/// integrating over omega from 0 to infinity gives sigma^2).
double DrydenPsdLongitudinal(double omega, double sigma, double L, double V);
double DrydenPsdLateral(double omega, double sigma, double L, double V);  ///< v and w
/// The mean wind [m/s] in W at height h [m] (0 below 0 m; log profile 0 below z0).
Eigen::Vector3d MeanWindAt(const MeanWindParams& params, double height);
/// A gust's air velocity [m/s] in W at time t [s].
Eigen::Vector3d GustAt(const GustParams& gust, double t);

/// One UAV's wind: the turbulence filters' state and the gust schedule, all from one seed.
/// Deterministic: the same params, seed and inputs give bit-identical outputs.
class WindModel {
 public:
  /// Random gusts are drawn for t in [0, horizon] [s]. Throws std::invalid_argument naming the
  /// field when a parameter is out of range (see docs/wind.md).
  WindModel(const WindParams& params, std::uint64_t seed, double horizon);

  /// Advances the turbulence by dt [s] to time t and returns the air velocity [m/s] in W at the UAV
  /// at p_W [m] moving at v_W [m/s]: mean + turbulence + gusts. The turbulence is frozen and carried
  /// past the UAV at its airspeed (|mean wind - v_W|, at least airspeed_floor); its u axis is along
  /// that relative wind (horizontal), v to its left, w up; scales follow the UAV's height.
  Eigen::Vector3d Step(double t, double dt, const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W);

  /// Parts of the last Step's air velocity [m/s] in W.
  const Eigen::Vector3d& mean_W() const { return mean_W_; }
  const Eigen::Vector3d& turbulence_W() const { return turbulence_W_; }
  const Eigen::Vector3d& gust_W() const { return gust_W_; }
  /// Scheduled and drawn gusts together, sorted by start.
  const std::vector<GustParams>& gusts() const { return gusts_; }

 private:
  /// Discrete coefficients of the shaping filters for one (height, airspeed, dt); see wind.cc.
  struct Coefficients {
    double height = -1.0, airspeed = -1.0, dt = -1.0;                        // what they were computed for
    double sigma_u = 0.0, sigma_v = 0.0, sigma_w = 0.0;                      // [m/s]
    double decay_uv = 1.0, gain_u = 0.0;                                     // u: z' = decay z + gain n
    double a_uv = 0.0, l11_uv = 0.0, l21_uv = 0.0, l22_uv = 0.0;             // v: chi' = Phi chi + L n
    double decay_w = 1.0, a_w = 0.0, l11_w = 0.0, l21_w = 0.0, l22_w = 0.0;  // w, likewise
  };
  void UpdateCoefficients(double height, double airspeed, double dt);
  double Uniform() { return rng_.Uniform(); }  // [0, 1)
  double Normal() { return rng_.Normal(); }    // N(0, 1)

  WindParams params_;
  common::Random rng_;
  std::vector<GustParams> gusts_;
  double w20_ = 0.0;                                           // [m/s] 0: no turbulence
  Eigen::Vector2d mean_direction_ = Eigen::Vector2d::UnitX();  // unit, horizontal
  Eigen::Vector2d u_axis_ = Eigen::Vector2d::UnitX();          // unit, horizontal, held below kAxisMinSpeed
  Coefficients coeffs_;
  // Filter states, normalised so that each has the same stationary distribution at every height and
  // airspeed: z_u ~ N(0, 1); chi ~ N(0, [[1/2, 1/4], [1/4, 1/4]]) with sqrt(3) chi_1 + (1 - sqrt(3))
  // chi_2 ~ N(0, 1). The turbulence is sigma times these.
  double u_state_ = 0.0;
  Eigen::Vector2d v_state_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d w_state_ = Eigen::Vector2d::Zero();
  Eigen::Vector3d mean_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d turbulence_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d gust_W_ = Eigen::Vector3d::Zero();
};

}  // namespace alight::engine
