// Everything the flight software's loop takes from outside: the clock, the serial
// line, the stop signal and (vehicle_io's RecordedTransport) the Ground Station link.
// One loop (fsw/flight_software.cc) runs on either source:
//   - LiveIo: the devices (a serial port, CLOCK_MONOTONIC or the sim clock), recording
//     every input to inputs.log as it is taken;
//   - ReplayIo: an inputs.log, each input handed out at the same point of the loop
//     where it was taken live, so that the loop takes the same steps (docs/replay.md).
// Both record what they hand out, so a replay writes its own inputs.log too.
#pragma once

#include <csignal>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "bridge/wire/clock.h"
#include "bridge/wire/serial_port.h"
#include "bridge/wire/inputs_log.h"
#include "fsw/gs_transport.h"
#include "fsw/inputs_log.h"

namespace hexsim::fsw {

/// What a wait for input found.
struct InputWake {
  bool serial = false;  ///< serial bytes (or an error, a hang-up) to read
  bool gs = false;      ///< the Ground Station link has something to receive
};

/// The loop's inputs and its serial output.
class VehicleIo {
 public:
  virtual ~VehicleIo() = default;
  /// The clock now [us].
  virtual int64_t NowUs() = 0;
  /// Waits up to `timeout_ms` (wall clock) for serial input, and for the Ground
  /// Station link too when `with_gs`; both false: timed out or a signal came.
  virtual InputWake Wait(int timeout_ms, bool with_gs) = 0;
  /// Reads the serial bytes there are (at most `capacity`) and the clock right after,
  /// into `*t_us`: the time of every frame in them.
  virtual wire::IoResult ReadSerial(uint8_t* out, size_t capacity, int64_t* t_us) = 0;
  /// Writes all `size` bytes to the serial line (see SerialPort::WriteAll).
  virtual wire::IoResult WriteSerial(const uint8_t* data, size_t size, int timeout_ms) = 0;
  /// The signal that asks the loop to stop, 0 while none has.
  virtual int StopSignal() = 0;
  /// True when a recorded source has no more input for the loop: the loop ends there.
  virtual bool ended() const = 0;
  /// True while the serial line is open.
  virtual bool serial_open() const = 0;
  /// The serial device's path and baud rate (for logs).
  virtual const std::string& serial_path() const = 0;
  virtual int baud() const = 0;  ///< see serial_path
};

/// The devices of a flight, recording every input. Not copyable.
class LiveIo final : public VehicleIo {
 public:
  /// Takes the clock and the port (preconditions: not null); `stop_signal` is the
  /// handler's flag, `recorder` (not null) takes every input; `gs_fd` is polled when
  /// a wait includes the Ground Station link. All must outlive this object.
  LiveIo(std::unique_ptr<wire::Clock> clock, std::unique_ptr<wire::SerialPort> port,
         const volatile std::sig_atomic_t* stop_signal, InputRecorder* recorder);
  /// The descriptor of the Ground Station link, for waits that include it.
  void SetGsFd(const GsTransport* gs) { gs_ = gs; }

  int64_t NowUs() override;
  InputWake Wait(int timeout_ms, bool with_gs) override;
  wire::IoResult ReadSerial(uint8_t* out, size_t capacity, int64_t* t_us) override;
  wire::IoResult WriteSerial(const uint8_t* data, size_t size, int timeout_ms) override;
  int StopSignal() override;
  bool ended() const override { return false; }
  bool serial_open() const override { return port_->is_open(); }
  const std::string& serial_path() const override { return port_->path(); }
  int baud() const override { return port_->baud(); }

 private:
  std::unique_ptr<wire::Clock> clock_;
  std::unique_ptr<wire::SerialPort> port_;
  const volatile std::sig_atomic_t* stop_signal_;
  InputRecorder* recorder_;
  const GsTransport* gs_ = nullptr;
  uint64_t writes_ = 0;
  bool stop_recorded_ = false;
};

/// A replay's input stream is out of step with the loop or corrupt: what() names the
/// byte offset in inputs.log. Bad input, not a bug.
class ReplayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The loop asked a replay for an input past the end of its record (a flight cut short:
/// hexfsw killed, a power cut): the replay ends there, before the step that needed it.
class RecordEnded : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The inputs of a recorded flight. Not copyable. Throws ReplayError when the record
/// does not hold what the loop asks for next, and RecordEnded (once) when it holds
/// nothing more; after that the clock stays at its last reading.
class ReplayIo final : public VehicleIo {
 public:
  /// Replays `reader` (a valid one, which must outlive this object) and records what it
  /// hands out to `recorder` (not null); `stop_signal` still stops the replay.
  ReplayIo(wire::InputLogReader* reader, InputRecorder* recorder, const volatile std::sig_atomic_t* stop_signal);

  int64_t NowUs() override;
  InputWake Wait(int timeout_ms, bool with_gs) override;
  wire::IoResult ReadSerial(uint8_t* out, size_t capacity, int64_t* t_us) override;
  wire::IoResult WriteSerial(const uint8_t* data, size_t size, int timeout_ms) override;
  int StopSignal() override;
  bool ended() const override { return ended_; }
  bool serial_open() const override { return true; }
  const std::string& serial_path() const override { return serial_path_; }
  int baud() const override { return baud_; }

  /// The next record, not consumed; nullptr at the end (marks the record ended).
  const wire::InputRecord* PeekRecord();
  /// The next record when it is of `type` (consumed), else nullptr; marks the record
  /// ended when there is none. For the recorded Ground Station link.
  const wire::InputRecord* Take(wire::InputRecordType type);
  /// The next record, which must be of `type` (consumed); throws ReplayError naming the
  /// offset otherwise. At the end of the record it throws RecordEnded the first time
  /// and returns nullptr after that.
  const wire::InputRecord* Expect(wire::InputRecordType type);
  /// True when the loop asked for more than the record holds (RecordEnded was thrown).
  bool ended_early() const { return end_reported_; }
  /// The reader.
  const wire::InputLogReader& reader() const { return *reader_; }
  /// The recorder.
  InputRecorder* recorder() { return recorder_; }

 private:
  bool PeekNext();  // next_ filled; false at the end (ended_ set) or on corruption (throws)

  wire::InputLogReader* reader_;
  InputRecorder* recorder_;
  const volatile std::sig_atomic_t* stop_signal_;
  std::string serial_path_;
  int baud_ = 0;
  int64_t last_t_us_ = 0;
  uint64_t writes_ = 0;
  bool ended_ = false;
  bool end_reported_ = false;  // RecordEnded thrown
  wire::InputRecord next_;
};

/// The Ground Station link of a recorded flight: every Receive hands out the next
/// kGsReceive record, every Send succeeds unless a kGsTxFailed record names it.
class RecordedTransport final : public GsTransport {
 public:
  /// Reads from `io` (which must outlive this object); `keyed` and `url` as recorded.
  RecordedTransport(ReplayIo* io, bool keyed, std::string url);

  void Receive(double t_s, std::vector<wire::gs::Packet>* out) override;
  bool Send(double t_s, const wire::gs::Packet& packet) override;
  bool connected() const override { return connected_; }
  bool keyed() const override { return keyed_; }
  const wire::gs::DecoderStats& decoder_stats() const override { return decoder_stats_; }
  const wire::LinkStats& link_stats() const override { return link_stats_; }
  std::string connect_url() const override { return url_; }
  int fd() const override { return -1; }

 private:
  ReplayIo* io_;
  bool keyed_;
  std::string url_;
  bool connected_ = false;
  uint64_t sends_ = 0;
  wire::gs::DecoderStats decoder_stats_;
  wire::LinkStats link_stats_;
  wire::GsReceiveRecord record_;  // the record being replayed
};

}  // namespace hexsim::fsw
