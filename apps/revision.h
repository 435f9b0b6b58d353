// The source revision (git) for metrics and reports, found at run time ("unknown" outside a checkout).
#pragma once

#include <string>

namespace alight::apps {

/// `git rev-parse --short HEAD` in the source folder, with "+dirty" when the tree has changes.
std::string SourceRevision();

}  // namespace alight::apps
