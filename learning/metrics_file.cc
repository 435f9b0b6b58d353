// metrics.csv: one row per training episode, written from and read into EpisodeRecord through its one
// field list.
#include "learning/metrics_file.h"

#include <fstream>
#include <sstream>
#include <type_traits>

#include "common/atomic_file.h"
#include "common/csv.h"
#include "common/input_error.h"
#include "engine/flight_log.h"

namespace alight::learning {
namespace {

/// Counts a record's fields (the columns of a metrics row).
class FieldCounter {
 public:
  template <typename T>
  void Visit(const char* /*name*/, T* /*value*/) {
    ++count_;
  }
  size_t count() const { return count_; }

 private:
  size_t count_ = 0;
};

/// Writes metrics.csv's header line: the field names, comma-separated.
class CsvHeaderWriter {
 public:
  template <typename T>
  void Visit(const char* name, T* /*value*/) {
    if (!first_) line_ += ',';
    first_ = false;
    line_ += name;
  }
  const std::string& line() const { return line_; }

 private:
  std::string line_;
  bool first_ = true;
};

/// Writes one metrics.csv row: integers in full, bools as 1/0, strings as they are, floating-point
/// values by engine::AppendNumber (a float as the double it widens to, as the file always had).
class CsvRowWriter {
 public:
  template <typename T>
  void Visit(const char* /*name*/, const T* v) {
    if (!first_) line_ += ',';
    first_ = false;
    if constexpr (std::is_same_v<T, std::string>)
      line_ += *v;
    else if constexpr (std::is_same_v<T, bool>)
      line_ += *v ? "1" : "0";
    else if constexpr (std::is_floating_point_v<T>)
      engine::AppendNumber(&line_, *v);
    else
      line_ += std::to_string(*v);
  }
  const std::string& line() const { return line_; }

 private:
  std::string line_;
  bool first_ = true;
};

/// Reads one metrics.csv row (split into fields, as many as the record has): strings as they are,
/// anything else parsed as a double and converted (a bool: nonzero). Throws common::InputError.
class CsvRowReader {
 public:
  /// `fields`: at least as many as the record has (ReadMetrics checks); `where`: "path:line" for messages.
  CsvRowReader(const std::vector<std::string>& fields, std::string where) : fields_(fields), where_(std::move(where)) {}

  template <typename T>
  void Visit(const char* /*name*/, T* v) {
    const std::string& f = fields_[k_++];
    if constexpr (std::is_same_v<T, std::string>) {
      *v = f;
    } else {
      double x;
      if (!common::ParseDouble(f, &x))
        throw common::InputError(where_ + ": field " + std::to_string(k_) + " (" + f + ") must be a number");
      if constexpr (std::is_same_v<T, bool>)
        *v = x != 0.0;
      else
        *v = static_cast<T>(x);
    }
  }

 private:
  const std::vector<std::string>& fields_;
  std::string where_;
  size_t k_ = 0;
};

}  // namespace

void WriteMetrics(const std::string& path, const std::vector<EpisodeRecord>& rows, const std::string& comment) {
  std::ostringstream s;
  s << "# " << comment;
  CsvHeaderWriter header;
  EpisodeRecord().Serialize(&header);
  s << "\n" << header.line() << "\n";
  for (const auto& r : rows) {
    CsvRowWriter row;
    VisitForWriting(r, &row);
    s << row.line() << "\n";
  }
  common::WriteFileAtomic(path, s.str());
}

std::vector<EpisodeRecord> ReadMetrics(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw common::InputError(path + ": cannot read the metrics file");
  FieldCounter fields;
  EpisodeRecord().Serialize(&fields);
  std::vector<EpisodeRecord> rows;
  std::string line;
  int lineno = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      header = true;
      continue;
    }
    const std::string where = path + ":" + std::to_string(lineno);
    const auto f = common::SplitCsvLine(line);
    if (f.size() != fields.count())
      throw common::InputError(where + ": a row needs " + std::to_string(fields.count()) + " fields");
    EpisodeRecord r;
    CsvRowReader reader(f, where);
    r.Serialize(&reader);
    rows.push_back(r);
  }
  return rows;
}

}  // namespace alight::learning
