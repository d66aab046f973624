// HEXSIM_TIMEOUT_SCALE: the factor by which the tests' wall-clock waits (watchdogs on
// child processes, answers on a link) are stretched. test/CMakeLists.txt sets it to 4
// in the sanitized builds, whose binaries run several times slower; the release build
// keeps 1. Simulated time is never scaled.
#pragma once

#ifndef HEXSIM_TIMEOUT_SCALE
#define HEXSIM_TIMEOUT_SCALE 1
#endif
