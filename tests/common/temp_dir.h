// A scratch folder for tests, removed with everything in it when the object goes away.
//
// ctest runs every test case in a process of its own, so a folder named by the process id alone and
// never removed leaves one folder per test case behind on every run. Hold a TempDir in the test (or in
// a function-local static for a folder that lives as long as the process) instead.
#pragma once

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace alight::testing {

class TempDir {
 public:
  /// Creates <system temp>/alight_test_<tag>_<pid>_<n>, empty; n counts the folders of this process.
  explicit TempDir(const std::string& tag) {
    static std::atomic<int> count{0};
    path_ = std::filesystem::temp_directory_path() /
            ("alight_test_" + tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(count++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;  // a destructor must not throw; a folder left behind is only litter
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  /// The path of `name` inside the folder, as a string.
  std::string File(const std::string& name) const { return (path_ / name).string(); }
  /// Writes `text` to `name` inside the folder and returns its path.
  std::string Write(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name) << text;
    return File(name);
  }

 private:
  std::filesystem::path path_;
};

}  // namespace alight::testing
