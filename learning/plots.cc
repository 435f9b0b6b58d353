// Plot data files, gnuplot scripts and the gnuplot call.
#include "learning/plots.h"

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "common/atomic_file.h"

namespace alight::learning {
namespace {

void Write(const std::string& path, const std::string& text) { common::WriteFileAtomic(path, text); }

std::string Escape(const std::string& s) {
  std::string o;
  for (char c : s) o += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return o;
}

/// Writes the script and runs gnuplot on it; the PNG is drawn to a temporary name and renamed.
std::string RunGnuplot(const std::string& script_path, const std::string& script, const std::string& png) {
  Write(script_path, script);
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0)
    return "gnuplot not found (apt-get install gnuplot-nox): data and script written, " + script_path;
  const std::string cmd = "gnuplot '" + script_path + "' 2>/dev/null";
  if (std::system(cmd.c_str()) != 0) return "gnuplot failed on " + script_path;
  std::error_code ec;
  std::filesystem::rename(png + ".tmp.png", png, ec);
  if (ec) return "could not write " + png;
  return "wrote " + png;
}

std::string Stem(const std::string& png) {
  std::filesystem::path p(png);
  return (p.parent_path() / p.stem()).string();
}

}  // namespace

std::string PlotLearningCurve(const std::vector<EpisodeRecord>& episodes, const std::string& title,
                              const std::string& png) {
  const std::string stem = Stem(png), dat = stem + ".dat";
  std::ostringstream d;
  d << "# episode return return_avg50 success_avg50 wall_s\n";
  double sum = 0, succ = 0;
  for (size_t i = 0; i < episodes.size(); ++i) {
    sum += episodes[i].episode_return;
    succ += episodes[i].success;
    if (i >= 50) {
      sum -= episodes[i - 50].episode_return;
      succ -= episodes[i - 50].success;
    }
    const double n = static_cast<double>(std::min<size_t>(i + 1, 50));
    d << episodes[i].episode << " " << episodes[i].episode_return << " " << sum / n << " " << 100.0 * succ / n << " "
      << episodes[i].wall_s << "\n";
  }
  Write(dat, d.str());
  std::ostringstream g;
  g << "set terminal pngcairo size 1000,600 noenhanced\nset output \"" << Escape(png) << ".tmp.png\"\n"
    << "set title \"" << Escape(title) << "\"\nset xlabel \"episode\"\nset ylabel \"return (sum of eq. 11)\"\n"
    << "set y2label \"success rate, last 50 episodes [%]\"\nset y2range [0:100]\nset y2tics\nset ytics nomirror\n"
    << "set key bottom right\nset grid\n"
    << "plot \"" << Escape(dat) << "\" using 1:2 with points pt 7 ps 0.3 lc rgb \"#a0a0c0\" title \"return\", "
    << "\"\" using 1:3 with lines lw 2 lc rgb \"#202080\" title \"return, mean of 50\", "
    << "\"\" using 1:4 axes x1y2 with lines lw 2 lc rgb \"#c04000\" title \"success [%]\"\n";
  return RunGnuplot(stem + ".gp", g.str(), png);
}

std::string PlotTrajectories(const std::vector<TrialResult>& trials, const std::string& title, const std::string& png) {
  const std::string stem = Stem(png), dat = stem + ".dat";
  std::ostringstream d;
  d << "# t x y z episode (UAV minus pad centre, W, metres); blocks separated by blank lines\n";
  int blocks = 0;
  for (const auto& r : trials) {
    if (r.trajectory.empty()) continue;
    for (const auto& p : r.trajectory)
      d << p[0] << " " << p[1] << " " << p[2] << " " << p[3] << " " << r.episode << "\n";
    d << "\n\n";
    ++blocks;
  }
  Write(dat, d.str());
  std::ostringstream g;
  g << "set terminal pngcairo size 1200,560 noenhanced\nset output \"" << Escape(png) << ".tmp.png\"\n"
    << "set multiplot layout 1,2 title \"" << Escape(title) << " (" << blocks << " episodes, relative to the pad)\"\n"
    << "set palette rgbformulae 33,13,10\nunset colorbox\nset grid\n"
    << "set title \"top view\"\nset xlabel \"x [m] (east)\"\nset ylabel \"y [m] (north)\"\nset size ratio -1\n"
    << "plot \"" << Escape(dat) << "\" using 2:3:5 with lines lc palette notitle, "
    << "\"< echo 0 0\" using 1:2 with points pt 7 ps 2 lc rgb \"black\" title \"pad\"\n"
    << "set title \"side view\"\nset xlabel \"x [m] (east)\"\nset ylabel \"height above the pad [m]\"\nset size "
       "noratio\n"
    << "plot \"" << Escape(dat) << "\" using 2:4:5 with lines lc palette notitle, "
    << "\"< echo 0 0\" using 1:2 with points pt 7 ps 2 lc rgb \"black\" title \"pad\"\n"
    << "unset multiplot\n";
  return RunGnuplot(stem + ".gp", g.str(), png);
}

}  // namespace alight::learning
