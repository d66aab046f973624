hexsim_gtest(wire_check_test SOURCES check_test.cc LIBS hexsim_wire)
hexsim_gtest(wire_clock_test SOURCES clock_test.cc LIBS hexsim_wire)
hexsim_gtest(wire_csv_line_test SOURCES csv_line_test.cc LIBS hexsim_wire)
hexsim_gtest(wire_line_file_test SOURCES line_file_test.cc LIBS hexsim_wire)
hexsim_gtest(wire_log_text_test SOURCES log_text_test.cc LIBS hexsim_wire)
hexsim_gtest(wire_inputs_log_test SOURCES inputs_log_test.cc LIBS hexsim_wire)

# MikroKopter protocol and serial transports.
hexsim_gtest(wire_mk_frame_test SOURCES mk_frame_test.cc LIBS hexsim_wire)
hexsim_gtest(wire_mk_messages_test SOURCES mk_messages_test.cc LIBS hexsim_wire)
hexsim_gtest(wire_mk_debug_layout_test SOURCES mk_debug_layout_test.cc LIBS hexsim_wire)
hexsim_gtest(wire_serial_port_test SOURCES serial_port_test.cc LIBS hexsim_wire)
hexsim_gtest(wire_pty_test SOURCES pty_test.cc LIBS hexsim_wire)
hexsim_gtest(wire_pty_answerer_test SOURCES pty_answerer_test.cc LIBS hexsim_wire)
# The decoders' fuzz targets are in test/fuzz/.

# Ground Station packets and socket transports.
hexsim_gtest(wire_gs_packet_test SOURCES gs_packet_test.cc LIBS hexsim_wire)
hexsim_gtest(wire_gs_stream_test SOURCES gs_stream_test.cc LIBS hexsim_wire)
hexsim_gtest(wire_socket_test SOURCES socket_test.cc LIBS hexsim_wire)
hexsim_gtest(wire_time_sync_test SOURCES time_sync_test.cc LIBS hexsim_wire)
hexsim_gtest(wire_gs_signing_test SOURCES gs_signing_test.cc LIBS hexsim_wire)
