#include "fsw/estimation/history_buffer.h"

#include <gtest/gtest.h>

namespace hexsim::fsw {
namespace {

ImuRecord At(double t_s) {
  ImuRecord r;
  r.t_s = t_s;
  r.x[kN] = t_s;
  return r;
}

CameraRecord Cam(double t_s, uint64_t arrival) {
  CameraRecord c;
  c.t_img_s = t_s;
  c.stamp_s = t_s;
  c.arrival = arrival;
  return c;
}

TEST(HistoryBuffer, RingOverwritesOldestWhenFull) {
  // GIVEN a buffer of 4 records
  HistoryBuffer b(4, 2);
  // WHEN 6 records are pushed
  int overwrites = 0;
  for (int i = 0; i < 6; ++i) overwrites += b.PushBack(At(0.1 * i)) ? 1 : 0;
  // THEN the 4 newest remain in order and 2 overwrites were reported
  EXPECT_EQ(overwrites, 2);
  ASSERT_EQ(b.size(), 4u);
  EXPECT_DOUBLE_EQ(b.at(0).t_s, 0.2);
  EXPECT_DOUBLE_EQ(b.back().t_s, 0.5);
  EXPECT_DOUBLE_EQ(b.at(2).x[kN], 0.4);
}

TEST(HistoryBuffer, FindAtOrBeforeSearchesTheRing) {
  // GIVEN records at 0.0 .. 0.4 s after a wrap-around
  HistoryBuffer b(5, 2);
  for (int i = -3; i < 5; ++i) b.PushBack(At(0.1 * i));
  // THEN lookups find the newest record at or before the time, or -1
  EXPECT_EQ(b.FindAtOrBefore(0.25), 2);
  EXPECT_EQ(b.FindAtOrBefore(0.2), 2);
  EXPECT_EQ(b.FindAtOrBefore(10.0), 4);
  EXPECT_EQ(b.FindAtOrBefore(-0.01), -1);
}

TEST(HistoryBuffer, PruneKeepsRecordAtOrBeforeHorizonAndDropsUnreplayableCameras) {
  // GIVEN records every 0.1 s and cameras at 0.05, 0.15, 0.35
  HistoryBuffer b(10, 4);
  for (int i = 0; i < 6; ++i) b.PushBack(At(0.1 * i));
  b.InsertCamera(Cam(0.35, 2));
  b.InsertCamera(Cam(0.05, 0));
  b.InsertCamera(Cam(0.15, 1));
  // WHEN pruned at 0.23 s
  b.PruneBefore(0.23);
  // THEN the oldest record is the one at 0.2 (still covering 0.23) and the camera at
  // 0.05 and 0.15, before it, are gone
  EXPECT_DOUBLE_EQ(b.at(0).t_s, 0.2);
  ASSERT_EQ(b.cameras().size(), 1u);
  EXPECT_DOUBLE_EQ(b.cameras()[0].t_img_s, 0.35);
}

TEST(HistoryBuffer, CamerasStaySortedByTimeThenArrival) {
  // GIVEN cameras inserted out of order, two with the same time
  HistoryBuffer b(4, 4);
  b.PushBack(At(0.0));
  EXPECT_EQ(b.InsertCamera(Cam(0.3, 0)), 0u);
  EXPECT_EQ(b.InsertCamera(Cam(0.1, 1)), 0u);
  EXPECT_EQ(b.InsertCamera(Cam(0.3, 2)), 2u);
  EXPECT_EQ(b.InsertCamera(Cam(0.2, 3)), 1u);
  // THEN they are in (time, arrival) order and the buffer reports full
  EXPECT_TRUE(b.cameras_full());
  EXPECT_EQ(b.cameras()[2].arrival, 0u);
  EXPECT_EQ(b.cameras()[3].arrival, 2u);
  EXPECT_EQ(b.FirstCameraAtOrAfter(0.2), 1u);
  EXPECT_EQ(b.FirstCameraAtOrAfter(0.25), 2u);
  EXPECT_EQ(b.FirstCameraAtOrAfter(0.5), 4u);
  EXPECT_TRUE(b.HasCameraStamped(0.2));
  EXPECT_FALSE(b.HasCameraStamped(0.21));
  // AND Clear empties both parts
  b.Clear();
  EXPECT_EQ(b.size(), 0u);
  EXPECT_TRUE(b.cameras().empty());
}

TEST(HistoryBuffer, CopyKeepsCameraCapacity) {
  // GIVEN a copy of a buffer with room for 2 cameras
  HistoryBuffer original(4, 2);
  original.PushBack(At(0.0));
  HistoryBuffer b = original;
  // THEN the copy also takes exactly 2
  EXPECT_FALSE(b.cameras_full());
  b.InsertCamera(Cam(0.1, 0));
  EXPECT_FALSE(b.cameras_full());
  b.InsertCamera(Cam(0.2, 1));
  EXPECT_TRUE(b.cameras_full());
}

TEST(HistoryBufferDeathTest, ReadsPastTheNewestRecordAndMisorderedPushesAbortInEveryBuild) {
  // GIVEN a ring of 4 holding 2 records
  HistoryBuffer b(4, 1);
  b.PushBack(At(0.0));
  b.PushBack(At(0.1));
  // THEN an index past the newest aborts rather than reading a stale slot
  EXPECT_DEATH(b.at(2), "check failed: i < count_");
  // AND a record not after the newest aborts, as does a camera beyond the capacity
  EXPECT_DEATH(b.PushBack(At(0.1)), "check failed");
  b.InsertCamera(Cam(0.05, 0));
  EXPECT_DEATH(b.InsertCamera(Cam(0.06, 1)), "check failed: !cameras_full\\(\\)");
}

}  // namespace
}  // namespace hexsim::fsw
