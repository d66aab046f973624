hexsim_gtest(wire_clock_test SOURCES clock_test.cc LIBS hexsim_wire)

# MikroKopter protocol and serial transports.

# Ground Station packets and socket transports.
