// EvaluateAcrossRanks: deal, fly, gather as trial lines (learning/trial_line.h), put back in order.
#include "distributed/mpi_eval.h"

#include <algorithm>
#include <map>
#include <sstream>
#include <string>

#include "distributed/mpi_world.h"
#include "learning/trial_line.h"

namespace alight::distributed {

std::vector<learning::TrialResult> EvaluateAcrossRanks(const learning::EvalOptions& options, const FlyEpisodes& fly) {
  std::vector<std::uint64_t> all = options.episode_list;
  if (all.empty())
    for (int k = 0; k < options.episodes; ++k) all.push_back(options.first_episode + static_cast<std::uint64_t>(k));
  const int ranks = MpiWorld::size(), rank = MpiWorld::rank();
  learning::EvalOptions mine = options;
  mine.episode_list.clear();
  for (size_t k = static_cast<size_t>(rank); k < all.size(); k += static_cast<size_t>(ranks))
    mine.episode_list.push_back(all[k]);
  std::string lines;
  try {
    if (!mine.episode_list.empty())
      for (const auto& t : fly(mine)) lines += learning::TrialLine(t) + "\n";
  } catch (const std::exception& e) {
    // The other ranks wait in the gather below: end them all, with this rank's reason.
    MpiWorld::Abort("alight eval (rank " + std::to_string(rank) + "): " + e.what(), 2);
  }
  const std::vector<std::string> gathered = GatherToRoot(lines);
  std::vector<learning::TrialResult> trials;
  for (const auto& text : gathered) {
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) trials.push_back(learning::ParseTrialLine(line));
  }
  std::map<std::uint64_t, size_t> position;
  for (size_t k = 0; k < all.size(); ++k) position.emplace(all[k], k);
  std::stable_sort(trials.begin(), trials.end(), [&](const auto& a, const auto& b) {
    const size_t pa = position.at(a.episode), pb = position.at(b.episode);
    return pa != pb ? pa < pb : a.uav < b.uav;
  });
  return trials;
}

}  // namespace alight::distributed
