#include "fsw/inputs_log.h"

#include "bridge/wire/check.h"
#include "fsw/logging.h"

namespace hexsim::fsw {
namespace {

using wire::InputRecordType;

void PutLe(std::vector<uint8_t>* out, uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out->push_back(static_cast<uint8_t>(value >> (8 * i)));
}

}  // namespace

InputRecorder::InputRecorder(RunLog* log) : log_(log) { HEXSIM_CHECK(log != nullptr); }

void InputRecorder::Header(int64_t t0_us, const std::vector<wire::InputHeaderEntry>& entries) {
  last_t_us_ = t0_us;
  const std::vector<uint8_t> bytes = wire::EncodeInputsHeader(entries);
  log_->Input(last_t_us_ * 1e-6, bytes.data(), bytes.size());
}

// The record of payload_ as `type` at `t_us`, to inputs.log.
void InputRecorder::Write(InputRecordType type, int64_t t_us) {
  record_.clear();
  wire::AppendInputRecord(type, t_us, payload_.data(), payload_.size(), &record_);
  log_->Input(t_us * 1e-6, record_.data(), record_.size());
  payload_.clear();
}

void InputRecorder::Clock(int64_t t_us) {
  last_t_us_ = t_us;
  Write(InputRecordType::kClock, t_us);
}

void InputRecorder::SerialRx(int64_t t_us, const uint8_t* data, size_t size) {
  last_t_us_ = t_us;
  payload_.assign(data, data + size);
  Write(InputRecordType::kSerialRx, t_us);
}

void InputRecorder::SerialRxFailed(int64_t t_us, uint8_t status, int32_t sys_errno) {
  last_t_us_ = t_us;
  PutLe(&payload_, status, 1);
  PutLe(&payload_, static_cast<uint32_t>(sys_errno), 4);
  Write(InputRecordType::kSerialRxFailed, t_us);
}

void InputRecorder::SerialTxFailed(uint64_t ordinal, uint8_t status, int32_t sys_errno) {
  PutLe(&payload_, ordinal, 8);
  PutLe(&payload_, status, 1);
  PutLe(&payload_, static_cast<uint32_t>(sys_errno), 4);
  Write(InputRecordType::kSerialTxFailed, last_t_us_);
}

void InputRecorder::GsWake(bool serial_ready) {
  PutLe(&payload_, serial_ready ? 1 : 0, 1);
  Write(InputRecordType::kGsWake, last_t_us_);
}

void InputRecorder::GsReceive(int64_t t_us, const wire::GsReceiveRecord& record) {
  wire::AppendGsReceivePayload(record, &payload_);
  Write(InputRecordType::kGsReceive, t_us);
}

void InputRecorder::GsTxFailed(uint64_t ordinal, bool connected) {
  PutLe(&payload_, ordinal, 8);
  PutLe(&payload_, connected ? 1 : 0, 1);
  Write(InputRecordType::kGsTxFailed, last_t_us_);
}

void InputRecorder::Stop(int32_t signal_number) {
  PutLe(&payload_, static_cast<uint32_t>(signal_number), 4);
  Write(InputRecordType::kStop, last_t_us_);
}

}  // namespace hexsim::fsw
