# alight::scenarios: the vehicle and scenario files (YAML): distributions, extends, sampling, validation.
add_library(alight_scenarios
  vehicle_file.cc
  scenario_spec.cc
  scenario_file.cc)
add_library(alight::scenarios ALIAS alight_scenarios)
target_link_libraries(alight_scenarios PUBLIC alight::engine alight::yaml)
target_compile_definitions(alight_scenarios PRIVATE ALIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
