// physics_bench: physics steps per second for the room + vehicle model, bare MuJoCo stepping
// against the World's step with the rotor-force plugin and motor model, in the same run.
//
// Bare: mj_step on a second mjData of the same compiled model, the vehicle held in the air
// by a constant xfrc_applied equal to its weight. Plugin: World::Step with all six motors
// at hover speed. Each is timed in alternating rounds and the best round is reported.
// Time is this thread's CPU time (CLOCK_THREAD_CPUTIME_ID), so that other processes on a
// busy machine do not count against the figures; "per second" means per CPU-second of one
// core. A second pair of figures is measured with the vehicle resting on its four feet
// (contacts active).
//
// Usage: physics_bench [--steps N] [--rounds R] [--model PATH]
#include <mujoco/mujoco.h>

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "sim/world.h"

namespace {

using hexsim::sim::World;

// This thread's CPU time in seconds.
double ThreadCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Times `steps` calls of `step` and returns steps per CPU-second.
template <typename F>
double StepsPerSecond(int steps, F&& step) {
  const double start = ThreadCpuSeconds();
  for (int k = 0; k < steps; ++k) step();
  return steps / (ThreadCpuSeconds() - start);
}

struct Pair {
  double bare = 0.0;
  double plugin = 0.0;
};

// Best of `rounds` alternating rounds; `reset_bare` / `reset_plugin` restore the start state.
template <typename RB, typename SB, typename RP, typename SP>
Pair Measure(int steps, int rounds, RB&& reset_bare, SB&& step_bare, RP&& reset_plugin, SP&& step_plugin) {
  Pair best;
  for (int r = 0; r < rounds; ++r) {
    reset_bare();
    best.bare = std::max(best.bare, StepsPerSecond(steps, step_bare));
    reset_plugin();
    best.plugin = std::max(best.plugin, StepsPerSecond(steps, step_plugin));
  }
  return best;
}

void Print(const char* prefix, const Pair& p) {
  std::printf("%sbare_steps_per_s=%.0f %splugin_steps_per_s=%.0f %splugin_overhead=%.1f%%\n", prefix, p.bare, prefix,
              p.plugin, prefix, 100.0 * (p.bare / p.plugin - 1.0));
}

}  // namespace

int main(int argc, char** argv) {
  int steps = 20000;
  int rounds = 20;
  std::string model_path = hexsim::sim::DefaultRoomModelPath();
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "--steps" || arg == "--rounds" || arg == "--model") && i + 1 < argc) {
      const char* value = argv[++i];
      if (arg == "--model") {
        model_path = value;
      } else {
        const int n = std::atoi(value);
        if (n <= 0) {
          std::fprintf(stderr, "physics_bench: %s needs a positive integer, got '%s'\n", arg.c_str(), value);
          return 2;
        }
        (arg == "--steps" ? steps : rounds) = n;
      }
    } else {
      std::fprintf(stderr, "usage: physics_bench [--steps N] [--rounds R] [--model PATH]\n");
      return 2;
    }
  }

  std::unique_ptr<World> world;
  try {
    world = World::Load(model_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "physics_bench: %s\n", e.what());
    return 1;
  }
  const mjModel* m = world->model();
  const hexsim::sim::VehicleParams& p = world->params();
  const int body = mj_name2id(m, mjOBJ_BODY, hexsim::sim::kVehicleBodyName);
  const double weight_N = p.mass_kg * -m->opt.gravity[2];
  const double omega_h = std::sqrt(weight_N / (6.0 * p.k_F));
  std::unique_ptr<mjData, void (*)(mjData*)> bare(mj_makeData(m), mj_deleteData);

  // In the air: weight held by xfrc_applied (bare) or by the rotors at omega_h (plugin).
  // Both fly at the same heading; MuJoCo's kinematics is measurably cheaper at an exactly
  // identity attitude, so a generic heading keeps the comparison fair.
  const Eigen::Vector3d p_air(0.0, 0.0, 1.5);
  const double yaw_rad = 0.5;
  auto set_bare_pose = [&](const Eigen::Vector3d& p_world_m) {
    for (int k = 0; k < 3; ++k) bare->qpos[k] = p_world_m[k];
    bare->qpos[3] = std::cos(0.5 * yaw_rad);
    bare->qpos[6] = std::sin(0.5 * yaw_rad);
  };
  auto reset_bare_air = [&] {
    mj_resetData(m, bare.get());
    set_bare_pose(p_air);
    bare->xfrc_applied[6 * body + 2] = weight_N;
    mj_forward(m, bare.get());
  };
  auto step_bare = [&] { mj_step(m, bare.get()); };
  auto reset_plugin_air = [&] { world->Reset(p_air, yaw_rad, omega_h); };
  auto step_plugin = [&] { world->Step(); };
  const Pair air = Measure(steps, rounds, reset_bare_air, step_bare, reset_plugin_air, step_plugin);

  // On the floor: both resting on the feet; the plugin's motors idle at Gas_Min.
  world->ResetOnFloor(0.0, 0.0, yaw_rad);
  const hexsim::sim::TruthState rest = world->Truth();
  auto reset_bare_floor = [&] {
    mj_resetData(m, bare.get());
    set_bare_pose(rest.p_world_m);
    mj_forward(m, bare.get());
  };
  auto reset_plugin_floor = [&] {
    world->ResetOnFloor(0.0, 0.0, yaw_rad);
    hexsim::sim::RotorArray idle;
    idle.fill(p.motor_min);
    world->SetMotorSpeeds(idle);
  };
  const Pair floor = Measure(steps, rounds, reset_bare_floor, step_bare, reset_plugin_floor, step_plugin);

  std::printf("physics_bench: model %s, timestep %.4g s, %d steps x %d rounds (best round, thread CPU time)\n", model_path.c_str(),
              world->timestep_s(), steps, rounds);
  Print("", air);
  Print("floor_", floor);
  return 0;
}
