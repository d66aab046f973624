hexsim_gtest(wire_check_test SOURCES check_test.cc LIBS hexsim_wire)
hexsim_gtest(wire_clock_test SOURCES clock_test.cc LIBS hexsim_wire)
hexsim_gtest(wire_csv_line_test SOURCES csv_line_test.cc LIBS hexsim_wire)
hexsim_gtest(wire_log_text_test SOURCES log_text_test.cc LIBS hexsim_wire)

# MikroKopter protocol and serial transports.
hexsim_gtest(wire_mk_frame_test SOURCES mk_frame_test.cc LIBS hexsim_wire)
hexsim_gtest(wire_mk_messages_test SOURCES mk_messages_test.cc LIBS hexsim_wire)
hexsim_gtest(wire_mk_debug_layout_test SOURCES mk_debug_layout_test.cc LIBS hexsim_wire)
hexsim_gtest(wire_serial_port_test SOURCES serial_port_test.cc LIBS hexsim_wire)
hexsim_gtest(wire_pty_test SOURCES pty_test.cc LIBS hexsim_wire)
hexsim_gtest(wire_pty_answerer_test SOURCES pty_answerer_test.cc LIBS hexsim_wire)
# libFuzzer target for the frame decoder; clang only, not part of the test run:
#   build/<dir>/bin/mk_decoder_fuzz -max_total_time=60
if(CMAKE_CXX_COMPILER_ID MATCHES Clang)
  # The decoder sources are compiled in (not linked from hexsim_wire) so that they
  # carry the fuzzer's coverage instrumentation.
  add_executable(mk_decoder_fuzz mk_decoder_fuzz.cc
    ${HEXSIM_SOURCE_DIR}/bridge/wire/check.cc
    ${HEXSIM_SOURCE_DIR}/bridge/wire/mk_frame.cc
    ${HEXSIM_SOURCE_DIR}/bridge/wire/mk_messages.cc)
  target_include_directories(mk_decoder_fuzz PRIVATE ${HEXSIM_SOURCE_DIR})
  target_compile_options(mk_decoder_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(mk_decoder_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
endif()

# Ground Station packets and socket transports.
hexsim_gtest(wire_gs_packet_test SOURCES gs_packet_test.cc LIBS hexsim_wire)
hexsim_gtest(wire_gs_stream_test SOURCES gs_stream_test.cc LIBS hexsim_wire)
hexsim_gtest(wire_socket_test SOURCES socket_test.cc LIBS hexsim_wire)
hexsim_gtest(wire_time_sync_test SOURCES time_sync_test.cc LIBS hexsim_wire)
hexsim_gtest(wire_gs_signing_test SOURCES gs_signing_test.cc LIBS hexsim_wire)
