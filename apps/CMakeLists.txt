# The alight command-line tool: thin subcommands over the libraries.
add_executable(alight
  main.cc
  cli.cc
  simulate.cc
  simulate_scenario.cc
  scenario.cc
  render.cc
  bench.cc
  train.cc
  export.cc
  plot.cc
  bench_train.cc
  bench_vision.cc
  eval.cc
  rendered_cameras.cc
  eval_workers.cc
  tracker.cc
  pilots.cc
  revision.cc
  log.cc
  calibrate.cc
  replay.cc
  bench_calibrate.cc)
target_link_libraries(alight PRIVATE alight::scenarios alight::engine alight::render alight::calibration alight::learning CLI11::CLI11)
target_compile_definitions(alight PRIVATE ALIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(alight PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
