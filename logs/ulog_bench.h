// ULog parse speed against the speed of reading the same bytes (what `cat FILE > /dev/null` does).
#pragma once

#include <string>
#include <vector>

namespace alight::logs {

/// One file's timings.
struct UlogBenchFile {
  std::string path;
  size_t bytes = 0;       ///< [bytes] file size
  size_t samples = 0;     ///< data samples parsed
  int repeats = 0;        ///< timed passes of each kind (best taken)
  double read_mb_s = 0;   ///< [MB/s, 1e6 bytes] reading the file into memory (the baseline)
  double parse_mb_s = 0;  ///< [MB/s] reading and parsing it (ReadUlogFile)
  double ratio = 0;       ///< parse_mb_s / read_mb_s (1 = parsing is free)
};

/// The result for each file, in order.
struct UlogBenchResult {
  std::vector<UlogBenchFile> files;
};

/// Times ReadUlogFile against reading the bytes for each file (best of several passes, each kind
/// interleaved so both see the same page cache); throws common::InputError for a file that does not
/// parse.
UlogBenchResult RunUlogBench(const std::vector<std::string>& files);

}  // namespace alight::logs
