// Calibration report writers (JSON, Markdown, gnuplot plots).
#include "calibration/fit_report.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "common/atomic_file.h"
#include "engine/flight_log.h"

namespace alight::calibration {
namespace {

std::string Num(double v) {
  if (!std::isfinite(v)) return "null";
  std::string s;
  engine::AppendNumber(&s, v);
  return s;
}

}  // namespace

std::string JsonString(const std::string& s) {
  std::string o = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\')
      o += '\\', o += c;
    else if (static_cast<unsigned char>(c) < 0x20) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\u%04x", static_cast<unsigned char>(c));
      o += hex;
    } else
      o += c;
  }
  return o + "\"";
}

namespace {

std::string Str(const std::string& s) { return JsonString(s); }

std::string Sig(double v, int digits = 4) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

// A shell word in single quotes.
std::string ShellQuote(const std::string& s) {
  std::string o = "'";
  for (const char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

void WriteFile(const std::string& path, const std::string& text) { common::WriteFileAtomic(path, text); }

}  // namespace

std::string ReportJson(const FitResult& r, const ReportContext& c, const ReportFiles& files) {
  std::string j = "{\n";
  j += "  \"usable\": " + std::string(r.usable ? "true" : "false") + ",\n";
  j += "  \"why\": " + Str(r.why) + ",\n";
  j += "  \"log\": " + Str(c.log_path) + ",\n  \"vehicle\": " + Str(c.vehicle_path) + ",\n";
  j += "  \"config\": " + Str(c.config_path) + ",\n  \"fitted_vehicle\": " + Str(c.fitted_path) + ",\n";
  j += "  \"parameters\": [\n";
  for (int id = 0; id < kParameterCount; ++id) {
    const ParameterResult& p = r.parameters[id];
    j += "    {\"name\": " + Str(ParameterNames()[id]) + ", \"unit\": " + Str(ParameterUnits()[id]) +
         ", \"fitted\": " + (p.fitted ? "true" : "false") + ", \"initial\": " + Num(p.initial) +
         ", \"value\": " + Num(p.value) + ", \"std\": " + Num(p.std) +
         ", \"relative_std\": " + Num(p.value != 0.0 ? p.std / std::abs(p.value) : 0.0) +
         ", \"robust_std\": " + Num(p.robust_std) + ", \"stated_std\": " + Num(p.fitted ? p.StatedStd() : 0.0) +
         ", \"excited\": " + (p.excited ? "true" : "false") +
         (p.halves_compared
              ? ", \"slow\": " + Num(p.slow) + ", \"slow_std\": " + Num(p.slow_std) + ", \"fast\": " + Num(p.fast) +
                    ", \"fast_std\": " + Num(p.fast_std) + ", \"model_error\": " + (p.model_error ? "true" : "false")
              : std::string()) +
         "}" + (id + 1 < kParameterCount ? ",\n" : "\n");
  }
  j += "  ],\n  \"uncertainty\": {\"robust_window\": " + Num(r.robust_window) + ", \"halves\": " + Str(r.halves) +
       ", \"model_error\": [";
  for (size_t i = 0; i < r.model_error.size(); ++i) j += (i ? ", " : "") + Str(r.model_error[i]);
  j += "], \"model_error_family\": " + Str(r.model_error_family) + "},\n";
  j += "  \"thrust_to_weight\": " + Num(r.thrust_to_weight) + ",\n";
  j += "  \"residuals\": [\n";
  for (size_t i = 0; i < r.residuals.size(); ++i) {
    const ResidualStats& s = r.residuals[i];
    j += "    {\"name\": " + Str(s.name) + ", \"unit\": " + Str(s.unit) + ", \"count\": " + std::to_string(s.count) +
         ", \"rms_before\": " + Num(s.rms_before) + ", \"rms_after\": " + Num(s.rms_after) + "}" +
         (i + 1 < r.residuals.size() ? ",\n" : "\n");
  }
  j += "  ],\n  \"residual_families\": [";
  for (size_t i = 0; i < r.residual_families.size(); ++i) j += (i ? ", " : "") + Str(r.residual_families[i]);
  j += "],\n  \"correlation\": {\"parameters\": [";
  for (size_t i = 0; i < r.free.size(); ++i) j += (i ? ", " : "") + Str(ParameterNames()[r.free[i]]);
  j += "], \"matrix\": [";
  for (int a = 0; a < r.correlation.rows(); ++a) {
    j += a ? ", [" : "[";
    for (int b = 0; b < r.correlation.cols(); ++b) j += (b ? ", " : "") + Num(r.correlation(a, b));
    j += "]";
  }
  j += "]},\n  \"warnings\": [";
  for (size_t i = 0; i < r.warnings.size(); ++i) j += (i ? ", " : "") + Str(r.warnings[i]);
  const SampleStats& s = r.samples;
  j += "],\n  \"samples\": {\"total\": " + std::to_string(s.total) + ", \"used\": " + std::to_string(s.used) +
       ", \"non_finite\": " + std::to_string(s.non_finite) +
       ", \"outside_time_range\": " + std::to_string(s.outside_time_range) +
       ", \"disarmed\": " + std::to_string(s.disarmed) + ", \"landed\": " + std::to_string(s.landed) +
       ", \"ground_contact\": " + std::to_string(s.ground_contact) + ", \"saturated\": " + std::to_string(s.saturated) +
       ", \"dt\": " + Num(s.dt) + ", \"motor_windows\": " + std::to_string(s.motor_windows) +
       ", \"specific_force_source\": " + Str(s.specific_force_source) +
       ", \"rotor_speed_source\": " + Str(s.rotor_speed_source) +
       ", \"command_warmup\": " + std::to_string(s.command_warmup) + "},\n";
  j += "  \"solver\": {\"iterations\": " + std::to_string(r.iterations) +
       ", \"solve_seconds\": " + Num(r.solve_seconds) + ", \"total_seconds\": " + Num(r.total_seconds) +
       ", \"residual_blocks\": " + std::to_string(r.residual_blocks) +
       ", \"residual_evaluations\": " + std::to_string(r.residual_evaluations) +
       ", \"jacobian_evaluations\": " + std::to_string(r.jacobian_evaluations) + ", \"report\": " + Str(r.termination) +
       "},\n";
  j += "  \"plots\": [";
  for (size_t i = 0; i < files.plots.size(); ++i) j += (i ? ", " : "") + Str(files.plots[i]);
  j += "],\n  \"plot_note\": " + Str(files.plot_note) + "\n}\n";
  return j;
}

std::string ReportMarkdown(const FitResult& r, const ReportContext& c, const ReportFiles& files) {
  std::string m = "# Calibration report\n\n";
  m += "- log: `" + c.log_path + "`\n- vehicle: `" + c.vehicle_path +
       "`\n- config: " + (c.config_path.empty() ? std::string("defaults") : "`" + c.config_path + "`") + "\n";
  if (r.usable)
    m += "- fitted vehicle: `" + c.fitted_path + "`\n\n";
  else
    m += "\n**The fit is not usable; no vehicle file was written:** " + r.why + "\n\n";
  m += "## Parameters\n\n± is the stated uncertainty: the largest of Ceres' std, the robust (sandwich, " +
       Sig(r.robust_window) + " s windows) std and half the difference of the halves (" + r.halves +
       ").\n\n| parameter | unit | initial | fitted | ± | ± / value | Ceres std | robust std | slow half | fast "
       "half | |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (int id = 0; id < kParameterCount; ++id) {
    const ParameterResult& p = r.parameters[id];
    if (!p.fitted) continue;
    const double stated = p.StatedStd();
    std::string flags = p.excited ? "" : "**not excited**";
    if (p.model_error) flags += std::string(flags.empty() ? "" : ", ") + "**model error suspected**";
    m += "| " + std::string(ParameterNames()[id]) + " | " + ParameterUnits()[id] + " | " + Sig(p.initial, 6) + " | " +
         Sig(p.value, 6) + " | " + Sig(stated, 2) + " | " +
         (p.value != 0.0 ? Sig(100.0 * stated / std::abs(p.value), 2) + " %" : "-") + " | " + Sig(p.std, 2) + " | " +
         Sig(p.robust_std, 2) + " | " + (p.halves_compared ? Sig(p.slow, 4) : "-") + " | " +
         (p.halves_compared ? Sig(p.fast, 4) : "-") + " | " + flags + " |\n";
  }
  m += "\nHeld: ";
  bool first = true;
  for (int id = 0; id < kParameterCount; ++id)
    if (!r.parameters[id].fitted) {
      m += std::string(first ? "" : ", ") + ParameterNames()[id] + " = " + Sig(r.parameters[id].value, 6);
      first = false;
    }
  m += ".\n\nThrust-to-weight ratio with the fitted values: " + Sig(r.thrust_to_weight, 4) + ".\n\n";
  m += "## Residuals (RMS)\n\n| residual | unit | count | before | after |\n|---|---|---|---|---|\n";
  for (const auto& s : r.residuals)
    m += "| " + s.name + " | " + s.unit + " | " + std::to_string(s.count) + " | " + Sig(s.rms_before) + " | " +
         Sig(s.rms_after) + " |\n";
  if (!r.warnings.empty()) {
    m += "\n## Warnings\n\n";
    for (const auto& w : r.warnings) m += "- " + w + "\n";
  }
  const SampleStats& s = r.samples;
  m += "\n## Samples\n\n" + std::to_string(s.used) + " of " + std::to_string(s.total) + " samples used (step " +
       Sig(s.dt * 1e3) + " ms; left out: " + std::to_string(s.landed) + " landed, " + std::to_string(s.ground_contact) +
       " on the ground, " + std::to_string(s.saturated) + " saturated, " + std::to_string(s.non_finite) +
       " non-finite, " + std::to_string(s.disarmed) + " disarmed, " + std::to_string(s.outside_time_range) +
       " outside the time range); specific force from " + s.specific_force_source + "; rotor speeds " +
       s.rotor_speed_source + "; " + std::to_string(s.motor_windows) +
       (s.rotor_speed_source == "measured"
            ? std::string(" motor windows")
            : " command windows (run-in " + std::to_string(s.command_warmup) + " samples)") +
       ".\n\nResidual families: ";
  for (size_t i = 0; i < r.residual_families.size(); ++i) m += (i ? ", " : "") + r.residual_families[i];
  m += ".\n\n";
  m += "## Solver\n\n" + std::to_string(r.iterations) + " iterations, " + Sig(r.solve_seconds) +
       " s in ceres::Solve, " + Sig(r.total_seconds) + " s in all; " + std::to_string(r.residual_blocks) +
       " residual blocks.\n\n    " + r.termination + "\n";
  m += "\n## Plots\n\n";
  if (files.plots.empty()) m += files.plot_note + "\n";
  // Links relative to the report file, so that the report and its plots can move together.
  const std::filesystem::path md_dir = std::filesystem::absolute(files.markdown).parent_path();
  for (const auto& p : files.plots)
    m += "![" + std::filesystem::path(p).stem().string() + "](" +
         std::filesystem::absolute(p).lexically_relative(md_dir).generic_string() + ")\n";
  return m;
}

ReportFiles WriteReport(const FitResult& r, const ReportContext& c, const std::string& stem, bool plots) {
  namespace fs = std::filesystem;
  ReportFiles files;
  files.json = stem + ".report.json";
  files.markdown = stem + ".report.md";
  if (!plots) {
    files.plot_note = "Plots were not asked for (report.plots: false).";
  } else if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    files.plot_note = "No plots: gnuplot is not installed (apt-get install gnuplot-nox).";
  } else {
    const fs::path dir = stem + ".plots";
    fs::create_directories(dir);
    for (const FitTrace& t : r.traces) {
      if (t.t.empty()) continue;
      std::string data = "# t logged before after\n";
      for (size_t i = 0; i < t.t.size(); ++i)
        data += Num(t.t[i]) + " " + Num(t.logged[i]) + " " + Num(t.before[i]) + " " + Num(t.after[i]) + "\n";
      const std::string base = (dir / t.name).string();
      WriteFile(base + ".dat", data);
      const std::string png = base + ".png";
      std::string gp =
          "set terminal pngcairo size 1200,500 noenhanced\nset output " + Str(png) +
          "\nset xlabel 't [s]'\nset ylabel " + Str(t.name + " [" + t.unit + "]") + "\nset grid\nplot " +
          Str(base + ".dat") +
          " using 1:2 with lines lw 1 lc rgb '#888888' title 'logged', '' using 1:3 with lines lc rgb "
          "'#d62728' title 'predicted, initial', '' using 1:4 with lines lc rgb '#1f77b4' title 'predicted, fitted'\n";
      WriteFile(base + ".gp", gp);
      if (std::system(("gnuplot " + ShellQuote(base + ".gp") + " >/dev/null 2>&1").c_str()) == 0 && fs::exists(png))
        files.plots.push_back(png);
    }
    if (files.plots.empty())
      files.plot_note = "No plots: gnuplot failed (see the .gp scripts in " + dir.string() + ").";
  }
  WriteFile(files.json, ReportJson(r, c, files));
  WriteFile(files.markdown, ReportMarkdown(r, c, files));
  return files;
}

}  // namespace alight::calibration
