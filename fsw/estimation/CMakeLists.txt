# hexfsw_estimation: the EKF of report Section II-C. Eigen, std and the checks of
# bridge/wire/check.h only, so that hexfsw links no simulator code.
add_library(hexfsw_estimation STATIC
  estimator_params.cc
  state_model.cc
  measurement_models.cc
  history_buffer.cc
  estimator.cc
  ground_anchor.cc
)
hexsim_folder_headers(estimation_headers)
hexsim_headers(hexfsw_estimation ${estimation_headers})
target_link_libraries(hexfsw_estimation PUBLIC hexsim_param_schema hexsim_check Eigen3::Eigen)
