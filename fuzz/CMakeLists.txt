# Fuzz targets. With -DALIGHT_BUILD_FUZZERS=ON and clang (scripts/fuzz): the libFuzzer executables.
# Otherwise: the same targets over replay_main.cc, which run the seed and regression corpora once
# (ctest fuzz_replay_*; under the sanitizer build in CI).
set(ALIGHT_FUZZ_BASE_DIR "${PROJECT_SOURCE_DIR}/scenarios/library")

if(ALIGHT_BUILD_FUZZERS)
  add_executable(scenario_fuzzer scenario_fuzzer.cc)
  target_link_options(scenario_fuzzer PRIVATE -fsanitize=fuzzer)
  add_executable(ulog_fuzzer ulog_fuzzer.cc)
  target_link_options(ulog_fuzzer PRIVATE -fsanitize=fuzzer)
  add_executable(csv_fuzzer csv_fuzzer.cc)
  target_link_options(csv_fuzzer PRIVATE -fsanitize=fuzzer)
  set(ALIGHT_SCENARIO_FUZZ scenario_fuzzer)
  set(ALIGHT_ULOG_FUZZ ulog_fuzzer)
  set(ALIGHT_CSV_FUZZ csv_fuzzer)
else()
  add_executable(scenario_replay scenario_fuzzer.cc replay_main.cc)
  add_executable(ulog_replay ulog_fuzzer.cc replay_main.cc)
  add_executable(csv_replay csv_fuzzer.cc replay_main.cc)
  set(ALIGHT_SCENARIO_FUZZ scenario_replay)
  set(ALIGHT_ULOG_FUZZ ulog_replay)
  set(ALIGHT_CSV_FUZZ csv_replay)
endif()

# The scenario loader and a short flight of what it loads; `extends: base.yaml` and the other shipped
# files resolve against the scenario library.
target_link_libraries(${ALIGHT_SCENARIO_FUZZ} PRIVATE alight::scenarios alight::guidance)
target_compile_definitions(${ALIGHT_SCENARIO_FUZZ} PRIVATE ALIGHT_FUZZ_BASE_DIR="${ALIGHT_FUZZ_BASE_DIR}")
# The PX4 ULog reader and its conversion to FlightData.
target_link_libraries(${ALIGHT_ULOG_FUZZ} PRIVATE alight::logs)
# The CSV reader through three column maps (alight's, PX4-style NED with normalised commands, PWM).
target_link_libraries(${ALIGHT_CSV_FUZZ} PRIVATE alight::logs)
set_target_properties(${ALIGHT_SCENARIO_FUZZ} ${ALIGHT_ULOG_FUZZ} ${ALIGHT_CSV_FUZZ} PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                                                    ${PROJECT_BINARY_DIR})

if(NOT ALIGHT_BUILD_FUZZERS AND ALIGHT_BUILD_TESTS)
  add_test(NAME fuzz_replay_scenario
           COMMAND scenario_replay ${PROJECT_SOURCE_DIR}/fuzz/seeds ${PROJECT_SOURCE_DIR}/scenarios/library)
  # The shared PX4 sample logs too, when ../shared/data is there.
  add_test(NAME fuzz_replay_ulog
           COMMAND ulog_replay ${PROJECT_SOURCE_DIR}/fuzz/seeds-ulog ${PROJECT_SOURCE_DIR}/../shared/data/px4-ulog)
  add_test(NAME fuzz_replay_csv COMMAND csv_replay ${PROJECT_SOURCE_DIR}/fuzz/seeds-csv)
endif()
