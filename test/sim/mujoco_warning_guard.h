// Test helper: fails the running test on any MuJoCo warning (mju_warning and friends).
#pragma once

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

namespace hexsim::sim::testing {

/// Installs a MuJoCo warning handler for its lifetime that turns every warning into a
/// GoogleTest failure naming the warning text; restores the previous handler on exit.
class MujocoWarningGuard {
 public:
  MujocoWarningGuard() : previous_(mju_user_warning) { mju_user_warning = &Fail; }
  ~MujocoWarningGuard() { mju_user_warning = previous_; }
  MujocoWarningGuard(const MujocoWarningGuard&) = delete;
  MujocoWarningGuard& operator=(const MujocoWarningGuard&) = delete;

 private:
  static void Fail(const char* message) { ADD_FAILURE() << "MuJoCo warning: " << message; }
  void (*previous_)(const char*);
};

}  // namespace hexsim::sim::testing
