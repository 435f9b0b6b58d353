// The calibration report: each parameter's value +- std, residual RMS before and after, warnings,
// as JSON and Markdown, and PNG plots of logged against predicted signals (through gnuplot).
#pragma once

#include <string>
#include <vector>

#include "calibration/fit.h"

namespace alight::calibration {

/// What the report says about where its inputs came from.
struct ReportContext {
  std::string log_path;
  std::string vehicle_path;
  std::string config_path;  ///< empty: defaults
  std::string fitted_path;  ///< the fitted vehicle file (empty when the fit was not usable)
};

/// The files written, and whether the plots were drawn.
struct ReportFiles {
  std::string json, markdown;
  std::vector<std::string> plots;  ///< PNG paths
  std::string plot_note;           ///< why there are no plots, when there are none
};

/// `s` as a JSON string literal (quotes and escapes included).
std::string JsonString(const std::string& s);

/// The report as JSON (one object; numbers in shortest round-trip form).
std::string ReportJson(const FitResult& fit, const ReportContext& context, const ReportFiles& files);
/// The report as Markdown.
std::string ReportMarkdown(const FitResult& fit, const ReportContext& context, const ReportFiles& files);

/// Writes STEM.report.json, STEM.report.md and, with `plots`, STEM.plots/*.png (data files and a
/// gnuplot script beside them) atomically; a missing gnuplot is noted in the report, not an error.
ReportFiles WriteReport(const FitResult& fit, const ReportContext& context, const std::string& stem, bool plots);

}  // namespace alight::calibration
