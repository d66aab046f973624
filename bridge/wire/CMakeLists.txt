# hexsim_check: HEXSIM_CHECK and hexsim::InputError (check.h), standard library only,
# for every library, including the pure-math ones that link nothing else of ours.
add_library(hexsim_check STATIC check.cc)
target_include_directories(hexsim_check PUBLIC ${HEXSIM_SOURCE_DIR})

# hexsim_wire: everything that crosses a process boundary. Linked by both hexsim
# and hexfsw, so it may use the C++ standard library and POSIX only.
add_library(hexsim_wire STATIC clock.cc)
target_include_directories(hexsim_wire PUBLIC ${HEXSIM_SOURCE_DIR})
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
# openpty() lives in libutil.
target_link_libraries(hexsim_wire PUBLIC util)

# Ground Station packets and the socket transports.
target_sources(hexsim_wire PRIVATE
  gs_packet.cc
  gs_stream.cc
  socket.cc
  time_sync.cc
)
