#include "sim/render/video_writer.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "bridge/wire/check.h"
#include "sim/render/png_writer.h"

extern char** environ;

namespace hexsim::render {

namespace fs = std::filesystem;

namespace {

std::string Errno(int err) { return std::strerror(err); }

// Resolves a program name the way a shell would: a name containing '/' is used as is,
// any other name is looked up in the directories of PATH. Empty when not executable.
std::string FindExecutable(const std::string& name) {
  auto executable = [](const std::string& p) {
    struct stat st {};
    return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
  };
  if (name.find('/') != std::string::npos) return executable(name) ? name : std::string();
  const char* path_env = std::getenv("PATH");
  std::stringstream dirs(path_env != nullptr ? path_env : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const std::string candidate = dir + "/" + name;
    if (executable(candidate)) return candidate;
  }
  return std::string();
}

// A frame rate as ffmpeg reads it ("30", "29.97").
std::string FpsText(double fps) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", fps);
  return text;
}

// True for names the PNG sequence writes: frame_ followed by six digits and .png.
bool IsFrameName(const std::string& name) {
  if (name.size() != 16 || name.compare(0, 6, "frame_") != 0 || name.compare(12, 4, ".png") != 0) {
    return false;
  }
  for (size_t i = 6; i < 12; ++i) {
    if (name[i] < '0' || name[i] > '9') return false;
  }
  return true;
}

}  // namespace

VideoWriter::VideoWriter(const VideoParams& params) : params_(params) {
  // Parameters.
  if (params_.path.empty()) throw VideoError("video: no output path given");
  if (params_.width_px <= 0 || params_.height_px <= 0) {
    throw VideoError("video '" + params_.path + "': frame size " + std::to_string(params_.width_px) +
                     "x" + std::to_string(params_.height_px) + " is not positive");
  }
  if (!(params_.fps > 0.0) || !std::isfinite(params_.fps)) {
    throw VideoError("video '" + params_.path + "': frame rate " + std::to_string(params_.fps) +
                     " is not a positive number");
  }
  if (params_.queue_frames < 1) params_.queue_frames = 1;
  frame_bytes_ = static_cast<size_t>(params_.width_px) * static_cast<size_t>(params_.height_px) * 3;

  // Output location: the directory must exist and the path must not be a directory.
  const fs::path out(params_.path);
  const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::exists(dir, ec)) {
    throw VideoError("cannot write video '" + params_.path + "': directory '" + dir.string() +
                     "' does not exist");
  }
  if (!fs::is_directory(dir, ec)) {
    throw VideoError("cannot write video '" + params_.path + "': '" + dir.string() +
                     "' is not a directory");
  }
  if (fs::is_directory(out, ec)) {
    throw VideoError("cannot write video '" + params_.path + "': it is a directory");
  }

  // Encoder: ffmpeg when found, else the PNG sequence with a notice saying why.
  const std::string ffmpeg_path = params_.ffmpeg.empty() ? std::string() : FindExecutable(params_.ffmpeg);
  format_ = ffmpeg_path.empty() ? VideoFormat::kPngSequence : VideoFormat::kMp4;

  if (format_ == VideoFormat::kMp4) {
    if (params_.width_px % 2 != 0 || params_.height_px % 2 != 0) {
      throw VideoError("video '" + params_.path + "': H.264 yuv420p needs an even frame size, got " +
                       std::to_string(params_.width_px) + "x" + std::to_string(params_.height_px));
    }
    output_path_ = params_.path;
    temp_path_ = params_.path + ".part";
    // Probe writability by creating the temporary file ffmpeg will overwrite.
    const int fd = ::open(temp_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) {
      throw VideoError("cannot write video '" + params_.path + "': " + Errno(errno));
    }
    ::close(fd);
    try {
      StartFfmpeg(ffmpeg_path);
    } catch (...) {
      if (log_fd_ >= 0) ::close(log_fd_);
      log_fd_ = -1;
      RemovePartialOutput();
      throw;
    }
  } else {
    const std::string stem = out.stem().string();
    output_path_ = (dir / (stem + "_frames")).string();
    temp_path_ = (dir / ("." + stem + "_frames.part")).string();
    fs::remove_all(temp_path_, ec);  // a stale partial sequence of an aborted run
    if (!fs::create_directory(temp_path_, ec)) {
      throw VideoError("cannot write video frames to '" + output_path_ + "': " + ec.message());
    }
    if (params_.ffmpeg.empty()) {
      notice_ = "no video encoder configured; writing PNG frames to '" + output_path_ + "'";
    } else {
      notice_ = "ffmpeg not found ('" + params_.ffmpeg + "' is not an executable" +
                (params_.ffmpeg.find('/') == std::string::npos ? " in PATH" : "") +
                "); writing PNG frames to '" + output_path_ + "' instead of '" + params_.path + "'";
    }
  }

  thread_ = std::thread(&VideoWriter::WriterLoop, this);
}

VideoWriter::~VideoWriter() {
  if (!closed_) Abort();
}

void VideoWriter::StartFfmpeg(const std::string& ffmpeg_path) {
  // ffmpeg's stderr goes to an unlinked temporary file, read back only on failure.
  std::string log_template = (fs::temp_directory_path() / "hexsim-ffmpeg-XXXXXX").string();
  log_fd_ = ::mkostemp(log_template.data(), O_CLOEXEC);
  if (log_fd_ < 0) throw VideoError("video '" + params_.path + "': cannot create ffmpeg log: " + Errno(errno));
  ::unlink(log_template.c_str());

  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    throw VideoError("video '" + params_.path + "': pipe to ffmpeg failed: " + Errno(errno));
  }

  // Raw RGB frames in on stdin; H.264 yuv420p MP4 out, moov atom first for streaming.
  const std::string size = std::to_string(params_.width_px) + "x" + std::to_string(params_.height_px);
  std::vector<std::string> args = {ffmpeg_path, "-hide_banner", "-loglevel", "error", "-y",
                                   "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", size,
                                   "-framerate", FpsText(params_.fps), "-i", "pipe:0", "-an",
                                   "-c:v", "libx264", "-preset", params_.preset,
                                   "-crf", std::to_string(params_.crf), "-pix_fmt", "yuv420p",
                                   "-movflags", "+faststart", "-f", "mp4", temp_path_};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, log_fd_, STDERR_FILENO);

  // Own process group, default SIGPIPE/SIGINT handling, nothing blocked.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  posix_spawnattr_setpgroup(&attr, 0);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGPIPE);
  sigaddset(&defaults, SIGINT);
  posix_spawnattr_setsigdefault(&attr, &defaults);

  const int rc = posix_spawn(&child_pid_, ffmpeg_path.c_str(), &actions, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  ::close(fds[0]);
  if (rc != 0) {
    child_pid_ = -1;
    ::close(fds[1]);
    throw VideoError("video '" + params_.path + "': cannot start '" + ffmpeg_path + "': " + Errno(rc));
  }
  pipe_fd_ = fds[1];
  // A frame is about 1 MB; a pipe that holds one whole frame halves the context
  // switches between this process and ffmpeg (Linux; a refusal only costs speed).
  ::fcntl(pipe_fd_, F_SETPIPE_SZ, 1 << 20);
}

std::vector<uint8_t> VideoWriter::AcquireFrameBuffer() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!free_buffers_.empty()) {
    std::vector<uint8_t> buffer = std::move(free_buffers_.back());
    free_buffers_.pop_back();
    buffer.resize(frame_bytes_);
    return buffer;
  }
  return std::vector<uint8_t>(frame_bytes_);
}

void VideoWriter::Write(std::vector<uint8_t> rgb) {
  HEXSIM_CHECK(rgb.size() == frame_bytes_);
  HEXSIM_CHECK(!closed_);
  std::unique_lock<std::mutex> lock(mutex_);
  queue_changed_.wait(lock, [&] { return failed_ || queue_.size() < static_cast<size_t>(params_.queue_frames); });
  if (failed_) throw VideoError(error_ + EncoderLogTail());
  queue_.push_back(std::move(rgb));
  ++frames_queued_;
  queue_changed_.notify_all();
}

void VideoWriter::WriterLoop() {
  // A write to a pipe whose reader has exited raises SIGPIPE on this thread; block it
  // here and see EPIPE instead, so a dead ffmpeg is an error, not a killed process.
  sigset_t pipe_set;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, nullptr);

  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    queue_changed_.wait(lock, [&] { return finish_ || !queue_.empty(); });
    if (queue_.empty()) break;  // finish_ with nothing left
    std::vector<uint8_t> frame = std::move(queue_.front());
    queue_.pop_front();
    const bool skip = failed_;
    const int index = frames_written_;
    lock.unlock();

    std::string error;
    const bool ok = skip || WriteFrame(frame, index, &error);

    lock.lock();
    if (!skip) {
      if (ok) {
        ++frames_written_;
      } else {
        failed_ = true;
        error_ = error;
      }
    }
    if (free_buffers_.size() < static_cast<size_t>(params_.queue_frames) + 2) {
      free_buffers_.push_back(std::move(frame));
    }
    queue_changed_.notify_all();
  }
}

bool VideoWriter::WriteFrame(const std::vector<uint8_t>& rgb, int index, std::string* error) {
  if (format_ == VideoFormat::kPngSequence) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%06d.png", index);
    return WritePngFile((fs::path(temp_path_) / name).string(), rgb, params_.width_px,
                        params_.height_px, error);
  }
  // Whole frame into ffmpeg's stdin, across partial writes and interrupts.
  size_t at = 0;
  while (at < rgb.size()) {
    const ssize_t n = ::write(pipe_fd_, rgb.data() + at, rgb.size() - at);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      if (err == EPIPE) {
        // Consume the SIGPIPE now pending on this thread (blocked in WriterLoop).
        sigset_t pipe_set;
        sigemptyset(&pipe_set);
        sigaddset(&pipe_set, SIGPIPE);
        const timespec zero{0, 0};
        sigtimedwait(&pipe_set, nullptr, &zero);
        *error = "ffmpeg stopped reading frames for '" + params_.path + "' at frame " +
                 std::to_string(index);
      } else {
        *error = "writing frame " + std::to_string(index) + " to ffmpeg for '" + params_.path +
                 "' failed: " + Errno(err);
      }
      return false;
    }
    at += static_cast<size_t>(n);
  }
  return true;
}

void VideoWriter::StopThread(bool discard_queue) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (discard_queue) queue_.clear();
    finish_ = true;
  }
  queue_changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void VideoWriter::Close() {
  if (closed_) return;
  closed_ = true;
  StopThread(false);

  // Finish the encoder and collect its verdict.
  std::string error = failed_ ? error_ : std::string();
  if (format_ == VideoFormat::kMp4) {
    ::close(pipe_fd_);
    pipe_fd_ = -1;
    int status = 0;
    while (::waitpid(child_pid_, &status, 0) < 0 && errno == EINTR) {
    }
    child_pid_ = -1;
    const bool exited_ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (error.empty() && !exited_ok && frames_written_ > 0) {
      error = WIFEXITED(status)
                  ? "ffmpeg exited with status " + std::to_string(WEXITSTATUS(status)) +
                        " while writing '" + params_.path + "'"
                  : "ffmpeg was killed by signal " + std::to_string(WTERMSIG(status)) +
                        " while writing '" + params_.path + "'";
    }
    if (!error.empty()) error += EncoderLogTail();
  }
  if (error.empty() && frames_written_ == 0) {
    error = "no frames were rendered for video '" + params_.path + "'";
  }
  if (log_fd_ >= 0) {
    ::close(log_fd_);
    log_fd_ = -1;
  }
  if (!error.empty()) {
    RemovePartialOutput();
    throw VideoError(error);
  }

  // Move the finished output to its final name.
  std::error_code ec;
  if (format_ == VideoFormat::kMp4) {
    if (fs::file_size(temp_path_, ec) == 0 || ec) {
      RemovePartialOutput();
      throw VideoError("ffmpeg produced no output for '" + params_.path + "'");
    }
    fs::rename(temp_path_, output_path_, ec);
  } else {
    // Replace an older frame directory of the same name, but only if it holds frames only.
    if (fs::exists(output_path_)) {
      for (const auto& entry : fs::directory_iterator(output_path_, ec)) {
        if (!IsFrameName(entry.path().filename().string())) {
          RemovePartialOutput();
          throw VideoError("cannot replace '" + output_path_ + "': it holds other files than frames");
        }
      }
      fs::remove_all(output_path_, ec);
    }
    fs::rename(temp_path_, output_path_, ec);
  }
  if (ec) {
    RemovePartialOutput();
    throw VideoError("cannot move the finished video to '" + output_path_ + "': " + ec.message());
  }
}

void VideoWriter::Abort() {
  // Stop ffmpeg first so that a writer blocked on the pipe is released.
  if (child_pid_ > 0) ::kill(child_pid_, SIGTERM);
  StopThread(true);
  if (pipe_fd_ >= 0) {
    ::close(pipe_fd_);
    pipe_fd_ = -1;
  }
  if (child_pid_ > 0) {
    int status = 0;
    while (::waitpid(child_pid_, &status, 0) < 0 && errno == EINTR) {
    }
    child_pid_ = -1;
  }
  if (log_fd_ >= 0) {
    ::close(log_fd_);
    log_fd_ = -1;
  }
  RemovePartialOutput();
}

std::string VideoWriter::EncoderLogTail() const {
  if (log_fd_ < 0) return std::string();
  // The last few lines ffmpeg wrote to stderr.
  const off_t size = ::lseek(log_fd_, 0, SEEK_END);
  if (size <= 0) return std::string();
  const off_t start = size > 2000 ? size - 2000 : 0;
  std::string text(static_cast<size_t>(size - start), '\0');
  const ssize_t n = ::pread(log_fd_, text.data(), text.size(), start);
  if (n <= 0) return std::string();
  text.resize(static_cast<size_t>(n));
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  size_t from = text.size();
  for (int lines = 0; lines < 5 && from != std::string::npos && from > 0; ++lines) {
    from = text.rfind('\n', from - 1);
  }
  if (from == std::string::npos) from = 0; else if (text[from] == '\n') ++from;
  return "; ffmpeg said: " + text.substr(from);
}

void VideoWriter::RemovePartialOutput() {
  std::error_code ec;
  if (format_ == VideoFormat::kMp4) {
    fs::remove(temp_path_, ec);
  } else {
    fs::remove_all(temp_path_, ec);
  }
}

}  // namespace hexsim::render
