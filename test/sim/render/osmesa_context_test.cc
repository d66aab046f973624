#include "sim/render/osmesa_context.h"

#include <GL/osmesa.h>
#include <gtest/gtest.h>

#include <string>

namespace hexsim::render {
namespace {

TEST(OsMesaContextTest, CreatesAndMakesCurrent) {
  OsMesaContext a(64, 48);
  EXPECT_EQ(a.width_px(), 64);
  OsMesaContext b(32, 32);  // creating b makes it current on this thread
  EXPECT_NE(OSMesaGetCurrentContext(), nullptr);
  a.MakeCurrent();
  GLint width = 0;
  OSMesaGetIntegerv(OSMESA_WIDTH, &width);
  EXPECT_EQ(width, 64);
}

TEST(OsMesaContextTest, ImpossibleSizesGiveAClearMessage) {
  for (const auto& [w, h] : {std::pair{0, 10}, std::pair{10, -1}, std::pair{1 << 20, 1}}) {
    try {
      OsMesaContext c(w, h);
      FAIL() << "no error for " << w << "x" << h;
    } catch (const RenderError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("OSMesa"), std::string::npos) << what;
      EXPECT_NE(what.find(std::to_string(w) + "x" + std::to_string(h)), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace hexsim::render
