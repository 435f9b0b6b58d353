// One evaluation trial as one line of text, exact to the bit (doubles as %.17g), for the rendered
// evaluation's worker processes to hand their trials back to `alight eval` (apps/eval_workers.h).
#pragma once

#include <string>

#include "learning/evaluator.h"

namespace alight::learning {

/// The trial as one line (no newline): tab-separated fields, the trajectory last.
std::string TrialLine(const TrialResult& trial);

/// The trial from a line TrialLine wrote. Throws std::invalid_argument naming the field that does not
/// parse.
TrialResult ParseTrialLine(const std::string& line);

}  // namespace alight::learning
