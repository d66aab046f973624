// Error types of the off-screen renderer and the video writer.
#pragma once

#include <stdexcept>

namespace hexsim::render {

/// Rendering could not be set up or carried out (no OSMesa context, frame larger than
/// the model's offscreen buffer, unknown camera, bad run log); the message says which.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A video could not be written (unwritable output path, encoder failure); the message
/// names the path and, for an encoder failure, the encoder's own last error lines.
class VideoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace hexsim::render
