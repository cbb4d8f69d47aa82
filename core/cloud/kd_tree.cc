#include "core/cloud/kd_tree.h"

#include <algorithm>

namespace whiteout::cloud {
namespace {

// Leaves this small keep the scan in a leaf cheaper than one more level of descent.
constexpr int32_t kLeafSize = 8;

}  // namespace

KdTree::KdTree(std::vector<MapPoint> points) : points_(std::move(points)) {
  if (points_.empty()) return;
  nodes_.reserve(2 * (points_.size() / kLeafSize + 1));
  Build(0, static_cast<int32_t>(points_.size()));
}

int32_t KdTree::Build(int32_t begin, int32_t end) {
  const int32_t id = static_cast<int32_t>(nodes_.size());
  nodes_.push_back({begin, end, -1, 0.0f, -1, -1});
  if (end - begin <= kLeafSize) return id;
  // Split the widest extent at the median.
  Eigen::Vector3f lo = points_[begin].position, hi = lo;
  for (int32_t i = begin + 1; i < end; ++i) {
    lo = lo.cwiseMin(points_[i].position);
    hi = hi.cwiseMax(points_[i].position);
  }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const int32_t mid = begin + (end - begin) / 2;
  std::nth_element(points_.begin() + begin, points_.begin() + mid, points_.begin() + end,
                   [axis](const MapPoint& a, const MapPoint& b) { return a.position[axis] < b.position[axis]; });
  const float split = points_[mid].position[axis];
  const int32_t left = Build(begin, mid);
  const int32_t right = Build(mid, end);
  Node& n = nodes_[id];
  n.axis = axis;
  n.split = split;
  n.left = left;
  n.right = right;
  return id;
}

void KdTree::Search(int32_t node, const Eigen::Vector3f& q, Neighbor* best) const {
  const Node& n = nodes_[node];
  if (n.axis < 0) {
    for (int32_t i = n.begin; i < n.end; ++i) {
      const float d2 = (points_[i].position - q).squaredNorm();
      if (d2 <= best->distance_sq_m2) {
        best->distance_sq_m2 = d2;
        best->point = &points_[i];
      }
    }
    return;
  }
  const float diff = q[n.axis] - n.split;
  const int32_t near = diff < 0.0f ? n.left : n.right;
  const int32_t far = diff < 0.0f ? n.right : n.left;
  Search(near, q, best);
  // Every point beyond the split plane is at least |diff| away.
  if (diff * diff <= best->distance_sq_m2) Search(far, q, best);
}

void KdTree::SearchTwo(int32_t node, const Eigen::Vector3f& q, TwoNearest* best) const {
  const Node& n = nodes_[node];
  if (n.axis < 0) {
    for (int32_t i = n.begin; i < n.end; ++i) {
      const float d2 = (points_[i].position - q).squaredNorm();
      if (d2 < best->second_sq_m2) {
        if (d2 < best->first_sq_m2 || best->first == nullptr) {
          if (best->first != nullptr) best->second_sq_m2 = best->first_sq_m2;
          best->first_sq_m2 = d2;
          best->first = &points_[i];
        } else {
          best->second_sq_m2 = d2;
        }
      }
    }
    return;
  }
  const float diff = q[n.axis] - n.split;
  const int32_t near = diff < 0.0f ? n.left : n.right;
  const int32_t far = diff < 0.0f ? n.right : n.left;
  SearchTwo(near, q, best);
  if (diff * diff < best->second_sq_m2) SearchTwo(far, q, best);
}

KdTree::TwoNearest KdTree::NearestTwo(const Eigen::Vector3f& q, float radius_m) const {
  TwoNearest best;
  best.first_sq_m2 = best.second_sq_m2 = radius_m * radius_m;
  if (!nodes_.empty()) SearchTwo(0, q, &best);
  if (best.first == nullptr) best.first_sq_m2 = best.second_sq_m2;
  return best;
}

KdTree::Neighbor KdTree::Nearest(const Eigen::Vector3f& q, float max_distance_m) const {
  Neighbor best;
  if (nodes_.empty()) return best;
  best.distance_sq_m2 = max_distance_m * max_distance_m;
  Search(0, q, &best);
  if (best.point == nullptr) best.distance_sq_m2 = 0.0f;
  return best;
}

}  // namespace whiteout::cloud
