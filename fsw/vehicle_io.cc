#include "fsw/vehicle_io.h"

#include <poll.h>

#include <cmath>
#include <cstdlib>
#include <cstring>

#include "bridge/wire/check.h"

namespace hexsim::fsw {
namespace {

namespace gs = wire::gs;

std::string At(const wire::InputRecord& record) { return "inputs.log byte " + std::to_string(record.offset); }

}  // namespace

// ---- Live ----

LiveIo::LiveIo(std::unique_ptr<wire::Clock> clock, std::unique_ptr<wire::SerialPort> port,
               const volatile std::sig_atomic_t* stop_signal, InputRecorder* recorder)
    : clock_(std::move(clock)), port_(std::move(port)), stop_signal_(stop_signal), recorder_(recorder) {
  HEXSIM_CHECK(clock_ != nullptr && port_ != nullptr && stop_signal_ != nullptr && recorder_ != nullptr);
}

int64_t LiveIo::NowUs() {
  const int64_t t_us = clock_->NowUs();
  recorder_->Clock(t_us);
  return t_us;
}

InputWake LiveIo::Wait(int timeout_ms, bool with_gs) {
  if (!with_gs || gs_ == nullptr) return {port_->WaitReadable(timeout_ms), false};
  pollfd fds[2] = {{port_->fd(), POLLIN, 0}, {gs_->fd(), POLLIN, 0}};
  if (::poll(fds, 2, timeout_ms) <= 0) return {};  // timeout, or a signal to look at
  const InputWake wake{fds[0].revents != 0, fds[1].revents != 0};
  if (wake.gs) recorder_->GsWake(wake.serial);
  return wake;
}

wire::IoResult LiveIo::ReadSerial(uint8_t* out, size_t capacity, int64_t* t_us) {
  const wire::IoResult result = port_->Read(out, capacity);
  *t_us = clock_->NowUs();
  if (result.status == wire::IoStatus::kDisconnected || result.status == wire::IoStatus::kError) {
    recorder_->SerialRxFailed(*t_us, static_cast<uint8_t>(result.status), result.sys_errno);
  } else {
    recorder_->SerialRx(*t_us, out, result.bytes);
  }
  return result;
}

wire::IoResult LiveIo::WriteSerial(const uint8_t* data, size_t size, int timeout_ms) {
  const uint64_t ordinal = writes_++;
  const wire::IoResult result = port_->WriteAll(data, size, timeout_ms);
  if (result.status != wire::IoStatus::kOk) {
    recorder_->SerialTxFailed(ordinal, static_cast<uint8_t>(result.status), result.sys_errno);
  }
  return result;
}

int LiveIo::StopSignal() {
  const int signal_number = static_cast<int>(*stop_signal_);
  if (signal_number != 0 && !stop_recorded_) {
    recorder_->Stop(signal_number);
    stop_recorded_ = true;
  }
  return signal_number;
}

// ---- Replay ----

ReplayIo::ReplayIo(wire::InputLogReader* reader, InputRecorder* recorder,
                   const volatile std::sig_atomic_t* stop_signal)
    : reader_(reader), recorder_(recorder), stop_signal_(stop_signal) {
  HEXSIM_CHECK(reader_ != nullptr && reader_->ok() && recorder_ != nullptr && stop_signal_ != nullptr);
  serial_path_ = reader_->HeaderValue("serial");
  baud_ = std::atoi(reader_->HeaderValue("baud").c_str());
  last_t_us_ = std::atoll(reader_->HeaderValue("t0_us").c_str());
}

bool ReplayIo::PeekNext() {
  if (ended_) return false;
  if (reader_->Peek(&next_)) return true;
  if (!reader_->ok()) throw ReplayError("inputs.log " + reader_->error());
  ended_ = true;
  return false;
}

const wire::InputRecord* ReplayIo::PeekRecord() { return PeekNext() ? &next_ : nullptr; }

const wire::InputRecord* ReplayIo::Take(wire::InputRecordType type) {
  if (!PeekNext() || next_.type != type) return nullptr;
  reader_->Consume();
  return &next_;
}

const wire::InputRecord* ReplayIo::Expect(wire::InputRecordType type) {
  // The outcome of an output the replay did not make the same way (another
  // configuration) is passed over.
  while (PeekNext() && next_.type != type &&
         (next_.type == wire::InputRecordType::kSerialTxFailed || next_.type == wire::InputRecordType::kGsTxFailed)) {
    reader_->Consume();
  }
  if (ended_) {
    if (end_reported_) return nullptr;
    end_reported_ = true;
    throw RecordEnded(std::string("the record ends where the flight software takes a ") + wire::ToString(type) +
                      " record");
  }
  if (next_.type != type) {
    throw ReplayError(At(next_) + ": a " + std::string(wire::ToString(next_.type)) +
                      " record where the flight software takes a " + wire::ToString(type) +
                      " record: the record is out of step with this configuration, or corrupt");
  }
  reader_->Consume();
  return &next_;
}

int64_t ReplayIo::NowUs() {
  const wire::InputRecord* record = Expect(wire::InputRecordType::kClock);
  if (record == nullptr) return last_t_us_;
  last_t_us_ = record->t_us;
  recorder_->Clock(last_t_us_);
  return last_t_us_;
}

InputWake ReplayIo::Wait(int /*timeout_ms*/, bool with_gs) {
  if (!PeekNext()) return {};
  switch (next_.type) {
    case wire::InputRecordType::kSerialRx:
    case wire::InputRecordType::kSerialRxFailed:
      return {true, false};
    case wire::InputRecordType::kGsWake: {
      if (!with_gs) return {};
      reader_->Consume();
      const InputWake wake{next_.payload[0] != 0, true};
      recorder_->GsWake(wake.serial);
      return wake;
    }
    default:
      return {};
  }
}

wire::IoResult ReplayIo::ReadSerial(uint8_t* out, size_t capacity, int64_t* t_us) {
  *t_us = last_t_us_;
  if (PeekNext() && next_.type == wire::InputRecordType::kSerialRxFailed) {
    reader_->Consume();
    last_t_us_ = *t_us = next_.t_us;
    const auto status = static_cast<wire::IoStatus>(next_.payload[0]);
    if (status != wire::IoStatus::kDisconnected && status != wire::IoStatus::kError) {
      throw ReplayError(At(next_) + ": serial_rx_failed status " + std::to_string(next_.payload[0]));
    }
    const int32_t sys_errno = static_cast<int32_t>(wire::ReadU32(next_.payload + 1));
    recorder_->SerialRxFailed(*t_us, next_.payload[0], sys_errno);
    return {status, 0, sys_errno};
  }
  const wire::InputRecord* record = Expect(wire::InputRecordType::kSerialRx);
  if (record == nullptr) return {wire::IoStatus::kOk, 0, 0};
  if (record->size > capacity) {
    throw ReplayError(At(*record) + ": a serial read of " + std::to_string(record->size) +
                      " bytes, more than the " + std::to_string(capacity) + " the loop reads at once");
  }
  std::memcpy(out, record->payload, record->size);
  last_t_us_ = *t_us = record->t_us;
  recorder_->SerialRx(*t_us, out, record->size);
  return {wire::IoStatus::kOk, record->size, 0};
}

wire::IoResult ReplayIo::WriteSerial(const uint8_t* /*data*/, size_t size, int /*timeout_ms*/) {
  const uint64_t ordinal = writes_++;
  if (PeekNext() && next_.type == wire::InputRecordType::kSerialTxFailed && wire::ReadU64(next_.payload) == ordinal) {
    reader_->Consume();
    const uint8_t status = next_.payload[8];
    const int32_t sys_errno = static_cast<int32_t>(wire::ReadU32(next_.payload + 9));
    if (status < static_cast<uint8_t>(wire::IoStatus::kWouldBlock) ||
        status > static_cast<uint8_t>(wire::IoStatus::kError)) {
      throw ReplayError(At(next_) + ": serial_tx_failed status " + std::to_string(status));
    }
    recorder_->SerialTxFailed(ordinal, status, sys_errno);
    return {static_cast<wire::IoStatus>(status), 0, sys_errno};
  }
  return {wire::IoStatus::kOk, size, 0};
}

int ReplayIo::StopSignal() {
  int signal_number = static_cast<int>(*stop_signal_);
  if (signal_number == 0) {
    if (const wire::InputRecord* record = Take(wire::InputRecordType::kStop)) {
      signal_number = static_cast<int>(wire::ReadU32(record->payload));
    }
  }
  if (signal_number != 0) recorder_->Stop(signal_number);
  return signal_number;
}

// ---- The recorded Ground Station link ----

RecordedTransport::RecordedTransport(ReplayIo* io, bool keyed, std::string url)
    : io_(io), keyed_(keyed), url_(std::move(url)) {
  HEXSIM_CHECK(io_ != nullptr);
}

void RecordedTransport::Receive(double t_s, std::vector<gs::Packet>* out) {
  const wire::InputRecord* record = io_->Expect(wire::InputRecordType::kGsReceive);
  if (record == nullptr) return;
  std::string why;
  if (!wire::DecodeGsReceivePayload(record->payload, record->size, &record_, &why)) {
    throw ReplayError(At(*record) + ": gs_receive: " + why);
  }
  connected_ = record_.connected;
  if (record_.has_verdicts) {
    const size_t statuses = static_cast<size_t>(gs::DecodeStatus::kCount) - 1;
    const std::vector<uint64_t>& counts = record_.verdicts.counts;
    if (counts.size() != statuses + 3) {
      throw ReplayError(At(*record) + ": " + std::to_string(counts.size()) +
                        " verdict counters, this hexfsw keeps " + std::to_string(statuses + 3));
    }
    for (size_t i = 0; i < statuses; ++i) decoder_stats_.rejected[i + 1] = counts[i];
    link_stats_.newcomers_dropped = counts[statuses];
    link_stats_.connections_refused = counts[statuses + 1];
    link_stats_.peer_replacements = counts[statuses + 2];
  }
  for (size_t i = 0; i < record_.packets.size(); ++i) {
    const std::vector<uint8_t>& bytes = record_.packets[i];
    gs::Packet packet;
    size_t consumed = 0;
    const gs::DecodeStatus status = gs::Decode(bytes.data(), bytes.size(), gs::PacketLimits{}, &packet, &consumed);
    if (status != gs::DecodeStatus::kOk || consumed != bytes.size()) {
      throw ReplayError(At(*record) + ": packet " + std::to_string(i) + " does not decode (" +
                        gs::ToString(status) + ")");
    }
    out->push_back(packet);
  }
  io_->recorder()->GsReceive(static_cast<int64_t>(std::llround(t_s * 1e6)), record_);
}

bool RecordedTransport::Send(double /*t_s*/, const gs::Packet& /*packet*/) {
  const uint64_t ordinal = sends_++;
  const wire::InputRecord* next = io_->PeekRecord();
  if (next == nullptr || next->type != wire::InputRecordType::kGsTxFailed || wire::ReadU64(next->payload) != ordinal) {
    return true;
  }
  connected_ = next->payload[8] != 0;
  io_->Take(wire::InputRecordType::kGsTxFailed);
  io_->recorder()->GsTxFailed(ordinal, connected_);
  return false;
}

}  // namespace hexsim::fsw
