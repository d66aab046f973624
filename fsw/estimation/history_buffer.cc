#include "fsw/estimation/history_buffer.h"

#include <algorithm>

#include "bridge/wire/check.h"

namespace hexsim::fsw {

HistoryBuffer::HistoryBuffer(std::size_t imu_capacity, std::size_t camera_capacity)
    : imu_(imu_capacity), camera_capacity_(camera_capacity) {
  // Sizes come from validated parameters; anything smaller is a programmer error.
  HEXSIM_CHECK(imu_capacity >= 2 && camera_capacity >= 1);
  cameras_.reserve(camera_capacity_);
}

void HistoryBuffer::Clear() {
  head_ = 0;
  count_ = 0;
  cameras_.clear();
}

ImuRecord& HistoryBuffer::at(std::size_t i) {
  HEXSIM_CHECK(i < count_);
  return imu_[(head_ + i) % imu_.size()];
}

const ImuRecord& HistoryBuffer::at(std::size_t i) const {
  HEXSIM_CHECK(i < count_);
  return imu_[(head_ + i) % imu_.size()];
}

bool HistoryBuffer::PushBack(const ImuRecord& record) {
  HEXSIM_CHECK(count_ == 0 || record.t_s > back().t_s);
  // A full ring overwrites its oldest record.
  bool overwrote = false;
  if (count_ == imu_.size()) {
    head_ = (head_ + 1) % imu_.size();
    --count_;
    overwrote = true;
  }
  imu_[(head_ + count_) % imu_.size()] = record;
  ++count_;
  if (overwrote) PruneBefore(at(0).t_s);
  return overwrote;
}

long HistoryBuffer::FindAtOrBefore(double t_s) const {
  // Binary search over the time-ordered ring.
  long lo = 0, hi = static_cast<long>(count_) - 1, found = -1;
  while (lo <= hi) {
    const long mid = lo + (hi - lo) / 2;
    if (at(static_cast<std::size_t>(mid)).t_s <= t_s) {
      found = mid;
      lo = mid + 1;
    } else {
      hi = mid - 1;
    }
  }
  return found;
}

void HistoryBuffer::PruneBefore(double t_s) {
  // Keep the newest record at or before t_s as the oldest one.
  while (count_ >= 2 && at(1).t_s <= t_s) {
    head_ = (head_ + 1) % imu_.size();
    --count_;
  }
  // Cameras before the oldest record can never be replayed.
  if (count_ > 0) {
    const double t0 = at(0).t_s;
    const auto first_kept = std::find_if(cameras_.begin(), cameras_.end(),
                                         [t0](const CameraRecord& c) { return c.t_img_s >= t0; });
    cameras_.erase(cameras_.begin(), first_kept);
  }
}

bool HistoryBuffer::HasCameraStamped(double stamp_s) const {
  return std::any_of(cameras_.begin(), cameras_.end(),
                     [stamp_s](const CameraRecord& c) { return c.stamp_s == stamp_s; });
}

std::size_t HistoryBuffer::InsertCamera(const CameraRecord& record) {
  HEXSIM_CHECK(!cameras_full());
  if (cameras_.capacity() < camera_capacity_) cameras_.reserve(camera_capacity_);
  // After every camera with an earlier time, or the same time and earlier arrival.
  const auto pos = std::upper_bound(
      cameras_.begin(), cameras_.end(), record, [](const CameraRecord& a, const CameraRecord& b) {
        return a.t_img_s < b.t_img_s || (a.t_img_s == b.t_img_s && a.arrival < b.arrival);
      });
  const std::size_t index = static_cast<std::size_t>(pos - cameras_.begin());
  cameras_.insert(pos, record);
  return index;
}

std::size_t HistoryBuffer::FirstCameraAtOrAfter(double t_s) const {
  const auto it = std::lower_bound(
      cameras_.begin(), cameras_.end(), t_s,
      [](const CameraRecord& c, double t) { return c.t_img_s < t; });
  return static_cast<std::size_t>(it - cameras_.begin());
}

}  // namespace hexsim::fsw
