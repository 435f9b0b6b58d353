# alight: vision-based autonomous landing of multicopters, a Bullet scenario engine.
cmake_minimum_required(VERSION 3.20)
project(alight VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

option(ALIGHT_BULLET_DOUBLE "Link Bullet's double-precision build (see docs/physics.md)" ON)
option(ALIGHT_BUILD_TESTS "Build the Catch2 tests" ON)
option(ALIGHT_BUILD_FUZZERS "Build fuzz/ with libFuzzer, ASan and UBSan (clang only; see scripts/fuzz)" OFF)
option(ALIGHT_SANITIZE "Build everything with ASan and UBSan (scripts/test --sanitize; docs/testing.md)" OFF)
# AUTO: on when the packages are found (the Python module: not in sanitizer or fuzzing builds, whose
# runtime Python would have to preload).
set(ALIGHT_PYTHON AUTO CACHE STRING "Build the Python module (pybind11; docs/python.md): ON, OFF or AUTO")
set(ALIGHT_MPI AUTO CACHE STRING "Build with MPI (Open MPI; docs/scaling.md): ON, OFF or AUTO")
set_property(CACHE ALIGHT_PYTHON PROPERTY STRINGS ON OFF AUTO)
set_property(CACHE ALIGHT_MPI PROPERTY STRINGS ON OFF AUTO)

# Sanitizers must cover every object, so in a fuzzing build they go in the global flags.
if(ALIGHT_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ALIGHT_BUILD_FUZZERS needs clang: -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g -O1)
  add_link_options(-fsanitize=address,undefined)
endif()

if(ALIGHT_SANITIZE)
  # Under ASan, Eigen switches to its own aligned allocator (Memory.h); Ceres and OpenCV, built without
  # it, then free blocks our code allocated and back. glibc's malloc and ASan's are 16-byte aligned on
  # x86-64, which is all Eigen needs there, so keep the system allocator on both sides.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  # -O1 -g1 (line tables only): half the compile time of -O2 -g, and the reports still name the lines.
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g1 -DNDEBUG")
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings and options live on an interface target, not in global flags.
add_library(alight_options INTERFACE)
target_compile_options(alight_options INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
target_include_directories(alight_options INTERFACE ${PROJECT_SOURCE_DIR})

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
include(cmake/Bullet.cmake)
include(cmake/Optional.cmake)  # ALIGHT_WITH_PYTHON, ALIGHT_WITH_MPI

add_subdirectory(common)
add_subdirectory(vehicles)
add_subdirectory(engine)
add_subdirectory(render)
add_subdirectory(scenarios)
add_subdirectory(guidance)
add_subdirectory(learning)
add_subdirectory(logs)
add_subdirectory(calibration)
add_subdirectory(distributed)
add_subdirectory(apps)
if(ALIGHT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ALIGHT_WITH_PYTHON)
  add_subdirectory(python)
endif()
add_subdirectory(fuzz)
