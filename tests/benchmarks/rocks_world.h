// Benchmark helper: the mesh world of the LiDAR benchmarks (no bundled
// world holds a mesh).
#pragma once

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

namespace gauntlet {

// A mesh world for the mesh figures (no bundled world holds a mesh): the
// 10 × 6 × 3 m room of calibration_box with 12 concave "rocks" around the
// sensor, each a UV sphere of 48 × 24 vertices with its radius modulated
// (0.6-1.4 m), 2,208 triangles each (decorative: contype 0, as DESIGN asks
// of concave meshes). Its body `base` (a free box, the sensor's own body,
// left out of the scene) stands 0.15 m up, as the ugv's base does.
inline std::string RocksMjcf() {
  std::ostringstream xml;
  xml << "<mujoco model=\"rocks\"><compiler autolimits=\"true\"/><asset>\n";
  constexpr int kRocks = 12, kAround = 48, kUp = 24;
  for (int r = 0; r < kRocks; ++r) {
    xml << "<mesh name=\"rock" << r << "\" vertex=\"";
    for (int i = 0; i <= kUp; ++i) {
      const double theta = std::numbers::pi * i / kUp;
      for (int j = 0; j < kAround; ++j) {
        const double phi = 2 * std::numbers::pi * j / kAround;
        const double radius = 0.4 * (1.0 + 0.4 * std::sin(3 * phi + r) * std::sin(2 * theta));
        xml << radius * std::sin(theta) * std::cos(phi) << " " << radius * std::sin(theta) * std::sin(phi) << " "
            << radius * std::cos(theta) << " ";
      }
    }
    xml << "\" face=\"";
    for (int i = 0; i < kUp; ++i) {
      for (int j = 0; j < kAround; ++j) {
        const int a = i * kAround + j, b = i * kAround + (j + 1) % kAround;
        const int c = a + kAround, d = b + kAround;
        if (i > 0) xml << a << " " << c << " " << b << " ";
        if (i < kUp - 1) xml << b << " " << c << " " << d << " ";
      }
    }
    xml << "\"/>\n";
  }
  xml << "</asset><worldbody>\n"
      << "<geom type=\"box\" pos=\"0 0 -0.1\" size=\"5.2 3.2 0.1\"/>"
      << "<geom type=\"box\" pos=\"0 0 3.1\" size=\"5.2 3.2 0.1\"/>"
      << "<geom type=\"box\" pos=\"5.1 0 1.5\" size=\"0.1 3.2 1.7\"/>"
      << "<geom type=\"box\" pos=\"-5.1 0 1.5\" size=\"0.1 3.2 1.7\"/>"
      << "<geom type=\"box\" pos=\"0 3.1 1.5\" size=\"5.2 0.1 1.7\"/>"
      << "<geom type=\"box\" pos=\"0 -3.1 1.5\" size=\"5.2 0.1 1.7\"/>\n";
  for (int r = 0; r < kRocks; ++r) {
    const double a = 2 * std::numbers::pi * r / kRocks;
    xml << "<geom type=\"mesh\" mesh=\"rock" << r << "\" contype=\"0\" conaffinity=\"0\" pos=\""
        << 2.2 * std::cos(a) * 1.6 << " " << 2.2 * std::sin(a) << " " << 0.3 + 0.2 * (r % 3) << "\"/>\n";
  }
  xml << "<body name=\"base\" pos=\"0 0 0.15\"><freejoint/><geom type=\"box\" size=\"0.1 0.1 0.05\"/></body>"
      << "</worldbody></mujoco>\n";
  return xml.str();
}

}  // namespace gauntlet
