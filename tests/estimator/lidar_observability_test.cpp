// Tests for estimator/lidar/src/lidar_observability.cpp
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <numbers>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "gauntlet/core/axes.h"
#include "gauntlet/core/error.h"
#include "gauntlet/core/frames.h"
#include "gauntlet/estimator/lidar_observability.h"

namespace gauntlet::estimator {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr double kDegToRad = std::numbers::pi / 180.0;

// Round-off of a 3×3 or 6×6 symmetric eigen-solve on O(1) data is ~1e-15;
// 1e-12 leaves three orders of margin.
constexpr double kEigenTol = 1e-12;

// ------------------------------------------------------------ scene helpers

// An infinite plane n · x = d in the scene frame C (n unit).
struct Plane {
  Eigen::Vector3d n;
  double d = 0.0;
};

// A return of the synthetic LiDAR: the hit point and the surface normal, in C.
struct Return {
  Eigen::Vector3d p_CP_C;
  Eigen::Vector3d n_C;
};

// An idealised full-sphere LiDAR at p_CS_C with axes along C: `rays` directions
// on a Fibonacci lattice (irrational spacing, so no two returns tie exactly in
// an observability entry), each returning the nearest plane within range.
std::vector<Return> CastScan(const std::vector<Plane>& planes, const Eigen::Vector3d& p_CS_C,
                             int rays, double max_range_m) {
  std::vector<Return> out;
  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < rays; ++k) {
    const double z = 1.0 - (k + 0.5) * 2.0 / rays;
    const double r = std::sqrt(1.0 - z * z);
    const Eigen::Vector3d u(r * std::cos(golden_angle * k), r * std::sin(golden_angle * k), z);
    double best = max_range_m;
    const Plane* hit = nullptr;
    for (const Plane& plane : planes) {
      const double along = plane.n.dot(u);
      if (std::abs(along) < 1e-12) continue;  // ray parallel to the plane
      const double t = (plane.d - plane.n.dot(p_CS_C)) / along;
      if (t > 1e-9 && t < best) {
        best = t;
        hit = &plane;
      }
    }
    if (hit != nullptr) out.push_back({p_CS_C + best * u, hit->n});
  }
  return out;
}

// Two parallel walls 2 m apart (y = ±1), floor z = 0 and ceiling z = 2.5: a
// corridor along x of C, open at both ends beyond the LiDAR's range.
std::vector<Plane> Corridor() {
  return {{Eigen::Vector3d::UnitY(), 1.0}, {Eigen::Vector3d::UnitY(), -1.0},
          {Eigen::Vector3d::UnitZ(), 0.0}, {Eigen::Vector3d::UnitZ(), 2.5}};
}
// Sensor off the corridor's centre line, at a UGV's height.
const Eigen::Vector3d kCorridorSensor_C(0.0, 0.1, 0.7);

// A closed 6 m × 5 m × 3 m room (a small office).
std::vector<Plane> BoxRoom(double length_m = 6.0, double width_m = 5.0) {
  return {{Eigen::Vector3d::UnitX(), length_m / 2}, {Eigen::Vector3d::UnitX(), -length_m / 2},
          {Eigen::Vector3d::UnitY(), width_m / 2},  {Eigen::Vector3d::UnitY(), -width_m / 2},
          {Eigen::Vector3d::UnitZ(), 0.0},          {Eigen::Vector3d::UnitZ(), 3.0}};
}
// Off-centre, so no symmetry of the room makes the votes tie.
const Eigen::Vector3d kRoomSensor_C(0.31, -0.23, 1.2);

constexpr int kRays = 4000;
constexpr double kMaxRange_m = 40.0;

// Where a scene is placed in the world, and the body in the scene: the body
// is aligned with C, its sensor at p_BS_B.
struct Placement {
  Pose X_WC = Pose::Identity();
  Eigen::Vector3d p_BS_B = Eigen::Vector3d(0.2, 0.0, 0.3);  // m

  Pose X_WB(const Eigen::Vector3d& p_CS_C) const {
    return X_WC * MakePose(Eigen::Matrix3d::Identity(), p_CS_C - p_BS_B);
  }
};

Placement Placed(double yaw_deg, const Eigen::Vector3d& offset_W) {
  Placement placement;
  placement.X_WC = MakePose(RotZ(yaw_deg * kDegToRad), offset_W);
  return placement;
}

// The scan as the estimator would see it: world points and normals after the
// initial guess, turned into sensor-relative body-frame correspondences.
std::vector<PlaneCorrespondence> SensorRelative(const std::vector<Return>& scan,
                                                const Placement& placement,
                                                const Eigen::Vector3d& p_CS_C) {
  const Pose X_WB = placement.X_WB(p_CS_C);
  std::vector<PlaneCorrespondence> out;
  for (const Return& r : scan) {
    const Eigen::Vector3d p_WP_W = placement.X_WC * r.p_CP_C;
    const Eigen::Vector3d n_W = placement.X_WC.linear() * r.n_C;
    out.push_back(MakePlaneCorrespondence(X_WB, placement.p_BS_B, p_WP_W, n_W, 1.0));
  }
  return out;
}

// The same scan with moments about the world origin in world axes: the rule
// DESIGN §4 forbids, kept here only to show why.
std::vector<PlaneCorrespondence> WorldOrigin(const std::vector<Return>& scan,
                                             const Placement& placement) {
  std::vector<PlaneCorrespondence> out;
  for (const Return& r : scan) {
    out.push_back({placement.X_WC * r.p_CP_C, placement.X_WC.linear() * r.n_C, 1.0});
  }
  return out;
}

// Angle between two directions, ignoring sign, degrees.
double AxisAngleDeg(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const double c = std::abs(a.dot(b)) / (a.norm() * b.norm());
  return std::acos(std::min(1.0, c)) / kDegToRad;
}

Vector6d Unit6(Axis axis) { return Vector6d::Unit(Index(axis)); }

std::array<bool, 6> Weak(std::initializer_list<Axis> axes) {
  std::array<bool, 6> out{};
  for (Axis a : axes) out[static_cast<std::size_t>(Index(a))] = true;
  return out;
}

std::string Describe(const Vector6d& gamma) {
  std::string out;
  for (int i = 0; i < 6; ++i) {
    out += std::string(kAxisNames[static_cast<std::size_t>(i)]) + "=" +
           std::to_string(gamma(i)) + " ";
  }
  return out;
}

// ------------------------------------------------------------ (1) PCA weights

TEST(PcaWeightsTest, PointsOnALineAreALine) {
  // Eleven points along a tilted direction, 1 km from the origin.
  const Eigen::Vector3d dir = Eigen::Vector3d(1.0, 2.0, -0.5).normalized();
  const Eigen::Vector3d base(1000.0, -400.0, 20.0);
  std::vector<Eigen::Vector3d> points;
  for (int k = -5; k <= 5; ++k) points.push_back(base + 0.1 * k * dir);

  const FeatureWeights w = PcaWeights(points);
  ASSERT_TRUE(w.ok()) << ToString(w.status);
  // σ2 = σ3 = 0 exactly in exact arithmetic; the 1 km offset leaves
  // coordinates with ~1e-13 m round-off, σ ~ 1e-26 m² against σ1 ~ 0.1 m².
  EXPECT_NEAR(w.w_line, 1.0, 1e-9);
  EXPECT_NEAR(w.w_plane, 0.0, 1e-9);
  EXPECT_NEAR(w.w_point, 0.0, 1e-9);
  EXPECT_NEAR(w.planarity, 0.0, 1e-9);
  EXPECT_LT(AxisAngleDeg(w.line_direction, dir), 1e-6);
  EXPECT_NEAR((w.centroid - base).norm(), 0.0, 1e-9);
}

TEST(PcaWeightsTest, PointsOnAPlaneAreAPlane) {
  // A square 7 × 7 grid (equal spread in both in-plane directions, so
  // σ1 = σ2) on a tilted plane 1 km out.
  const Eigen::Matrix3d R = FromRollPitchYaw(0.3, -0.2, 1.1);
  const Eigen::Vector3d base(-800.0, 600.0, 5.0);
  std::vector<Eigen::Vector3d> points;
  for (int i = -3; i <= 3; ++i) {
    for (int j = -3; j <= 3; ++j) points.push_back(base + R * Eigen::Vector3d(0.2 * i, 0.2 * j, 0));
  }
  const FeatureWeights w = PcaWeights(points);
  ASSERT_TRUE(w.ok());
  // σ1 = σ2, σ3 = 0: w_plane = σ2/(σ1 + σ2) = 1/2, the most the paper's
  // μ = Σσ normalisation allows; the planarity a_2D = σ2/σ1 = 1. Round-off as
  // above: ~1e-13 m on coordinates, far inside 1e-9.
  EXPECT_NEAR(w.w_line, 0.0, 1e-9);
  EXPECT_NEAR(w.w_plane, 0.5, 1e-9);
  EXPECT_NEAR(w.w_point, 0.0, 1e-9);
  EXPECT_NEAR(w.planarity, 1.0, 1e-9);
  // The plane is the dominant shape whichever way it is read.
  EXPECT_GT(w.w_plane, std::max(w.w_line, w.w_point));
  EXPECT_LT(AxisAngleDeg(w.normal, R.col(2)), 1e-6);
}

TEST(PcaWeightsTest, IsotropicBlobIsScatter) {
  // The eight corners of a cube: covariance (1/8) Σ q qᵀ = a² I, so
  // σ1 = σ2 = σ3 = a².
  std::vector<Eigen::Vector3d> points;
  for (int c = 0; c < 8; ++c) {
    points.emplace_back((c & 1) ? 0.5 : -0.5, (c & 2) ? 0.5 : -0.5, (c & 4) ? 0.5 : -0.5);
  }
  const FeatureWeights w = PcaWeights(points);
  ASSERT_TRUE(w.ok());
  EXPECT_NEAR(w.eigenvalues(0), 0.25, kEigenTol);
  EXPECT_NEAR(w.eigenvalues(2), 0.25, kEigenTol);
  EXPECT_NEAR(w.w_line, 0.0, kEigenTol);
  EXPECT_NEAR(w.w_plane, 0.0, kEigenTol);
  EXPECT_NEAR(w.w_point, 1.0 / 3.0, kEigenTol);
  EXPECT_NEAR(w.planarity, 0.0, kEigenTol);
}

TEST(PcaWeightsTest, AnisotropicGridMatchesClosedForm) {
  // A 3 × 3 × 3 grid {−a, 0, a} × {−b, 0, b} × {−c, 0, c}: per-axis variance
  // (2/3)·size², so σ = (6, 8/3, 2/3) m² for (a, b, c) = (3, 2, 1) m and
  // μ = 28/3: w_line = 10/28, w_plane = 6/28, w_point = 2/28, a_2D = 1/3.
  std::vector<Eigen::Vector3d> points;
  for (int i = -1; i <= 1; ++i) {
    for (int j = -1; j <= 1; ++j) {
      for (int k = -1; k <= 1; ++k) points.emplace_back(3.0 * i, 2.0 * j, 1.0 * k);
    }
  }
  const FeatureWeights w = PcaWeights(points);
  ASSERT_TRUE(w.ok());
  EXPECT_NEAR(w.eigenvalues(0), 6.0, kEigenTol);
  EXPECT_NEAR(w.eigenvalues(1), 8.0 / 3.0, kEigenTol);
  EXPECT_NEAR(w.eigenvalues(2), 2.0 / 3.0, kEigenTol);
  EXPECT_NEAR(w.w_line, 10.0 / 28.0, kEigenTol);
  EXPECT_NEAR(w.w_plane, 6.0 / 28.0, kEigenTol);
  EXPECT_NEAR(w.w_point, 2.0 / 28.0, kEigenTol);
  EXPECT_NEAR(w.w_line + w.w_plane + w.w_point, 18.0 / 28.0, kEigenTol);  // σ1/μ, not 1
  EXPECT_NEAR(w.planarity, 1.0 / 3.0, kEigenTol);
  EXPECT_LT(AxisAngleDeg(w.line_direction, Eigen::Vector3d::UnitX()), 1e-6);
  EXPECT_LT(AxisAngleDeg(w.normal, Eigen::Vector3d::UnitZ()), 1e-6);
}

TEST(PcaWeightsTest, DegenerateNeighbourhoodsAreFlagged) {
  const std::vector<Eigen::Vector3d> none;
  const std::vector<Eigen::Vector3d> two = {{0, 0, 0}, {1, 0, 0}};
  const std::vector<Eigen::Vector3d> same(5, Eigen::Vector3d(1000.0, 2000.0, 3.0));
  const std::vector<Eigen::Vector3d> origin(4, Eigen::Vector3d::Zero());

  for (const auto* points : {&none, &two}) {
    const FeatureWeights w = PcaWeights(*points);
    EXPECT_EQ(w.status, NeighbourhoodStatus::kTooFewPoints);
    EXPECT_FALSE(w.ok());
    EXPECT_EQ(w.num_points, static_cast<int>(points->size()));
    EXPECT_EQ(w.planarity, 0.0);
    EXPECT_EQ(w.w_plane, 0.0);
  }
  for (const auto* points : {&same, &origin}) {
    const FeatureWeights w = PcaWeights(*points);
    EXPECT_EQ(w.status, NeighbourhoodStatus::kCoincident);
    EXPECT_EQ(ToString(w.status), "coincident");
    EXPECT_EQ(w.planarity, 0.0);
    EXPECT_EQ(w.w_line + w.w_plane + w.w_point, 0.0);
  }
  const std::vector<Eigen::Vector3d> bad = {{0, 0, 0}, {1, 0, 0}, {0, std::nan(""), 0}};
  EXPECT_EQ(PcaWeights(bad).status, NeighbourhoodStatus::kNonFinite);
  EXPECT_EQ(PcaWeights(bad).planarity, 0.0);
  // Three distinct collinear points are a line, not a failure.
  const std::vector<Eigen::Vector3d> collinear = {{0, 0, 0}, {1, 1, 0}, {2, 2, 0}};
  const FeatureWeights line = PcaWeights(collinear);
  EXPECT_TRUE(line.ok());
  EXPECT_NEAR(line.w_line, 1.0, kEigenTol);
  EXPECT_NEAR(line.planarity, 0.0, kEigenTol);
}

// ------------------------------------------------------------ per correspondence

TEST(ObservabilityVectorTest, HandComputedEntriesInSixAxisOrder) {
  // p = (0, 0, 5) m, n = x: C = p × n = (0, 5, 0), a moment about pitch.
  const PlaneCorrespondence c{{0.0, 0.0, 5.0}, Eigen::Vector3d::UnitX(), 1.0};
  Vector6d expected;
  expected << 1, 0, 0, 0, 5, 0;  // [x y z roll pitch yaw]: translation first
  EXPECT_TRUE(ObservabilityVector(c).isApprox(expected));
  EXPECT_EQ(DominantAxis(ObservabilityVector(c)), Axis::kPitch);
  // With L = 10 m the 5 m moment counts as 0.5: translation along x wins.
  EXPECT_TRUE(ObservabilityVector(c, 10.0).isApprox((Vector6d() << 1, 0, 0, 0, 0.5, 0).finished()));
  EXPECT_EQ(DominantAxis(ObservabilityVector(c, 10.0)), Axis::kX);
  // a_2D² scales every entry; the normal's sign does not matter.
  const PlaneCorrespondence half{{0.0, 0.0, 5.0}, -Eigen::Vector3d::UnitX(), 0.5};
  EXPECT_TRUE(ObservabilityVector(half).isApprox(0.25 * expected));
  // Ties go to the first axis in the 6-axis order.
  EXPECT_EQ(DominantAxis((Vector6d() << 0, 1, 0, 0, 1, 0).finished()), Axis::kY);
}

TEST(MakePlaneCorrespondenceTest, SensorRelativeInBodyAxes) {
  // Body yawed 90° at (10, 0, 0), sensor 0.5 m ahead and 0.2 m up: the
  // sensor sits at (10, 0.5, 0.2) in the world. A point 3 m further along
  // world y is 3 m ahead of the sensor (body x); the wall facing back at it,
  // n_W = −y, faces body −x.
  const Pose X_WB = MakePose(RotZ(std::numbers::pi / 2), Eigen::Vector3d(10.0, 0.0, 0.0));
  const PlaneCorrespondence c = MakePlaneCorrespondence(
      X_WB, Eigen::Vector3d(0.5, 0.0, 0.2), Eigen::Vector3d(10.0, 3.5, 0.2),
      Eigen::Vector3d(0.0, -1.0, 0.0), 0.8);
  EXPECT_NEAR((c.p_SP_B - Eigen::Vector3d(3.0, 0.0, 0.0)).norm(), 0.0, kEigenTol);
  EXPECT_NEAR((c.n_B - Eigen::Vector3d(-1.0, 0.0, 0.0)).norm(), 0.0, kEigenTol);
  EXPECT_EQ(c.planarity, 0.8);
}

// ------------------------------------------------------------ (2) scenes

TEST(DirectionConfidenceTest, CorridorFlagsTranslationAlongItsAxis) {
  const auto scan = CastScan(Corridor(), kCorridorSensor_C, kRays, kMaxRange_m);
  const auto corr = SensorRelative(scan, Placement{}, kCorridorSensor_C);
  const ObservabilityParams params;  // paper's L = 1 m, threshold 0.3
  const ObservabilityDiagnostics d = AnalyzeObservability(corr, params);
  RecordProperty("gamma", Describe(d.gamma));

  // No wall, floor or ceiling normal has an x component, so no return is
  // ever labelled x: γ_x = 0 exactly, the lowest.
  EXPECT_EQ(d.label_counts[0], 0);
  EXPECT_EQ(d.gamma(0), 0.0);
  for (int i = 1; i < 6; ++i) EXPECT_GT(d.gamma(i), d.gamma(0)) << kAxisNames[i];
  // Only x is flagged. Roll is the next weakest (measured γ ≈ 0.37): only
  // returns near the sensor's cross-section vote for it, the long walls and
  // floor vote for yaw and pitch.
  EXPECT_EQ(d.weak, Weak({Axis::kX})) << Describe(d.gamma);

  // Gelfand: translation along x is in C's null space exactly.
  const AlignmentRisk risk = ComputeAlignmentRisk(corr);
  EXPECT_LT(AxisAngleDeg(risk.WeakestDirection(), Unit6(Axis::kX)), 10.0);
  EXPECT_EQ(risk.WeakestAxis(), Axis::kX);
  EXPECT_NEAR(risk.eigenvalues(0), 0.0, kEigenTol * risk.eigenvalues(5));
  EXPECT_GT(risk.eigenvalues(1), 0.05 * risk.eigenvalues(5));  // the rest is constrained
  EXPECT_TRUE(std::isinf(risk.condition_number));
  EXPECT_EQ(d.gelfand_weakest_axis, Axis::kX);
}

TEST(DirectionConfidenceTest, ClosedBoxRoomFlagsNothing) {
  const auto scan = CastScan(BoxRoom(), kRoomSensor_C, kRays, kMaxRange_m);
  const auto corr = SensorRelative(scan, Placement{}, kRoomSensor_C);
  const ObservabilityDiagnostics d = AnalyzeObservability(corr, ObservabilityParams{});
  RecordProperty("gamma", Describe(d.gamma));
  RecordProperty("gelfand_condition", std::to_string(d.gelfand_condition_number));
  EXPECT_EQ(d.weak, Weak({})) << Describe(d.gamma);
  EXPECT_EQ(d.num_labelled, d.num_correspondences);  // every wall is planar
  // Every direction is constrained: a finite, moderate condition number
  // (measured ≈ 5.7 for this room and L = 1 m).
  EXPECT_TRUE(std::isfinite(d.gelfand_condition_number));
  EXPECT_LT(d.gelfand_condition_number, 20.0);
}

TEST(DirectionConfidenceTest, ElongatedHallAgreesWithGelfand) {
  // A closed 12 m hall: its end walls are 6 m away and constrain x, only
  // less than the side walls 3 m away constrain y. Gelfand names x the
  // weakest axis; the default (soft) vote reads x as the lowest translation
  // confidence without flagging it (measured γ_x ≈ 0.21 against the 0.1
  // threshold). The paper's six-way vote at L = 1 m compares moments in
  // metres with unitless normals: only returns within ~1 m of the end walls'
  // feet vote x, so it flags the closed hall (γ_x measured ≈ 0.10 < 0.3).
  const auto scan = CastScan(BoxRoom(12.0, 6.0), kRoomSensor_C, kRays, kMaxRange_m);
  const auto corr = SensorRelative(scan, Placement{}, kRoomSensor_C);
  const ObservabilityDiagnostics d = AnalyzeObservability(corr, ObservabilityParams{});
  RecordProperty("gamma", Describe(d.gamma));
  EXPECT_EQ(d.weak, Weak({})) << Describe(d.gamma);
  EXPECT_LT(d.gamma(0), d.gamma(1));
  EXPECT_LT(d.gamma(0), d.gamma(2));
  EXPECT_EQ(d.gelfand_weakest_axis, Axis::kX);
  EXPECT_TRUE(std::isfinite(d.gelfand_condition_number));

  ObservabilityParams six_way;
  six_way.vote = LabelVote::kSixWay;
  six_way.weak_confidence_threshold = 0.3;
  six_way.max_condition = 0.0;  // confidences alone, as the paper
  const ObservabilityDiagnostics paper = AnalyzeObservability(corr, six_way);
  EXPECT_EQ(paper.weak, Weak({Axis::kX})) << Describe(paper.gamma);
  // The alignment risk vetoes that flag: the hall's Gelfand matrix is far
  // from degenerate (its condition number is below 1000), so x keeps its
  // LiDAR information.
  six_way.max_condition = 1000.0;
  EXPECT_LT(d.gelfand_condition_number, 1000.0);
  EXPECT_EQ(AnalyzeObservability(corr, six_way).weak, Weak({})) << Describe(paper.gamma);
}

// WeakDirections on a known spectrum, λ = 1e-6, 1, 10, 100, 1000, 1e4:
// at a bound of 1000, λ1 and λ2 lie more than 1000 times below the largest
// (weak), λ3 exactly 1000 times (held); at 1e5 only λ1; at 1e12 none
// (1e4 / 1e-6 = 1e10). Each weak direction marks its dominant axis: λ1's
// eigenvector is mostly y with some x, λ2's is yaw.
TEST(DirectionConfidenceTest, WeakDirectionsAreTheEigenvaluesFarBelowTheLargest) {
  AlignmentRisk risk;
  risk.eigenvalues << 1e-6, 1.0, 10.0, 100.0, 1000.0, 1e4;
  // Eigenvectors: λ1 along y (with a little x), λ2 along yaw, the rest on
  // the remaining axes.
  risk.eigenvectors.setZero();
  risk.eigenvectors(1, 0) = 0.9;
  risk.eigenvectors(0, 0) = std::sqrt(1.0 - 0.81);
  risk.eigenvectors(5, 1) = 1.0;
  risk.eigenvectors(2, 2) = 1.0;
  risk.eigenvectors(3, 3) = 1.0;
  risk.eigenvectors(4, 4) = 1.0;
  risk.eigenvectors(0, 5) = 1.0;
  EXPECT_EQ(WeakDirections(risk, 1000.0), Weak({Axis::kY, Axis::kYaw}));
  EXPECT_EQ(WeakDirections(risk, 1e5), Weak({Axis::kY}));
  EXPECT_EQ(WeakDirections(risk, 1e12), Weak({}));
  EXPECT_EQ(WeakDirections(AlignmentRisk{}, 1000.0), Weak({}));  // C = 0: nothing to call weak
}

TEST(DirectionConfidenceTest, OpenPlaneLeavesInPlaneMotionWeak) {
  const std::vector<Plane> floor = {{Eigen::Vector3d::UnitZ(), 0.0}};
  const Eigen::Vector3d sensor_C(0.0, 0.0, 1.0);
  const auto scan = CastScan(floor, sensor_C, kRays, kMaxRange_m);
  const auto corr = SensorRelative(scan, Placement{}, sensor_C);
  const ObservabilityDiagnostics d = AnalyzeObservability(corr, ObservabilityParams{});

  // n = z and C = p × z = (p_y, −p_x, 0): nothing ever votes x, y or yaw.
  EXPECT_EQ(d.weak, Weak({Axis::kX, Axis::kY, Axis::kYaw})) << Describe(d.gamma);
  EXPECT_EQ(d.gamma(0), 0.0);
  EXPECT_EQ(d.gamma(1), 0.0);
  EXPECT_EQ(d.gamma(5), 0.0);

  // Gelfand: three null directions spanning exactly {x, y, yaw}.
  const AlignmentRisk risk = ComputeAlignmentRisk(corr);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(risk.eigenvalues(k), 0.0, kEigenTol * risk.eigenvalues(5));
    const Vector6d v = risk.eigenvectors.col(k);
    const double in_plane = v(0) * v(0) + v(1) * v(1) + v(5) * v(5);
    EXPECT_NEAR(in_plane, 1.0, kEigenTol) << "eigenvector " << k;
  }
  EXPECT_GT(risk.eigenvalues(3), 0.01 * risk.eigenvalues(5));
}

// ------------------------------------------------------------ (3) invariance

TEST(DirectionConfidenceTest, CorridorConfidenceDoesNotDependOnWorldPlacement) {
  const auto scan = CastScan(Corridor(), kCorridorSensor_C, kRays, kMaxRange_m);
  const Placement reference;
  const auto ref_corr = SensorRelative(scan, reference, kCorridorSensor_C);
  const DirectionConfidence ref = ComputeDirectionConfidence(ref_corr);
  const AlignmentRisk ref_risk = ComputeAlignmentRisk(ref_corr);
  const DirectionConfidence ref_world = ComputeDirectionConfidence(WorldOrigin(scan, reference));

  const Eigen::Vector3d km_W(600.0, 800.0, 0.0);  // 1 km from the origin
  for (double yaw_deg : {0.0, 45.0, 90.0}) {
    SCOPED_TRACE("yaw " + std::to_string(yaw_deg) + " deg, 1 km out");
    const Placement placed = Placed(yaw_deg, km_W);
    const auto corr = SensorRelative(scan, placed, kCorridorSensor_C);

    // Moments about the sensor in body axes: the same γ. The only difference
    // is ~1e-13 m of round-off from the 1 km round trip; no vote flips.
    const DirectionConfidence conf = ComputeDirectionConfidence(corr);
    EXPECT_EQ(conf.label_counts, ref.label_counts);
    EXPECT_LT((conf.gamma - ref.gamma).cwiseAbs().maxCoeff(), 1e-9);

    // The weak direction, taken to the world, follows the corridor's axis.
    const AlignmentRisk risk = ComputeAlignmentRisk(corr);
    EXPECT_LT((risk.eigenvalues - ref_risk.eigenvalues).cwiseAbs().maxCoeff(),
              1e-9 * ref_risk.eigenvalues(5));
    const Eigen::Vector3d weak_W =
        placed.X_WB(kCorridorSensor_C).linear() * risk.WeakestDirection().head<3>();
    const Eigen::Vector3d axis_W = placed.X_WC.linear() * Eigen::Vector3d::UnitX();
    EXPECT_LT(AxisAngleDeg(weak_W, axis_W), 10.0);
    EXPECT_LT(risk.WeakestDirection().tail<3>().norm(), 1e-6);  // a pure translation

    // Counter-check: moments about the world origin. 1 km out every moment
    // arm is ~1000 m, every return votes a rotation and the translations all
    // read 0, although the corridor still pins y and z as well as before.
    const DirectionConfidence world = ComputeDirectionConfidence(WorldOrigin(scan, placed));
    RecordProperty("world_origin_gamma_yaw_" + std::to_string(static_cast<int>(yaw_deg)),
                   Describe(world.gamma));
    EXPECT_EQ(world.gamma.head<3>().maxCoeff(), 0.0) << Describe(world.gamma);
    EXPECT_GT((world.gamma - ref_world.gamma).cwiseAbs().maxCoeff(), 0.5)
        << "world-origin moments: " << Describe(world.gamma) << " vs at the origin "
        << Describe(ref_world.gamma);
  }
}

// ------------------------------------------------------------ (4) counts, clamping

TEST(ConfidenceFromCountsTest, ClampsToUnitAndScalesByAxisCount) {
  // 6 N_i / N_total with N_total = 30: (0.2, 0.4, 0.6, 0.8, 1.0, 3.0 → 1).
  const DirectionConfidence c = ConfidenceFromCounts({1, 2, 3, 4, 5, 15});
  EXPECT_EQ(c.num_labelled, 30);
  const Vector6d expected = (Vector6d() << 0.2, 0.4, 0.6, 0.8, 1.0, 1.0).finished();
  EXPECT_LT((c.gamma - expected).cwiseAbs().maxCoeff(), 1e-15);  // one division each
  EXPECT_TRUE(c.SigmaCov().isApprox(Matrix6d(expected.asDiagonal())));

  // Uniform votes: every axis reads exactly 1.
  EXPECT_EQ(ConfidenceFromCounts({7, 7, 7, 7, 7, 7}).gamma, Vector6d::Ones().eval());
  // All votes on one axis: it clamps at 1 (not 6), the rest are 0.
  EXPECT_EQ(ConfidenceFromCounts({0, 0, 60, 0, 0, 0}).gamma, Unit6(Axis::kZ));
  // No votes at all: nothing is observed.
  const DirectionConfidence none = ConfidenceFromCounts({});
  EXPECT_EQ(none.num_labelled, 0);
  EXPECT_EQ(none.gamma, Vector6d::Zero().eval());
}

TEST(ConfidenceFromCountsTest, PerGroupSharesVotesWithinTranslationAndRotation) {
  // Translations share 1 + 2 + 3 = 6 votes, rotations 4 + 5 + 15 = 24:
  // γ = 3 N_i / N_group, clamped.
  const DirectionConfidence c = ConfidenceFromCounts({1, 2, 3, 4, 5, 15}, LabelVote::kPerGroup);
  const Vector6d expected = (Vector6d() << 0.5, 1.0, 1.0, 0.5, 0.625, 1.0).finished();
  EXPECT_TRUE(c.gamma.isApprox(expected, 1e-12)) << c.gamma.transpose();
  EXPECT_EQ(c.num_labelled, 24);
  // A group without votes reads 0 whatever the other has.
  EXPECT_EQ(ConfidenceFromCounts({0, 0, 0, 3, 3, 3}, LabelVote::kPerGroup).gamma,
            (Vector6d() << 0, 0, 0, 1, 1, 1).finished());
}

TEST(ConfidenceFromCountsTest, SoftVoteSplitsEachCorrespondenceByItsInformation) {
  // Two floor returns, n = z: translation votes all go to z. Rotation:
  // C = p × z = (p_y, −p_x, 0), split by squares. A return at (3, 0) gives
  // all of its rotation vote to pitch; one at (3, 3) half to roll and half
  // to pitch. Shares: roll 0.5/2, pitch 1.5/2, yaw 0 → γ = 3 × share.
  std::vector<PlaneCorrespondence> corr = {{{3.0, 0.0, -1.0}, Eigen::Vector3d::UnitZ(), 1.0},
                                           {{3.0, 3.0, -1.0}, Eigen::Vector3d::UnitZ(), 1.0}};
  const DirectionConfidence c = ComputeDirectionConfidence(corr, 1.0, LabelVote::kSoft);
  const Vector6d expected = (Vector6d() << 0, 0, 1, 0.75, 1, 0).finished();
  EXPECT_TRUE(c.gamma.isApprox(expected, 1e-12)) << c.gamma.transpose();
  EXPECT_EQ(c.num_labelled, 2);
  // The soft vote does not depend on L (each group is normalised alone).
  EXPECT_TRUE(ComputeDirectionConfidence(corr, 7.0, LabelVote::kSoft).gamma.isApprox(expected, 1e-12));
}

TEST(ConfidenceFromCountsTest, CountsOneLabelPerPlanarCorrespondence) {
  const std::vector<PlaneCorrespondence> corr = {
      {{3.0, 0.0, 0.0}, Eigen::Vector3d::UnitX(), 1.0},  // C = 0: x
      {{0.0, 3.0, 0.0}, Eigen::Vector3d::UnitY(), 0.9},  // C = 0: y
      {{0.0, 0.0, 4.0}, Eigen::Vector3d::UnitX(), 1.0},  // C = (0, 4, 0): pitch
      {{0.5, 0.0, 0.0}, Eigen::Vector3d::UnitY(), 1.0},  // C = (0, 0, 0.5), |n_y| = 1: y
      {{9.0, 9.0, 9.0}, Eigen::Vector3d::UnitZ(), 0.0},  // not planar: no label
  };
  const DirectionConfidence c = ComputeDirectionConfidence(corr);
  EXPECT_THAT(c.label_counts, ElementsAre(1, 2, 0, 0, 1, 0));
  EXPECT_EQ(c.num_labelled, 4);
  // 6·1/4 = 1.5 → 1, 6·2/4 = 3 → 1, 6·1/4 → 1.
  EXPECT_EQ(c.gamma, (Vector6d() << 1, 1, 0, 0, 1, 0).finished());
  EXPECT_EQ(FlagWeakAxes(c.gamma, 0.3), Weak({Axis::kZ, Axis::kRoll, Axis::kYaw}));
  // The threshold is strict: γ equal to it is not weak.
  EXPECT_EQ(FlagWeakAxes(Vector6d::Constant(0.3), 0.3), Weak({}));
}

// ------------------------------------------------------------ (5) information split

TEST(SplitInformationTest, LidarAndPriorShareEachAxis) {
  const Vector6d gamma = (Vector6d() << 0.0, 0.25, 1.0, 0.6, -0.2, 1.7).finished();
  const InformationSplit split = SplitInformation(gamma);
  EXPECT_EQ(split.lidar, (Vector6d() << 0.0, 0.25, 1.0, 0.6, 0.0, 1.0).finished());
  EXPECT_EQ(split.lidar + split.prior, Vector6d::Ones().eval());

  // A diagonal information: the two scaled copies add back to it exactly up
  // to one rounding per entry.
  const Vector6d diag = (Vector6d() << 400.0, 250.0, 90.0, 1e4, 3e3, 2e2).finished();
  const Matrix6d info = diag.asDiagonal();
  const Matrix6d sum = ScaleInformation(info, split.lidar) + ScaleInformation(info, split.prior);
  EXPECT_LT((sum - info).cwiseAbs().maxCoeff(), 1e-12 * diag.maxCoeff());

  // A full information (the box room's Gelfand matrix): each axis's own
  // information splits exactly, and each part stays symmetric PSD.
  const auto scan = CastScan(BoxRoom(), kRoomSensor_C, kRays, kMaxRange_m);
  const Matrix6d full =
      ComputeAlignmentRisk(SensorRelative(scan, Placement{}, kRoomSensor_C)).information;
  const Matrix6d lidar = ScaleInformation(full, split.lidar);
  const Matrix6d prior = ScaleInformation(full, split.prior);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(lidar(i, i) + prior(i, i), full(i, i), 1e-12 * full(i, i)) << kAxisNames[i];
    EXPECT_NEAR(lidar(i, i), split.lidar(i) * full(i, i), 1e-12 * full(i, i));
  }
  for (const Matrix6d* m : {&lidar, &prior}) {
    EXPECT_LT((*m - m->transpose()).cwiseAbs().maxCoeff(), 1e-12 * full.maxCoeff());
    const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(*m);
    EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-9 * full.maxCoeff());
  }
}

// ------------------------------------------------------------ params, CSV

TEST(ObservabilityParamsTest, ValidateNamesFieldValueAndRule) {
  ObservabilityParams params;
  EXPECT_NO_THROW(params.Validate());
  params.moment_scale_m = 0.0;
  try {
    params.Validate(SourceLocation{"scenarios/x.yaml", 12, 5}, "estimator.super_odometry");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "scenarios/x.yaml:12:5: estimator.super_odometry.moment_scale_m = 0: "
                 "must be a finite length > 0 m");
  }
  params = ObservabilityParams{};
  params.weak_confidence_threshold = 1.5;
  try {
    params.Validate();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("estimator.observability.weak_confidence_threshold = 1.5"));
    EXPECT_THAT(e.what(), HasSubstr("must be in [0, 1]"));
  }
}

TEST(ObservabilityDiagnosticsTest, ValuesMatchColumns) {
  const auto scan = CastScan(Corridor(), kCorridorSensor_C, kRays, kMaxRange_m);
  const ObservabilityDiagnostics d = AnalyzeObservability(
      SensorRelative(scan, Placement{}, kCorridorSensor_C), ObservabilityParams{});
  const std::vector<std::string> columns = ObservabilityDiagnostics::ColumnNames();
  const std::vector<double> values = d.Values();
  ASSERT_EQ(columns.size(), 28u);  // 6 γ + 6 flags + 6 counts + 2 totals + 6 λ + 2
  ASSERT_EQ(values.size(), columns.size());
  EXPECT_EQ(columns[0], "gamma_x");
  EXPECT_EQ(columns[5], "gamma_yaw");
  EXPECT_EQ(columns[6], "weak_x");
  EXPECT_EQ(columns[27], "gelfand_weakest_axis");
  // The corridor along x: γ_x = 0, γ_y = γ_z = 1, only x flagged, no x labels.
  EXPECT_EQ(values[0], 0.0);
  EXPECT_EQ(values[1], 1.0);
  EXPECT_EQ(values[2], 1.0);
  EXPECT_EQ(values[6], 1.0);
  for (int i = 7; i < 12; ++i) EXPECT_EQ(values[i], 0.0) << columns[i];
  EXPECT_EQ(values[12], 0.0);
  EXPECT_TRUE(std::isinf(values[26]));
  EXPECT_EQ(values[27], 0.0);  // x
  EXPECT_EQ(values[18], static_cast<double>(scan.size()));
}

}  // namespace
}  // namespace gauntlet::estimator
