#include "bridge/flightctrl/flightctrl_link.h"

#include <algorithm>
#include <cmath>

namespace hexsim::flightctrl {

FlightCtrlLink::FlightCtrlLink(FlightCtrlEmulator* emulator, wire::SimClockWriter* clock)
    : emulator_(emulator), clock_(clock) {}

FlightCtrlLink::~FlightCtrlLink() = default;

std::unique_ptr<FlightCtrlLink> FlightCtrlLink::CreatePty(FlightCtrlEmulator* emulator,
                                                          wire::SimClockWriter* clock) {
  std::unique_ptr<FlightCtrlLink> link(new FlightCtrlLink(emulator, clock));
  // Our own slave fd stays open, so the master never reads EIO while no client is there.
  link->pty_ = std::make_unique<wire::PtyPair>(wire::PtyParams{});
  link->fd_ = link->pty_->master_fd();
  link->path_ = link->pty_->slave_path();
  return link;
}

std::unique_ptr<FlightCtrlLink> FlightCtrlLink::OpenDevice(FlightCtrlEmulator* emulator, const std::string& path,
                                                           wire::SimClockWriter* clock) {
  std::unique_ptr<FlightCtrlLink> link(new FlightCtrlLink(emulator, clock));
  link->port_ = std::make_unique<wire::SerialPort>(path, wire::SerialPortParams{emulator->params().baud});
  link->fd_ = link->port_->fd();
  link->path_ = path;
  return link;
}

LinkStatus FlightCtrlLink::Note(const wire::IoResult& r) {
  switch (r.status) {
    case wire::IoStatus::kOk:
    case wire::IoStatus::kWouldBlock:
      return LinkStatus::kOk;
    case wire::IoStatus::kDisconnected:
      last_error_ = wire::DescribeIo(r, path_);
      return LinkStatus::kDisconnected;
    case wire::IoStatus::kError:
      last_error_ = wire::DescribeIo(r, path_);
      return LinkStatus::kError;
  }
  return LinkStatus::kError;
}

LinkStatus FlightCtrlLink::Receive(double t_s) {
  // Drain the port; every chunk is stamped with the same read time.
  std::array<uint8_t, 1024> buf;
  for (;;) {
    const wire::IoResult r = wire::ReadFd(fd_, buf.data(), buf.size());
    if (r.status != wire::IoStatus::kOk || r.bytes == 0) return Note(r);
    counters_.rx_bytes += r.bytes;
    emulator_->OnRxBytes(buf.data(), r.bytes, t_s);
  }
}

bool FlightCtrlLink::FlushPending(LinkStatus* status) {
  while (pending_sent_ < pending_size_) {
    const wire::IoResult r = wire::WriteFd(fd_, pending_.data() + pending_sent_, pending_size_ - pending_sent_);
    if (r.status != wire::IoStatus::kOk || r.bytes == 0) {
      *status = Note(r);
      return false;
    }
    pending_sent_ += r.bytes;
    counters_.tx_bytes += r.bytes;
  }
  if (pending_size_ > 0) ++counters_.tx_frames;
  pending_size_ = pending_sent_ = 0;
  return true;
}

LinkStatus FlightCtrlLink::Transmit(double t_s) {
  LinkStatus status = LinkStatus::kOk;
  // A frame cut short by a full port goes out first, whole, before anything newer.
  const bool line_free = FlushPending(&status);
  TxFrame frame;
  while (emulator_->PopDueTx(t_s, &frame)) {
    if (!line_free || status != LinkStatus::kOk || pending_size_ > 0) {
      ++counters_.tx_dropped;
      continue;
    }
    // Sim time first, then the bytes (docs/lockstep.md).
    if (clock_ != nullptr) {
      const int64_t t_us = std::max<int64_t>(last_published_us_, std::llround(t_s * 1e6));
      clock_->Publish(t_us);
      last_published_us_ = t_us;
    }
    std::copy(frame.frame.bytes.begin(), frame.frame.bytes.begin() + frame.frame.size, pending_.begin());
    pending_size_ = frame.frame.size;
    pending_sent_ = 0;
    if (!FlushPending(&status) && pending_sent_ == 0) {
      // Nothing of it went out: the port is full (nobody reads), drop it whole.
      pending_size_ = 0;
      ++counters_.tx_dropped;
    }
  }
  return status;
}

bool FlightCtrlLink::WaitReadable(int timeout_ms) { return wire::WaitReadableFd(fd_, timeout_ms); }

}  // namespace hexsim::flightctrl
