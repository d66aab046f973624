# The Python package hexsim (docs/python.md): the compiled extension _hexsim (pybind11,
# hexsim_module.cc) and the pure-Python modules beside it, assembled in
# <build>/python/hexsim so that `PYTHONPATH=<build>/python` imports it, and installed by
# `cmake --install` with the executables (hexsim, hexfsw, hexgs).

set(HEXSIM_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
    "The Python interpreter the module is built for and its tests run with")
set(HEXSIM_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where `cmake --install` puts the package, relative to the prefix (Debian's site folder)")
set(Python_EXECUTABLE ${HEXSIM_PYTHON_EXECUTABLE})
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(package_dir ${CMAKE_BINARY_DIR}/python/hexsim)
file(MAKE_DIRECTORY ${package_dir})

# hexsim_position_independent(TARGET): TARGET and every hexsim library it links, compiled
# as position-independent code, so that the static libraries link into the extension.
function(hexsim_position_independent target)
  get_target_property(type ${target} TYPE)
  if(NOT type STREQUAL "INTERFACE_LIBRARY")
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
  get_target_property(links ${target} INTERFACE_LINK_LIBRARIES)
  foreach(link ${links})
    if(TARGET ${link} AND link MATCHES "^hex(sim|fsw)_")
      hexsim_position_independent(${link})
    endif()
  endforeach()
endfunction()
hexsim_position_independent(hexsim_app)

pybind11_add_module(_hexsim MODULE hexsim_module.cc)
target_link_libraries(_hexsim PRIVATE hexsim_app)
set_target_properties(_hexsim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})

# The pure-Python modules, linked into the package folder (an edit needs no build).
file(GLOB python_sources RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/hexsim CONFIGURE_DEPENDS hexsim/*.py)
foreach(source ${python_sources})
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/hexsim/${source} ${package_dir}/${source} SYMBOLIC)
endforeach()

# Where the package finds hexsim and hexfsw: the build tree's bin folder, or after
# `cmake --install` the prefix's bin folder, relative to the installed package.
set(HEXSIM_PACKAGE_BIN_DIR "\"${CMAKE_RUNTIME_OUTPUT_DIRECTORY}\"")
configure_file(_paths.py.in ${package_dir}/_paths.py @ONLY)
file(RELATIVE_PATH bin_from_package /prefix/${HEXSIM_PYTHON_INSTALL_DIR}/hexsim /prefix/bin)
set(HEXSIM_PACKAGE_BIN_DIR
    "os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), \"${bin_from_package}\"))")
configure_file(_paths.py.in ${CMAKE_CURRENT_BINARY_DIR}/install/_paths.py @ONLY)

install(TARGETS hexsim hexfsw hexgs RUNTIME DESTINATION bin)
install(TARGETS _hexsim LIBRARY DESTINATION ${HEXSIM_PYTHON_INSTALL_DIR}/hexsim)
list(TRANSFORM python_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/hexsim/)
install(FILES ${python_sources} ${CMAKE_CURRENT_BINARY_DIR}/install/_paths.py
        DESTINATION ${HEXSIM_PYTHON_INSTALL_DIR}/hexsim)
