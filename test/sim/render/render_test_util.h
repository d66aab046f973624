// Shared fixtures of the renderer tests: a small inline room with a hexacopter-like
// vehicle (same names as the shipped models: rotorN sites, propN geoms, mocapN and
// top cameras), and image helpers.
#pragma once

#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "bridge/wire/constants.h"

namespace hexsim::render::test {

// Loads MJCF text through a MuJoCo virtual file system; throws with MuJoCo's message.
inline mjModel* LoadXmlString(const std::string& xml) {
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  mj_makeEmptyFileVFS(&vfs, "inline.xml", static_cast<int>(xml.size()));
  const int index = mj_findFileVFS(&vfs, "inline.xml");
  std::memcpy(vfs.filedata[index], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* model = mj_loadXML("inline.xml", &vfs, error, sizeof(error));
  mj_deleteVFS(&vfs);
  if (model == nullptr) throw std::runtime_error(std::string("inline MJCF: ") + error);
  return model;
}

// A room (floor, light, cameras mocap1 on the south wall looking north and top) with a
// free-flying vehicle: a body, six arms, six two-blade propellers at rotor sites, 0.3 m
// from the centre at 0, 60, ..., 300 degrees clockwise from forward (seen from above).
inline std::string InlineRoomXml(bool with_vehicle = true) {
  std::string xml = R"(
<mujoco model="inline_room">
  <visual><global offwidth="1280" offheight="720"/></visual>
  <worldbody>
    <light pos="0 0 4" dir="0 0 -1" directional="false" diffuse="0.8 0.8 0.8"/>
    <light pos="-3 0 3" dir="1 0 -0.5" diffuse="0.4 0.4 0.4"/>
    <geom name="floor" type="plane" size="5 5 0.1" rgba="0.55 0.55 0.55 1"/>
    <camera name="mocap1" pos="-4 0 2.2" xyaxes="0 -1 0 0.3 0 1"/>
    <camera name="top" pos="0 0 6" xyaxes="0 -1 0 1 0 0"/>
)";
  if (with_vehicle) {
    xml += R"(
    <body name="hexakopter" pos="0 0 1">
      <freejoint/>
      <geom name="core" type="box" size="0.09 0.09 0.03" rgba="0.15 0.15 0.15 1" mass="1.2"/>
      <geom name="battery" type="box" pos="-0.03 0 -0.06" size="0.07 0.03 0.02" rgba="0.1 0.3 0.9 1" mass="0.4"/>
)";
    for (int i = 0; i < 6; ++i) {
      const double a = i * kPi / 3.0;
      const double x = 0.3 * std::cos(a), y = -0.3 * std::sin(a);
      char text[800];
      std::snprintf(text, sizeof(text),
                    "      <geom name=\"arm%d\" type=\"capsule\" fromto=\"0 0 0 %.4f %.4f 0\" size=\"0.01\" "
                    "rgba=\"0.8 0.8 0.8 1\" mass=\"0.05\"/>\n"
                    "      <site name=\"rotor%d\" pos=\"%.4f %.4f 0.03\"/>\n"
                    "      <geom name=\"prop%d\" type=\"box\" pos=\"%.4f %.4f 0.03\" size=\"0.12 0.015 0.003\" "
                    "rgba=\"%s\" mass=\"0.01\" contype=\"0\" conaffinity=\"0\"/>\n",
                    i + 1, x, y, i + 1, x, y, i + 1, x, y, i == 0 ? "1 0.4 0 1" : "0.9 0.9 0.1 1");
      xml += text;
    }
    xml += "    </body>\n";
  }
  xml += "  </worldbody>\n</mujoco>\n";
  return xml;
}

// Pixels where two RGB frames differ by more than `threshold` in any channel.
inline std::vector<bool> DiffMask(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b,
                                  int threshold = 24) {
  std::vector<bool> mask(a.size() / 3, false);
  for (size_t p = 0; p < mask.size(); ++p) {
    for (int c = 0; c < 3; ++c) {
      if (std::abs(int(a[3 * p + c]) - int(b[3 * p + c])) > threshold) mask[p] = true;
    }
  }
  return mask;
}

inline int CountTrue(const std::vector<bool>& mask) {
  int n = 0;
  for (bool m : mask) n += m ? 1 : 0;
  return n;
}

// Centroid (column, row; row 0 at the top) of a mask; (-1, -1) when empty.
struct Centroid {
  double x = -1.0;
  double y = -1.0;
};
inline Centroid MaskCentroid(const std::vector<bool>& mask, int width) {
  double sx = 0.0, sy = 0.0;
  int n = 0;
  for (size_t p = 0; p < mask.size(); ++p) {
    if (!mask[p]) continue;
    sx += static_cast<double>(p % static_cast<size_t>(width));
    sy += static_cast<double>(p / static_cast<size_t>(width));
    ++n;
  }
  if (n == 0) return {};
  return {sx / n, sy / n};
}

}  // namespace hexsim::render::test
