// Evaluate, Summarise and the reports.
#include "learning/evaluator.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "engine/episode.h"
#include "guidance/pilot_loop.h"
#include "scenarios/scenario_file.h"
#include "scenarios/scenario_spec.h"

namespace alight::learning {

std::vector<TrialResult> Evaluate(const std::string& path, const PilotFactory& factory, const EvalOptions& o) {
  const scenarios::ScenarioSpec probe = scenarios::LoadScenarioSpec(path);
  const std::uint64_t seed = o.seed.value_or(probe.seed);
  std::vector<std::uint64_t> indices = o.episode_list;
  if (indices.empty())
    for (int k = 0; k < o.episodes; ++k) indices.push_back(o.first_episode + static_cast<std::uint64_t>(k));
  const int n = static_cast<int>(indices.size());
  std::vector<std::vector<TrialResult>> per_episode(n);
  const int threads = std::clamp(o.threads, 1, std::max(1, n));
  std::vector<std::exception_ptr> errors(threads);
  std::atomic<int> next{0};
  auto work = [&](int t) {
    try {
      const scenarios::ScenarioSpec spec = t == 0 ? probe : scenarios::LoadScenarioSpec(path);
      // Episodes are handed out one at a time (their lengths differ several-fold); each episode's
      // result depends on its index only, so the split does not change the report.
      for (int k = next.fetch_add(1); k < n; k = next.fetch_add(1)) {
        const std::uint64_t episode = indices[k];
        engine::Scenario s = scenarios::ParseScenario(scenarios::Sample(spec, seed, episode));
        s.camera.latency += o.added_latency;
        s.camera.tracker_error.stream = o.tracker_error_stream;
        engine::Episode ep(s);
        const std::shared_ptr<void> attached = o.attach ? o.attach(ep, s) : nullptr;
        std::vector<std::unique_ptr<guidance::Pilot>> pilots;
        std::vector<guidance::Pilot*> raw;
        for (int u = 0; u < ep.UavCount(); ++u) {
          pilots.push_back(factory(s, u));
          raw.push_back(pilots.back().get());
        }
        std::vector<TrialResult> trials(ep.UavCount());
        const bool keep = episode >= o.first_episode &&
                          episode - o.first_episode < static_cast<std::uint64_t>(std::max(0, o.trajectories));
        guidance::RunEpisode(&ep, raw, nullptr, 1,
                             [&](int u, const engine::Observation& seen, const engine::PilotAction&) {
                               if (keep) {
                                 const Eigen::Vector3d rel = seen.p_W - seen.pad_W;
                                 trials[u].trajectory.emplace_back(seen.t, rel.x(), rel.y(), rel.z());
                               }
                             });
        for (int u = 0; u < ep.UavCount(); ++u) {
          const engine::UavOutcome& out = ep.outcome(u);
          TrialResult& r = trials[u];
          r.episode = episode;
          r.uav = u;
          r.end = engine::EndReasonName(out.reason);
          r.touched_down = out.touched_down;
          r.success = out.touched_down && out.touchdown.success;
          r.distance = out.touchdown.distance;
          r.vertical_speed = out.touchdown.vertical_speed;
          r.horizontal_speed = out.touchdown.horizontal_speed;
          r.tilt_deg = out.touchdown.tilt_deg;
          r.time = out.t_end;
          r.target_lost = out.target_ever_lost;
          if (out.touched_down) {
            const engine::EpisodeSpec& e = s.episode_spec;
            r.missed = {r.distance > e.success_radius, std::abs(r.vertical_speed) > e.max_vertical_speed,
                        r.horizontal_speed > e.max_horizontal_speed, r.tilt_deg > e.max_tilt_at_touchdown_deg};
          }
          r.episode_return = out.total_reward;
          r.delay = s.camera.latency + o.processing_delay;
          r.appearance = AppearanceBin(s.appearance);
        }
        if (o.on_episode) o.on_episode(trials);
        per_episode[k] = std::move(trials);
      }
    } catch (...) {
      errors[t] = std::current_exception();
      next.store(n);  // the others stop after their current episode
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
  std::vector<TrialResult> all;
  for (auto& v : per_episode)
    for (auto& r : v) all.push_back(std::move(r));
  return all;
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  // Linear interpolation between order statistics.
  const double pos = q * (v.size() - 1);
  const size_t lo = static_cast<size_t>(pos);
  const double frac = pos - lo;
  return lo + 1 < v.size() ? v[lo] * (1 - frac) + v[lo + 1] * frac : v[lo];
}

Interval Wilson(int k, int n) {
  if (n == 0) return {};
  const double z = 1.959963984540054, p = static_cast<double>(k) / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4.0 * n * n)) / (1 + z2 / n);
  return {p, std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

PairedSuccess CompareSuccess(const std::vector<TrialResult>& first, const std::vector<TrialResult>& second) {
  std::map<std::pair<std::uint64_t, int>, bool> by_trial;
  for (const auto& r : first) by_trial[{r.episode, r.uav}] = r.success;
  if (by_trial.size() != first.size() || second.size() != first.size())
    throw std::invalid_argument("CompareSuccess: the runs must hold the same trials, each once");
  PairedSuccess p;
  for (const auto& r : second) {
    const auto it = by_trial.find({r.episode, r.uav});
    if (it == by_trial.end())
      throw std::invalid_argument("CompareSuccess: episode " + std::to_string(r.episode) + " uav " +
                                  std::to_string(r.uav) + " is in one run only");
    p.both += it->second && r.success;
    p.first_only += it->second && !r.success;
    p.second_only += !it->second && r.success;
  }
  const int n = p.pairs = static_cast<int>(first.size());
  p.first = Wilson(p.both + p.first_only, n);
  p.second = Wilson(p.both + p.second_only, n);
  if (n == 0) return p;
  const double mean = static_cast<double>(p.second_only - p.first_only) / n;
  const double square = static_cast<double>(p.second_only + p.first_only) / n;  // mean of d^2
  const double half = n > 1 ? 1.959963984540054 * std::sqrt(std::max(0.0, square - mean * mean) / (n - 1)) : 0.0;
  p.difference = {mean, mean - half, mean + half};
  return p;
}

double SignTestP(int k, int n) {
  if (n <= 0) return 1.0;
  const int low = std::min(k, n - k);
  double tail = 0.0;
  for (int i = 0; i <= low; ++i)
    tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) - n * std::log(2.0));
  return std::min(1.0, 2.0 * tail);
}

NullSummary SummariseNulls(double observed_gap, const std::vector<PairedSuccess>& nulls) {
  NullSummary s;
  if (nulls.empty()) return s;
  const double observed = std::abs(100.0 * observed_gap);
  const double count = static_cast<double>(nulls.size());
  s.lo = s.hi = 100.0 * nulls[0].difference.value;
  for (const auto& p : nulls) {
    const double gap = 100.0 * p.difference.value;
    s.lo = std::min(s.lo, gap);
    s.hi = std::max(s.hi, gap);
    s.mean_abs += std::abs(gap) / count;
    s.first_only += p.first_only / count;
    s.second_only += p.second_only / count;
    s.as_far += std::abs(gap) >= observed - 1e-9;
    s.mean_success += p.second.value / count;
  }
  s.differ = s.first_only + s.second_only;
  return s;
}

std::string DelayBin(double delay) {
  const int ms = static_cast<int>(std::floor(delay * 1000.0 / 50.0)) * 50;
  if (ms >= 200) return "200+ ms";
  return std::to_string(ms) + "-" + std::to_string(ms + 50) + " ms";
}

std::string AppearanceBin(const engine::AppearanceSpec& a) {
  return a.ground + "/" + (a.light < 0.6 ? "dusk" : a.light <= 1.1 ? "day" : "noon");
}

EvalSummary Summarise(const std::vector<TrialResult>& trials) {
  EvalSummary s;
  std::map<std::string, std::pair<int, int>> by_delay, by_appearance;
  for (const auto& r : trials) {
    for (auto* m : {&by_delay, &by_appearance}) {
      auto& bin = (*m)[m == &by_delay ? DelayBin(r.delay) : r.appearance];
      bin.first += r.success;
      ++bin.second;
    }
  }
  s.by_delay.assign(by_delay.begin(), by_delay.end());
  s.by_appearance.assign(by_appearance.begin(), by_appearance.end());
  s.trials = static_cast<int>(trials.size());
  std::vector<double> err, vz_abs;
  double vz = 0, vh = 0, t_land = 0, ret = 0;
  int lost = 0;
  std::map<std::string, int> ends;
  for (const auto& r : trials) {
    ++ends[r.end];
    ret += r.episode_return;
    lost += r.target_lost;
    for (size_t c = 0; c < r.missed.size(); ++c) s.missed[c] += r.missed[c];
    if (r.touched_down) {
      err.push_back(r.distance);
      vz += r.vertical_speed;
      vz_abs.push_back(std::abs(r.vertical_speed));
      vh += r.horizontal_speed;
    }
    if (r.success) {
      ++s.successes;
      t_land += r.time;
    } else {
      s.failures.push_back(r);
      s.failures.back().trajectory.clear();
      s.failures.back().trajectory.shrink_to_fit();
    }
  }
  std::sort(s.failures.begin(), s.failures.end(), [](const TrialResult& a, const TrialResult& b) {
    return a.episode != b.episode ? a.episode < b.episode : a.uav < b.uav;
  });
  s.touchdowns = static_cast<int>(err.size());
  s.success_rate = Wilson(s.successes, s.trials);
  s.target_lost_share = Wilson(lost, s.trials);
  if (!err.empty()) {
    double mean = 0, var = 0;
    for (double e : err) mean += e;
    mean /= err.size();
    for (double e : err) var += (e - mean) * (e - mean);
    const double sd = err.size() > 1 ? std::sqrt(var / (err.size() - 1)) : 0.0;
    const double half = 1.959963984540054 * sd / std::sqrt(static_cast<double>(err.size()));
    s.touchdown_error = {mean, mean - half, mean + half};
    s.touchdown_error_std = sd;
    s.touchdown_error_p95 = Quantile(err, 0.95);
    s.touchdown_error_median = Quantile(err, 0.5);
    s.vertical_speed_median = Quantile(vz_abs, 0.5);
    s.vertical_speed_mean = vz / err.size();
    s.horizontal_speed_mean = vh / err.size();
  }
  if (s.successes) s.time_to_land_mean = t_land / s.successes;
  if (s.trials) s.return_mean = ret / s.trials;
  for (const auto& [k, v] : ends) s.ends.emplace_back(k, v);
  return s;
}

namespace {

std::string Num(double v) {
  if (!std::isfinite(v)) return "null";
  char b[32];
  std::snprintf(b, sizeof(b), "%.6g", v);
  return b;
}

std::string Str(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof(b), "\\u%04x", c);
      o += b;
      continue;
    }
    o += c;
  }
  return o + "\"";
}

std::string IntervalJson(const Interval& i) {
  return "{\"value\": " + Num(i.value) + ", \"ci95\": [" + Num(i.lo) + ", " + Num(i.hi) + "]}";
}

}  // namespace

std::string EvalReportJson(const std::vector<ScenarioEval>& scenarios, int episodes, const std::string& revision) {
  std::ostringstream o;
  o << "{\n  \"report\": \"alight eval\",\n  \"revision\": " << Str(revision) << ",\n  \"episodes\": " << episodes
    << ",\n  \"scenarios\": [\n";
  for (size_t i = 0; i < scenarios.size(); ++i) {
    const auto& sc = scenarios[i];
    o << "    {\"scenario\": " << Str(sc.scenario_path) << ", \"name\": " << Str(sc.scenario_name)
      << ", \"seed\": " << sc.seed << ", \"pilots\": [\n";
    for (size_t j = 0; j < sc.pilots.size(); ++j) {
      const auto& [name, s] = sc.pilots[j];
      o << "      {\"pilot\": " << Str(name) << ", \"trials\": " << s.trials << ", \"successes\": " << s.successes
        << ", \"success_rate\": " << IntervalJson(s.success_rate)
        << ", \"target_lost_share\": " << IntervalJson(s.target_lost_share) << ", \"touchdowns\": " << s.touchdowns
        << ", \"touchdown_error_m\": {\"mean\": " << Num(s.touchdown_error.value) << ", \"ci95\": ["
        << Num(s.touchdown_error.lo) << ", " << Num(s.touchdown_error.hi)
        << "], \"std\": " << Num(s.touchdown_error_std) << ", \"median\": " << Num(s.touchdown_error_median)
        << ", \"p95\": " << Num(s.touchdown_error_p95) << "}, \"vertical_speed_mean\": " << Num(s.vertical_speed_mean)
        << ", \"vertical_speed_median\": " << Num(s.vertical_speed_median)
        << ", \"horizontal_speed_mean\": " << Num(s.horizontal_speed_mean)
        << ", \"time_to_land_mean\": " << Num(s.time_to_land_mean) << ", \"return_mean\": " << Num(s.return_mean)
        << ", \"ends\": {";
      for (size_t k = 0; k < s.ends.size(); ++k)
        o << (k ? ", " : "") << Str(s.ends[k].first) << ": " << s.ends[k].second;
      o << "}, \"touchdowns_missing\": {";
      for (size_t c = 0; c < s.missed.size(); ++c)
        o << (c ? ", " : "") << Str(kTouchdownLimitNames[c]) << ": " << s.missed[c];
      o << "}";
      for (const auto& [key, bins] :
           {std::pair{"by_delay", &s.by_delay}, std::pair{"by_appearance", &s.by_appearance}}) {
        o << ", " << Str(key) << ": {";
        for (size_t k = 0; k < bins->size(); ++k)
          o << (k ? ", " : "") << Str((*bins)[k].first) << ": [" << (*bins)[k].second.first << ", "
            << (*bins)[k].second.second << "]";
        o << "}";
      }
      o << ", \"failures\": [";
      for (size_t k = 0; k < s.failures.size(); ++k) {
        const TrialResult& f = s.failures[k];
        o << (k ? ", " : "") << "{\"episode\": " << f.episode << ", \"uav\": " << f.uav << ", \"end\": " << Str(f.end)
          << ", \"time\": " << Num(f.time) << ", \"target_lost\": " << (f.target_lost ? "true" : "false");
        if (f.touched_down) {
          o << ", \"distance_m\": " << Num(f.distance) << ", \"vertical_speed\": " << Num(f.vertical_speed)
            << ", \"horizontal_speed\": " << Num(f.horizontal_speed) << ", \"tilt_deg\": " << Num(f.tilt_deg)
            << ", \"missed\": [";
          bool first = true;
          for (size_t c = 0; c < f.missed.size(); ++c)
            if (f.missed[c]) {
              o << (first ? "" : ", ") << Str(kTouchdownLimitNames[c]);
              first = false;
            }
          o << "]";
        }
        o << "}";
      }
      o << "]}" << (j + 1 < sc.pilots.size() ? "," : "") << "\n";
    }
    o << "    ]}" << (i + 1 < scenarios.size() ? "," : "") << "\n";
  }
  o << "  ]\n}\n";
  return o.str();
}

std::string EvalReportMarkdown(const std::vector<ScenarioEval>& scenarios, int episodes) {
  std::ostringstream o;
  o << "| scenario | pilot | success (95 % CI) | touchdown error mean / median / p95 [m] | v_z mean / median, v_h "
       "[m/s] "
       "| time to land [s] | "
       "target lost | touchdowns missing r / v_z / v_h / tilt |\n"
    << "|---|---|---|---|---|---|---|---|\n";
  char b[512];
  for (const auto& sc : scenarios)
    for (const auto& [name, s] : sc.pilots) {
      std::snprintf(b, sizeof(b),
                    "| %s | %s | %.1f %% (%.1f-%.1f) | %.2f / %.2f / %.2f | %.2f / %.2f, %.2f | %.1f | %.1f %% | %d / "
                    "%d / %d / %d "
                    "|\n",
                    sc.scenario_name.c_str(), name.c_str(), 100 * s.success_rate.value, 100 * s.success_rate.lo,
                    100 * s.success_rate.hi, s.touchdown_error.value, s.touchdown_error_median, s.touchdown_error_p95,
                    s.vertical_speed_mean, s.vertical_speed_median, s.horizontal_speed_mean, s.time_to_land_mean,
                    100 * s.target_lost_share.value, s.missed[0], s.missed[1], s.missed[2], s.missed[3]);
      o << b;
    }
  o << "\n" << episodes << " episodes per scenario, the same seeds for every pilot.\n";
  // The breakdowns, where some scenario spans more than one bin: successes / trials per bin.
  for (const bool delay : {true, false}) {
    std::vector<std::string> bins;
    for (const auto& sc : scenarios)
      for (const auto& [name, s] : sc.pilots)
        for (const auto& [bin, counts] : delay ? s.by_delay : s.by_appearance)
          if (std::find(bins.begin(), bins.end(), bin) == bins.end()) bins.push_back(bin);
    std::sort(bins.begin(), bins.end(), [&](const std::string& x, const std::string& y) {
      return delay ? std::atoi(x.c_str()) < std::atoi(y.c_str()) : x < y;
    });
    if (bins.size() < 2) continue;
    o << "\nSuccess by " << (delay ? "camera delay (latency + processing)" : "appearance (ground/light)")
      << ", successes / trials:\n\n| scenario | pilot |";
    for (const auto& b : bins) o << " " << b << " |";
    o << "\n|---|---|";
    for (size_t k = 0; k < bins.size(); ++k) o << "---|";
    o << "\n";
    for (const auto& sc : scenarios)
      for (const auto& [name, s] : sc.pilots) {
        o << "| " << sc.scenario_name << " | " << name << " |";
        const auto& have = delay ? s.by_delay : s.by_appearance;
        for (const auto& b : bins) {
          const auto it = std::find_if(have.begin(), have.end(), [&](const auto& p) { return p.first == b; });
          if (it == have.end()) {
            o << " - |";
          } else {
            o << " " << it->second.first << " / " << it->second.second << " |";
          }
        }
        o << "\n";
      }
  }
  return o.str();
}

}  // namespace alight::learning
