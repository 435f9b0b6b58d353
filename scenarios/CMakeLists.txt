# alight::scenarios: YAML vehicle (and, later, scenario) files.
add_library(alight_scenarios
  yaml_reader.cc
  vehicle_file.cc
  scenario_spec.cc
  scenario_file.cc
  calibration_config_file.cc)
add_library(alight::scenarios ALIAS alight_scenarios)
target_link_libraries(alight_scenarios PUBLIC alight::engine yaml-cpp)
# The calibration config's plain struct and its Validate() (calibration_config_file.cc).
target_link_libraries(alight_scenarios PRIVATE alight::calibration)
target_compile_definitions(alight_scenarios PRIVATE ALIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
