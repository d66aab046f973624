# Runs one command line and checks what it did; the driver of hexsim_cli_test().
#   cmake -DEXIT_CODE=N "-DOUTPUT=regex;regex" "-DFILES=path;path" -P cli_test.cmake -- COMMAND ARGS...
# Passes when the command exits with EXIT_CODE, every OUTPUT regex (a CMake regex, no
# ';' in it) matches its stdout and stderr together, and every FILES path (removed
# before the run) exists and is not empty; otherwise prints the command, what differed
# and the output, and fails.

# The command line: every argument after "--".
set(command "")
set(in_command FALSE)
math(EXPR last "${CMAKE_ARGC} - 1")
foreach(i RANGE ${last})
  if(in_command)
    list(APPEND command "${CMAKE_ARGV${i}}")
  elseif(CMAKE_ARGV${i} STREQUAL "--")
    set(in_command TRUE)
  endif()
endforeach()
list(LENGTH command command_words)
if(command_words EQUAL 0)
  message(FATAL_ERROR "cli_test.cmake: no command after --")
endif()

# Run it, stdout and stderr merged in the order written.
foreach(path IN LISTS FILES)
  file(REMOVE "${path}")
endforeach()
execute_process(COMMAND ${command} RESULT_VARIABLE code OUTPUT_VARIABLE output ERROR_VARIABLE output)

# Compare.
set(problems "")
if(NOT code STREQUAL "${EXIT_CODE}")
  string(APPEND problems "exit code ${code}, expected ${EXIT_CODE}\n")
endif()
foreach(regex IN LISTS OUTPUT)
  if(NOT output MATCHES "${regex}")
    string(APPEND problems "output does not match '${regex}'\n")
  endif()
endforeach()
foreach(path IN LISTS FILES)
  if(NOT EXISTS "${path}")
    string(APPEND problems "no file ${path}\n")
  else()
    file(SIZE "${path}" size)
    if(size EQUAL 0)
      string(APPEND problems "empty file ${path}\n")
    endif()
  endif()
endforeach()
if(NOT problems STREQUAL "")
  list(JOIN command " " command_line)
  message(FATAL_ERROR "${command_line}\n${problems}--- output ---\n${output}")
endif()
message(STATUS "exit code ${code}\n${output}")
