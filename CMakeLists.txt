cmake_minimum_required(VERSION 3.22)
project(hexsim VERSION 0.1.0 LANGUAGES C CXX)

# C++17 everywhere, no compiler extensions.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

# All executables land in <build>/bin so tools and tests find each other.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Sanitized builds (presets asan, tsan, fuzz). Any report stops the program: a
# finding fails its test instead of scrolling by. At most one of the three.
option(HEXSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HEXSIM_TSAN "Build with ThreadSanitizer" OFF)
option(HEXSIM_FUZZ "Build the libFuzzer targets of test/fuzz (clang): every library \
instrumented for coverage, AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(HEXSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
if(HEXSIM_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(HEXSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES Clang)
    message(FATAL_ERROR "HEXSIM_FUZZ needs clang (libFuzzer): use the fuzz preset")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# Dependencies: Debian 12 packages only, found through their CMake packages.
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(mujoco 2.2 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)

# Paths baked into binaries so they find the shipped models and configs when run
# from the build tree; every such path can be overridden on the command line.
set(HEXSIM_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# hexsim_headers(TARGET HEADERS...): the library's include interface. Each header (a
# path relative to the current folder) is linked into <build>/include/TARGET/ under its
# path in the tree, and that folder is the target's public include root: a library
# compiles against its own headers and those of the libraries it links, and no others
# (docs/architecture.md; test/include_graph_test.cc checks the same rule on the sources).
function(hexsim_headers target)
  set(root ${CMAKE_BINARY_DIR}/include/${target})
  file(RELATIVE_PATH folder ${HEXSIM_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  foreach(header ${ARGN})
    set(link ${root}/${folder}/${header})
    get_filename_component(dir ${link} DIRECTORY)
    file(MAKE_DIRECTORY ${dir})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${header} ${link} SYMBOLIC)
  endforeach()
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    target_include_directories(${target} INTERFACE ${root})
  else()
    target_include_directories(${target} PUBLIC ${root})
  endif()
endfunction()

# Every header of the current folder (for a folder that holds one library).
macro(hexsim_folder_headers var)
  file(GLOB ${var} RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS *.h)
endmacro()

include(CTest)
enable_testing()
include(GoogleTest)

add_subdirectory(bridge/wire)
add_subdirectory(bridge/schema)
add_subdirectory(sim)
add_subdirectory(bridge)
add_subdirectory(fsw)
add_subdirectory(sim/render)
add_subdirectory(sim/app)
add_subdirectory(tools/bench)
# The Python module (docs/python.md). A sanitized extension would need the sanitizer
# runtime preloaded into the interpreter, so the sanitized builds leave it out.
if(HEXSIM_SANITIZE OR HEXSIM_TSAN OR HEXSIM_FUZZ)
  set(HEXSIM_PYTHON_DEFAULT OFF)
else()
  set(HEXSIM_PYTHON_DEFAULT ON)
endif()
option(HEXSIM_PYTHON "Build the Python module hexsim (pybind11)" ${HEXSIM_PYTHON_DEFAULT})
if(HEXSIM_PYTHON)
  add_subdirectory(python)
endif()
add_subdirectory(test)
