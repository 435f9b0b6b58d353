# alight::logs: flight-log readers (PX4 ULog with its events, CSV with a column map) into FlightData,
# and `alight log info`'s summaries. No Ceres: the fit that consumes them is calibration/.
add_library(alight_logs
  flight_data.cc
  log_config.cc
  ulog.cc
  ulog_events.cc
  ulog_flight_data.cc
  csv_log.cc
  load_log.cc
  log_info.cc
  ulog_bench.cc)
add_library(alight::logs ALIAS alight_logs)
target_link_libraries(alight_logs PUBLIC alight::vehicles)

# PX4 event definitions in ULogs are xz-compressed (Debian's liblzma-dev).
find_package(LibLZMA REQUIRED)
target_link_libraries(alight_logs PRIVATE LibLZMA::LibLZMA)
