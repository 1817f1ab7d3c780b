// Tests for harness/src/alignment_reference.cpp on hand-built scans whose
// geometry is known: a box room (every direction held), a corridor (the
// axis along it free), a mount turned by 90° (the free axis follows the
// body), the thinning to one return per cube, and returns that are not
// hard targets.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "gauntlet/harness/alignment_reference.h"

namespace gauntlet::harness {
namespace {

using sensors::LabeledScan;
using sensors::PointTruth;
using sensors::ReturnLabel;

// A hard return at p (sensor frame) on a surface of normal n: the measured
// point is off its true range by `noise` along the ray.
void AddReturn(LabeledScan& scan, const Eigen::Vector3d& p, const Eigen::Vector3d& n, double noise = 0.0,
               ReturnLabel label = ReturnLabel::kHardTarget) {
  const Eigen::Vector3d measured = p + noise * p.normalized();
  LidarPoint point;
  point.x = static_cast<float>(measured.x());
  point.y = static_cast<float>(measured.y());
  point.z = static_cast<float>(measured.z());
  scan.scan.points.push_back(point);
  scan.labels.push_back(label);
  PointTruth truth;
  truth.range_m = static_cast<float>(p.norm());
  const Eigen::Vector3d facing = n.dot(p) > 0.0 ? -n : n;
  for (int a = 0; a < 3; ++a) truth.normal_S[a] = static_cast<float>(facing[a]);
  scan.truth.push_back(truth);
}

// The faces of the box [lo, hi] about the sensor, sampled every `step` m.
LabeledScan Box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double step, bool end_walls = true) {
  LabeledScan scan;
  for (int axis = 0; axis < 3; ++axis) {
    if (axis == 0 && !end_walls) continue;
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (const double face : {lo[axis], hi[axis]}) {
      for (double a = lo[u] + step / 2; a < hi[u]; a += step) {
        for (double b = lo[v] + step / 2; b < hi[v]; b += step) {
          Eigen::Vector3d p;
          p[axis] = face;
          p[u] = a;
          p[v] = b;
          AddReturn(scan, p, Eigen::Vector3d::Unit(axis));
        }
      }
    }
  }
  return scan;
}

bool NoneWeak(const ReferenceAlignment& r) {
  for (const bool w : r.weak) {
    if (w) return false;
  }
  return true;
}

// A 10 × 6 × 3 m room: every direction is held (its condition number, with
// L the median range, is ~10, far below 1000), nothing is weak.
TEST(AlignmentReferenceTest, ABoxRoomHoldsEveryDirection) {
  const ReferenceAlignment r =
      ComputeReferenceAlignment(Box({-5, -3, -1.5}, {5, 3, 1.5}, 0.25), Eigen::Matrix3d::Identity());
  EXPECT_GT(r.points, 100);
  EXPECT_GT(r.moment_scale_m, 1.5);
  EXPECT_LT(r.risk.condition_number, 100.0);
  EXPECT_TRUE(NoneWeak(r));
}

// Walls, floor and ceiling of a corridor along x, without end walls: no
// normal has an x component, so translation along x is a null direction of
// C and the only weak axis.
TEST(AlignmentReferenceTest, ACorridorLeavesItsAxisFree) {
  const ReferenceAlignment r =
      ComputeReferenceAlignment(Box({-40, -1.2, -0.5}, {40, 1.2, 2.5}, 0.25, false), Eigen::Matrix3d::Identity());
  EXPECT_TRUE(std::isinf(r.risk.condition_number) || r.risk.condition_number > 1e6);
  EXPECT_EQ(r.risk.WeakestAxis(), Axis::kX);
  for (int a = 0; a < 6; ++a) EXPECT_EQ(r.weak[static_cast<std::size_t>(a)], a == 0) << kAxisNames[a];
}

// The same corridor seen by a sensor yawed by 90° on its mount: in the
// sensor frame the corridor runs along y, in the body frame along x again.
TEST(AlignmentReferenceTest, TheWeakAxisIsInBodyAxes) {
  const Eigen::Matrix3d R_BS = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const LabeledScan along_x = Box({-40, -1.2, -0.5}, {40, 1.2, 2.5}, 0.25, false);
  LabeledScan along_y;  // the same returns in the sensor frame: p_S = R_BSᵀ p_B
  for (std::size_t i = 0; i < along_x.scan.points.size(); ++i) {
    const LidarPoint& p = along_x.scan.points[i];
    const float* n = along_x.truth[i].normal_S;
    AddReturn(along_y, R_BS.transpose() * Eigen::Vector3d(p.x, p.y, p.z),
              R_BS.transpose() * Eigen::Vector3d(n[0], n[1], n[2]));
  }
  const ReferenceAlignment r = ComputeReferenceAlignment(along_y, R_BS);
  EXPECT_EQ(r.risk.WeakestAxis(), Axis::kX);
  EXPECT_TRUE(r.weak[0]);
  EXPECT_FALSE(r.weak[1]);
  const ReferenceAlignment unturned = ComputeReferenceAlignment(along_y, Eigen::Matrix3d::Identity());
  EXPECT_EQ(unturned.risk.WeakestAxis(), Axis::kY);
}

// One return per 0.5 m cube, whatever the density: sampling the room's
// faces every 5 cm or every 2.5 cm (both reach every cube the faces cross)
// keeps the same number of returns, a small fraction of those given, and
// the same weak set. The room is off the cube grid, so no face lies on a
// cube boundary where float round-off would pick the side.
TEST(AlignmentReferenceTest, ReturnsAreThinnedToOnePerCube) {
  const Eigen::Vector3d lo(-5.1, -3.1, -1.4), hi(4.9, 2.9, 1.6);
  const LabeledScan fine = Box(lo, hi, 0.05), finer = Box(lo, hi, 0.025);
  const ReferenceAlignment a = ComputeReferenceAlignment(fine, Eigen::Matrix3d::Identity());
  const ReferenceAlignment b = ComputeReferenceAlignment(finer, Eigen::Matrix3d::Identity());
  EXPECT_EQ(a.points, b.points);
  EXPECT_LT(a.points, static_cast<int>(fine.scan.points.size()) / 50);
  EXPECT_EQ(a.weak, b.weak);
}

// The truth, not the measurement: range noise on the measured points does
// not change C; medium and cover returns are left out.
TEST(AlignmentReferenceTest, UsesTheTruthOfHardReturnsOnly) {
  const LabeledScan clean = Box({-40.1, -1.2, -0.45}, {39.9, 1.2, 2.55}, 0.25, false);
  LabeledScan noisy;
  for (std::size_t i = 0; i < clean.scan.points.size(); ++i) {
    const LidarPoint& p = clean.scan.points[i];
    const float* n = clean.truth[i].normal_S;
    AddReturn(noisy, Eigen::Vector3d(p.x, p.y, p.z), Eigen::Vector3d(n[0], n[1], n[2]),
              i % 2 == 0 ? 0.03 : -0.03);
  }
  // A cloud of smoke returns with normals across x, which would hold x if
  // they counted.
  for (int k = 1; k <= 50; ++k) AddReturn(noisy, Eigen::Vector3d(0.1 * k, 0.2, 0.1), Eigen::Vector3d::UnitX(), 0.0,
                                          ReturnLabel::kMedium);
  const ReferenceAlignment a = ComputeReferenceAlignment(clean, Eigen::Matrix3d::Identity());
  const ReferenceAlignment b = ComputeReferenceAlignment(noisy, Eigen::Matrix3d::Identity());
  EXPECT_EQ(a.points, b.points);
  EXPECT_LT((a.risk.information - b.risk.information).norm(), 1e-4 * a.risk.information.norm());
  EXPECT_TRUE(b.weak[0]);
}

// The row written per scan: six flags, six eigenvalues, the condition
// number, the weakest axis and the count, under their column names.
TEST(AlignmentReferenceTest, RowMatchesColumns) {
  const ReferenceAlignment r =
      ComputeReferenceAlignment(Box({-40, -1.2, -0.5}, {40, 1.2, 2.5}, 0.5, false), Eigen::Matrix3d::Identity());
  const std::vector<std::string> columns = ReferenceAlignmentColumns();
  const std::vector<double> values = ReferenceAlignmentValues(r);
  ASSERT_EQ(columns.size(), values.size());
  EXPECT_EQ(columns.front(), "weak_x");
  EXPECT_EQ(values.front(), 1.0);
  EXPECT_EQ(columns.back(), "points");
  EXPECT_EQ(values.back(), r.points);
}

// An empty scan: nothing to analyse, nothing weak.
TEST(AlignmentReferenceTest, AnEmptyScanHasNothingWeak) {
  const ReferenceAlignment r = ComputeReferenceAlignment(LabeledScan{}, Eigen::Matrix3d::Identity());
  EXPECT_EQ(r.points, 0);
  EXPECT_TRUE(NoneWeak(r));
}

}  // namespace
}  // namespace gauntlet::harness
