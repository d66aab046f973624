# hexsim_check: HEXSIM_CHECK, hexsim::InputError and OutputError (check.h) and the shared constants
# (constants.h), standard library only,
# for every library, including the pure-math ones that link nothing else of ours.
add_library(hexsim_check STATIC check.cc)
hexsim_headers(hexsim_check check.h constants.h)

# hexsim_wire: everything that crosses a process boundary. Linked by both hexsim
# and hexfsw, so it may use the C++ standard library, POSIX and libsodium (the MAC of
# the Ground Station link, gs_signing.cc) only.
add_library(hexsim_wire STATIC clock.cc inputs_log.cc line_file.cc)
file(GLOB wire_headers RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS *.h)
list(REMOVE_ITEM wire_headers check.h constants.h)
hexsim_headers(hexsim_wire ${wire_headers})
target_link_libraries(hexsim_wire PUBLIC hexsim_check Threads::Threads)

# MikroKopter serial protocol and the serial/pty transports.
target_sources(hexsim_wire PRIVATE
  mk_frame.cc
  mk_messages.cc
  mk_debug_layout.cc
  serial_port.cc
  pty.cc
  pty_answerer.cc
)

# Ground Station packets and the socket transports.
target_sources(hexsim_wire PRIVATE
  gs_packet.cc
  gs_stream.cc
  socket.cc
  time_sync.cc
  gs_signing.cc
)
# Packet signing: libsodium's HMAC-SHA-256, random bytes and BLAKE2b.
target_link_libraries(hexsim_wire PRIVATE PkgConfig::SODIUM)
