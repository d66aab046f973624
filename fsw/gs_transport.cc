#include "fsw/gs_transport.h"

#include <cmath>

namespace hexsim::fsw {

namespace gs = wire::gs;

wire::InputVerdicts VerdictsOf(const gs::DecoderStats& decoder, const wire::LinkStats& link) {
  wire::InputVerdicts verdicts;
  for (size_t i = 1; i < static_cast<size_t>(gs::DecodeStatus::kCount); ++i) {
    verdicts.counts.push_back(decoder.rejected[i]);
  }
  verdicts.counts.push_back(link.newcomers_dropped);
  verdicts.counts.push_back(link.connections_refused);
  verdicts.counts.push_back(link.peer_replacements);
  return verdicts;
}

ChannelTransport::ChannelTransport(const std::string& url, const gs::SigningKey* key, uint8_t link_id,
                                   const gs::LinkGuardParams& guard)
    : channel_(wire::ListenLink(url)) {
  if (key) channel_.UseKey(*key, link_id, guard);
  record_.verdicts = VerdictsOf(channel_.decoder_stats(), channel_.link().stats());
}

std::string ChannelTransport::connect_url() const {
  wire::LinkUrl url = wire::ParseLinkUrl(channel_.link().local_url());
  if (url.host == "0.0.0.0") url.host = "127.0.0.1";
  return url.ToString();
}

void ChannelTransport::Receive(double t_s, std::vector<gs::Packet>* out) {
  const size_t first = out->size();
  const wire::PacketLink& link = channel_.link();
  // Called at every D frame; most have no packet waiting: in lockstep the simulator's
  // byte count says so without a system call, else one poll that never blocks.
  const bool skip = (lockstep_clock_ != nullptr && link.connected() &&
                     lockstep_clock_->gs_bytes_sent() == std::optional<uint64_t>(link.stats().bytes_received)) ||
                    !link.Ready();
  if (!skip) {
    channel_.SetTime(t_s);
    channel_.Service(t_s);
    channel_.Drain(out);
  }
  if (recorder_) Record(t_s, *out, first);
}

// One kGsReceive record: the packets appended from `first` on, re-encoded unsigned, the
// connection state, and the verdict counters when they changed.
void ChannelTransport::Record(double t_s, const std::vector<gs::Packet>& packets, size_t first) {
  record_.packets.resize(packets.size() - first);
  for (size_t i = first; i < packets.size(); ++i) {
    record_.packets[i - first].clear();
    gs::AppendEncoded(packets[i], &record_.packets[i - first]);
  }
  record_.connected = connected();
  wire::InputVerdicts verdicts = VerdictsOf(channel_.decoder_stats(), channel_.link().stats());
  record_.has_verdicts = verdicts != record_.verdicts;
  if (record_.has_verdicts) record_.verdicts = std::move(verdicts);
  recorder_->GsReceive(static_cast<int64_t>(std::llround(t_s * 1e6)), record_);
}

bool ChannelTransport::Send(double t_s, const gs::Packet& packet) {
  const uint64_t ordinal = sends_++;
  channel_.SetTime(t_s);
  const bool sent = channel_.Send(packet);
  if (!sent && recorder_) recorder_->GsTxFailed(ordinal, connected());
  return sent;
}

}  // namespace hexsim::fsw
