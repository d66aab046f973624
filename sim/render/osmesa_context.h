// An OSMesa (software OpenGL) context for rendering without a display.
#pragma once

#include <cstdint>
#include <vector>

#include "sim/render/render_error.h"

namespace hexsim::render {

/// Owns one OSMesa RGBA context (24-bit depth, 8-bit stencil, 8-bit accumulation) and
/// the client colour buffer it draws into. MuJoCo's renderer finds the GL functions
/// through OSMesaGetProcAddress once this context is current. Not copyable or movable;
/// the context is destroyed with the object.
class OsMesaContext {
 public:
  /// Creates the context and makes it current on a `width_px` x `height_px` buffer.
  /// Throws RenderError with OSMesa's limits in the message when the size is not
  /// positive or above the implementation's maximum, or when OSMesa cannot create or
  /// bind the context.
  OsMesaContext(int width_px, int height_px);
  ~OsMesaContext();
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

  /// Makes this context current on the calling thread (each thread that renders must
  /// call this before its GL calls); throws RenderError if OSMesa refuses.
  void MakeCurrent();

  /// Width of the client buffer in pixels.
  int width_px() const { return width_px_; }
  /// Height of the client buffer in pixels.
  int height_px() const { return height_px_; }

 private:
  void* context_ = nullptr;  // OSMesaContext, kept opaque so the GL headers stay private
  std::vector<uint8_t> buffer_;
  int width_px_ = 0;
  int height_px_ = 0;
};

}  // namespace hexsim::render
