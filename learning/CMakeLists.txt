# alight::learning: the environment over scenarios, the observation vectors, MLPs on Eigen, DDPG/TD3,
# the trainer, evaluation against the baselines, policy files and ONNX export.
set(ALIGHT_LEARNING_SOURCES
  mlp.cc
  gru.cc
  policy_input.cc
  env.cc
  env_pool.cc
  env_group.cc
  train_config.cc
  agent.cc
  ppo.cc
  curriculum.cc
  checkpoint.cc
  policy_file.cc
  trainer.cc
  metrics_file.cc
  evaluator.cc
  trial_line.cc
  plots.cc
  train_bench.cc)
# ONNX export of a policy's actor (libonnx's schema through protobuf).
set(ALIGHT_LEARNING_ONNX_SOURCES
  onnx_export.cc)

add_library(alight_learning ${ALIGHT_LEARNING_SOURCES} ${ALIGHT_LEARNING_ONNX_SOURCES})
add_library(alight::learning ALIAS alight_learning)
target_link_libraries(alight_learning PUBLIC alight::scenarios alight::guidance Threads::Threads)
# ONNX export: Debian's libonnx (generated onnx-ml protobuf classes, onnx::checker) over libprotobuf.
find_package(Protobuf REQUIRED)
find_package(ONNX REQUIRED CONFIG)
target_link_libraries(alight_learning PRIVATE onnx onnx_proto protobuf::libprotobuf)
