#include "fsw/fc_session.h"

#include <algorithm>

#include "bridge/wire/check.h"
#include "bridge/wire/mk_debug_layout.h"

namespace hexsim::fsw {

namespace mk = wire::mk;
namespace layout = wire::mk::layout;

FcSession::FcSession(const SerialConfig& serial) : serial_(serial) {}

uint8_t FcSession::next_frame() const { return last_frame_ == 255 ? 1 : last_frame_ + 1; }

std::vector<mk::Message> FcSession::Start(double t_s) {
  HEXSIM_CHECK(phase_ == FcPhase::kIdle);
  phase_ = FcPhase::kVersion;
  start_t_s_ = t_s;
  std::vector<mk::Message> burst;
  Request(mk::VersionRequest{}, t_s, &burst);
  return burst;
}

// The request the handshake is waiting on.
mk::Message FcSession::PendingRequest() const {
  if (phase_ == FcPhase::kVersion) return mk::VersionRequest{};
  return mk::LabelRequest{layout::kCheckedIndices[label_pos_]};
}

void FcSession::Request(const mk::Message& request, double t_s, std::vector<mk::Message>* burst) {
  burst->push_back(request);
  request_t_s_ = t_s;
}

FcEvent FcSession::OnMessage(const mk::Message& message, double t_s,
                             std::vector<mk::Message>* burst) {
  // Handshake step 1: the version answer.
  if (const auto* version = std::get_if<mk::Version>(&message)) {
    if (phase_ != FcPhase::kVersion) {
      ++counters_.ignored;
      return FcEvent::kNone;
    }
    version_ = *version;
    if (version->proto_major != kProtocolMajor) {
      phase_ = FcPhase::kRefused;
      refusal_ = "FlightCtrl serial protocol " + std::to_string(version->proto_major) + "." +
                 std::to_string(version->proto_minor) + " (firmware " +
                 std::to_string(version->sw_major) + "." + std::to_string(version->sw_minor) +
                 "), expected protocol " + std::to_string(kProtocolMajor);
      return FcEvent::kRefused;
    }
    phase_ = FcPhase::kLabels;
    label_pos_ = 0;
    Request(PendingRequest(), t_s, burst);
    return FcEvent::kNone;
  }
  // Handshake step 2: one label per request, then the layout check and `d`.
  if (const auto* label = std::get_if<mk::Label>(&message)) {
    if (phase_ != FcPhase::kLabels || label->index != layout::kCheckedIndices[label_pos_]) {
      ++counters_.ignored;
      return FcEvent::kNone;
    }
    labels_.push_back(*label);
    ++label_pos_;
    if (label_pos_ < layout::kCheckedIndices.size()) {
      Request(PendingRequest(), t_s, burst);
      return FcEvent::kNone;
    }
    const layout::LayoutCheck check = layout::CheckLayout(labels_);
    if (!check.ok) {
      phase_ = FcPhase::kRefused;
      refusal_ = "unknown debug layout: " + check.error;
      return FcEvent::kRefused;
    }
    phase_ = FcPhase::kRunning;
    burst->push_back(mk::DebugRequest{static_cast<uint8_t>(serial_.debug_interval_10ms)});
    last_renew_t_s_ = t_s;
    last_debug_t_s_ = t_s;
    return FcEvent::kHandshakeDone;
  }
  // Running: debug frames to answer, confirms to match.
  if (std::holds_alternative<mk::DebugOut>(message)) {
    if (phase_ != FcPhase::kRunning) {
      ++counters_.ignored;
      return FcEvent::kNone;
    }
    ++counters_.debug_frames;
    last_debug_t_s_ = t_s;
    return FcEvent::kDebug;
  }
  if (const auto* confirm = std::get_if<mk::Confirm>(&message)) {
    const auto it = std::find(outstanding_.begin(), outstanding_.end(), confirm->frame);
    if (it == outstanding_.end()) {
      ++counters_.confirms_unexpected;
      return FcEvent::kNone;
    }
    // Frames older than the confirmed one were skipped by the board.
    counters_.confirms_missing += static_cast<uint64_t>(it - outstanding_.begin());
    outstanding_.erase(outstanding_.begin(), it + 1);
    ++counters_.confirms;
    return FcEvent::kNone;
  }
  ++counters_.ignored;
  return FcEvent::kNone;
}

bool FcSession::RetryDue(double t_s, std::vector<mk::Message>* burst) {
  if (phase_ != FcPhase::kVersion && phase_ != FcPhase::kLabels) return false;
  if (t_s - request_t_s_ < serial_.request_retry_s) return false;
  ++counters_.retries;
  Request(PendingRequest(), t_s, burst);
  return true;
}

bool FcSession::StartupTimedOut(double t_s) const {
  return (phase_ == FcPhase::kVersion || phase_ == FcPhase::kLabels) &&
         t_s - start_t_s_ > serial_.startup_timeout_s;
}

void FcSession::AnswerDebug(double t_s, mk::ExternControl extern_control,
                            std::vector<mk::Message>* burst) {
  HEXSIM_CHECK(phase_ == FcPhase::kRunning);
  // Housekeeping first: renew the subscription before it lapses.
  if (t_s - last_renew_t_s_ >= serial_.debug_renew_s) {
    burst->push_back(mk::DebugRequest{static_cast<uint8_t>(serial_.debug_interval_10ms)});
    last_renew_t_s_ = t_s;
    ++counters_.renewals;
  }
  // Confirms still missing after confirm_timeout_frames later frames are lost.
  while (outstanding_.size() >= static_cast<size_t>(serial_.confirm_timeout_frames)) {
    outstanding_.pop_front();
    ++counters_.confirms_missing;
  }
  last_frame_ = next_frame();
  extern_control.frame = last_frame_;
  outstanding_.push_back(last_frame_);
  ++counters_.extern_sent;
  burst->push_back(extern_control);
}

}  // namespace hexsim::fsw
