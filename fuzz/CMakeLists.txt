# libFuzzer targets, built only with -DALIGHT_BUILD_FUZZERS=ON and clang (scripts/fuzz does both).
add_executable(scenario_fuzzer scenario_fuzzer.cc)
target_link_libraries(scenario_fuzzer PRIVATE alight::scenarios alight::guidance)
# `extends: base.yaml` and the other shipped files resolve against the scenario library.
target_compile_definitions(scenario_fuzzer PRIVATE ALIGHT_FUZZ_BASE_DIR="${PROJECT_SOURCE_DIR}/scenarios/library")
target_link_options(scenario_fuzzer PRIVATE -fsanitize=fuzzer)
set_target_properties(scenario_fuzzer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The PX4 ULog reader and its conversion to FlightData (scripts/fuzz --target ulog).
add_executable(ulog_fuzzer ulog_fuzzer.cc)
target_link_libraries(ulog_fuzzer PRIVATE alight::logs)
target_link_options(ulog_fuzzer PRIVATE -fsanitize=fuzzer)
set_target_properties(ulog_fuzzer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
