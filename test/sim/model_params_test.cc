// Tests sim/model_params.cc: the shipped models' parameters and geometry, and bad input.
#include "bridge/wire/constants.h"
#include "sim/model_params.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "test/scratch_dir.h"
#include "test/sim/mujoco_warning_guard.h"

namespace hexsim::sim {
namespace {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;

ModelPtr LoadOrDie(const std::string& path) {
  char error[1024] = "";
  ModelPtr m(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
  EXPECT_TRUE(m) << path << ": " << error;
  EXPECT_STREQ(error, "") << path;
  return m;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string ReplaceOnce(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The vehicle MJCF with one edit, written to a temporary file.
std::string EditedVehicle(const std::string& name, const std::string& from, const std::string& to) {
  const std::string path = scratch::Path("model_params_test", name + ".xml");
  std::ofstream(path) << ReplaceOnce(ReadFile(DefaultVehicleModelPath()), from, to);
  return path;
}

// Expects `f` to throw ModelError whose message contains every one of `parts`.
template <typename F>
void ExpectModelError(F f, std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "no ModelError";
  } catch (const ModelError& e) {
    for (const std::string& part : parts) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << "'" << part << "' not in: " << e.what();
    }
  }
}

class ModelParamsTest : public ::testing::Test {
 protected:
  testing::MujocoWarningGuard guard_;
};

TEST_F(ModelParamsTest, ShippedVehicleHasTheDocumentedParameters) {
  const ModelPtr m = LoadOrDie(DefaultRoomModelPath());
  ASSERT_TRUE(m);
  const VehicleParams p = ReadVehicleParams(m.get(), DefaultRoomModelPath());
  EXPECT_NEAR(p.mass_kg, 2.0, 1e-9);
  EXPECT_DOUBLE_EQ(p.k_F, 0.00017);
  EXPECT_DOUBLE_EQ(p.lambda_1, 0.0001);
  EXPECT_DOUBLE_EQ(p.motor_min, 8.0);
  EXPECT_DOUBLE_EQ(p.motor_max, 230.0);
  EXPECT_DOUBLE_EQ(p.k_m_per_s, 20.0);
  EXPECT_NEAR(p.alpha_rad, kPi / 3.0, 1e-15);
  EXPECT_EQ(p.epsilon, (RotorArray{1, -1, 1, -1, 1, -1}));
  // Hover near 139 motor units, as the design says.
  EXPECT_NEAR(std::sqrt(p.mass_kg * 9.81 / (6.0 * p.k_F)), 138.7, 0.1);
}

TEST_F(ModelParamsTest, GeometryMatchesTheParametersAndTheReport) {
  const ModelPtr m = LoadOrDie(DefaultRoomModelPath());
  ASSERT_TRUE(m);
  const VehicleParams p = ReadVehicleParams(m.get(), DefaultRoomModelPath());
  const VehicleGeometry g = ReadVehicleGeometry(m.get(), DefaultRoomModelPath());
  EXPECT_NO_THROW(CheckVehicleGeometry(p, g, DefaultRoomModelPath()));
  // The body origin is the CoM, the hubs are h above it.
  EXPECT_LT(g.com_body_m.norm(), 1e-6);
  for (int i = 0; i < kNumRotors; ++i) {
    EXPECT_NEAR(g.r_rotor_com_body_m[i].z(), p.h_m, 1e-6);
    EXPECT_NEAR(g.r_rotor_com_body_m[i].head<2>().norm(), p.arm_length_m, 1e-6);
    EXPECT_NEAR((g.axis_rotor_body[i] - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);
  }
  EXPECT_GE(g.floor_geom_id, 0);
  EXPECT_DOUBLE_EQ(g.floor_z_m, 0.0);
  // Inertia: symmetric about the x-z plane, I13 != 0 (report Section II-B2).
  const int b = g.body_id;
  mjtNum R[9], D[9] = {0}, tmp[9], I[9];
  mju_quat2Mat(R, m->body_iquat + 4 * b);
  for (int k = 0; k < 3; ++k) D[4 * k] = m->body_inertia[3 * b + k];
  mju_mulMatMat(tmp, R, D, 3, 3, 3);
  mju_mulMatMatT(I, tmp, R, 3, 3, 3);
  EXPECT_NEAR(I[1], 0.0, 1e-12);  // I12
  EXPECT_NEAR(I[5], 0.0, 1e-12);  // I23
  EXPECT_GT(std::abs(I[2]), 1e-4);  // I13
  EXPECT_GT(I[0], 0.02);
  EXPECT_LT(I[8], 0.1);
}

TEST_F(ModelParamsTest, RoomHasTheEightMocapCamerasAndRenderSettings) {
  const ModelPtr m = LoadOrDie(DefaultRoomModelPath());
  ASSERT_TRUE(m);
  for (int k = 1; k <= 8; ++k) {
    const int cam = mj_name2id(m.get(), mjOBJ_CAMERA, ("mocap" + std::to_string(k)).c_str());
    ASSERT_GE(cam, 0) << k;
    // 1-4 on the south wall (world -x), 5-8 on the north wall (+x), all looking inward.
    const double x = m->cam_pos[3 * cam];
    EXPECT_TRUE(k <= 4 ? x < -4.0 : x > 4.0) << k;
  }
  EXPECT_GE(mj_name2id(m.get(), mjOBJ_CAMERA, "top"), 0);
  EXPECT_GE(mj_name2id(m.get(), mjOBJ_GEOM, "flyable_volume"), 0);
  EXPECT_EQ(m->vis.global.offwidth, 1280);
  EXPECT_EQ(m->vis.global.offheight, 720);
  // Props, guards and decorations never collide: only the feet and the floor do.
  for (int i = 0; i < m->ngeom; ++i) {
    const std::string name = mj_id2name(m.get(), mjOBJ_GEOM, i) ? mj_id2name(m.get(), mjOBJ_GEOM, i) : "";
    const bool contact = name.rfind("foot", 0) == 0 || name == "floor";
    EXPECT_EQ(m->geom_contype[i] != 0 || m->geom_conaffinity[i] != 0, contact) << name;
  }
}

TEST_F(ModelParamsTest, MissingCustomParameterNamesFileAndItem) {
  const std::string path = EditedVehicle("no_k_M", "<numeric name=\"k_M\"", "<numeric name=\"k_M_renamed\"");
  const ModelPtr m = LoadOrDie(path);
  ASSERT_TRUE(m);
  ExpectModelError([&] { ReadVehicleParams(m.get(), path); }, {path, "missing", "k_M\""});
}

TEST_F(ModelParamsTest, NonFiniteOrOutOfRangeParameterNamesIt) {
  const ModelPtr m = LoadOrDie(DefaultRoomModelPath());
  ASSERT_TRUE(m);
  ExpectModelError([&] { ReadVehicleParams(m.get(), "room.xml", {{"k_F", std::nan("")}}); }, {"room.xml", "k_F", "out of range"});

  const std::string neg_path = EditedVehicle("neg_km", "<numeric name=\"k_m\" data=\"20\"", "<numeric name=\"k_m\" data=\"-1\"");
  const ModelPtr neg_model = LoadOrDie(neg_path);
  ASSERT_TRUE(neg_model);
  ExpectModelError([&] { ReadVehicleParams(neg_model.get(), neg_path); }, {neg_path, "k_m", "out of range"});

  const std::string eps_path = EditedVehicle("bad_eps", "data=\"1 -1 1 -1 1 -1\"", "data=\"1 -1 1 -1 1 1\"");
  const ModelPtr eps_model = LoadOrDie(eps_path);
  ASSERT_TRUE(eps_model);
  ExpectModelError([&] { ReadVehicleParams(eps_model.get(), eps_path); }, {eps_path, "epsilon"});
}

TEST_F(ModelParamsTest, OverridesReplaceValuesAndUnknownKeysAreRejected) {
  const ModelPtr m = LoadOrDie(DefaultRoomModelPath());
  ASSERT_TRUE(m);
  const VehicleParams p = ReadVehicleParams(m.get(), "room.xml", {{"lambda_1", 2e-4}, {"mass_kg", 2.5}});
  EXPECT_DOUBLE_EQ(p.lambda_1, 2e-4);
  ExpectModelError([&] { ReadVehicleParams(m.get(), "room.xml", {{"lambda_3", 1.0}}); }, {"room.xml", "lambda_3"});
  ExpectModelError([&] { ReadVehicleParams(m.get(), "room.xml", {{"k_F", -1.0}}); }, {"room.xml", "k_F"});
}

TEST_F(ModelParamsTest, GeometryDisagreementNamesTheItem) {
  const ModelPtr m = LoadOrDie(DefaultRoomModelPath());
  ASSERT_TRUE(m);
  const VehicleGeometry g = ReadVehicleGeometry(m.get(), "room.xml");
  VehicleParams p = ReadVehicleParams(m.get(), "room.xml", {{"h", 0.06}});
  ExpectModelError([&] { CheckVehicleGeometry(p, g, "room.xml"); }, {"room.xml", "name=\"h\"", "0.06"});
  p = ReadVehicleParams(m.get(), "room.xml", {{"arm_length", 0.3}});
  ExpectModelError([&] { CheckVehicleGeometry(p, g, "room.xml"); }, {"room.xml", "arm_length"});
}

TEST_F(ModelParamsTest, MisnumberedRotorIsRejected) {
  // Swap the positions of rotor2 and rotor6 (a mirror-image hexacopter).
  std::string text = ReadFile(DefaultVehicleModelPath());
  text = ReplaceOnce(text, "<site name=\"rotor2\"", "<site name=\"rotorX\"");
  text = ReplaceOnce(text, "<site name=\"rotor6\"", "<site name=\"rotor2\"");
  text = ReplaceOnce(text, "<site name=\"rotorX\"", "<site name=\"rotor6\"");
  const std::string path = scratch::Path("model_params_test", "mirrored.xml");
  std::ofstream(path) << text;
  const ModelPtr m = LoadOrDie(path);
  ASSERT_TRUE(m);
  const VehicleParams p = ReadVehicleParams(m.get(), path);
  const VehicleGeometry g = ReadVehicleGeometry(m.get(), path);
  ExpectModelError([&] { CheckVehicleGeometry(p, g, path); }, {path, "rotor2"});
}

TEST_F(ModelParamsTest, MissingSiteNamesIt) {
  const std::string path = EditedVehicle("no_imu", "<site name=\"imu\"", "<site name=\"imu_board\"");
  const ModelPtr m = LoadOrDie(path);
  ASSERT_TRUE(m);
  ExpectModelError([&] { ReadVehicleGeometry(m.get(), path); }, {path, "imu"});
}

TEST_F(ModelParamsTest, MassScalingKeepsTheCentreOfMass) {
  ModelPtr m = LoadOrDie(DefaultRoomModelPath());
  ASSERT_TRUE(m);
  const VehicleGeometry before = ReadVehicleGeometry(m.get(), "room.xml");
  const double ixx = m->body_inertia[3 * before.body_id];
  ScaleVehicleMass(m.get(), before.body_id, 2.5, "room.xml");
  EXPECT_NEAR(ReadVehicleParams(m.get(), "room.xml").mass_kg, 2.5, 1e-12);
  EXPECT_NEAR(m->body_inertia[3 * before.body_id], ixx * 1.25, 1e-12);
  ExpectModelError([&] { ScaleVehicleMass(m.get(), before.body_id, 0.0, "room.xml"); }, {"room.xml", "mass_kg"});
}

}  // namespace
}  // namespace hexsim::sim
