# alight::engine: the Bullet world, sensors, command scripts, flight logs and the physics benchmark.
add_library(alight_engine
  bullet_util.cc
  appearance.cc
  camera.cc
  world.cc
  command_script.cc
  episode.cc
  observation.cc
  flight_log.cc
  physics_bench.cc
  scenario.cc
  wind.cc)
add_library(alight::engine ALIAS alight_engine)
target_link_libraries(alight_engine PUBLIC alight::vehicles PRIVATE alight::bullet Threads::Threads)
