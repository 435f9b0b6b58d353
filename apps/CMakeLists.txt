# What the command-line tool and the Python module share: pilots by name, the rendered cameras, the
# source revision.
add_library(alight_pilots pilots.cc rendered_cameras.cc revision.cc)
add_library(alight::pilots ALIAS alight_pilots)
target_link_libraries(alight_pilots PUBLIC alight::learning alight::render)
target_compile_definitions(alight_pilots PRIVATE ALIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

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
  eval_workers.cc
  tracker.cc
  log.cc
  calibrate.cc
  replay.cc
  sweep.cc
  sweep_grid.cc
  bench_calibrate.cc)
target_link_libraries(alight PRIVATE alight::scenarios alight::engine alight::render alight::calibration alight::learning alight::pilots CLI11::CLI11)
target_compile_definitions(alight PRIVATE ALIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(alight PRIVATE alight::launch)
if(ALIGHT_WITH_PYTHON)
  target_compile_definitions(alight PRIVATE ALIGHT_PYTHON_DIR="${PROJECT_BINARY_DIR}/python")
endif()
if(ALIGHT_WITH_MPI)
  target_link_libraries(alight PRIVATE alight::distributed)
  target_compile_definitions(alight PRIVATE ALIGHT_HAVE_MPI=1)
endif()
set_target_properties(alight PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
