# The Python module (docs/python.md): alight._alight (pybind11) and the pure-Python package over it
# (the Gymnasium classes), assembled in the build folder as ${PROJECT_BINARY_DIR}/python/alight, so
# `PYTHONPATH=build/python /usr/bin/python3 -c "import alight"` works without installing.
add_library(alight_python_core STATIC gym_core.cc)
target_link_libraries(alight_python_core PUBLIC alight::learning alight::pilots)

# NO_EXTRAS: no link-time optimisation of the whole static library set (minutes of serial LTRANS on 2 cores).
pybind11_add_module(alight_python_module MODULE NO_EXTRAS module.cc)
target_link_libraries(alight_python_module PRIVATE alight_python_core)
set(ALIGHT_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/alight)
set_target_properties(alight_python_module PROPERTIES OUTPUT_NAME _alight LIBRARY_OUTPUT_DIRECTORY ${ALIGHT_PYTHON_DIR})

# The package's Python files, copied beside the module whenever they change.
file(GLOB ALIGHT_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/alight/*.py)
set(ALIGHT_PYTHON_COPIES)
foreach(src ${ALIGHT_PYTHON_SOURCES})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${ALIGHT_PYTHON_DIR}/${name} COMMAND ${CMAKE_COMMAND} -E copy ${src} ${ALIGHT_PYTHON_DIR}/${name}
                     DEPENDS ${src})
  list(APPEND ALIGHT_PYTHON_COPIES ${ALIGHT_PYTHON_DIR}/${name})
endforeach()
add_custom_target(alight_python ALL DEPENDS alight_python_module ${ALIGHT_PYTHON_COPIES})

# `cmake --install` puts the package in Python's site-packages (or under CMAKE_INSTALL_PREFIX).
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib', vars={'platbase': '.'}))"
                OUTPUT_VARIABLE ALIGHT_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
install(TARGETS alight_python_module LIBRARY DESTINATION ${ALIGHT_PYTHON_SITE}/alight)
install(FILES ${ALIGHT_PYTHON_SOURCES} DESTINATION ${ALIGHT_PYTHON_SITE}/alight)

# The pytest suite (python3-pytest), run by ctest and so by CI.
if(ALIGHT_BUILD_TESTS)
  add_test(NAME python_api COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_api PROPERTIES ENVIRONMENT
                       "ALIGHT_PYTHON_DIR=${PROJECT_BINARY_DIR}/python;ALIGHT_BIN=$<TARGET_FILE:alight>")
endif()
