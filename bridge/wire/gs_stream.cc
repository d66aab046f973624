#include "bridge/wire/gs_stream.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "bridge/wire/check.h"
#include "bridge/wire/gs_signing.h"

namespace hexsim::wire::gs {
namespace {

// Receive buffer of a channel: large enough for any UDP datagram.
constexpr size_t kScratchSize = 64 * 1024;

}  // namespace

DecoderStats operator+(const DecoderStats& a, const DecoderStats& b) {
  DecoderStats sum;
  sum.accepted = a.accepted + b.accepted;
  sum.skipped_bytes = a.skipped_bytes + b.skipped_bytes;
  for (size_t i = 0; i < sum.rejected.size(); ++i) sum.rejected[i] = a.rejected[i] + b.rejected[i];
  return sum;
}

uint64_t DecoderStats::total_rejected() const {
  uint64_t sum = 0;
  for (size_t i = 1; i < rejected.size(); ++i) sum += rejected[i];
  return sum;
}

void Validate(const LinkGuardParams& params) {
  RequireFinitePositive(params.verifier.stale_window_s, "LinkGuardParams.verifier.stale_window_s");
  RequireFinitePositive(params.max_packets_per_s, "LinkGuardParams.max_packets_per_s");
  if (!(params.max_packets_burst >= 1.0 && params.max_packets_burst < 1e9)) {
    ThrowFieldError("LinkGuardParams.max_packets_burst", "within [1, 1e9)", params.max_packets_burst);
  }
  if (params.max_bytes_per_drain < kMaxSignedPacketSize) {
    ThrowFieldError("LinkGuardParams.max_bytes_per_drain", ">= 143 (one signed pose)",
                    static_cast<double>(params.max_bytes_per_drain));
  }
}

PacketDecoder::PacketDecoder(const PacketLimits& limits) : limits_(limits) {}
PacketDecoder::~PacketDecoder() = default;
PacketDecoder::PacketDecoder(PacketDecoder&&) noexcept = default;
PacketDecoder& PacketDecoder::operator=(PacketDecoder&&) noexcept = default;

void PacketDecoder::RequireSignatures(const SigningKey& key, const LinkGuardParams& guard) {
  Validate(guard);
  RequireSignatures(std::make_shared<Verifier>(key, guard.verifier), guard);
}

void PacketDecoder::RequireSignatures(std::shared_ptr<Verifier> verifier, const LinkGuardParams& guard) {
  HEXSIM_CHECK(verifier != nullptr);
  Validate(guard);
  verifier_ = std::move(verifier);
  guard_ = guard;
  tokens_ = guard.max_packets_burst;
  tokens_at_s_ = now_s_;
}

// The bucket fills at the sustained rate up to the burst.
void PacketDecoder::SetTime(double now_s) {
  now_s_ = std::max(now_s_, now_s);
  if (!verifier_) return;
  tokens_ = std::min(guard_.max_packets_burst,
                     tokens_ + (now_s_ - tokens_at_s_) * guard_.max_packets_per_s);
  tokens_at_s_ = now_s_;
}

// A framed packet (header good, `size` its full length): the rate cap, the values
// (CRC first), then the signature, whose verdict comes before the values' one so
// that an unsigned packet counts as unsigned whatever it holds.
DecodeStatus PacketDecoder::DecodeFramed(const uint8_t* data, size_t size, Packet* packet,
                                         size_t* consumed) {
  if (verifier_) {
    if (tokens_ < 1.0) {
      *consumed = size;
      return DecodeStatus::kRateLimited;
    }
    tokens_ -= 1.0;
  }
  const DecodeStatus status = Decode(data, size, limits_, packet, consumed);
  if (!verifier_ || status == DecodeStatus::kBadCrc || status == DecodeStatus::kTruncated) {
    return status;
  }
  const DecodeStatus signature = verifier_->Check(data, *consumed, now_s_);
  return signature != DecodeStatus::kOk ? signature : status;
}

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
    const DecodeStatus status = DecodeFramed(buffer_.data(), total, &packet, &consumed);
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
  size_t framed = 0;
  DecodeStatus status = size >= kHeaderSize ? CheckHeader(data, &framed) : DecodeStatus::kTruncated;
  if (status == DecodeStatus::kOk) {
    status = framed <= size ? DecodeFramed(data, framed, &packet, &consumed) : DecodeStatus::kTruncated;
  } else if (size < kHeaderSize) {
    status = Decode(data, size, limits_, &packet, &consumed);  // bad magic or truncated
  }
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
    : link_(std::move(link)), limits_(limits), decoder_(limits), scratch_(kScratchSize) {
  HEXSIM_CHECK(link_ != nullptr);
  disconnects_seen_ = link_->stats().disconnects;
}

PacketChannel::~PacketChannel() = default;

void PacketChannel::UseKey(const SigningKey& key, uint8_t link_id, const LinkGuardParams& guard) {
  Validate(guard);
  Validate(guard.listen);
  guard_ = guard;
  signer_ = std::make_unique<Signer>(key, link_id);
  verifier_ = std::make_shared<Verifier>(key, guard.verifier);
  decoder_.RequireSignatures(verifier_, guard);
  link_->HoldNewcomers(guard.listen);
}

void PacketChannel::SetTime(double now_s) {
  now_s_ = std::max(now_s_, now_s);
  decoder_.SetTime(now_s_);
  for (auto& [id, decoder] : candidates_) decoder.SetTime(now_s_);
}

bool PacketChannel::Send(const Packet& packet) {
  uint8_t bytes[kMaxSignedPacketSize];
  size_t size = Encode(packet, bytes, sizeof bytes);
  if (signer_) {
    size = signer_->Sign(bytes, size, sizeof bytes, static_cast<int64_t>(std::llround(now_s_ * 1e6)));
  }
  return link_->Send(bytes, size);
}

bool PacketChannel::SendBytes(const uint8_t* data, size_t size) { return link_->Send(data, size); }

// Read until the link has nothing more (or the budget is spent); a lost connection ends
// the decoder's stream before any byte of a new connection is fed.
size_t PacketChannel::Drain(std::vector<Packet>* out) {
  size_t appended = 0;
  size_t budget = keyed() ? guard_.max_bytes_per_drain : std::numeric_limits<size_t>::max();
  while (budget > 0) {
    const size_t n = link_->Receive(scratch_.data(), std::min(scratch_.size(), budget));
    if (link_->stats().disconnects != disconnects_seen_) {
      disconnects_seen_ = link_->stats().disconnects;
      decoder_.EndOfStream();
      if (n == 0) continue;
    }
    if (n == 0) break;
    budget -= n;
    if (link_->is_datagram()) {
      const bool accepted = decoder_.FeedDatagram(scratch_.data(), n, out);
      if (accepted && keyed()) link_->MarkAuthenticated();
      appended += accepted ? 1 : 0;
    } else {
      appended += decoder_.Feed(scratch_.data(), n, out);
    }
  }
  if (keyed()) DrainCandidates(out, &budget, &appended);
  UpdateStats();
  return appended;
}

// Newcomers of a held TCP listener: each has its own decoder (stream framing) and
// shares the replay state; one whose packet fails is dropped, the first whose packet
// passes becomes the peer and its decoder the channel's.
void PacketChannel::DrainCandidates(std::vector<Packet>* out, size_t* budget, size_t* appended) {
  std::vector<uint64_t> ids;
  link_->Candidates(&ids);
  // Forget decoders of newcomers the link no longer holds (timed out, displaced).
  for (size_t i = 0; i < candidates_.size();) {
    if (std::find(ids.begin(), ids.end(), candidates_[i].first) == ids.end()) {
      candidates_[i].second.EndOfStream();
      retired_ = retired_ + candidates_[i].second.stats();
      candidates_.erase(candidates_.begin() + static_cast<std::ptrdiff_t>(i));
    } else {
      ++i;
    }
  }
  std::vector<Packet> got;
  for (const uint64_t id : ids) {
    auto it = std::find_if(candidates_.begin(), candidates_.end(),
                           [&](const auto& entry) { return entry.first == id; });
    if (it == candidates_.end()) {
      PacketDecoder decoder(limits_);
      decoder.RequireSignatures(verifier_, guard_);
      decoder.SetTime(now_s_);
      candidates_.emplace_back(id, std::move(decoder));
      it = candidates_.end() - 1;
    }
    PacketDecoder& decoder = it->second;
    bool closed = false;
    got.clear();
    while (*budget > 0 && !closed) {
      const size_t n = link_->ReceiveCandidate(id, scratch_.data(), std::min(scratch_.size(), *budget), &closed);
      if (n == 0) break;
      *budget -= n;
      decoder.Feed(scratch_.data(), n, &got);
      if (decoder.stats().total_rejected() > 0 || !got.empty()) break;
    }
    if (decoder.stats().total_rejected() > 0 || closed) {
      // Failed or gone: the link forgets it; its counters stay in the channel's.
      link_->DropCandidate(id);
      decoder.EndOfStream();
      retired_ = retired_ + decoder.stats();
      candidates_.erase(it);
      continue;
    }
    if (!got.empty()) {
      link_->PromoteCandidate(id);
      disconnects_seen_ = link_->stats().disconnects;
      decoder_.EndOfStream();
      retired_ = retired_ + decoder_.stats();
      decoder_ = std::move(decoder);
      candidates_.erase(it);
      out->insert(out->end(), got.begin(), got.end());
      *appended += got.size();
      return;  // one promotion per call; the others are looked at next time
    }
  }
}

void PacketChannel::UpdateStats() {
  stats_ = retired_ + decoder_.stats();
  for (const auto& entry : candidates_) stats_ = stats_ + entry.second.stats();
}

}  // namespace hexsim::wire::gs
