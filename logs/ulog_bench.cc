// RunUlogBench: best-of-N timings of reading a file's bytes and of reading and parsing it.
#include "logs/ulog_bench.h"

#include <algorithm>
#include <chrono>
#include <limits>

#include "logs/ulog.h"

namespace alight::logs {

UlogBenchResult RunUlogBench(const std::vector<std::string>& files) {
  using Clock = std::chrono::steady_clock;
  UlogBenchResult result;
  for (const std::string& path : files) {
    UlogBenchFile f;
    f.path = path;
    const Ulog first = ReadUlogFile(path);  // warms the page cache and checks the file parses
    f.bytes = ReadFileBytes(path).size();
    for (const auto& t : first.topics) f.samples += t.size();
    // Enough passes for about 0.3 s of parsing, at least 5.
    double best_read = std::numeric_limits<double>::infinity(), best_parse = best_read;
    const auto start = Clock::now();
    for (f.repeats = 0; f.repeats < 5 || (f.repeats < 200 && Clock::now() - start < std::chrono::milliseconds(600));
         ++f.repeats) {
      auto t0 = Clock::now();
      const std::vector<std::uint8_t> bytes = ReadFileBytes(path);
      auto t1 = Clock::now();
      best_read = std::min(best_read, std::chrono::duration<double>(t1 - t0).count());
      if (bytes.size() != f.bytes) f.bytes = bytes.size();
      t0 = Clock::now();
      const Ulog u = ReadUlogFile(path);
      t1 = Clock::now();
      best_parse = std::min(best_parse, std::chrono::duration<double>(t1 - t0).count());
      if (u.topics.size() != first.topics.size()) f.samples = 0;  // (keeps the parse from being optimised away)
    }
    f.read_mb_s = f.bytes / best_read / 1e6;
    f.parse_mb_s = f.bytes / best_parse / 1e6;
    f.ratio = f.parse_mb_s / f.read_mb_s;
    result.files.push_back(f);
  }
  return result;
}

}  // namespace alight::logs
