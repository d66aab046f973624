# Off-screen rendering (OSMesa + MuJoCo), video writing and flight recordings.
add_library(hexsim_render STATIC
  osmesa_context.cc
  png_writer.cc
  recording.cc
  renderer.cc
  run_log.cc
  video_bench.cc
  video_writer.cc)
hexsim_folder_headers(render_headers)
hexsim_headers(hexsim_render ${render_headers})
target_link_libraries(hexsim_render PUBLIC
  hexsim_core mujoco::mujoco Eigen3::Eigen PkgConfig::OSMESA Threads::Threads)
