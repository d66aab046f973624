// libFuzzer target for the inputs.log reader (bridge/wire/inputs_log.h), which
// `hexfsw --replay` and `hexsim replay` run on files from anywhere.
//
// Input: a whole inputs.log. Invariants: the reader never reads outside the buffer
// (ASan); every record it hands out lies inside the file and re-encodes to its own
// bytes; it ends in exactly one way (all read, a cut-short record at the offset where
// it stopped, or an error naming a byte offset); a gs_receive payload either decodes
// and re-encodes to itself, or is refused with a reason.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "bridge/wire/inputs_log.h"
#include "test/fuzz/fuzz_check.h"

namespace {

namespace wire = hexsim::wire;

void Check(bool ok, const char* what) { hexsim::fuzz::Check(ok, "inputs_log_fuzz", what); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<uint8_t> file(data, data + size);
  wire::InputLogReader reader(file);
  if (!reader.ok()) {
    Check(reader.error().rfind("byte ", 0) == 0, "a header error names its byte");
    return 0;
  }
  wire::InputRecord record;
  std::vector<uint8_t> again;
  while (reader.Peek(&record)) {
    Check(record.offset + wire::kInputRecordHeaderBytes + record.size <= size, "record inside the file");
    again.clear();
    wire::AppendInputRecord(record.type, record.t_us, record.payload, record.size, &again);
    Check(std::memcmp(again.data(), data + record.offset, again.size()) == 0, "record re-encodes to its bytes");
    if (record.type == wire::InputRecordType::kGsReceive) {
      wire::GsReceiveRecord receive;
      std::string why;
      if (wire::DecodeGsReceivePayload(record.payload, record.size, &receive, &why)) {
        again.clear();
        wire::AppendGsReceivePayload(receive, &again);
        Check(again.size() == record.size && std::memcmp(again.data(), record.payload, record.size) == 0,
              "gs_receive payload re-encodes to itself");
      } else {
        Check(!why.empty(), "a refused gs_receive payload says why");
      }
    }
    reader.Consume();
  }
  if (!reader.ok()) {
    Check(reader.error().rfind("byte ", 0) == 0, "a record error names its byte");
  } else if (reader.truncated()) {
    Check(reader.truncated_offset() < size, "a cut-short record starts inside the file");
  } else {
    Check(reader.offset() == size, "a whole file is read to its end");
  }
  return 0;
}
