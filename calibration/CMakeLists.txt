# alight::calibration: the Ceres fit of a vehicle to a flight log (cost functors, excitation check,
# covariance, report), replay, the calibration config and its YAML reader, and bench calibrate.
find_package(Ceres REQUIRED)

add_library(alight_calibration
  calibration_config.cc
  config_file.cc
  excitation.cc
  fit_samples.cc
  fit.cc
  fit_uncertainty.cc
  ceres_log.cc
  fit_report.cc
  replay.cc
  calibration_bench.cc)
add_library(alight::calibration ALIAS alight_calibration)
target_link_libraries(alight_calibration PUBLIC alight::logs alight::engine alight::yaml Ceres::ceres)
