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
target_include_directories(hexfsw_control PUBLIC ${HEXSIM_SOURCE_DIR})
target_link_libraries(hexfsw_control PUBLIC hexsim_check Eigen3::Eigen)
