// hexfsw's side of the FlightCtrl serial protocol as a state machine without I/O:
// the start-up handshake (`v` -> `V`, `a` -> `A` for every checked debug index, then the
// `d` subscription), the subscription renewal, the ExternControl frame counter and the
// bookkeeping of `B` confirms. The caller feeds it decoded messages with their receipt
// time and writes the frames it returns, in one burst per answered frame
// (docs/lockstep.md rule 2).
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "bridge/wire/mk_messages.h"
#include "fsw/config.h"

namespace hexsim::fsw {

/// Where the session stands.
enum class FcPhase {
  kIdle,      ///< Start() not called yet
  kVersion,   ///< `v` sent, waiting for `V`
  kLabels,    ///< reading the `A` label table
  kRunning,   ///< subscribed to `D` frames
  kRefused,   ///< unknown board or layout: refuse to fly (see refusal())
};

/// What a received message meant.
enum class FcEvent {
  kNone,          ///< nothing for the caller (answered internally or ignored)
  kHandshakeDone, ///< the label table checked out and `d` is in the burst
  kRefused,       ///< the version or label table is unknown; refusal() says why
  kDebug,         ///< a `D` frame while running: the caller answers it (AnswerDebug)
};

/// Counters of the serial protocol.
struct FcCounters {
  uint64_t debug_frames = 0;        ///< `D` frames received while running
  uint64_t extern_sent = 0;         ///< `b` frames built
  uint64_t confirms = 0;            ///< `B` frames matching an outstanding `b`
  uint64_t confirms_missing = 0;    ///< `b` frames never confirmed in time
  uint64_t confirms_unexpected = 0; ///< `B` frames matching no outstanding `b`
  uint64_t renewals = 0;            ///< `d` renewals sent
  uint64_t retries = 0;             ///< start-up requests sent again
  uint64_t ignored = 0;             ///< messages not expected in the current phase
};

/// The protocol state machine. All times are vehicle seconds (the configured clock).
class FcSession {
 public:
  /// Uses the handshake, renewal and confirm settings of `serial`.
  explicit FcSession(const SerialConfig& serial);

  /// Begins the handshake at `t_s`; returns the first request (`v`).
  /// Precondition (checked, aborts): called once, in phase kIdle.
  std::vector<wire::mk::Message> Start(double t_s);

  /// Handles one message received at `t_s`; appends the answer frames for the
  /// handshake (`a`, `d`) to `*burst`. For kDebug the caller builds the answer with
  /// AnswerDebug(). Never throws on any message.
  FcEvent OnMessage(const wire::mk::Message& message, double t_s,
                    std::vector<wire::mk::Message>* burst);

  /// During the handshake: when the pending request has gone unanswered for
  /// request_retry_s, appends it again to `*burst` and returns true.
  bool RetryDue(double t_s, std::vector<wire::mk::Message>* burst);

  /// True when the handshake has not finished within startup_timeout_s of Start().
  bool StartupTimedOut(double t_s) const;

  /// Completes the answer to a `D` frame received at `t_s`: appends the `d` renewal
  /// when debug_renew_s has passed since the last `d`, then `extern_control` with the
  /// next frame counter (1..255, never 0) as the last frame. Missing confirms older than
  /// confirm_timeout_frames are counted here. Precondition (checked, aborts): phase kRunning.
  void AnswerDebug(double t_s, wire::mk::ExternControl extern_control,
                   std::vector<wire::mk::Message>* burst);

  /// The frame counter of the last ExternControl built (0 before any).
  uint8_t last_frame() const { return last_frame_; }
  /// The next frame counter AnswerDebug will use.
  uint8_t next_frame() const;

  FcPhase phase() const { return phase_; }
  /// Why the board was refused (names the index, expected and actual label, or the version).
  const std::string& refusal() const { return refusal_; }
  /// The board's version answer (valid from kLabels on).
  const wire::mk::Version& version() const { return version_; }
  /// Time of the last `D` frame received while running (or of the handshake's end).
  double last_debug_t_s() const { return last_debug_t_s_; }
  const FcCounters& counters() const { return counters_; }

  /// The `V` protocol major version hexfsw understands (V0.84a: 11).
  static constexpr uint8_t kProtocolMajor = 11;

 private:
  wire::mk::Message PendingRequest() const;
  void Request(const wire::mk::Message& request, double t_s, std::vector<wire::mk::Message>* burst);

  SerialConfig serial_;
  FcPhase phase_ = FcPhase::kIdle;
  double start_t_s_ = 0.0;
  double request_t_s_ = 0.0;
  size_t label_pos_ = 0;  // next index of kCheckedIndices to read
  std::vector<wire::mk::Label> labels_;
  wire::mk::Version version_;
  std::string refusal_;
  double last_renew_t_s_ = 0.0;
  double last_debug_t_s_ = 0.0;
  uint8_t last_frame_ = 0;
  std::deque<uint8_t> outstanding_;  // frame counters awaiting `B`, oldest first
  FcCounters counters_;
};

}  // namespace hexsim::fsw
