// metrics.csv (docs/training.md): a comment line, a header of EpisodeRecord's field names, then one row
// per finished training episode. The checkpoint keeps the same records in binary.
#pragma once

#include <string>
#include <vector>

namespace alight::learning {

/// One finished training episode (a row of metrics.csv, a record of checkpoint.bin).
struct EpisodeRecord {
  /// The one list of the fields, in file order, with metrics.csv's column names: the CSV header, row
  /// writer and reader and the checkpoint's record writer and reader all visit it, so a new field is
  /// one line here (appended to the binary records it changes the checkpoint layout: bump its version).
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("episode", &episode);
    a->Visit("scenario", &scenario);
    a->Visit("return", &episode_return);
    a->Visit("steps", &steps);
    a->Visit("end", &end);
    a->Visit("success", &success);
    a->Visit("touchdown_distance", &touchdown_distance);
    a->Visit("env_steps", &env_steps);
    a->Visit("updates", &updates);
    a->Visit("wall_s", &wall_s);
    a->Visit("critic_loss", &critic_loss);
  }

  long long episode = 0;
  int scenario = 0;
  double episode_return = 0.0;       ///< sum of eq. (11) rewards
  int steps = 0;                     ///< pilot steps
  std::string end;                   ///< engine::EndReasonName
  bool success = false;              ///< touchdown success (docs/training.md)
  double touchdown_distance = -1.0;  ///< [m], -1 when no touchdown
  long long env_steps = 0;           ///< pilot steps of all environments so far
  long long updates = 0;             ///< gradient steps so far
  double wall_s = 0.0;               ///< [s] training wall time so far (across resumes)
  float critic_loss = 0.0f;          ///< mean over this round's updates
};

/// Visits a record's fields with an archive that only reads them. Serialize is non-const so that the
/// one field list serves the readers too (Drake's YamlWriteArchive casts the same way).
template <class Archive>
void VisitForWriting(const EpisodeRecord& r, Archive* a) {
  const_cast<EpisodeRecord&>(r).Serialize(a);
}

/// Writes `rows` to `path` atomically, after the line "# " + comment and the header.
void WriteMetrics(const std::string& path, const std::vector<EpisodeRecord>& rows, const std::string& comment);

/// Reads the metrics file's rows (for plots and resume checks). Throws common::InputError naming the
/// file, the line and the field.
std::vector<EpisodeRecord> ReadMetrics(const std::string& path);

}  // namespace alight::learning
