# alight::calibration: flight-log readers (PX4 ULog, CSV), Ceres cost functors and the fitter, replay.
find_package(Ceres REQUIRED)

# Flight-log readers and `alight log info` support (PX4 ULog; CSV summary).
set(ALIGHT_CALIBRATION_LOG_SOURCES
  flight_data.cc
  ulog.cc
  ulog_events.cc
  ulog_flight_data.cc
  log_info.cc
  ulog_bench.cc)
# The fit, its report and replay (CSV with a column map, cost functors, fitter, covariance, replay, bench).
set(ALIGHT_CALIBRATION_FIT_SOURCES
  calibration_config.cc
  csv_log.cc
  excitation.cc
  fit_samples.cc
  fit.cc
  fit_report.cc
  load_log.cc
  replay.cc
  calibration_bench.cc)

add_library(alight_calibration ${ALIGHT_CALIBRATION_LOG_SOURCES} ${ALIGHT_CALIBRATION_FIT_SOURCES})
add_library(alight::calibration ALIAS alight_calibration)
target_link_libraries(alight_calibration PUBLIC alight::vehicles alight::engine Ceres::ceres)

# PX4 event definitions in ULogs are xz-compressed (Debian's liblzma-dev).
find_package(LibLZMA REQUIRED)
target_link_libraries(alight_calibration PRIVATE LibLZMA::LibLZMA)
