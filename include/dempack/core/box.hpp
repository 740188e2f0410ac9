#pragma once
// The container: an axis-aligned box, whose six faces are fixed planar walls (LIGGGHTS fix
// wall/gran primitive xplane/yplane/zplane, one per face; formulas.md section 7). Inside the box
// each plane acts on its inner side. In core/ because every layer uses it (setup places spheres in
// it, the solver's walls are its faces, io reads it and analysis measures in it); walls/box.hpp
// includes it.
#include <array>
#include <string>

#include <dempack/core/error.hpp>
#include <dempack/core/vec3.hpp>

namespace dempack {

struct Box {
  Vec3 lo = Vec3::Zero();   ///< m
  Vec3 hi = Vec3::Zero();   ///< m

  static constexpr int wall_count = 6;

  Vec3 extent() const { return hi - lo; }
  double volume() const { const Vec3 e = extent(); return e.x() * e.y() * e.z(); }

  /// Wall w: axis w / 2, lower face for even w. Centre-to-wall distance of a point x.
  double wall_distance(int w, const Vec3& x) const noexcept {
    const int axis = w >> 1;
    return (w & 1) ? hi[axis] - x[axis] : x[axis] - lo[axis];
  }
  /// Unit normal of wall w, pointing into the box (from the wall to the particle).
  static Vec3 wall_normal(int w) noexcept {
    Vec3 n = Vec3::Zero();
    n[w >> 1] = (w & 1) ? -1.0 : 1.0;
    return n;
  }

  /// Whether coordinate x on `axis` lies in the box, its faces included (false for NaN).
  bool contains(int axis, double x) const noexcept { return x >= lo[axis] && x <= hi[axis]; }

  /// Refuses a centre outside the box by the first coordinate out: "`who` position z = V: centre
  /// outside the box [lo, hi]`unit`". The one set-up check of every layer that takes a bed.
  void require_inside(const std::string& who, const Vec3& x, const std::string& unit = "") const {
    for (int a = 0; a < 3; ++a)
      require(contains(a, x[a]), who + " position " + "xyz"[a], x[a],
              "centre outside the box [" + format_value(lo[a]) + ", " + format_value(hi[a]) + "]" + unit);
  }

  void validate() const {
    static const char* names[3] = {"box.x", "box.y", "box.z"};
    for (int a = 0; a < 3; ++a)
      require(hi[a] > lo[a], std::string(names[a]) + " extent", hi[a] - lo[a], "must be > 0 (hi > lo)");
  }
};

}  // namespace dempack
