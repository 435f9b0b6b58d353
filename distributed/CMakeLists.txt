# alight::launch: whether mpirun started this process (no MPI needed). alight::distributed (only with
# MPI): the MPI world, evaluation dealt over ranks, the trainer's environments over ranks
# (docs/scaling.md).
add_library(alight_launch launch.cc)
add_library(alight::launch ALIAS alight_launch)
target_link_libraries(alight_launch PUBLIC alight_options)
if(ALIGHT_WITH_MPI)
  target_compile_definitions(alight_launch PRIVATE ALIGHT_HAVE_MPI=1)
  add_library(alight_distributed mpi_world.cc mpi_eval.cc mpi_envs.cc)
  add_library(alight::distributed ALIAS alight_distributed)
  target_link_libraries(alight_distributed PUBLIC alight::learning alight::launch MPI::MPI_CXX)
endif()
