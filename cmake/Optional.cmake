# The optional parts: the Python module (pybind11 against Debian's /usr/bin/python3 and NumPy) and
# MPI (Open MPI). Each is ON (required), OFF, or AUTO (on when found); the result is ALIGHT_WITH_*.

set(ALIGHT_WITH_PYTHON OFF)
if(NOT ALIGHT_PYTHON STREQUAL "OFF")
  set(_python_allowed ON)
  if(ALIGHT_SANITIZE OR ALIGHT_BUILD_FUZZERS)
    set(_python_allowed OFF)
    if(ALIGHT_PYTHON STREQUAL "ON")
      message(FATAL_ERROR "ALIGHT_PYTHON=ON: the Python module is not built with the sanitizers or fuzzers")
    endif()
  endif()
  if(_python_allowed)
    # Debian's interpreter, not whichever python3 comes first on PATH.
    if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
      set(Python3_EXECUTABLE /usr/bin/python3)
    endif()
    find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
    find_package(pybind11 CONFIG QUIET)
    if(Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND)
      set(ALIGHT_WITH_PYTHON ON)
    elseif(ALIGHT_PYTHON STREQUAL "ON")
      message(FATAL_ERROR "ALIGHT_PYTHON=ON needs python3-dev, python3-numpy and pybind11-dev (scripts/setup)")
    endif()
  endif()
endif()
if(ALIGHT_WITH_PYTHON)
  # The static libraries go into a shared module.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
message(STATUS "alight: Python module ${ALIGHT_WITH_PYTHON}")

set(ALIGHT_WITH_MPI OFF)
# AUTO leaves MPI out of sanitizer and fuzzing builds (Open MPI's own allocations would fill the leak
# reports); those builds test the message a build without MPI gives under mpirun instead.
if(ALIGHT_MPI STREQUAL "ON" OR (ALIGHT_MPI STREQUAL "AUTO" AND NOT ALIGHT_SANITIZE AND NOT ALIGHT_BUILD_FUZZERS))
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    set(ALIGHT_WITH_MPI ON)
  elseif(ALIGHT_MPI STREQUAL "ON")
    message(FATAL_ERROR "ALIGHT_MPI=ON needs libopenmpi-dev (scripts/setup)")
  endif()
endif()
message(STATUS "alight: MPI ${ALIGHT_WITH_MPI}")
