// The flight log (CSV) that simulate writes and calibrate/replay read (docs/flight-log.md).
#pragma once

#include <string>
#include <vector>

#include "common/atomic_file.h"
#include "engine/world.h"

namespace alight::engine {

/// The column names of a log for a vehicle with `rotors` rotors.
std::vector<std::string> FlightLogColumns(int rotors);

/// The optional specific-force columns (acc_x, acc_y, acc_z [m/s^2] in B), written as extra columns.
std::vector<std::string> SpecificForceColumns();

/// Appends one row per call; the file appears at `path` only after Commit().
class FlightLogWriter {
 public:
  /// `extra_columns` follow the standard ones (scenario episodes: wind, carrier, sensors, pilot).
  FlightLogWriter(const std::string& path, int rotors, std::vector<std::string> extra_columns = {});
  /// One row: time [s], the UAV's snapshot (fewer rotors than the log: NaN-padded) and one value per
  /// extra column. Numbers are written in shortest round-trip form.
  void Append(double t, const UavSnapshot& uav, const std::vector<double>& extra = {});
  void Commit();
  long long rows() const { return rows_; }

 private:
  common::AtomicFile file_;
  int rotors_;
  size_t extra_;
  long long rows_ = 0;
  std::string line_;
};

/// Appends `v` to `out` in the shortest text that reads back to the same double ("nan" for NaN).
void AppendNumber(std::string* out, double v);

}  // namespace alight::engine
