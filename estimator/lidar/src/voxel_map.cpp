#include "gauntlet/estimator/voxel_map.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include <Eigen/Eigenvalues>

namespace gauntlet::estimator {
namespace {

// Same threshold as PcaWeights: a spread at or below this many ulps of the
// coordinates' magnitude is round-off, not geometry.
constexpr double kCoincidentUlps = 64.0;

// Lexicographic order of coordinates, the tie-break wherever two points are
// equally good.
bool LexLess(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  if (a.x() != b.x()) return a.x() < b.x();
  if (a.y() != b.y()) return a.y() < b.y();
  return a.z() < b.z();
}

// The PCA shape from a voxel's running moments, with PcaWeights' formulas
// (Super Odometry, "Adaptive Sensor Fusion"): eigenvalues σ1 ≥ σ2 ≥ σ3 of
// the population covariance, w_line = (σ1−σ2)/μ, w_plane = (σ2−σ3)/μ,
// w_point = σ3/μ, μ = Σσ, a_2D = (σ2−σ3)/σ1.
FeatureWeights ShapeFromMoments(const Voxel& v) {
  FeatureWeights out;
  const int n = static_cast<int>(v.points.size());
  out.num_points = n;
  out.centroid = v.anchor + v.mean;
  if (n < 3) {
    out.status = NeighbourhoodStatus::kTooFewPoints;
    return out;
  }
  const Eigen::Matrix3d covariance = v.scatter / static_cast<double>(n);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(covariance);
  const Eigen::Vector3d lambda = eig.eigenvalues().cwiseMax(0.0);
  const double s1 = lambda(2), s2 = lambda(1), s3 = lambda(0);
  const double magnitude = v.anchor.cwiseAbs().maxCoeff();
  const double floor_m = kCoincidentUlps * std::numeric_limits<double>::epsilon() * magnitude;
  if (!(s1 > 0.0) || std::sqrt(s1) <= floor_m) {
    out.status = NeighbourhoodStatus::kCoincident;
    return out;
  }
  const double mu = s1 + s2 + s3;
  out.status = NeighbourhoodStatus::kOk;
  out.eigenvalues = Eigen::Vector3d(s1, s2, s3);
  out.w_line = (s1 - s2) / mu;
  out.w_plane = (s2 - s3) / mu;
  out.w_point = s3 / mu;
  out.planarity = (s2 - s3) / s1;
  out.normal = eig.eigenvectors().col(0).normalized();
  // Face the side the surface was seen from, so signed distances mean
  // "in front of" (> 0) and "behind" (< 0).
  if (out.normal.dot(v.view_sum) < 0.0) out.normal = -out.normal;
  out.line_direction = eig.eigenvectors().col(2).normalized();
  return out;
}

// Adds q to a non-full voxel: Welford's update of the mean and scatter of
// q − anchor, and the unit view direction towards the sensor.
void AddPoint(Voxel& v, const Eigen::Vector3d& q, const Eigen::Vector3d& p_WS_W) {
  if (v.points.empty()) v.anchor = q;
  v.points.push_back(q);
  const double n = static_cast<double>(v.points.size());
  const Eigen::Vector3d x = q - v.anchor;
  const Eigen::Vector3d delta = x - v.mean;
  v.mean += delta / n;
  v.scatter += delta * (x - v.mean).transpose();
  const Eigen::Vector3d view = p_WS_W - q;
  const double range = view.norm();
  if (range > 0.0) v.view_sum += view / range;
}

// Whether q lies within the spacing of a point already stored in v (strictly
// closer than √spacing2).
bool TooClose(const Voxel& v, const Eigen::Vector3d& q, double spacing2) {
  if (spacing2 <= 0.0) return false;
  for (const Eigen::Vector3d& p : v.points) {
    if ((p - q).squaredNorm() < spacing2) return true;
  }
  return false;
}

}  // namespace

// ---------------------------------------------------------------- voxel keys

std::size_t VoxelKeyHash::operator()(const VoxelKey& key) const noexcept {
  // Teschner et al. (2003): (x p1) xor (y p2) xor (z p3), then a
  // multiplicative mix so neighbouring keys spread over the buckets.
  const std::uint64_t h = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(key.x)) * 73856093u) ^
                          (static_cast<std::uint64_t>(static_cast<std::uint32_t>(key.y)) * 19349669u) ^
                          (static_cast<std::uint64_t>(static_cast<std::uint32_t>(key.z)) * 83492791u);
  return static_cast<std::size_t>((h * 0x9E3779B97F4A7C15ull) >> 16);
}

bool HasVoxelKey(const Eigen::Vector3d& p, double voxel_size_m) {
  for (int i = 0; i < 3; ++i) {
    const double s = p(i) / voxel_size_m;
    if (!(std::abs(s) < kMaxVoxelIndex)) return false;  // also rejects NaN
  }
  return true;
}

VoxelKey VoxelKeyOf(const Eigen::Vector3d& p, double voxel_size_m) {
  return {static_cast<std::int32_t>(std::floor(p.x() / voxel_size_m)),
          static_cast<std::int32_t>(std::floor(p.y() / voxel_size_m)),
          static_cast<std::int32_t>(std::floor(p.z() / voxel_size_m))};
}

Eigen::Vector3d VoxelCentre(const VoxelKey& key, double voxel_size_m) {
  return Eigen::Vector3d(key.x + 0.5, key.y + 0.5, key.z + 0.5) * voxel_size_m;
}

// -------------------------------------------------------------- downsampling

std::vector<Eigen::Vector3d> VoxelDownsample(std::span<const Eigen::Vector3d> points,
                                             double voxel_size_m) {
  CheckField(std::isfinite(voxel_size_m) && voxel_size_m > 0.0, {}, "downsample", "voxel_size_m",
        voxel_size_m, "must be a finite length > 0 m");

  // One pass: for each voxel, the index of its best point so far.
  struct Best {
    std::size_t index;
    double d2;  // squared distance to the voxel centre, m²
  };
  std::unordered_map<VoxelKey, Best, VoxelKeyHash> best;
  best.reserve(points.size() / 2 + 1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d& p = points[i];
    if (!HasVoxelKey(p, voxel_size_m)) continue;
    const VoxelKey key = VoxelKeyOf(p, voxel_size_m);
    const double d2 = (p - VoxelCentre(key, voxel_size_m)).squaredNorm();
    const auto [it, inserted] = best.try_emplace(key, Best{i, d2});
    if (inserted) continue;
    Best& b = it->second;
    if (d2 < b.d2 || (d2 == b.d2 && LexLess(p, points[b.index]))) b = Best{i, d2};
  }

  // Sorted by key: the output does not depend on the input order.
  std::vector<std::pair<VoxelKey, std::size_t>> kept;
  kept.reserve(best.size());
  for (const auto& [key, b] : best) kept.emplace_back(key, b.index);
  std::sort(kept.begin(), kept.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Eigen::Vector3d> out;
  out.reserve(kept.size());
  for (const auto& [key, index] : kept) out.push_back(points[index]);
  return out;
}

// --------------------------------------------------------------- local map

void VoxelMapParams::Validate(const SourceLocation& where, std::string_view path) const {
  CheckField(std::isfinite(voxel_size_m) && voxel_size_m > 0.0, where, path, "voxel_size_m",
        voxel_size_m, "must be a finite length > 0 m");
  CheckField(max_points_per_voxel >= 1 && max_points_per_voxel <= 1000, where, path,
        "max_points_per_voxel", max_points_per_voxel, "must be in [1, 1000]");
  CheckField(min_point_spacing_m >= 0.0 && min_point_spacing_m < voxel_size_m, where, path,
        "min_point_spacing_m", min_point_spacing_m, "must be in [0, voxel_size_m)");
  CheckField(min_points_for_plane >= 3 && min_points_for_plane <= max_points_per_voxel, where, path,
        "min_points_for_plane", min_points_for_plane,
        "must be in [3, max_points_per_voxel = " + std::to_string(max_points_per_voxel) + "]");
  CheckField(min_planarity >= 0.0 && min_planarity <= 1.0, where, path, "min_planarity",
        min_planarity, "must be in [0, 1]");
  CheckField(std::isfinite(max_range_m) && max_range_m > voxel_size_m, where, path, "max_range_m",
        max_range_m, "must be a finite length > voxel_size_m");
  CheckField(max_age_s > 0.0 && !std::isnan(max_age_s), where, path, "max_age_s", max_age_s,
        "must be > 0 s (inf disables the time bound)");
  CheckField(max_voxels >= 1, where, path, "max_voxels", max_voxels, "must be >= 1");
  CheckField(std::isfinite(neighbour_radius_m) && neighbour_radius_m > 0.0 &&
            neighbour_radius_m <= 3.0 * voxel_size_m,
        where, path, "neighbour_radius_m", neighbour_radius_m,
        "must be in (0, 3 voxel_size_m]");
}

VoxelMap::VoxelMap(const VoxelMapParams& params) : params_(params) {
  params_.Validate();
  // Ages beyond ~292 years do not fit in int64 ns; they mean "never".
  max_age_ns_ = params_.max_age_s < 9e9 ? FromSeconds(params_.max_age_s)
                                        : std::numeric_limits<Timestamp>::max();
}

VoxelMapUpdateStats VoxelMap::Update(std::span<const Eigen::Vector3d> points_W,
                                     const Eigen::Vector3d& p_WS_W, Timestamp t) {
  VoxelMapUpdateStats stats = Insert(points_W, p_WS_W, t);
  const VoxelMapUpdateStats removed = Prune(p_WS_W, t);
  stats.voxels_removed_far = removed.voxels_removed_far;
  stats.voxels_removed_stale = removed.voxels_removed_stale;
  stats.voxels_removed_cap = removed.voxels_removed_cap;
  return stats;
}

VoxelMapUpdateStats VoxelMap::Insert(std::span<const Eigen::Vector3d> points_W,
                                     const Eigen::Vector3d& p_WS_W, Timestamp t) {
  VoxelMapUpdateStats stats;
  const double s = params_.voxel_size_m;
  const std::size_t capacity = static_cast<std::size_t>(params_.max_points_per_voxel);
  const double spacing2 = params_.min_point_spacing_m * params_.min_point_spacing_m;
  // Voxels that gained a point; node addresses are stable under rehashing.
  std::vector<Voxel*> changed;
  for (const Eigen::Vector3d& q : points_W) {
    if (!HasVoxelKey(q, s)) {
      ++stats.points_skipped;
      continue;
    }
    const VoxelKey key = VoxelKeyOf(q, s);
    auto [it, created] = voxels_.try_emplace(key);
    Voxel& v = it->second;
    if (created) {
      v.key = key;
      v.points.reserve(capacity);
      ++stats.voxels_created;
    }
    v.last_observed = t;
    if (v.points.size() >= capacity || TooClose(v, q, spacing2)) {
      ++stats.points_skipped;
      continue;
    }
    // A voxel is listed once per Insert: its shape is stale only after it
    // gains its first point of this call.
    if (v.shape.num_points == static_cast<int>(v.points.size())) changed.push_back(&v);
    AddPoint(v, q, p_WS_W);
    ++stats.points_inserted;
  }
  // One eigen-analysis per changed voxel.
  for (Voxel* v : changed) v->shape = ShapeFromMoments(*v);
  return stats;
}

VoxelMapUpdateStats VoxelMap::Prune(const Eigen::Vector3d& p_WS_W, Timestamp now) {
  VoxelMapUpdateStats stats;
  const double s = params_.voxel_size_m;
  const double r2 = params_.max_range_m * params_.max_range_m;
  for (auto it = voxels_.begin(); it != voxels_.end();) {
    const Voxel& v = it->second;
    if ((VoxelCentre(v.key, s) - p_WS_W).squaredNorm() > r2) {
      ++stats.voxels_removed_far;
      it = voxels_.erase(it);
    } else if (now - v.last_observed > max_age_ns_) {
      ++stats.voxels_removed_stale;
      it = voxels_.erase(it);
    } else {
      ++it;
    }
  }

  const std::size_t cap = static_cast<std::size_t>(params_.max_voxels);
  if (voxels_.size() > cap) {
    // Least recently observed first, ties by key: a total order, so the
    // removed set does not depend on the hash map's iteration order.
    std::vector<std::pair<Timestamp, VoxelKey>> age;
    age.reserve(voxels_.size());
    for (const auto& [key, v] : voxels_) age.emplace_back(v.last_observed, key);
    const std::size_t excess = voxels_.size() - cap;
    std::nth_element(age.begin(), age.begin() + static_cast<std::ptrdiff_t>(excess - 1), age.end());
    for (std::size_t i = 0; i < excess; ++i) voxels_.erase(age[i].second);
    stats.voxels_removed_cap = static_cast<int>(excess);
  }
  return stats;
}

std::optional<PlaneMatch> VoxelMap::NearestPlane(const Eigen::Vector3d& q_W) const {
  const double s = params_.voxel_size_m;
  if (!HasVoxelKey(q_W, s)) return std::nullopt;
  const VoxelKey centre = VoxelKeyOf(q_W, s);
  const Voxel* best = nullptr;
  double best_abs = std::numeric_limits<double>::infinity();
  double best_d = 0.0;
  // dx, dy, dz ascending: keys are visited in increasing order, so a strict
  // < keeps the smallest key among equal distances.
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        const auto it = voxels_.find({centre.x + dx, centre.y + dy, centre.z + dz});
        if (it == voxels_.end()) continue;
        const Voxel& v = it->second;
        if (!v.shape.ok() || v.shape.num_points < params_.min_points_for_plane ||
            v.shape.planarity < params_.min_planarity) {
          continue;
        }
        const double d = v.shape.normal.dot(q_W - v.shape.centroid);
        if (std::abs(d) < best_abs) {
          best_abs = std::abs(d);
          best_d = d;
          best = &v;
        }
      }
    }
  }
  if (best == nullptr) return std::nullopt;
  PlaneMatch match;
  match.voxel = best->key;
  match.normal_W = best->shape.normal;
  match.centroid_W = best->shape.centroid;
  match.signed_distance_m = best_d;
  match.shape = best->shape;
  return match;
}

std::vector<Eigen::Vector3d> VoxelMap::KNearest(const Eigen::Vector3d& q_W, int k) const {
  return KNearest(q_W, k, params_.neighbour_radius_m);
}

std::vector<Eigen::Vector3d> VoxelMap::KNearest(const Eigen::Vector3d& q_W, int k,
                                                double radius_m) const {
  std::vector<Eigen::Vector3d> out;
  const double s = params_.voxel_size_m;
  const double r = std::min(radius_m, 3.0 * s);
  if (k <= 0 || !(r > 0.0) || !HasVoxelKey(q_W, s)) return out;
  const Eigen::Vector3d lo = q_W.array() - r;
  const Eigen::Vector3d hi = q_W.array() + r;
  if (!HasVoxelKey(lo, s) || !HasVoxelKey(hi, s)) return out;
  const VoxelKey a = VoxelKeyOf(lo, s);
  const VoxelKey b = VoxelKeyOf(hi, s);

  struct Candidate {
    double d2;
    const Eigen::Vector3d* p;
  };
  const auto closer = [](const Candidate& x, const Candidate& y) {
    if (x.d2 != y.d2) return x.d2 < y.d2;
    return LexLess(*x.p, *y.p);
  };
  // A bounded max-heap of the k best so far.
  std::vector<Candidate> heap;
  heap.reserve(static_cast<std::size_t>(k) + 1);
  const double r2 = r * r;
  // Voxels meeting the ball, nearest box first, so the k-th distance
  // tightens early and later boxes are skipped whole. r ≤ 3 s bounds the
  // block to 7³ voxels.
  struct Box {
    double gap2;  // squared distance from q to the voxel's box, m²
    VoxelKey key;
  };
  std::array<Box, 343> boxes;
  std::size_t num_boxes = 0;
  for (std::int32_t x = a.x; x <= b.x; ++x) {
    for (std::int32_t y = a.y; y <= b.y; ++y) {
      for (std::int32_t z = a.z; z <= b.z; ++z) {
        const Eigen::Vector3d box_lo = Eigen::Vector3d(x, y, z) * s;
        const Eigen::Vector3d gap =
            (box_lo - q_W).cwiseMax(q_W - (box_lo.array() + s).matrix()).cwiseMax(0.0);
        const double gap2 = gap.squaredNorm();
        if (gap2 <= r2 && num_boxes < boxes.size()) boxes[num_boxes++] = {gap2, {x, y, z}};
      }
    }
  }
  std::sort(boxes.begin(), boxes.begin() + static_cast<std::ptrdiff_t>(num_boxes),
            [](const Box& u, const Box& v) { return u.gap2 < v.gap2; });
  for (std::size_t i = 0; i < num_boxes; ++i) {
    const double bound = static_cast<int>(heap.size()) < k ? r2 : heap.front().d2;
    if (boxes[i].gap2 > bound) break;
    const auto it = voxels_.find(boxes[i].key);
    if (it == voxels_.end()) continue;
    for (const Eigen::Vector3d& p : it->second.points) {
      const Candidate c{(p - q_W).squaredNorm(), &p};
      if (c.d2 > r2) continue;
      if (static_cast<int>(heap.size()) < k) {
        heap.push_back(c);
        std::push_heap(heap.begin(), heap.end(), closer);
      } else if (closer(c, heap.front())) {
        std::pop_heap(heap.begin(), heap.end(), closer);
        heap.back() = c;
        std::push_heap(heap.begin(), heap.end(), closer);
      }
    }
  }
  std::sort_heap(heap.begin(), heap.end(), closer);
  out.reserve(heap.size());
  for (const Candidate& c : heap) out.push_back(*c.p);
  return out;
}

const Voxel* VoxelMap::Find(const VoxelKey& key) const {
  const auto it = voxels_.find(key);
  return it == voxels_.end() ? nullptr : &it->second;
}

std::vector<const Voxel*> VoxelMap::Voxels() const {
  std::vector<const Voxel*> out;
  out.reserve(voxels_.size());
  for (const auto& [key, v] : voxels_) out.push_back(&v);
  std::sort(out.begin(), out.end(), [](const Voxel* a, const Voxel* b) { return a->key < b->key; });
  return out;
}

std::size_t VoxelMap::num_points() const {
  std::size_t n = 0;
  for (const auto& [key, v] : voxels_) n += v.points.size();
  return n;
}

}  // namespace gauntlet::estimator
