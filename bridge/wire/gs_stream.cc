#include "bridge/wire/gs_stream.h"

#include <algorithm>
#include <cstring>

#include "bridge/wire/check.h"

namespace hexsim::wire::gs {
namespace {

// Receive buffer of a channel: large enough for any UDP datagram.
constexpr size_t kScratchSize = 64 * 1024;

}  // namespace

uint64_t DecoderStats::total_rejected() const {
  uint64_t sum = 0;
  for (size_t i = 1; i < rejected.size(); ++i) sum += rejected[i];
  return sum;
}

PacketDecoder::PacketDecoder(const PacketLimits& limits) : limits_(limits) {}

// Copy in as much as the fixed buffer takes, decode what is complete, repeat.
size_t PacketDecoder::Feed(const uint8_t* data, size_t size, std::vector<Packet>* out) {
  size_t appended = 0;
  while (size > 0) {
    const size_t take = std::min(size, buffer_.size() - size_);
    std::memcpy(buffer_.data() + size_, data, take);
    size_ += take;
    data += take;
    size -= take;
    Process(out, &appended);
  }
  return appended;
}

void PacketDecoder::Discard(size_t count) {
  HEXSIM_CHECK(count <= size_);
  std::memmove(buffer_.data(), buffer_.data() + count, size_ - count);
  size_ -= count;
}

// Decodes every complete packet in the buffer. On return the buffer holds less than
// one packet, starting at a magic (or at a lone first magic byte).
void PacketDecoder::Process(std::vector<Packet>* out, size_t* appended) {
  for (;;) {
    // Search for the magic; a final lone 'H' may be the start of one.
    size_t start = 0;
    while (start < size_ && !(buffer_[start] == kMagic0 &&
                              (start + 1 == size_ || buffer_[start + 1] == kMagic1))) {
      ++start;
    }
    if (start > 0) {
      stats_.skipped_bytes += start;
      Discard(start);
    }
    if (size_ < kHeaderSize) return;

    size_t total = 0;
    const DecodeStatus header = CheckHeader(buffer_.data(), &total);
    if (header != DecodeStatus::kOk) {
      ++stats_.rejected[static_cast<size_t>(header)];
      Discard(1);
      continue;
    }
    if (size_ < total) return;

    Packet packet;
    size_t consumed = 0;
    const DecodeStatus status = Decode(buffer_.data(), total, limits_, &packet, &consumed);
    if (status == DecodeStatus::kBadCrc) {
      // A packet cut short shows as a CRC failure with the next header inside it. Only
      // the failed packet's bytes decide (a magic too near its end for a whole header
      // counts), so the reason does not depend on how much of the stream has arrived.
      DecodeStatus reason = DecodeStatus::kBadCrc;
      for (size_t j = 1; j + 1 < total; ++j) {
        if (buffer_[j] != kMagic0 || buffer_[j + 1] != kMagic1) continue;
        size_t inner_total = 0;
        if (j + kHeaderSize > total || CheckHeader(buffer_.data() + j, &inner_total) ==
                                           DecodeStatus::kOk) {
          reason = DecodeStatus::kTruncated;
          break;
        }
      }
      ++stats_.rejected[static_cast<size_t>(reason)];
      Discard(1);
      continue;
    }
    // The CRC held, so the framing is right: consume the whole packet either way.
    Discard(total);
    if (status == DecodeStatus::kOk) {
      out->push_back(packet);
      ++stats_.accepted;
      ++*appended;
    } else {
      ++stats_.rejected[static_cast<size_t>(status)];
    }
  }
}

bool PacketDecoder::FeedDatagram(const uint8_t* data, size_t size, std::vector<Packet>* out) {
  Packet packet;
  size_t consumed = 0;
  const DecodeStatus status = Decode(data, size, limits_, &packet, &consumed);
  if (status != DecodeStatus::kOk) {
    ++stats_.rejected[static_cast<size_t>(status)];
    return false;
  }
  stats_.skipped_bytes += size - consumed;
  out->push_back(packet);
  ++stats_.accepted;
  return true;
}

void PacketDecoder::EndOfStream() {
  if (size_ >= 2) {
    ++stats_.rejected[static_cast<size_t>(DecodeStatus::kTruncated)];
  } else {
    stats_.skipped_bytes += size_;
  }
  size_ = 0;
}

PacketChannel::PacketChannel(std::unique_ptr<PacketLink> link, const PacketLimits& limits)
    : link_(std::move(link)), decoder_(limits), scratch_(kScratchSize) {
  HEXSIM_CHECK(link_ != nullptr);
  disconnects_seen_ = link_->stats().disconnects;
}

bool PacketChannel::Send(const Packet& packet) {
  uint8_t bytes[kMaxPacketSize];
  const size_t size = Encode(packet, bytes, sizeof bytes);
  return link_->Send(bytes, size);
}

bool PacketChannel::SendBytes(const uint8_t* data, size_t size) { return link_->Send(data, size); }

// Read until the link has nothing more; a lost connection ends the decoder's stream
// before any byte of a new connection is fed.
size_t PacketChannel::Drain(std::vector<Packet>* out) {
  size_t appended = 0;
  for (;;) {
    const size_t n = link_->Receive(scratch_.data(), scratch_.size());
    if (link_->stats().disconnects != disconnects_seen_) {
      disconnects_seen_ = link_->stats().disconnects;
      decoder_.EndOfStream();
      if (n == 0) continue;
    }
    if (n == 0) break;
    if (link_->is_datagram()) {
      appended += decoder_.FeedDatagram(scratch_.data(), n, out) ? 1 : 0;
    } else {
      appended += decoder_.Feed(scratch_.data(), n, out);
    }
  }
  return appended;
}

}  // namespace hexsim::wire::gs
