#include "sim/render/osmesa_context.h"

#include <GL/osmesa.h>

#include <string>

namespace hexsim::render {

namespace {

// OSMesa's maximum buffer size, queried from the library (no context needed).
void MaxSize(int* max_width, int* max_height) {
  *max_width = 0;
  *max_height = 0;
  OSMesaGetIntegerv(OSMESA_MAX_WIDTH, max_width);
  OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, max_height);
}

}  // namespace

OsMesaContext::OsMesaContext(int width_px, int height_px)
    : width_px_(width_px), height_px_(height_px) {
  // Check the size before allocating anything.
  int max_width = 0;
  int max_height = 0;
  MaxSize(&max_width, &max_height);
  const bool too_big = (max_width > 0 && width_px > max_width) ||
                       (max_height > 0 && height_px > max_height);
  if (width_px <= 0 || height_px <= 0 || too_big) {
    throw RenderError("OSMesa: cannot make a " + std::to_string(width_px) + "x" +
                      std::to_string(height_px) + " buffer (OSMesa maximum " +
                      std::to_string(max_width) + "x" + std::to_string(max_height) + ")");
  }

  // RGBA, 24-bit depth, 8-bit stencil, 8-bit accumulation; no shared context.
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
  if (ctx == nullptr) {
    throw RenderError(
        "OSMesa: OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8) failed; is libosmesa6 "
        "installed and working?");
  }
  context_ = ctx;
  buffer_.resize(static_cast<size_t>(width_px) * static_cast<size_t>(height_px) * 4);
  try {
    MakeCurrent();
  } catch (...) {
    OSMesaDestroyContext(ctx);
    context_ = nullptr;
    throw;
  }
}

OsMesaContext::~OsMesaContext() {
  if (context_ != nullptr) {
    auto* ctx = static_cast<OSMesaContext>(context_);
    if (OSMesaGetCurrentContext() == ctx) {
      OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    }
    OSMesaDestroyContext(ctx);
  }
}

void OsMesaContext::MakeCurrent() {
  auto* ctx = static_cast<OSMesaContext>(context_);
  if (OSMesaGetCurrentContext() == ctx) return;
  if (!OSMesaMakeCurrent(ctx, buffer_.data(), GL_UNSIGNED_BYTE, width_px_, height_px_)) {
    throw RenderError("OSMesa: OSMesaMakeCurrent failed for a " + std::to_string(width_px_) +
                      "x" + std::to_string(height_px_) + " RGBA buffer");
  }
}

}  // namespace hexsim::render
