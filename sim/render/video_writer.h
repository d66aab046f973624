// Writes rendered frames to an MP4 (H.264, yuv420p) through an ffmpeg child process,
// or to a numbered PNG sequence when ffmpeg is not available.
#pragma once

#include <sys/types.h>

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "sim/render/render_error.h"

namespace hexsim::render {

/// Parameters of one video file.
struct VideoParams {
  std::string path;            ///< output file, e.g. "RUN_DIR/video.mp4"
  int width_px = 640;          ///< frame width (even for MP4: yuv420p halves chroma)
  int height_px = 480;         ///< frame height (even for MP4)
  double fps = 30.0;           ///< frame rate stored in the file [frames per second]
  /// The encoder: a program name looked up in PATH, or a path containing '/'. Empty
  /// means "do not use ffmpeg" and selects the PNG sequence directly.
  std::string ffmpeg = "ffmpeg";
  int crf = 23;                    ///< x264 constant rate factor (0-51, lower is better)
  std::string preset = "veryfast"; ///< x264 speed preset
  int queue_frames = 8;            ///< frames buffered between the caller and the writer thread
};

/// What the writer produces.
enum class VideoFormat {
  kMp4,          ///< `path` itself, H.264 yuv420p in an MP4 container
  kPngSequence,  ///< directory `<path without extension>_frames/` of frame_000000.png ...
};

/// Accepts RGB frames (top row first, 3 bytes per pixel) and writes them on a separate
/// thread through a bounded queue, so that encoding overlaps simulation.
///
/// Output is written under a temporary name in the target directory (`<path>.part`,
/// or `.<dir>.part/` for PNG frames) and renamed only when Close() succeeds; on any
/// failure, and when the writer is destroyed without Close(), the partial output is
/// removed, so an empty or truncated video is never left behind. ffmpeg runs in its
/// own process group (a terminal Ctrl-C does not cut the video short) and always ends
/// with the writer: it sees end of input on Close() and is terminated on abort.
class VideoWriter {
 public:
  /// Checks the parameters and the output location and starts the writer thread (and
  /// ffmpeg, when found). When ffmpeg is not found the writer falls back to the PNG
  /// sequence and explains why in notice(). Throws VideoError naming the path when the
  /// output location cannot be written (missing directory, not a directory, no
  /// permission), when the size or frame rate is not positive, when MP4 output is
  /// asked for an odd frame size, or when ffmpeg cannot be started.
  explicit VideoWriter(const VideoParams& params);
  /// Aborts an unfinished video (removing its partial output) unless Close() ran.
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// A buffer of the frame size (3 * width * height bytes), recycled from frames
  /// already written when possible.
  std::vector<uint8_t> AcquireFrameBuffer();

  /// Queues one frame; blocks while the queue is full. Precondition (checked, aborts):
  /// `rgb.size() == 3 * width_px * height_px` and Close() has not been called.
  /// Throws VideoError if the writer has already failed (ffmpeg exited, disk full).
  void Write(std::vector<uint8_t> rgb);

  /// Writes every queued frame, finishes the encoder and moves the output to its
  /// final name. Throws VideoError (with ffmpeg's last error lines when it failed) if
  /// any frame could not be written, the encoder failed, or no frame was written at
  /// all; the partial output is removed in that case. Calling it twice is a no-op.
  void Close();

  /// The format actually written (MP4, or PNG after a fallback).
  VideoFormat format() const { return format_; }
  /// The final output: the MP4 file, or the directory of PNG frames.
  const std::string& output_path() const { return output_path_; }
  /// Why the writer chose the PNG fallback (names the ffmpeg it looked for and the
  /// output directory), or empty when it writes the requested MP4.
  const std::string& notice() const { return notice_; }
  /// Number of frames accepted by Write().
  int frames_queued() const { return frames_queued_; }

 private:
  void StartFfmpeg(const std::string& ffmpeg_path);
  void WriterLoop();
  bool WriteFrame(const std::vector<uint8_t>& rgb, int index, std::string* error);
  void StopThread(bool discard_queue);
  void Abort();
  std::string EncoderLogTail() const;
  void RemovePartialOutput();

  VideoParams params_;
  VideoFormat format_ = VideoFormat::kMp4;
  std::string output_path_;
  std::string temp_path_;
  std::string notice_;
  size_t frame_bytes_ = 0;
  int frames_queued_ = 0;
  bool closed_ = false;

  // ffmpeg child: pid, write end of its stdin pipe, unlinked temp file holding its stderr.
  pid_t child_pid_ = -1;
  int pipe_fd_ = -1;
  int log_fd_ = -1;

  // Queue shared with the writer thread.
  std::mutex mutex_;
  std::condition_variable queue_changed_;
  std::deque<std::vector<uint8_t>> queue_;
  std::vector<std::vector<uint8_t>> free_buffers_;
  bool finish_ = false;
  bool failed_ = false;
  std::string error_;
  int frames_written_ = 0;
  std::thread thread_;
};

}  // namespace hexsim::render
