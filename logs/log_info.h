// What a flight log holds and what calibration can use of it: the data behind `alight log info`
// (docs/log-info.md), for PX4 ULog files and alight's CSV flight logs.
#pragma once

#include <string>
#include <vector>

#include "logs/log_config.h"
#include "logs/ulog.h"

namespace alight::logs {

/// One topic of a ULog (or, for a CSV, one column group).
struct LogTopicSummary {
  std::string name;
  int multi_id = 0;
  size_t samples = 0;
  double rate_hz = 0;  ///< [Hz] samples over the topic's own time span (0 with fewer than 2)
};

/// One FlightData channel: where it comes from and how often it is measured.
struct LogChannelSummary {
  std::string channel;  ///< FlightData's name: t, p_W, v_W, q_WB, w_B, acc_B, rpm, command, battery_v, armed
  bool present = false;
  std::string source;  ///< topic/field or CSV columns, or why it is missing
  double rate_hz = 0;  ///< [Hz] of the source (0 when missing)
};

/// The summary `alight log info` prints.
struct LogSummary {
  std::string path;
  std::string format;                   ///< "ulog" or "csv"
  std::string config;                   ///< CSV read through a calibration config's column map: its path
  int version = 0;                      ///< ULog version
  double duration_s = 0;                ///< [s] ULog: last data timestamp minus the start; CSV: last t minus first
  std::vector<LogTopicSummary> topics;  ///< ULog topics (with samples), in file order
  size_t info_keys = 0, info_multiple_keys = 0, parameters = 0, parameter_changes = 0, default_parameters = 0;
  size_t dropouts = 0;
  double dropout_total_s = 0;  ///< [s]
  size_t logged_messages = 0;
  std::vector<std::string> columns;  ///< CSV header
  size_t rows = 0;                   ///< CSV data rows
  std::vector<LogChannelSummary> channels;
  int rotors = 0;
  std::vector<std::string> notes;     ///< conversion choices (PWM range, time base, rotor count)
  std::vector<std::string> usable;    ///< one line per calibration fit: what it can use, or what it lacks
  std::vector<std::string> warnings;  ///< the reader's warnings
};

/// Summarises a parsed ULog (converting it to FlightData to see which channels are present).
LogSummary SummariseUlog(const Ulog& log);
/// Summarises an alight CSV flight log (docs/flight-log.md) from its header and rows; throws
/// common::InputError "FILE:LINE: ..." when it cannot be read or `t` is missing or not a number.
LogSummary SummariseCsvLog(const std::string& path);
/// A CSV log read as calibrate reads it: through `config`'s column map, units, frame and command kind
/// (config_path names it in the printout); channels list the configured columns. Throws
/// common::InputError as logs::ReadCsvLog does.
LogSummary SummariseCsvLog(const std::string& path, const LogConfig& config, const std::string& config_path);
/// A ULog (by its magic bytes) or a CSV flight log.
LogSummary SummariseLog(const std::string& path);
/// The text `alight log info` prints.
std::string FormatLogSummary(const LogSummary& summary);

}  // namespace alight::logs
