// PNG plots through Debian's gnuplot (gnuplot-nox): the learning curve (the paper's Fig. 7) and
// flight trajectories, top and side views coloured by episode (Figs. 8-10). The data and the gnuplot
// script are written beside the PNG, so a plot can be redrawn or restyled without alight.
#pragma once

#include <string>
#include <vector>

#include "learning/evaluator.h"
#include "learning/trainer.h"

namespace alight::learning {

/// Return per episode with its moving average, and the moving success rate. Returns a one-line note
/// (what was written, or why gnuplot could not run; the data file is written either way).
std::string PlotLearningCurve(const std::vector<EpisodeRecord>& episodes, const std::string& title,
                              const std::string& png);
/// Trajectories relative to the pad (top view x-y, side view x-z), coloured by episode.
std::string PlotTrajectories(const std::vector<TrialResult>& trials, const std::string& title, const std::string& png);

}  // namespace alight::learning
