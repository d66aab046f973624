# hexsim_wire: everything that crosses a process boundary. Linked by both hexsim
# and hexfsw, so it may use the C++ standard library and POSIX only.
add_library(hexsim_wire STATIC clock.cc)
target_include_directories(hexsim_wire PUBLIC ${HEXSIM_SOURCE_DIR})
target_link_libraries(hexsim_wire PUBLIC Threads::Threads)

# MikroKopter serial protocol and the serial/pty transports.
target_sources(hexsim_wire PRIVATE
)

# Ground Station packets and the socket transports.
target_sources(hexsim_wire PRIVATE
)
