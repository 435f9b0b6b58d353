// Wind model tests: Dryden scales and spectra (variance and a Welch PSD against MIL-F-8785C), mean
// wind profiles and direction, 1 - cosine gusts, the random gust schedule, axes and determinism.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstdio>
#include <vector>

#include <catch2/catch.hpp>

#include "engine/wind.h"

namespace e = alight::engine;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kModerateW20 = 30.0 * 1852.0 / 3600.0;  // [m/s] 15.4333

// In-place iterative radix-2 FFT; x.size() must be a power of two.
void Fft(std::vector<std::complex<double>>& x) {
  const std::size_t n = x.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(x[i], x[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double angle = -2.0 * kPi / static_cast<double>(len);
    for (std::size_t i = 0; i < n; i += len) {
      for (std::size_t k = 0; k < len / 2; ++k) {
        const std::complex<double> w = std::polar(1.0, angle * static_cast<double>(k));
        const std::complex<double> a = x[i + k], b = x[i + k + len / 2] * w;
        x[i + k] = a + b;
        x[i + k + len / 2] = a - b;
      }
    }
  }
}

// Welch estimate of the one-sided PSD [(m/s)^2/(rad/s)] at omega_k = 2 pi k fs / n, k = 0..n/2:
// Hann windows of n samples, 50 % overlap, averaged periodograms.
std::vector<double> Welch(const std::vector<double>& signal, double fs, std::size_t n, int* segments) {
  std::vector<double> window(n);
  double window_power = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    window[i] = 0.5 * (1.0 - std::cos(2.0 * kPi * static_cast<double>(i) / static_cast<double>(n)));
    window_power += window[i] * window[i];
  }
  std::vector<double> psd(n / 2 + 1, 0.0);
  std::vector<std::complex<double>> buffer(n);
  *segments = 0;
  for (std::size_t start = 0; start + n <= signal.size(); start += n / 2) {
    for (std::size_t i = 0; i < n; ++i) buffer[i] = window[i] * signal[start + i];
    Fft(buffer);
    for (std::size_t k = 0; k <= n / 2; ++k) psd[k] += std::norm(buffer[k]);
    ++*segments;
  }
  // Per Hz, one-sided: 2 |X|^2 / (fs sum w^2); per rad/s: divide by 2 pi.
  for (double& p : psd) p *= 2.0 / (fs * window_power * *segments) / (2.0 * kPi);
  return psd;
}

// The one-sided PSD of the process sampled at fs: the continuous one folded (aliased) about fs/2.
template <typename Psd>
double Aliased(Psd psd, double omega, double fs) {
  const double omega_s = 2.0 * kPi * fs;
  double sum = psd(omega);
  for (int m = 1; m <= 200; ++m) sum += psd(m * omega_s - omega) + psd(m * omega_s + omega);
  return sum;
}

struct BandResult {
  double worst_db = 0.0;     // largest |10 log10(estimate / theory)| over the bands
  double mean_abs_db = 0.0;  // mean of those over the bands
  int bands = 0;
};

// Compares a Welch estimate with theory in bands of 1 / `per_octave` octave (at least 4 bins) from
// bin k_lo up to k_hi: the ratio of the band's summed estimate to its summed theory, in dB.
template <typename Psd>
BandResult CompareBands(const std::vector<double>& estimate, double fs, std::size_t n, std::size_t k_lo,
                        std::size_t k_hi, double per_octave, Psd psd, const char* name) {
  BandResult r;
  const double step = std::pow(2.0, 1.0 / per_octave);
  for (double lo = static_cast<double>(k_lo); lo < static_cast<double>(k_hi);) {
    const std::size_t a = static_cast<std::size_t>(std::ceil(lo));
    const std::size_t b = std::min(k_hi, std::max(a + 4, static_cast<std::size_t>(std::ceil(lo * step))));
    double est = 0.0, theory = 0.0;
    for (std::size_t k = a; k < b; ++k) {
      const double omega = 2.0 * kPi * fs * static_cast<double>(k) / static_cast<double>(n);
      est += estimate[k];
      theory += Aliased(psd, omega, fs);
    }
    const double db = 10.0 * std::log10(est / theory);
    r.worst_db = std::max(r.worst_db, std::abs(db));
    r.mean_abs_db += std::abs(db);
    ++r.bands;
    lo = static_cast<double>(b);
  }
  r.mean_abs_db /= r.bands;
  std::printf("[wind] PSD %s: %d bands, worst %.3f dB, mean |error| %.3f dB\n", name, r.bands, r.worst_db,
              r.mean_abs_db);
  return r;
}

e::WindParams Moderate(double mean_speed) {
  e::WindParams p;
  p.mean.speed = mean_speed;
  p.turbulence.severity = e::TurbulenceSeverity::kModerate;
  return p;
}

double Variance(const std::vector<double>& x) {
  double sum = 0.0, sum2 = 0.0;
  for (double v : x) {
    sum += v;
    sum2 += v * v;
  }
  const double n = static_cast<double>(x.size());
  return sum2 / n - (sum / n) * (sum / n);
}

}  // namespace

TEST_CASE("Dryden low-altitude scales match hand-computed MIL-F-8785C values", "[engine][wind]") {
  CHECK(e::W20ForSeverity(e::TurbulenceSeverity::kNone) == 0.0);
  CHECK(e::W20ForSeverity(e::TurbulenceSeverity::kLight) == Approx(7.716667).epsilon(1e-6));
  CHECK(e::W20ForSeverity(e::TurbulenceSeverity::kModerate) == Approx(15.433333).epsilon(1e-6));
  CHECK(e::W20ForSeverity(e::TurbulenceSeverity::kSevere) == Approx(23.15).epsilon(1e-6));
  CHECK(e::W20ForSeverity(e::TurbulenceSeverity::kCustom) == -1.0);

  // h = 10 m = 32.8084 ft: base = 0.177 + 0.000823 * 32.8084 = 0.204001;
  // L_u = 32.8084 / 0.204001^1.2 = 221.017 ft = 67.3660 m; sigma_w = 1.54333;
  // sigma_u = 1.54333 / 0.204001^0.4 = 2.91479 m/s.
  const e::DrydenScales s10 = e::DrydenLowAltitude(10.0, kModerateW20);
  CHECK(s10.L_w == Approx(10.0).epsilon(1e-12));
  CHECK(s10.L_u == Approx(67.36595).epsilon(1e-6));
  CHECK(s10.L_v == s10.L_u);
  CHECK(s10.sigma_w == Approx(1.543333).epsilon(1e-6));
  CHECK(s10.sigma_u == Approx(2.914785).epsilon(1e-6));
  CHECK(s10.sigma_v == s10.sigma_u);
  // h = 100 m = 328.084 ft: base = 0.447013; L_u = 862.18 ft = 262.794 m; sigma_u = 2.12976 m/s.
  const e::DrydenScales s100 = e::DrydenLowAltitude(100.0, kModerateW20);
  CHECK(s100.L_w == Approx(100.0).epsilon(1e-12));
  CHECK(s100.L_u == Approx(262.7941).epsilon(1e-6));
  CHECK(s100.sigma_w == Approx(1.543333).epsilon(1e-6));
  CHECK(s100.sigma_u == Approx(2.129765).epsilon(1e-6));
  // Clamped to [min_height, 1000 ft].
  CHECK(e::DrydenLowAltitude(1.0, kModerateW20).L_w == Approx(3.0).epsilon(1e-12));
  CHECK(e::DrydenLowAltitude(1.0, kModerateW20, 5.0).L_w == Approx(5.0).epsilon(1e-12));
  CHECK(e::DrydenLowAltitude(500.0, kModerateW20).L_w == Approx(304.8).epsilon(1e-12));
  CHECK(e::DrydenLowAltitude(500.0, kModerateW20).L_u == e::DrydenLowAltitude(304.8, kModerateW20).L_u);
  // At 1000 ft the model meets the medium/high-altitude one: L_u = L_w = 1000 ft, sigma_u = sigma_w.
  CHECK(e::DrydenLowAltitude(304.8, kModerateW20).L_u == Approx(304.8).epsilon(2e-3));
  CHECK(e::DrydenLowAltitude(304.8, kModerateW20).sigma_u == Approx(1.543333).epsilon(2e-3));
}

TEST_CASE("Dryden PSDs integrate to sigma^2 and are |H(j omega)|^2 of the shaping filters", "[engine][wind]") {
  const double sigma = 2.0, L = 40.0, V = 12.0;
  // Integrate over omega in [0, inf) with omega = (V / L) tan(theta): midpoint rule in theta.
  const int n = 200000;
  double lon = 0.0, lat = 0.0;
  for (int i = 0; i < n; ++i) {
    const double theta = (i + 0.5) * (kPi / 2.0) / n;
    const double omega = V / L * std::tan(theta);
    const double jacobian = V / L / (std::cos(theta) * std::cos(theta)) * (kPi / 2.0) / n;
    lon += e::DrydenPsdLongitudinal(omega, sigma, L, V) * jacobian;
    lat += e::DrydenPsdLateral(omega, sigma, L, V) * jacobian;
  }
  CHECK(lon == Approx(sigma * sigma).epsilon(1e-9));
  CHECK(lat == Approx(sigma * sigma).epsilon(1e-9));
  // The transfer functions of the brief: H_u = sigma sqrt(2 L / (pi V)) / (1 + (L/V) s),
  // H_v = sigma sqrt(L / (pi V)) (1 + sqrt(3) (L/V) s) / (1 + (L/V) s)^2.
  for (double omega : {0.0, 0.01, 0.3, 1.0, 7.0, 100.0}) {
    const std::complex<double> s(0.0, omega);
    const double T = L / V;
    const std::complex<double> hu = sigma * std::sqrt(2.0 * T / kPi) / (1.0 + T * s);
    const std::complex<double> hv =
        sigma * std::sqrt(T / kPi) * (1.0 + std::sqrt(3.0) * T * s) / ((1.0 + T * s) * (1.0 + T * s));
    CHECK(e::DrydenPsdLongitudinal(omega, sigma, L, V) == Approx(std::norm(hu)).epsilon(1e-12));
    CHECK(e::DrydenPsdLateral(omega, sigma, L, V) == Approx(std::norm(hv)).epsilon(1e-12));
  }
  // MIL-F-8785C's spatial forms: Phi_u(Omega) = sigma^2 (2 L / pi) / (1 + (L Omega)^2), omega = Omega V.
  const double Omega = 0.02;
  CHECK(e::DrydenPsdLongitudinal(Omega * V, sigma, L, V) * V ==
        Approx(sigma * sigma * 2.0 * L / kPi / (1.0 + L * L * Omega * Omega)).epsilon(1e-12));
  CHECK(
      e::DrydenPsdLateral(Omega * V, sigma, L, V) * V ==
      Approx(sigma * sigma * L / kPi * (1.0 + 3.0 * L * L * Omega * Omega) / std::pow(1.0 + L * L * Omega * Omega, 2.0))
          .epsilon(1e-12));
}

TEST_CASE("Turbulence variance is sigma^2 at 50 m, 10 m/s, moderate", "[engine][wind]") {
  // Mean wind 10 m/s toward +X, hovering: airspeed 10 m/s, u along +X, v along +Y, w up.
  // T_u = L_u / V = 20.2 s, T_w = 5 s. The discretisation is exact for any dt, so dt = 20 ms lets
  // the run span 4000 T_u (80 000 s) in 4 M steps (the relative standard error of the u variance is
  // sqrt(2 T_u / 80 000 s) = 2.2 %); the 1 ms variance is checked with the PSD below.
  const e::DrydenScales s = e::DrydenLowAltitude(50.0, kModerateW20);
  e::WindModel wind(Moderate(10.0), 7, 0.0);
  const double dt = 0.02;
  const int n = 4000000;
  std::vector<double> u(n), v(n), w(n);
  const Eigen::Vector3d p(0.0, 0.0, 50.0), vel = Eigen::Vector3d::Zero();
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    wind.Step((i + 1) * dt, dt, p, vel);
    u[i] = wind.turbulence_W().x();
    v[i] = wind.turbulence_W().y();
    w[i] = wind.turbulence_W().z();
  }
  const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count() / n;
  std::printf("[wind] Step with turbulence, constant height and airspeed: %.0f ns\n", ns);
  const double ru = Variance(u) / (s.sigma_u * s.sigma_u);
  const double rv = Variance(v) / (s.sigma_v * s.sigma_v);
  const double rw = Variance(w) / (s.sigma_w * s.sigma_w);
  std::printf("[wind] variance ratio at 50 m, 10 m/s, dt 20 ms, 80000 s: u %.4f v %.4f w %.4f\n", ru, rv, rw);
  CHECK(ru == Approx(1.0).margin(0.10));
  CHECK(rv == Approx(1.0).margin(0.10));
  CHECK(rw == Approx(1.0).margin(0.10));
}

TEST_CASE("Turbulence at 1 kHz: variance and Welch PSD against MIL-F-8785C Dryden", "[engine][wind]") {
  // 5 m, 25 m/s, moderate: L_u = 36.6 m, T_u = 1.46 s, T_w = 0.2 s; 6000 s at dt = 1 ms (6 M steps,
  // 4100 T_u: relative standard error of the u variance sqrt(2 T_u / 6000 s) = 2.2 %).
  const double height = 5.0, V = 25.0, dt = 0.001;
  const e::DrydenScales s = e::DrydenLowAltitude(height, kModerateW20);
  e::WindModel wind(Moderate(V), 11, 0.0);
  const int n = 6000000, decimation = 20;  // keep every 20th sample: the process sampled at 50 Hz
  const double fs = 1.0 / (dt * decimation);
  std::vector<double> u, v, w;
  u.reserve(n / decimation);
  v.reserve(n / decimation);
  w.reserve(n / decimation);
  const Eigen::Vector3d p(0.0, 0.0, height), vel = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    wind.Step((i + 1) * dt, dt, p, vel);
    if ((i + 1) % decimation == 0) {
      u.push_back(wind.turbulence_W().x());
      v.push_back(wind.turbulence_W().y());
      w.push_back(wind.turbulence_W().z());
    }
  }
  const double ru = Variance(u) / (s.sigma_u * s.sigma_u);
  const double rv = Variance(v) / (s.sigma_v * s.sigma_v);
  const double rw = Variance(w) / (s.sigma_w * s.sigma_w);
  std::printf("[wind] variance ratio at 5 m, 25 m/s, dt 1 ms, 6000 s: u %.4f v %.4f w %.4f\n", ru, rv, rw);
  CHECK(ru == Approx(1.0).margin(0.10));
  CHECK(rv == Approx(1.0).margin(0.10));
  CHECK(rw == Approx(1.0).margin(0.10));

  // Welch: 8192-sample (164 s) Hann segments, 50 % overlap (72 segments), bins 0.0383 rad/s apart.
  // Compared in third-octave bands (at least 4 bins) from bin 3 (0.115 rad/s; u's and v's corner
  // V / L_u is 0.685 rad/s, w's V / L_w is 5 rad/s) to bin 1638 (63 rad/s, 10 Hz), against the
  // theory sampled at 50 Hz (folded about 25 Hz).
  const std::size_t seg = 8192;
  int segments = 0;
  const std::vector<double> pu = Welch(u, fs, seg, &segments);
  const std::vector<double> pv = Welch(v, fs, seg, &segments);
  const std::vector<double> pw = Welch(w, fs, seg, &segments);
  CHECK(segments == 72);
  const BandResult bu = CompareBands(
      pu, fs, seg, 3, 1639, 3.0, [&](double om) { return e::DrydenPsdLongitudinal(om, s.sigma_u, s.L_u, V); }, "u");
  const BandResult bv = CompareBands(
      pv, fs, seg, 3, 1639, 3.0, [&](double om) { return e::DrydenPsdLateral(om, s.sigma_v, s.L_v, V); }, "v");
  const BandResult bw = CompareBands(
      pw, fs, seg, 3, 1639, 3.0, [&](double om) { return e::DrydenPsdLateral(om, s.sigma_w, s.L_w, V); }, "w");
  for (const BandResult& b : {bu, bv, bw}) {
    CHECK(b.worst_db < 1.5);
    CHECK(b.mean_abs_db < 0.3);
  }
}

TEST_CASE("Mean wind profiles and direction", "[engine][wind]") {
  e::MeanWindParams m;
  m.speed = 5.0;
  m.direction_deg = 90.0;  // blows toward +Y (north)
  const Eigen::Vector3d north = e::MeanWindAt(m, 10.0);
  CHECK(north.x() == Approx(0.0).margin(1e-12));
  CHECK(north.y() == Approx(5.0).epsilon(1e-15));
  CHECK(north.z() == 0.0);
  m.direction_deg = 0.0;
  CHECK(e::MeanWindAt(m, 10.0).isApprox(Eigen::Vector3d(5.0, 0.0, 0.0)));
  m.direction_deg = 225.0;
  CHECK(e::MeanWindAt(m, 10.0).isApprox(Eigen::Vector3d(-5.0 / std::sqrt(2.0), -5.0 / std::sqrt(2.0), 0.0)));
  CHECK(e::MeanWindAt(m, -0.1).isZero(0.0));

  m.direction_deg = 0.0;
  m.profile = e::MeanWindParams::Profile::kPowerLaw;  // 5 (h / 6.096)^(1/7)
  CHECK(e::MeanWindAt(m, 6.096).x() == Approx(5.0).epsilon(1e-14));
  CHECK(e::MeanWindAt(m, 24.384).x() == Approx(6.0950683).epsilon(1e-7));  // 5 * 4^(1/7)
  CHECK(e::MeanWindAt(m, 100.0).x() == Approx(7.4564998).epsilon(1e-7));
  CHECK(e::MeanWindAt(m, 0.0).x() == 0.0);

  m.profile = e::MeanWindParams::Profile::kLogarithmic;  // 5 ln(h / 0.03) / ln(6.096 / 0.03)
  CHECK(e::MeanWindAt(m, 6.096).x() == Approx(5.0).epsilon(1e-14));
  CHECK(e::MeanWindAt(m, 30.0).x() == Approx(6.4993483).epsilon(1e-7));
  CHECK(e::MeanWindAt(m, 2.0).x() == Approx(3.9514061).epsilon(1e-7));
  CHECK(e::MeanWindAt(m, 0.02).x() == 0.0);  // below z0

  // The model's mean part is MeanWindAt at the UAV's height.
  e::WindParams p;
  p.mean = m;
  e::WindModel wind(p, 1, 0.0);
  const Eigen::Vector3d out = wind.Step(0.001, 0.001, Eigen::Vector3d(3.0, 4.0, 30.0), Eigen::Vector3d(1.0, 0.0, 0.0));
  CHECK(out == e::MeanWindAt(m, 30.0));
  CHECK(wind.mean_W() == out);
  CHECK(wind.turbulence_W().isZero(0.0));
}

TEST_CASE("1 - cosine gusts: exact peak, duration and sum", "[engine][wind]") {
  e::GustParams g;
  g.start = 2.0;
  g.duration = 1.5;
  g.amplitude_W = Eigen::Vector3d(3.0, -2.0, 0.5);
  CHECK((e::GustAt(g, 2.75) - g.amplitude_W).norm() < 1e-12);         // the middle
  CHECK((e::GustAt(g, 2.375) - 0.5 * g.amplitude_W).norm() < 1e-12);  // a quarter
  CHECK(e::GustAt(g, std::nextafter(2.0, 0.0)).isZero(0.0));          // just before
  CHECK(e::GustAt(g, std::nextafter(3.5, 4.0)).isZero(0.0));          // just after
  CHECK(e::GustAt(g, 2.0).norm() < 1e-15);
  CHECK(e::GustAt(g, 3.5).norm() < 1e-15);
  CHECK(e::GustAt(g, -10.0).isZero(0.0));
  CHECK(e::GustAt(g, 10.0).isZero(0.0));

  // With no mean wind and no turbulence the model's output is the sum of the (overlapping) gusts.
  e::WindParams p;
  p.gusts.push_back(g);
  e::GustParams g2;
  g2.start = 1.0;
  g2.duration = 2.0;
  g2.amplitude_W = Eigen::Vector3d(0.0, 1.0, -1.0);
  p.gusts.push_back(g2);
  e::WindModel wind(p, 3, 10.0);
  REQUIRE(wind.gusts().size() == 2);
  CHECK(wind.gusts()[0].start == 1.0);  // sorted by start
  double peak = 0.0;
  for (int i = 0; i <= 5000; ++i) {
    const double t = i * 0.001;
    const Eigen::Vector3d out = wind.Step(t, 0.001, Eigen::Vector3d(0.0, 0.0, 10.0), Eigen::Vector3d(1.0, 2.0, 3.0));
    const Eigen::Vector3d expected = e::GustAt(g2, t) + e::GustAt(g, t);
    REQUIRE(out == expected);
    REQUIRE(wind.gust_W() == expected);
    peak = std::max(peak, wind.gust_W().x());
  }
  CHECK(peak == Approx(3.0).epsilon(1e-12));  // g's peak at t = 2.75 is on the 1 ms grid
}

TEST_CASE("Random gust schedule: reproducible, seed-dependent, Poisson count, in range", "[engine][wind]") {
  e::WindParams p;
  p.random_gusts.rate = 0.5;
  p.random_gusts.amplitude_min = 1.0;
  p.random_gusts.amplitude_max = 3.0;
  p.random_gusts.duration_min = 0.5;
  p.random_gusts.duration_max = 2.0;
  p.random_gusts.vertical_fraction = 0.3;
  e::GustParams scheduled;
  scheduled.start = 100.0;
  scheduled.duration = 1.0;
  scheduled.amplitude_W = Eigen::Vector3d(7.0, 0.0, 0.0);
  p.gusts.push_back(scheduled);
  const double horizon = 2000.0;
  const e::WindModel a(p, 42, horizon), b(p, 42, horizon), c(p, 43, horizon);

  REQUIRE(a.gusts().size() == b.gusts().size());
  for (std::size_t i = 0; i < a.gusts().size(); ++i) {
    REQUIRE(a.gusts()[i].start == b.gusts()[i].start);
    REQUIRE(a.gusts()[i].duration == b.gusts()[i].duration);
    REQUIRE(a.gusts()[i].amplitude_W == b.gusts()[i].amplitude_W);
  }
  const bool differs = a.gusts().size() != c.gusts().size() || a.gusts()[0].start != c.gusts()[0].start;
  CHECK(differs);

  // Count: Poisson with mean rate * horizon = 1000 (sd 31.6), plus the scheduled one.
  const double drawn = static_cast<double>(a.gusts().size()) - 1.0;
  std::printf("[wind] random gusts: %g drawn for an expected 1000\n", drawn);
  CHECK(std::abs(drawn - 1000.0) < 4.0 * std::sqrt(1000.0));
  bool found_scheduled = false;
  double sum_horizontal_x = 0.0, sum_horizontal_y = 0.0;
  int up = 0;
  for (std::size_t i = 0; i < a.gusts().size(); ++i) {
    const e::GustParams& g = a.gusts()[i];
    if (i > 0) REQUIRE(a.gusts()[i - 1].start <= g.start);
    if (g.amplitude_W == scheduled.amplitude_W && g.start == scheduled.start) {
      found_scheduled = true;
      continue;
    }
    REQUIRE(g.start >= 0.0);
    REQUIRE(g.start <= horizon);
    REQUIRE(g.duration >= 0.5);
    REQUIRE(g.duration <= 2.0);
    const double magnitude = g.amplitude_W.norm();
    REQUIRE(magnitude >= 1.0 - 1e-12);
    REQUIRE(magnitude <= 3.0 + 1e-12);
    REQUIRE(std::abs(g.amplitude_W.z()) == Approx(0.3 * magnitude).epsilon(1e-12));
    up += g.amplitude_W.z() > 0.0;
    sum_horizontal_x += g.amplitude_W.x() / magnitude;
    sum_horizontal_y += g.amplitude_W.y() / magnitude;
  }
  CHECK(found_scheduled);
  // Directions uniform: the mean horizontal unit vector is near zero, signs of w near half up.
  CHECK(std::hypot(sum_horizontal_x, sum_horizontal_y) / drawn < 0.1);
  CHECK(std::abs(up / drawn - 0.5) < 0.1);

  // Rate 0: only the scheduled gusts.
  p.random_gusts.rate = 0.0;
  CHECK(e::WindModel(p, 42, horizon).gusts().size() == 1);
}

TEST_CASE("Wind model is deterministic: same seed, bit-identical - other seed, different", "[engine][wind]") {
  e::WindParams p = Moderate(6.0);
  p.mean.profile = e::MeanWindParams::Profile::kPowerLaw;
  p.mean.direction_deg = 30.0;
  p.random_gusts.rate = 0.3;
  p.random_gusts.vertical_fraction = 0.2;
  e::WindModel a(p, 1234, 60.0), b(p, 1234, 60.0), c(p, 1235, 60.0);
  bool any_difference = false;
  for (int i = 0; i < 60000; ++i) {
    const double t = (i + 1) * 0.001;
    // A descending, circling UAV: height, airspeed and axis change every step.
    const Eigen::Vector3d pos(10.0 * std::cos(0.2 * t), 10.0 * std::sin(0.2 * t), 40.0 - 0.5 * t);
    const Eigen::Vector3d vel(-2.0 * std::sin(0.2 * t), 2.0 * std::cos(0.2 * t), -0.5);
    const Eigen::Vector3d wa = a.Step(t, 0.001, pos, vel);
    const Eigen::Vector3d wb = b.Step(t, 0.001, pos, vel);
    const Eigen::Vector3d wc = c.Step(t, 0.001, pos, vel);
    REQUIRE(wa.allFinite());
    REQUIRE(wa == wb);
    any_difference = any_difference || wa != wc;
  }
  CHECK(any_difference);
}

TEST_CASE("Turbulence axes follow the relative wind and the scales the height", "[engine][wind]") {
  const int n = 20000;
  const double dt = 0.001;
  const Eigen::Vector3d hover = Eigen::Vector3d::Zero();
  SECTION("direction 90 rotates (u, v, w) from +X, +Y to +Y, -X") {
    e::WindParams east = Moderate(8.0), north = Moderate(8.0);
    north.mean.direction_deg = 90.0;
    e::WindModel a(east, 5, 0.0), b(north, 5, 0.0);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d p(0.0, 0.0, 20.0);
      a.Step((i + 1) * dt, dt, p, hover);
      b.Step((i + 1) * dt, dt, p, hover);
      const Eigen::Vector3d& ta = a.turbulence_W();
      const Eigen::Vector3d& tb = b.turbulence_W();
      REQUIRE((tb - Eigen::Vector3d(-ta.y(), ta.x(), ta.z())).norm() < 1e-12);
    }
    CHECK(a.turbulence_W().norm() > 0.0);
  }
  SECTION("flying east in still air is hovering in a wind toward west") {
    e::WindParams still = Moderate(0.0), west = Moderate(10.0);
    west.mean.direction_deg = 180.0;
    e::WindModel a(still, 9, 0.0), b(west, 9, 0.0);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d p(0.0, 0.0, 20.0);
      a.Step((i + 1) * dt, dt, p, Eigen::Vector3d(10.0, 0.0, 0.0));
      b.Step((i + 1) * dt, dt, p, hover);
      REQUIRE((a.turbulence_W() - b.turbulence_W()).norm() < 1e-12);
      REQUIRE(a.mean_W().isZero(0.0));
    }
  }
  SECTION("frozen turbulence: w depends on dt V / L_w only") {
    // 20 m at 10 m/s and 40 m at 20 m/s have the same T_w = 2 s and sigma_w: identical w.
    e::WindModel a(Moderate(10.0), 21, 0.0), b(Moderate(20.0), 21, 0.0);
    for (int i = 0; i < n; ++i) {
      a.Step((i + 1) * dt, dt, Eigen::Vector3d(0.0, 0.0, 20.0), hover);
      b.Step((i + 1) * dt, dt, Eigen::Vector3d(0.0, 0.0, 40.0), hover);
      REQUIRE(a.turbulence_W().z() == b.turbulence_W().z());
    }
  }
  SECTION("heights are clamped to [min_height, 1000 ft], the airspeed to the floor") {
    e::WindModel low1(Moderate(0.0), 4, 0.0), low2(Moderate(0.0), 4, 0.0);
    e::WindModel high1(Moderate(0.0), 4, 0.0), high2(Moderate(0.0), 4, 0.0);
    for (int i = 0; i < n; ++i) {
      const double t = (i + 1) * dt;
      // Hovering in still air: airspeed is the 1 m/s floor, whatever small vertical speed.
      REQUIRE(low1.Step(t, dt, Eigen::Vector3d(0.0, 0.0, 0.5), hover) ==
              low2.Step(t, dt, Eigen::Vector3d(5.0, 5.0, 3.0), Eigen::Vector3d(0.0, 0.0, -0.5)));
      REQUIRE(high1.Step(t, dt, Eigen::Vector3d(0.0, 0.0, 304.8), hover) ==
              high2.Step(t, dt, Eigen::Vector3d(0.0, 0.0, 900.0), hover));
    }
  }
  SECTION("dt = 0 does not advance the filters") {
    e::WindModel a(Moderate(5.0), 8, 0.0);
    const Eigen::Vector3d p(0.0, 0.0, 15.0);
    const Eigen::Vector3d first = a.Step(0.001, 0.001, p, hover);
    CHECK(a.Step(0.001, 0.0, p, hover) == first);
    CHECK(a.Step(0.002, 0.001, p, hover) != first);
  }
}

TEST_CASE("Wind configuration errors name the field", "[engine][wind]") {
  e::WindParams p;
  p.turbulence.airspeed_floor = 0.0;
  REQUIRE_THROWS_WITH(e::WindModel(p, 1, 10.0), Catch::Contains("turbulence.airspeed_floor"));
  p = e::WindParams();
  p.mean.profile = e::MeanWindParams::Profile::kLogarithmic;
  p.mean.roughness_length = 10.0;
  REQUIRE_THROWS_WITH(e::WindModel(p, 1, 10.0), Catch::Contains("mean.roughness_length"));
  p = e::WindParams();
  p.gusts.push_back(e::GustParams{});
  p.gusts[0].duration = 0.0;
  REQUIRE_THROWS_WITH(e::WindModel(p, 1, 10.0), Catch::Contains("gusts[0].duration"));
  p = e::WindParams();
  p.random_gusts.rate = 1.0;
  p.random_gusts.amplitude_max = 0.5;
  REQUIRE_THROWS_WITH(e::WindModel(p, 1, 10.0), Catch::Contains("random_gusts.amplitude_max"));
}
