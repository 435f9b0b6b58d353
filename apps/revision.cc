// SourceRevision: asks git in the source folder.
#include "apps/revision.h"

#include <array>
#include <cstdio>

namespace alight::apps {
namespace {

std::string Run(const std::string& cmd) {
  std::string out;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    std::array<char, 128> buf{};
    while (fgets(buf.data(), buf.size(), p)) out += buf.data();
    pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

}  // namespace

std::string SourceRevision() {
  const std::string dir = ALIGHT_SOURCE_DIR;
  std::string rev = Run("git -C '" + dir + "' rev-parse --short HEAD 2>/dev/null");
  if (rev.empty()) return "unknown";
  if (!Run("git -C '" + dir + "' status --porcelain --untracked-files=no 2>/dev/null").empty()) rev += "+dirty";
  return rev;
}

}  // namespace alight::apps
