# alight::common: the ground floor every layer uses: input and field errors, CSV helpers, atomic file
# writes, stream seeds and portable random numbers (Eigen only). alight::yaml: the strict YAML reader
# of every file format (yaml-cpp), kept apart so that the pure models below it never link yaml-cpp.
add_library(alight_common
  atomic_file.cc
  csv.cc)
add_library(alight::common ALIAS alight_common)
target_link_libraries(alight_common PUBLIC Eigen3::Eigen alight_options)

add_library(alight_yaml yaml_reader.cc)
add_library(alight::yaml ALIAS alight_yaml)
target_link_libraries(alight_yaml PUBLIC alight::common yaml-cpp)
