// Distances between segments and boxes in the plane: the inchworm's capsule tests.
// Inline: these sit in the sampler's innermost loop.
#pragma once

#include <algorithm>

namespace cspz::detail {

struct Vec2 {
  double x, y;
};

inline double cross(Vec2 o, Vec2 a, Vec2 b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

// Squared distance from point p to segment ab (a == b allowed).
inline double point_segment_dist2(Vec2 p, Vec2 a, Vec2 b) {
  const double ux = b.x - a.x, uy = b.y - a.y;
  const double wx = p.x - a.x, wy = p.y - a.y;
  const double len2 = ux * ux + uy * uy;
  double t = len2 > 0 ? (wx * ux + wy * uy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double dx = wx - t * ux, dy = wy - t * uy;
  return dx * dx + dy * dy;
}

// True when segments ab and cd share a point (crossing or touching).
inline bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const double d1 = cross(c, d, a), d2 = cross(c, d, b);
  const double d3 = cross(a, b, c), d4 = cross(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  // Collinear or touching cases: an endpoint on the other segment.
  return (d1 == 0 && point_segment_dist2(a, c, d) == 0) || (d2 == 0 && point_segment_dist2(b, c, d) == 0) ||
         (d3 == 0 && point_segment_dist2(c, a, b) == 0) || (d4 == 0 && point_segment_dist2(d, a, b) == 0);
}

// Squared distance between segments ab and cd: 0 when they meet, otherwise attained at an
// endpoint of one of them.
inline double segment_segment_dist2(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  if (segments_intersect(a, b, c, d)) return 0.0;
  return std::min(std::min(point_segment_dist2(a, c, d), point_segment_dist2(b, c, d)),
                  std::min(point_segment_dist2(c, a, b), point_segment_dist2(d, a, b)));
}

struct Box2 {
  double x_min, x_max, y_min, y_max;
};

inline double point_box_dist2(Vec2 p, const Box2& box) {
  const double dx = std::max({box.x_min - p.x, 0.0, p.x - box.x_max});
  const double dy = std::max({box.y_min - p.y, 0.0, p.y - box.y_max});
  return dx * dx + dy * dy;
}

// True when segment ab comes closer than r to the box (distance < r).
inline bool segment_near_box(Vec2 a, Vec2 b, const Box2& box, double r) {
  // Separated along x or y by at least r: far.
  if (std::min(a.x, b.x) >= box.x_max + r || std::max(a.x, b.x) <= box.x_min - r) return false;
  if (std::min(a.y, b.y) >= box.y_max + r || std::max(a.y, b.y) <= box.y_min - r) return false;
  const double r2 = r * r;
  if (point_box_dist2(a, box) < r2 || point_box_dist2(b, box) < r2) return true;
  const Vec2 corners[4] = {
      {box.x_min, box.y_min}, {box.x_max, box.y_min}, {box.x_max, box.y_max}, {box.x_min, box.y_max}};
  // The segment meets the box when its bounding box overlaps the box and the corners do not all
  // lie strictly on one side of its line.
  const bool overlap_x = std::min(a.x, b.x) <= box.x_max && std::max(a.x, b.x) >= box.x_min;
  const bool overlap_y = std::min(a.y, b.y) <= box.y_max && std::max(a.y, b.y) >= box.y_min;
  if (overlap_x && overlap_y) {
    int pos = 0, neg = 0;
    for (const Vec2& c : corners) {
      const double s = cross(a, b, c);
      pos += s > 0;
      neg += s < 0;
    }
    if (pos < 4 && neg < 4) return true;
  }
  for (const Vec2& c : corners) {
    if (point_segment_dist2(c, a, b) < r2) return true;
  }
  return false;
}

}  // namespace cspz::detail
