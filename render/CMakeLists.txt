# alight::render: the headless EGL renderer and the OpenCV pad tracker (own target: the engine
# itself never links EGL, OpenGL or OpenCV).
find_package(OpenGL REQUIRED COMPONENTS EGL OpenGL)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d aruco)
add_library(alight_render
  egl_context.cc
  aruco_dictionary.cc
  renderer.cc
  textures.cc
  rectifier.cc
  tracker.cc
  rendered_source.cc
  tracker_model.cc
  tracker_report.cc
  tracker_bench.cc
  render_bench.cc)
add_library(alight::render ALIAS alight_render)
target_link_libraries(alight_render PUBLIC alight::engine ${OpenCV_LIBS} PRIVATE OpenGL::EGL OpenGL::OpenGL)
target_include_directories(alight_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(alight_render PRIVATE GL_GLEXT_PROTOTYPES)
