# The Python module's tests (pytest), one CTest per file, label python. They import the
# package from the build tree and fly with the build's hexsim and hexfsw.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)
set(python_tests scenario run threads fsw_failure load_run sweep plot_estimate install)
foreach(name ${python_tests})
  add_test(NAME python_${name}
    COMMAND ${HEXSIM_PYTHON_EXECUTABLE} -m pytest -v -s -p no:cacheprovider
            --basetemp=${CMAKE_CURRENT_BINARY_DIR}/tmp/${name}
            ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(python_${name} PROPERTIES
    LABELS python
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;\
HEXSIM_BUILD_DIR=${CMAKE_BINARY_DIR};HEXSIM_CMAKE=${CMAKE_COMMAND};\
HEXSIM_PYTHON_INSTALL_DIR=${HEXSIM_PYTHON_INSTALL_DIR}")
endforeach()
