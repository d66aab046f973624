# Hardware-in-the-loop rehearsal (tools/hil_rehearsal): board emulator on a real pty,
# MoCap UDP stream, hexgs and hexfsw --clock monotonic as separate processes on the
# wall clock. Label `hil`; each run takes its duration in real time.
find_program(HEXSIM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME hil_rehearsal_20s
  COMMAND ${HEXSIM_PYTHON3} ${HEXSIM_SOURCE_DIR}/tools/hil_rehearsal
          --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} --duration 20 --out ${CMAKE_CURRENT_BINARY_DIR}/rehearsal_57600)
# The same flight with board and hexfsw reconfigured to 115200 baud.
add_test(NAME hil_rehearsal_115200_baud
  COMMAND ${HEXSIM_PYTHON3} ${HEXSIM_SOURCE_DIR}/tools/hil_rehearsal
          --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} --duration 20 --baud 115200
          --out ${CMAKE_CURRENT_BINARY_DIR}/rehearsal_115200)
set_tests_properties(hil_rehearsal_20s hil_rehearsal_115200_baud PROPERTIES
  LABELS hil TIMEOUT 120 RUN_SERIAL TRUE PASS_REGULAR_EXPRESSION "hil rehearsal: PASS")
