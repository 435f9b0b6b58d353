// AtomicFile: write a file next to its destination, then rename it there, so a reader (or a kill)
// never sees half a file.
#pragma once

#include <fstream>
#include <string>
#include <string_view>

namespace alight::common {

class AtomicFile {
 public:
  /// Opens PATH.tmp for writing; throws std::runtime_error naming the path when it cannot.
  explicit AtomicFile(std::string path);
  /// Removes the temporary file unless Commit() succeeded.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  /// Flushes, closes and renames PATH.tmp to PATH; throws std::runtime_error on any failure.
  void Commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string tmp_path_;
  std::ofstream out_;
  bool committed_ = false;
};

/// Writes `bytes` to `path` through an AtomicFile: the whole file or, on any failure, none of it
/// (throws std::runtime_error naming the path).
void WriteFileAtomic(const std::string& path, std::string_view bytes);

}  // namespace alight::common
