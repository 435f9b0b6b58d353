// Runs the alight binary from tests and reads back what it printed and wrote.
#pragma once

#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/common/temp_dir.h"

namespace alight_test {

namespace fs = std::filesystem;

struct Result {
  int code = -1;
  std::string out;
  std::string err;
};

inline std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// This process's scratch folder, removed when the process exits.
inline const fs::path& Dir() {
  static const alight::testing::TempDir d("cli");
  return d.path();
}

inline Result Run(const std::string& args) {
  const fs::path out = Dir() / "stdout.txt", err = Dir() / "stderr.txt";
  const std::string cmd = std::string(ALIGHT_BINARY) + " " + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, Slurp(out), Slurp(err)};
}

inline fs::path Write(const std::string& name, const std::string& text) {
  const fs::path p = Dir() / name;
  std::ofstream(p) << text;
  return p;
}

inline int Lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

inline const std::string kSource = ALIGHT_SOURCE_DIR;

}  // namespace alight_test
