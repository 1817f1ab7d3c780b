// Tests for reports/src/pcd.cpp: binary PCD of LiDAR scans with labels.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gauntlet/core/error.h"
#include "gauntlet/reports/pcd.h"

namespace gauntlet::reports {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("gauntlet_pcd_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

LidarScan Sample() {
  LidarScan scan;
  scan.points.push_back({1.5f, -2.25f, 0.125f, 37.0f, 0.0125f, 63, 0});
  scan.points.push_back({-0.5f, 0.75f, 3.0f, 255.0f, 0.099f, 0, 1});
  scan.points.push_back({1e-3f, 1e3f, -7.0f, 0.0f, 0.0f, 65535, 0});
  return scan;
}

// The header PCL expects, the points and labels back bit for bit, and the
// same bytes for the same input.
TEST(PcdTest, RoundTripIsExactAndTheHeaderIsPcl07) {
  const fs::path dir = TempDir("round_trip");
  const LidarScan scan = Sample();
  const std::vector<std::uint8_t> labels = {0, 1, 2};
  WritePcd(dir / "a.pcd", scan, labels);
  WritePcd(dir / "b.pcd", scan, labels);
  const std::string bytes = Slurp(dir / "a.pcd");
  EXPECT_EQ(bytes, Slurp(dir / "b.pcd"));
  const std::string header =
      "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
      "FIELDS x y z intensity t ring return label\nSIZE 4 4 4 4 4 2 1 1\nTYPE F F F F F U U U\n"
      "COUNT 1 1 1 1 1 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA binary\n";
  ASSERT_EQ(bytes.substr(0, header.size()), header);
  EXPECT_EQ(bytes.size(), header.size() + 3 * 24);  // 5 floats + uint16 + 2 uint8 per point
  const PcdScan back = ReadPcd(dir / "a.pcd");
  ASSERT_EQ(back.scan.points.size(), 3u);
  EXPECT_EQ(back.labels, labels);
  for (std::size_t i = 0; i < 3; ++i) {
    const LidarPoint &a = back.scan.points[i], &b = scan.points[i];
    EXPECT_EQ(a.x, b.x) << i;
    EXPECT_EQ(a.y, b.y) << i;
    EXPECT_EQ(a.z, b.z) << i;
    EXPECT_EQ(a.intensity, b.intensity) << i;
    EXPECT_EQ(a.t, b.t) << i;
    EXPECT_EQ(a.ring, b.ring) << i;
    EXPECT_EQ(a.return_index, b.return_index) << i;
  }
  EXPECT_FALSE(fs::exists(dir / "a.pcd.tmp"));
}

// A PCD of other tools: x y z and a field Gauntlet does not know (rgb), skipped.
TEST(PcdTest, ReadsOtherBinaryLayouts) {
  const fs::path dir = TempDir("other");
  std::ofstream out(dir / "x.pcd", std::ios::binary);
  out << "VERSION .7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 1\nHEIGHT 1\n"
         "POINTS 1\nDATA binary\n";
  const float xyz[3] = {1.0f, 2.0f, 3.0f};
  const std::uint32_t rgb = 0xffffff;
  out.write(reinterpret_cast<const char*>(xyz), sizeof xyz);
  out.write(reinterpret_cast<const char*>(&rgb), sizeof rgb);
  out.close();
  const PcdScan scan = ReadPcd(dir / "x.pcd");
  ASSERT_EQ(scan.scan.points.size(), 1u);
  EXPECT_EQ(scan.scan.points[0].z, 3.0f);
  EXPECT_EQ(scan.scan.points[0].intensity, 0.0f);
  EXPECT_EQ(scan.labels[0], 0);
}

TEST(PcdTest, TruncatedAndAsciiFilesAreRejectedWithTheRule) {
  const fs::path dir = TempDir("bad");
  WritePcd(dir / "t.pcd", Sample(), {0, 0, 0});
  const std::string bytes = Slurp(dir / "t.pcd");
  std::ofstream(dir / "cut.pcd", std::ios::binary) << bytes.substr(0, bytes.size() - 10);
  try {
    ReadPcd(dir / "cut.pcd");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cut.pcd: POINTS = 3: the data hold 62 bytes, 3 points of 24 bytes need 72"),
              std::string::npos)
        << e.what();
  }
  std::ofstream(dir / "ascii.pcd") << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\nDATA ascii\n1 2 3\n";
  try {
    ReadPcd(dir / "ascii.pcd");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("DATA = ascii: only binary PCD is read"), std::string::npos) << e.what();
  }
  EXPECT_THROW(WritePcd(dir / "n.pcd", Sample(), {0}), RunError);
  // POINTS must be a whole number the file can hold: no wrap, no huge allocation.
  for (const char* points : {"-1", "100000000000", "3x"}) {
    std::ofstream(dir / "p.pcd") << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS " << points
                                 << "\nDATA binary\n";
    EXPECT_THROW(ReadPcd(dir / "p.pcd"), InputError) << points;
  }
}

// A header that disagrees with the data, or with itself, is refused naming
// the field: nothing is cut short, dropped or read as another type.
TEST(PcdTest, HeadersThatDisagreeAreRejected) {
  const fs::path dir = TempDir("header");
  WritePcd(dir / "t.pcd", Sample(), {0, 0, 0});
  const std::string bytes = Slurp(dir / "t.pcd");
  const auto error_of = [&](const std::string& from, const std::string& to, const std::string& tail = "") {
    std::string text = bytes;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    std::ofstream(dir / "e.pcd", std::ios::binary) << text << tail;
    try {
      ReadPcd(dir / "e.pcd");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_THAT(error_of("VERSION 0.7", "VERSION 9.9"), ::testing::HasSubstr("VERSION = 9.9: must be 0.7"));
  EXPECT_THAT(error_of("POINTS 3", "POINTS 2"), ::testing::HasSubstr("POINTS = 2: the data hold 72 bytes"));
  EXPECT_THAT(error_of("VERSION 0.7", "VERSION 0.7", "x"), ::testing::HasSubstr("POINTS = 3: the data hold 73 bytes"));
  EXPECT_THAT(error_of("WIDTH 3", "WIDTH 5"), ::testing::HasSubstr("WIDTH = 5: an unorganised scan is WIDTH = POINTS"));
  EXPECT_THAT(error_of("TYPE F F F F F U U U", "TYPE F F F F F U U I"),
              ::testing::HasSubstr("FIELDS = label: must have SIZE 1 and TYPE U, not SIZE 1 TYPE I"));
  // A coordinate that is not finite.
  std::string nan = bytes;
  const float q = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(nan.data() + nan.size() - 24, &q, sizeof q);
  std::ofstream(dir / "nan.pcd", std::ios::binary) << nan;
  try {
    ReadPcd(dir / "nan.pcd");
    ADD_FAILURE() << "a NaN coordinate was read";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("point 2 = "));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("must be finite"));
  }
}

}  // namespace
}  // namespace gauntlet::reports
