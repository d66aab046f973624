#include "sim/render/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "bridge/groundstation/cortex.h"
#include "bridge/wire/constants.h"
#include "sim/model_params.h"
#include "test/sim/render/render_test_util.h"

namespace hexsim::render {
namespace {

using test::CountTrue;
using test::DiffMask;
using test::MaskCentroid;

constexpr int kW = 320;
constexpr int kH = 240;

// One inline room model and one room-camera renderer shared by the tests (set-up of
// the GL context is the slow part).
class RendererTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = test::LoadXmlString(test::InlineRoomXml());
    RenderParams params;
    params.width_px = kW;
    params.height_px = kH;
    params.view = ParseView("room:1");
    params.shadows = false;  // shadows move with the vehicle and blur the centroids
    params.blob_shadow = false;
    renderer_ = new Renderer(model_, params);
  }
  static void TearDownTestSuite() {
    delete renderer_;
    renderer_ = nullptr;
    mj_deleteModel(model_);
    model_ = nullptr;
  }

  static FrameInput At(double x, double y, double z) {
    FrameInput in;
    in.vehicle.p_world_m = Eigen::Vector3d(x, y, z);
    return in;
  }
  static std::vector<uint8_t> Render(const FrameInput& in) {
    std::vector<uint8_t> rgb;
    renderer_->Render(in, &rgb);
    return rgb;
  }
  // The room without the vehicle: the vehicle far behind the camera.
  static std::vector<uint8_t> EmptyRoom() {
    FrameInput in = At(-500.0, 0.0, 1.0);
    in.t_s = 1.0;
    return Render(in);
  }
  // Camera axes in the world: x to the image right, y to the image top.
  static void CameraAxes(Eigen::Vector3d* right, Eigen::Vector3d* up) {
    const int cam = mj_name2id(model_, mjOBJ_CAMERA, "mocap1");
    mjData* d = mj_makeData(model_);
    mj_forward(model_, d);
    const mjtNum* m = d->cam_xmat + 9 * cam;
    *right = Eigen::Vector3d(m[0], m[3], m[6]);
    *up = Eigen::Vector3d(m[1], m[4], m[7]);
    mj_deleteData(d);
  }

  static mjModel* model_;
  static Renderer* renderer_;
};
mjModel* RendererTest::model_ = nullptr;
Renderer* RendererTest::renderer_ = nullptr;

TEST_F(RendererTest, HoveringVehicleFrameIsNotBlankAndDiffersFromEmptyRoom) {
  // GIVEN the vehicle hovering 1 m above the floor in front of camera mocap1
  FrameInput in = At(0.0, 0.0, 1.0);
  in.t_s = 1.0;
  const std::vector<uint8_t> frame = Render(in);
  ASSERT_EQ(frame.size(), size_t(kW * kH * 3));

  // THEN the frame has structure (not one colour) ...
  double mean = 0.0;
  for (uint8_t v : frame) mean += v;
  mean /= frame.size();
  double var = 0.0;
  for (uint8_t v : frame) var += (v - mean) * (v - mean);
  EXPECT_GT(std::sqrt(var / frame.size()), 10.0);
  // ... and more than 0.15% of its pixels differ from the empty room (the vehicle is
  // small at 4 m from the camera).
  const int changed = CountTrue(DiffMask(frame, EmptyRoom()));
  EXPECT_GT(changed, kW * kH * 15 / 10000) << "vehicle pixels: " << changed;
}

TEST_F(RendererTest, VehicleCentroidMovesInTheDirectionTheVehicleMoves) {
  Eigen::Vector3d right, up;
  CameraAxes(&right, &up);
  const std::vector<uint8_t> empty = EmptyRoom();
  auto centroid_at = [&](const Eigen::Vector3d& p) {
    FrameInput in = At(p.x(), p.y(), p.z());
    in.t_s = 1.0;
    return MaskCentroid(DiffMask(Render(in), empty), kW);
  };

  // GIVEN two positions 0.5 m apart, sideways and then up
  const Eigen::Vector3d p0(0.0, 0.0, 1.0);
  for (const Eigen::Vector3d& delta : {Eigen::Vector3d(0.0, 0.5, 0.0), Eigen::Vector3d(0.0, -0.5, 0.0),
                                       Eigen::Vector3d(0.0, 0.0, 0.5)}) {
    const auto c0 = centroid_at(p0);
    const auto c1 = centroid_at(p0 + delta);
    ASSERT_GE(c0.x, 0.0);
    ASSERT_GE(c1.x, 0.0);
    // THEN the pixel centroid moves along the camera's projection of the motion
    const double image_dx = c1.x - c0.x;
    const double image_dy = c1.y - c0.y;  // rows grow downwards
    const double expect_dx = delta.dot(right);
    const double expect_dy = -delta.dot(up);
    if (std::abs(expect_dx) > 0.1) {
      EXPECT_GT(image_dx * expect_dx, 0.0) << "delta " << delta.transpose();
      EXPECT_GT(std::abs(image_dx), 10.0);
    }
    if (std::abs(expect_dy) > 0.1) {
      EXPECT_GT(image_dy * expect_dy, 0.0) << "delta " << delta.transpose();
      EXPECT_GT(std::abs(image_dy), 10.0);
    }
  }
}

TEST_F(RendererTest, GhostAppearsOffsetWhenTheEstimateIsOffset) {
  Eigen::Vector3d right, up;
  CameraAxes(&right, &up);
  FrameInput truth_only = At(0.0, 0.0, 1.0);
  truth_only.t_s = 1.0;
  const std::vector<uint8_t> empty = EmptyRoom();
  const std::vector<uint8_t> plain = Render(truth_only);
  const auto vehicle = MaskCentroid(DiffMask(plain, empty), kW);

  // GIVEN an estimate 0.4 m to the camera's right of the true pose
  FrameInput with_ghost = truth_only;
  VehiclePose estimate = truth_only.vehicle;
  estimate.p_world_m += 0.4 * right;
  with_ghost.estimate = estimate;
  const std::vector<uint8_t> ghosted = Render(with_ghost);

  // THEN the added (ghost) pixels sit to the right of the vehicle
  const auto ghost_mask = DiffMask(ghosted, plain, 8);
  ASSERT_GT(CountTrue(ghost_mask), 50);
  const auto ghost = MaskCentroid(ghost_mask, kW);
  EXPECT_GT(ghost.x - vehicle.x, 15.0) << "ghost " << ghost.x << " vehicle " << vehicle.x;
  EXPECT_LT(std::abs(ghost.y - vehicle.y), 10.0);

  // AND with overlays off the ghost is not drawn
  RenderParams no_overlay = renderer_->params();
  no_overlay.overlays = false;
  Renderer bare(model_, no_overlay);
  std::vector<uint8_t> a, b;
  bare.Render(truth_only, &a);
  bare.Render(with_ghost, &b);
  EXPECT_EQ(CountTrue(DiffMask(a, b, 0)), 0);
}

TEST_F(RendererTest, PropellersTurnWithTheirAngles) {
  FrameInput in = At(0.0, 0.0, 1.0);
  in.t_s = 1.0;
  const std::vector<uint8_t> still = Render(in);
  in.prop_angle_rad.fill(kPi / 4.0);
  const std::vector<uint8_t> turned = Render(in);
  EXPECT_GT(CountTrue(DiffMask(still, turned)), 20);
  // A two-blade propeller turned by half a revolution looks as it did.
  in.prop_angle_rad.fill(kPi);
  const std::vector<uint8_t> half_turn = Render(in);
  EXPECT_LT(CountTrue(DiffMask(still, half_turn, 60)), 10);
}

TEST_F(RendererTest, ReferencePathAndTrailAreDrawn) {
  FrameInput in = At(0.0, 0.0, 1.0);
  in.t_s = 10.0;
  const std::vector<uint8_t> plain = Render(in);

  // GIVEN a reference line crossing the view at 1.3 m height
  std::vector<Eigen::Vector3d> reference = {Eigen::Vector3d(0.0, 1.5, 1.3), Eigen::Vector3d(0.0, -1.5, 1.3)};
  FrameInput with_ref = in;
  with_ref.reference_world_m = &reference;
  const int ref_pixels = CountTrue(DiffMask(Render(with_ref), plain));
  EXPECT_GT(ref_pixels, 100);

  // GIVEN a trail below the vehicle, recent and old
  Trail trail(10.0);
  for (int k = 0; k <= 100; ++k) trail.Add(k * 0.1, Eigen::Vector3d(0.0, 1.5 - 0.03 * k, 0.6));
  FrameInput with_trail = in;
  with_trail.trail = &trail.points();
  const int trail_pixels = CountTrue(DiffMask(Render(with_trail), plain));
  EXPECT_GT(trail_pixels, 100);
}

TEST_F(RendererTest, BlobShadowLiesOnTheFloorBelowTheVehicle) {
  RenderParams params = renderer_->params();
  params.blob_shadow = true;
  Renderer with_blob(model_, params);
  FrameInput in = At(0.0, 0.0, 1.0);
  in.t_s = 1.0;
  std::vector<uint8_t> a, b;
  renderer_->Render(in, &a);
  with_blob.Render(in, &b);
  // The blob darkens floor pixels below the vehicle's image.
  const auto blob = DiffMask(a, b, 8);
  ASSERT_GT(CountTrue(blob), 50);
  const auto vehicle = MaskCentroid(DiffMask(a, EmptyRoom()), kW);
  EXPECT_GT(MaskCentroid(blob, kW).y, vehicle.y + 5.0);
  for (size_t p = 0; p < blob.size(); ++p) {
    if (blob[p]) {
      EXPECT_LE(b[3 * p], a[3 * p]) << "pixel " << p;  // darker, never brighter
    }
  }
}

TEST_F(RendererTest, OverlayTextChangesWithTheValues) {
  FrameInput a = At(0.0, 0.0, 1.0);
  a.t_s = 1.0;
  FrameInput b = a;
  b.t_s = 2.5;
  b.overlay.fault = "motor 3 failed";
  b.overlay.camera_age_s = 0.3;
  const auto mask = DiffMask(Render(a), Render(b));
  ASSERT_GT(CountTrue(mask), 20);
  // The changed pixels are the text in the top-left part of the frame.
  const auto c = MaskCentroid(mask, kW);
  EXPECT_LT(c.x, kW * 3 / 4);
  EXPECT_LT(c.y, kH / 2);
}

TEST_F(RendererTest, ChaseAndTopViewsRenderTheVehicle) {
  for (const char* view : {"chase", "top"}) {
    RenderParams params = renderer_->params();
    params.view = ParseView(view);
    Renderer r(model_, params);
    FrameInput in = At(0.5, 0.5, 1.0);
    in.t_s = 1.0;
    FrameInput away = At(-500.0, 0.0, 1.0);
    away.t_s = 1.0;
    std::vector<uint8_t> with_vehicle, without;
    r.Render(in, &with_vehicle);
    r.Render(away, &without);
    EXPECT_GT(CountTrue(DiffMask(with_vehicle, without)), 200) << view;
  }
}

TEST_F(RendererTest, BadSetUpGivesClearErrors) {
  RenderParams big;
  big.width_px = 1920;
  big.height_px = 1080;
  try {
    Renderer r(model_, big);
    FAIL() << "no error for a frame larger than the offscreen buffer";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("1920x1080"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("1280x720"), std::string::npos) << e.what();
  }

  RenderParams room5;
  room5.width_px = kW;
  room5.height_px = kH;
  room5.view = ParseView("room:5");
  try {
    Renderer r(model_, room5);
    FAIL() << "no error for a missing camera";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("mocap5"), std::string::npos) << e.what();
  }

  mjModel* empty = test::LoadXmlString(test::InlineRoomXml(false));
  EXPECT_THROW(Renderer(empty, room5), RenderError);
  mj_deleteModel(empty);
}

// The shipped room and vehicle, seen from the south-west MoCap camera mocap2.
TEST(ShippedRoomRendererTest, HoveringVehicleIsVisibleAndFollowedByAFixedRoomCamera) {
  char error[1000] = "";
  mjModel* model = mj_loadXML(sim::DefaultRoomModelPath().c_str(), nullptr, error, sizeof(error));
  ASSERT_NE(model, nullptr) << error;
  RenderParams params;
  params.width_px = kW;
  params.height_px = kH;
  params.view = ParseView("room:2");
  params.shadows = false;
  params.blob_shadow = false;
  Renderer renderer(model, params);
  auto render_at = [&](const Eigen::Vector3d& p) {
    FrameInput in;
    in.t_s = 1.0;
    in.vehicle.p_world_m = p;
    std::vector<uint8_t> rgb;
    renderer.Render(in, &rgb);
    return rgb;
  };
  // GIVEN the empty room (vehicle far outside it) and the vehicle hovering at 1 m
  const std::vector<uint8_t> empty = render_at(Eigen::Vector3d(0.0, 0.0, -100.0));
  const std::vector<uint8_t> hover = render_at(Eigen::Vector3d(0.0, 0.0, 1.0));
  const auto mask = DiffMask(hover, empty);
  EXPECT_GT(CountTrue(mask), 100);
  const auto c0 = MaskCentroid(mask, kW);

  // WHEN the vehicle moves 1 m west (world +y)
  const auto c1 = MaskCentroid(DiffMask(render_at(Eigen::Vector3d(0.0, 1.0, 1.0)), empty), kW);
  // THEN its centroid moves the way the camera's x axis (image right) says
  mjData* d = mj_makeData(model);
  mj_forward(model, d);
  const mjtNum* cam = d->cam_xmat + 9 * mj_name2id(model, mjOBJ_CAMERA, "mocap2");
  const double right_dot_west = cam[3];  // y component of the camera's x axis
  mj_deleteData(d);
  ASSERT_GT(std::abs(right_dot_west), 0.5);
  EXPECT_GT((c1.x - c0.x) * right_dot_west, 0.0) << c0.x << " -> " << c1.x;
  EXPECT_GT(std::abs(c1.x - c0.x), 10.0);
  mj_deleteModel(model);
}

TEST(ViewTest, ParsesTheThreeKinds) {
  EXPECT_EQ(ParseView("chase").kind, View::Kind::kChase);
  EXPECT_EQ(ParseView("top").kind, View::Kind::kTop);
  const View v = ParseView("room:7");
  EXPECT_EQ(v.kind, View::Kind::kRoom);
  EXPECT_EQ(v.room_camera, 7);
  EXPECT_EQ(ViewName(v), "room:7");
  for (const char* bad : {"room:0", "room:9", "room", "side", ""}) {
    EXPECT_THROW(ParseView(bad), RenderError) << bad;
  }
}

TEST(PoseFromNedTest, ConvertsPositionAndEulerAnglesToWorldAndFlu) {
  // Position: x = n, y = -e, z = -d.
  const VehiclePose p = PoseFromNed(1.0, 2.0, -3.0, 0.0, 0.0, 0.0);
  EXPECT_TRUE(p.p_world_m.isApprox(Eigen::Vector3d(1.0, -2.0, 3.0)));
  EXPECT_TRUE(p.q_world_flu.toRotationMatrix().isIdentity(1e-12));

  // Heading east (psi = +90 deg): body forward points to world -y.
  const Eigen::Matrix3d yawed = PoseFromNed(0, 0, 0, 0, 0, kPi / 2).q_world_flu.toRotationMatrix();
  EXPECT_TRUE((yawed * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d(0, -1, 0), 1e-12));

  // Roll right (phi > 0): the left side (body FLU y) rises.
  const Eigen::Matrix3d rolled = PoseFromNed(0, 0, 0, 0.3, 0, 0).q_world_flu.toRotationMatrix();
  EXPECT_NEAR((rolled * Eigen::Vector3d::UnitY()).z(), std::sin(0.3), 1e-12);

  // Pitch up (theta > 0): the nose rises.
  const Eigen::Matrix3d pitched = PoseFromNed(0, 0, 0, 0, 0.2, 0).q_world_flu.toRotationMatrix();
  EXPECT_NEAR((pitched * Eigen::Vector3d::UnitX()).z(), std::sin(0.2), 1e-12);
}

TEST(PoseFromNedTest, InvertsTheCortexConversionOfTheLogs) {
  // GIVEN random poses in MuJoCo's frames, converted to NED as truth.csv is written
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    sim::TruthState truth;
    truth.p_world_m = Eigen::Vector3d(2 * u(rng), 2 * u(rng), 1 + u(rng));
    truth.q_world_flu = Eigen::Quaterniond(Eigen::AngleAxisd(3.1 * u(rng), Eigen::Vector3d::UnitZ()) *
                                            Eigen::AngleAxisd(0.6 * u(rng), Eigen::Vector3d::UnitY()) *
                                            Eigen::AngleAxisd(0.6 * u(rng), Eigen::Vector3d::UnitX()));
    const groundstation::CortexSample s = groundstation::ToNed(truth);
    // THEN converting back gives the same pose
    const VehiclePose back = PoseFromNed(s.p_ned_m.x(), s.p_ned_m.y(), s.p_ned_m.z(), s.euler_rad.x(),
                                         s.euler_rad.y(), s.euler_rad.z());
    EXPECT_TRUE(back.p_world_m.isApprox(truth.p_world_m, 1e-12)) << k;
    EXPECT_NEAR(back.q_world_flu.angularDistance(truth.q_world_flu), 0.0, 1e-9) << k;
  }
}

TEST(TrailTest, KeepsTheLastSecondsAndThinsClosePoints) {
  Trail trail(2.0, 0.05);
  for (int k = 0; k <= 50; ++k) trail.Add(k * 0.1, Eigen::Vector3d(0.1 * k, 0, 0));
  ASSERT_FALSE(trail.points().empty());
  EXPECT_GE(trail.points().front().t_s, 5.0 - 2.0 - 1e-9);
  EXPECT_DOUBLE_EQ(trail.points().back().t_s, 5.0);
  // Standing still: the newest point replaces the last instead of piling up.
  const size_t n = trail.points().size();
  for (int k = 1; k <= 10; ++k) trail.Add(5.0 + 0.01 * k, Eigen::Vector3d(5.0, 0, 0));
  EXPECT_LE(trail.points().size(), n + 1);
  EXPECT_DOUBLE_EQ(trail.points().back().t_s, 5.1);
}

TEST(PropSpinnerTest, IntegratesOmegaAtTheVisualRate) {
  PropSpinner spinner(0.01);
  sim::RotorArray omega{};
  omega.fill(100.0);
  omega[3] = 0.0;
  for (int k = 0; k < 1000; ++k) spinner.Advance(omega, 0.001);  // 1 s
  EXPECT_NEAR(spinner.angles_rad()[0], 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(spinner.angles_rad()[3], 0.0);
  for (int k = 0; k < 10000; ++k) spinner.Advance(omega, 0.001);
  EXPECT_LT(spinner.angles_rad()[0], 2.0 * kPi);
  EXPECT_NEAR(spinner.angles_rad()[0], std::fmod(11.0, 2.0 * kPi), 1e-6);
}

}  // namespace
}  // namespace hexsim::render
