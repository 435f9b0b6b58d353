// alight plot: the learning curve of a training run from its metrics.csv (docs/training.md).
#include <cstdio>
#include <filesystem>
#include <string>

#include "apps/cli.h"
#include "apps/commands.h"
#include "learning/plots.h"
#include "learning/trainer.h"

namespace alight::apps {

int RunPlot(int argc, char** argv) {
  CLI::App app(
      "Draws the learning curve of a training run (return and success per episode, the paper's Fig. 7) "
      "from its metrics.csv as PNG through gnuplot; the data and script are written beside it.",
      "plot");
  std::string metrics, png, title;
  app.add_option("metrics", metrics, "metrics.csv written by alight train")->required();
  app.add_option("--out", png, "PNG to write")->required();
  app.add_option("--title", title, "plot title (default: the metrics file)");
  if (int rc = ParseArgs(app, argc, argv); rc >= 0) return rc;
  const auto rows = learning::ReadMetrics(metrics);
  if (!std::filesystem::path(png).parent_path().empty())
    std::filesystem::create_directories(std::filesystem::path(png).parent_path());
  std::printf("plot: %zu episodes; %s\n", rows.size(),
              learning::PlotLearningCurve(rows, title.empty() ? "alight train: " + metrics : title, png).c_str());
  return kExitOk;
}

}  // namespace alight::apps
