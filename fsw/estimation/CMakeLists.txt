# hexfsw_estimation: the EKF of report Section II-C. Eigen, std and the checks of
# bridge/wire/check.h only, so that hexfsw links no simulator code.
add_library(hexfsw_estimation STATIC
  estimator_params.cc
  state_model.cc
  measurement_models.cc
  history_buffer.cc
  estimator.cc
)
target_include_directories(hexfsw_estimation PUBLIC ${HEXSIM_SOURCE_DIR})
target_link_libraries(hexfsw_estimation PUBLIC hexsim_check Eigen3::Eigen)
