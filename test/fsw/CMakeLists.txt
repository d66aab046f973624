add_subdirectory(estimation)
add_subdirectory(control)
