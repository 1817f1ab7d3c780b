// voxel_map: the LiDAR front end's point-cloud structures (DESIGN §4, issue 5).
//
// - VoxelDownsample thins a scan to one point per voxel before registration.
// - VoxelMap is the local map registration matches against: a hash map of
//   voxels, each holding up to N points and an incrementally maintained PCA
//   plane fit. It is bounded in space (voxels farther than R from the sensor
//   are dropped), in time (voxels not observed for T seconds are dropped) and
//   in size (a least-recently-observed cap on the voxel count), so memory and
//   per-scan time stay flat on long runs.
// - Queries give, for a scan point in the world frame, the nearest voxel
//   plane among the point's voxel and its 26 neighbours (point-to-plane
//   correspondence with the PCA weights of adaptive feature selection), and
//   the k nearest map points within a radius (point-to-line, point-to-point).
//
// Eigen only. All points are in one frame, the world frame W unless a name
// says otherwise, in metres. Voxel size and neighbour radius are parameters
// so they can follow the scale of the surroundings.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "gauntlet/core/error.h"
#include "gauntlet/core/time.h"
#include "gauntlet/estimator/lidar_observability.h"

namespace gauntlet::estimator {

// ---------------------------------------------------------------- voxel keys

// Integer coordinates of a voxel: floor(p / voxel_size) per axis. Voxel
// (i, j, k) covers [i s, (i+1) s) × [j s, (j+1) s) × [k s, (k+1) s).
// Ordered lexicographically (x, then y, then z).
struct VoxelKey {
  std::int32_t x = 0;
  std::int32_t y = 0;
  std::int32_t z = 0;

  friend bool operator==(const VoxelKey&, const VoxelKey&) = default;
  friend auto operator<=>(const VoxelKey&, const VoxelKey&) = default;
};

// Hash of a voxel key (Teschner et al. 2003 spatial hash, then mixed).
struct VoxelKeyHash {
  std::size_t operator()(const VoxelKey& key) const noexcept;
};

// Largest |floor(p / s)| a key may hold. Points beyond it (and non-finite
// points) are skipped by every function here; keys stay far from int32
// overflow even after adding a neighbour offset.
inline constexpr double kMaxVoxelIndex = 1 << 30;

// Whether p has a voxel key at size voxel_size_m: finite and
// |p_i / voxel_size_m| < kMaxVoxelIndex on every axis.
bool HasVoxelKey(const Eigen::Vector3d& p, double voxel_size_m);

// The key of the voxel holding p. Precondition: HasVoxelKey(p, voxel_size_m).
VoxelKey VoxelKeyOf(const Eigen::Vector3d& p, double voxel_size_m);

// The centre of voxel `key` at size voxel_size_m, m.
Eigen::Vector3d VoxelCentre(const VoxelKey& key, double voxel_size_m);

// -------------------------------------------------------------- downsampling

// Thins `points` to one point per occupied voxel of edge voxel_size_m.
// The kept point is the input point nearest the voxel centre (ties: the
// lexicographically smallest coordinates), not the centroid: it is a real
// return, so it lies on the measured surface even where a voxel straddles a
// corner or a curved surface (a centroid there lies off every surface), and
// the choice does not depend on the input order. The output is sorted by
// voxel key, so the same set of points in any order gives the same output,
// bit for bit. Points without a voxel key (non-finite, absurdly far) are
// dropped. Throws InputError (path "downsample.voxel_size_m") unless it is a
// finite length > 0. Any frame, m.
std::vector<Eigen::Vector3d> VoxelDownsample(std::span<const Eigen::Vector3d> points,
                                             double voxel_size_m);

// --------------------------------------------------------------- local map

// Parameters of the local map; a scenario sets them under
// estimator.<name>.voxel_map.
struct VoxelMapParams {
  // Edge of a map voxel, m, > 0. 0.5–1 m indoors; larger outdoors.
  double voxel_size_m = 1.0;
  // N: points a voxel keeps; later points falling in a full voxel refresh
  // its observation time but are not stored. [1, 1000].
  int max_points_per_voxel = 20;
  // A point closer than this to a point already in its voxel is not stored
  // (it still refreshes the voxel's observation time), so repeated scans of
  // one surface spread a voxel's N points over it instead of piling them up
  // where the first scan hit. m, [0, voxel_size_m).
  double min_point_spacing_m = 0.05;
  // Points a voxel needs before its plane may be matched. [3, N].
  int min_points_for_plane = 5;
  // A voxel plane is matched only if its planarity a_2D = (σ2−σ3)/σ1 is at
  // least this; lines and blobs are left to KNearest. [0, 1].
  double min_planarity = 0.3;
  // R: voxels whose centre is farther than this from the sensor are removed
  // on each update, m. > voxel_size_m.
  double max_range_m = 100.0;
  // T: voxels not observed for longer than this are removed on each update,
  // s. > 0; +inf disables the time bound.
  double max_age_s = 60.0;
  // Cap on the voxel count: after each update the least recently observed
  // voxels beyond it are removed. ≥ 1.
  std::int64_t max_voxels = 200'000;
  // Search radius of KNearest, m. (0, 3 voxel_size_m], so a query visits at
  // most 7³ voxels.
  double neighbour_radius_m = 1.0;

  // Throws InputError naming the field, the value and the rule.
  void Validate(const SourceLocation& where = {},
                std::string_view path = "estimator.voxel_map") const;
};

// One voxel of the map. The plane fit is kept incrementally: running mean and
// scatter of the stored points about the first stored point (Welford), so a
// voxel 1 km from the origin fits as precisely as one at the origin; the
// eigen-analysis is redone once per update for the voxels that gained points.
struct Voxel {
  VoxelKey key;
  std::vector<Eigen::Vector3d> points;  // m, world frame, ≤ max_points_per_voxel
  // PCA shape of `points` (PcaWeights' formulas: eigenvalues of the
  // population covariance, w_line, w_plane, w_point, planarity). Its normal is
  // oriented towards the side the surface was observed from (n · Σ unit
  // vectors from each point to its sensor ≥ 0); centroid in W.
  FeatureWeights shape;
  Timestamp last_observed = 0;  // ns, last update with a point in this voxel

  // Running moments (implementation state of the incremental fit).
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();  // first stored point, m
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();    // of points − anchor, m
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero(); // Σ (q − mean)(q − mean)ᵀ, m²
  Eigen::Vector3d view_sum = Eigen::Vector3d::Zero();  // Σ unit(p_sensor − q)
};

// A point-to-plane correspondence: the query point q against a voxel plane.
struct PlaneMatch {
  VoxelKey voxel;
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();  // unit, towards the observed side
  Eigen::Vector3d centroid_W = Eigen::Vector3d::Zero(); // m, a point on the plane
  // n · (q − centroid), m: > 0 in front of the surface (the side it was
  // observed from), < 0 behind it. The residual of a point-to-plane term.
  double signed_distance_m = 0.0;
  FeatureWeights shape;  // the voxel's PCA shape (weights, planarity, eigenvalues)
};

// Counts from one VoxelMap::Update, for per-scan diagnostics.
struct VoxelMapUpdateStats {
  int points_inserted = 0;   // stored in a voxel
  int points_skipped = 0;    // full voxel, too close to a stored point, or no voxel key
  int voxels_created = 0;
  int voxels_removed_far = 0;
  int voxels_removed_stale = 0;
  int voxels_removed_cap = 0;
};

// The local map. Copyable value (a copy is a snapshot of the map).
// Deterministic: results do not depend on the hash map's iteration order
// (every choice breaks ties by voxel key or coordinates).
class VoxelMap {
 public:
  // Throws InputError (via VoxelMapParams::Validate) on bad parameters.
  explicit VoxelMap(const VoxelMapParams& params = {});

  // Inserts a scan already in the world frame, observed at time t from the
  // sensor origin p_WS_W, then removes far, stale and excess voxels
  // (Prune). Points in full voxels, or within min_point_spacing_m of a stored
  // point, refresh the voxel's observation time only. Afterwards
  // num_voxels() ≤ max_voxels.
  VoxelMapUpdateStats Update(std::span<const Eigen::Vector3d> points_W,
                             const Eigen::Vector3d& p_WS_W, Timestamp t);

  // The insertion half of Update: no voxel is removed, so the count may
  // exceed max_voxels until the next Prune.
  VoxelMapUpdateStats Insert(std::span<const Eigen::Vector3d> points_W,
                             const Eigen::Vector3d& p_WS_W, Timestamp t);

  // The removal half of Update: voxels whose centre is farther than
  // max_range_m from p_WS_W, voxels with now − last_observed > max_age_s,
  // then the least recently observed (ties: smallest key) beyond max_voxels.
  VoxelMapUpdateStats Prune(const Eigen::Vector3d& p_WS_W, Timestamp now);

  // The nearest plane to q_W among q's voxel and its 26 neighbours: of the
  // voxels with at least min_points_for_plane points, a fitted shape and
  // planarity ≥ min_planarity, the one with the smallest |signed distance|
  // (ties: smallest key). nullopt when there is none or q has no key.
  std::optional<PlaneMatch> NearestPlane(const Eigen::Vector3d& q_W) const;

  // Up to k stored points within neighbour_radius_m of q_W (inclusive),
  // nearest first (ties: lexicographic coordinates). Precondition: k ≥ 0.
  std::vector<Eigen::Vector3d> KNearest(const Eigen::Vector3d& q_W, int k) const;
  // The same within radius_m instead (capped at 3 voxel_size_m; none when
  // ≤ 0), for a front end whose radius follows the scale of the scene.
  std::vector<Eigen::Vector3d> KNearest(const Eigen::Vector3d& q_W, int k, double radius_m) const;

  // The voxel with this key, or nullptr. Valid until the next non-const call.
  const Voxel* Find(const VoxelKey& key) const;

  // Every voxel, sorted by key. Valid until the next non-const call.
  std::vector<const Voxel*> Voxels() const;

  std::size_t num_voxels() const { return voxels_.size(); }
  std::size_t num_points() const;
  const VoxelMapParams& params() const { return params_; }

  // Removes every voxel.
  void Clear() { voxels_.clear(); }

 private:
  VoxelMapParams params_;
  Timestamp max_age_ns_;  // max_age_s in ns; INT64_MAX when unbounded
  std::unordered_map<VoxelKey, Voxel, VoxelKeyHash> voxels_;
};

}  // namespace gauntlet::estimator
