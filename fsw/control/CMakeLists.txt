# hexfsw_control: the position controller (flatness feedforward + LQR, report
# Section II-D) and the reference trajectories. Pure math: Eigen, std and the checks
# of bridge/wire/check.h only.
add_library(hexfsw_control STATIC
  care.cc
  controller.cc
  flatness.cc
  lqr.cc
  min_jerk.cc
  trajectories.cc
  trajectory.cc
)
hexsim_folder_headers(control_headers)
hexsim_headers(hexfsw_control ${control_headers})
target_link_libraries(hexfsw_control PUBLIC hexsim_param_schema hexsim_check Eigen3::Eigen)
