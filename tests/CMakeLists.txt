# Catch2 tests: one executable per folder, registered with ctest.
find_package(Catch2 2 REQUIRED)
include(Catch)

function(alight_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;ENVIRONMENT" ${ARGN})
  add_executable(${name} catch_main.cc ${T_SOURCES})
  target_link_libraries(${name} PRIVATE Catch2::Catch2 ${T_LIBS})
  target_compile_definitions(${name} PRIVATE ALIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(T_ENVIRONMENT)
    catch_discover_tests(${name} TEST_PREFIX "${name}: " WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
                         PROPERTIES ENVIRONMENT "${T_ENVIRONMENT}")
  else()
    catch_discover_tests(${name} TEST_PREFIX "${name}: " WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  endif()
endfunction()

# In the sanitizer build, LeakSanitizer is off for the renderer's tests only: Mesa's EGL driver leaks
# two 56-byte blocks when it initialises and is unloaded before the leak report, so its frames carry
# no names a suppression could match. ASan's other checks and UBSan stay on there (docs/testing.md).
set(ALIGHT_RENDER_TEST_ENV "")
if(ALIGHT_SANITIZE)
  set(ALIGHT_RENDER_TEST_ENV "ASAN_OPTIONS=detect_leaks=0")
endif()

alight_test(test_common SOURCES common/test_random.cc LIBS alight::common)
alight_test(test_vehicles
  SOURCES vehicles/test_multicopter.cc vehicles/test_rigid_body.cc vehicles/test_controller.cc
          vehicles/test_carrier_motion.cc
  LIBS alight::vehicles)
alight_test(test_engine
  SOURCES engine/test_world.cc engine/test_bullet_vs_rk4.cc engine/test_rangefinder.cc
          engine/test_command_script.cc engine/test_flight_log.cc engine/test_wind.cc
          engine/test_camera.cc engine/test_episode.cc
  LIBS alight::engine alight::guidance)  # the episode tests fly guidance's simple pilots
find_package(OpenCV 4 REQUIRED COMPONENTS core calib3d)
target_link_libraries(test_engine PRIVATE ${OpenCV_LIBS})
target_include_directories(test_engine SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

alight_test(test_scenarios
  SOURCES scenarios/test_vehicle_file.cc scenarios/test_shipped_vehicles.cc scenarios/test_scenario_spec.cc
          scenarios/test_scenario_file.cc scenarios/test_tracker_error.cc scenarios/test_shipped_scenarios.cc scenarios/test_fuzz_regressions.cc
          scenarios/test_enum_names.cc
  LIBS alight::scenarios alight::guidance)
alight_test(test_apps
  SOURCES apps/test_cli.cc apps/test_learning_cli.cc
  LIBS alight::scenarios)
add_dependencies(test_apps alight)
target_compile_definitions(test_apps PRIVATE ALIGHT_BINARY="$<TARGET_FILE:alight>")

alight_test(test_render
  SOURCES render/test_renderer.cc render/test_textures.cc render/test_tracker.cc render/test_rendered_pipeline.cc render/test_pad_pose.cc render/test_tracker_model.cc render/test_tracker_report.cc render/test_rectifier.cc
  LIBS alight::render
  ENVIRONMENT ${ALIGHT_RENDER_TEST_ENV})

# Flight-log readers: PX4 ULog against the shared golden files (skips when ../shared/data is absent),
# and CSV logs with a column map.
alight_test(test_logs SOURCES logs/test_ulog.cc logs/test_csv_log.cc LIBS alight::logs)
target_compile_definitions(test_logs PRIVATE ALIGHT_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
add_dependencies(test_logs alight)
target_compile_definitions(test_logs PRIVATE ALIGHT_BINARY="$<TARGET_FILE:alight>")

# Calibration: cost functors, the fit, replay, the config file.
set(ALIGHT_TEST_CALIBRATION_SOURCES calibration/test_fit.cc calibration/test_fit_commands.cc calibration/test_fit_rotor_drag.cc
    calibration/test_cost_functors.cc
    calibration/test_config_file.cc calibration/test_log_roundtrip.cc)
alight_test(test_calibration SOURCES ${ALIGHT_TEST_CALIBRATION_SOURCES} LIBS alight::calibration alight::scenarios)

# Learning: networks, agents, environment, baselines, evaluation, policy files and ONNX export.
set(ALIGHT_TEST_LEARNING_SOURCES learning/test_mlp.cc learning/test_gru.cc learning/test_agents.cc learning/test_training.cc
    learning/test_guidance.cc learning/test_pad_filter.cc learning/test_deck_motion.cc learning/test_deck_vibration.cc
    learning/test_rotation.cc)
set(ALIGHT_TEST_LEARNING_ONNX_SOURCES learning/test_onnx.cc)
alight_test(test_learning SOURCES ${ALIGHT_TEST_LEARNING_SOURCES} ${ALIGHT_TEST_LEARNING_ONNX_SOURCES}
            LIBS alight::learning)
# GCC 12 reports a false -Warray-bounds when Eigen's 4-float packet copy is inlined for 2-element
# vectors (the double-integrator test); Eigen reads within its allocation.
target_compile_options(test_learning PRIVATE -Wno-array-bounds)
# The ONNX export test loads the exported file with OpenCV's dnn module.
find_package(OpenCV 4 REQUIRED COMPONENTS core dnn)
target_link_libraries(test_learning PRIVATE ${OpenCV_LIBS})
target_include_directories(test_learning SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# ctest splits discovered test names at ';' and then runs filters that match nothing (and pass):
# keep ';' out of TEST_CASE names.
add_test(NAME test_case_names_have_no_semicolons
         COMMAND sh -c "! grep -rn 'TEST_CASE(\"[^\"]*;' '${CMAKE_CURRENT_SOURCE_DIR}'")

# The layers (docs/design.md): a library folder includes only folders below it.
add_test(NAME check_layers COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-layers)
# The house format (.clang-format, 120 columns).
add_test(NAME check_format COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format)

# MPI (docs/scaling.md): 2 ranks on this machine, or, in a build without MPI, its refusal under mpirun.
add_test(NAME mpi_two_ranks COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/distributed/mpi.sh $<TARGET_FILE:alight>
                                    ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mpi_work ${ALIGHT_WITH_MPI})
add_test(NAME sweep COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/apps/sweep.sh $<TARGET_FILE:alight> ${PROJECT_SOURCE_DIR}
                            ${CMAKE_CURRENT_BINARY_DIR}/sweep_work)
