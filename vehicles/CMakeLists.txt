# alight::vehicles: pure multicopter models (Eigen only).
add_library(alight_vehicles
  multicopter.cc
  flight_controller.cc
  reference_sim.cc
  carrier_motion.cc)
add_library(alight::vehicles ALIAS alight_vehicles)
target_link_libraries(alight_vehicles PUBLIC alight::common)
