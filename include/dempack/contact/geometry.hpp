#pragma once
// The geometry and kinematics of one contact (T = double) or of a pack of contacts (T = a pack),
// computed once and read by every law (formulas.md section 0). Conventions follow LIGGGHTS so that
// the codes can be compared:
//   n points from j to i (from the wall to the particle); overlap > 0 while touching;
//   v_n = (v_i - v_j) . n is negative on approach.
#include <dempack/core/vec3.hpp>
#include <dempack/simd/pack.hpp>

namespace dempack {

template <class T>
struct ContactGeometryOf {
  vec3_t<T> normal;      ///< unit vector from j (or the wall) to i
  T distance;            ///< centre-centre (or centre-wall) distance r, m
  T overlap;             ///< delta = R_i + R_j - r (wall: R_i - r), m; negative = gap
  T radius_i;            ///< R_i, m
  T radius_j;            ///< R_j, m; 0 for a wall
  T radius_eff;          ///< R* = R_i R_j / (R_i + R_j); R_i for a wall
  T mass_eff;            ///< m* = m_i m_j / (m_i + m_j); m_i for a wall, kg
  T arm_i;               ///< c_i = R_i - delta/2, lever arm of the tangential force on i, m
  T arm_j;               ///< c_j = R_j - delta/2 (0 for a wall)
  T v_normal;            ///< v_n, m/s
  vec3_t<T> v_slip;      ///< v_tr = v_t - (c_i w_i + c_j w_j) x n, slip velocity at the contact, m/s
  vec3_t<T> w_rel;       ///< w_i - w_j (wall: w_i), rad/s
  double dt;             ///< time step, s (the same for every lane)
  bool wall;             ///< a particle-wall contact (a pack holds pairs or walls, never both)

  /// Surface gap h = -overlap, m.
  DEMPACK_LANES_INLINE T gap() const noexcept { return -overlap; }
  /// LIGGGHTS' touch test: strict for pairs, gap <= 0 for walls.
  DEMPACK_LANES_INLINE mask_t<T> touching() const noexcept { return wall ? overlap >= T(0.0) : overlap > T(0.0); }
};
using ContactGeometry = ContactGeometryOf<double>;

/// R* = R_i R_j / (R_i + R_j), or m* of two masses: the one expression every caller uses, so that
/// a value cached per pair has the bits pair_geometry() computes.
inline double effective(double a, double b) noexcept { return a * b / (a + b); }

/// Geometry of the pair (i, j) from d = x_i - x_j, r = |d| > 0, and the pair's R* and m*
/// (effective() of the radii and masses).
template <class T>
DEMPACK_LANES_INLINE ContactGeometryOf<T> pair_geometry_of(const vec3_t<T>& d, const T& r, const T& ri, const T& rj,
                                                           const T& r_eff, const T& m_eff, const vec3_t<T>& vi,
                                                           const vec3_t<T>& vj, const vec3_t<T>& wi,
                                                           const vec3_t<T>& wj, double dt) noexcept {
  using V = vec3_t<T>;
  ContactGeometryOf<T> g;
  const T inv_r = 1.0 / r;   // one division, not three (the batched loop's throughput is in its divider)
  g.normal = d * inv_r;
  g.distance = r;
  g.overlap = ri + rj - r;
  g.radius_i = ri;
  g.radius_j = rj;
  g.radius_eff = r_eff;
  g.mass_eff = m_eff;
  g.arm_i = ri - 0.5 * g.overlap;
  g.arm_j = rj - 0.5 * g.overlap;
  const V vr = vi - vj;
  g.v_normal = vr.dot(g.normal);
  const V vt = vr - g.v_normal * g.normal;
  const V spin = g.arm_i * wi + g.arm_j * wj;
  g.v_slip = vt - spin.cross(g.normal);
  g.w_rel = wi - wj;
  g.dt = dt;
  g.wall = false;
  return g;
}

/// Geometry of particle i against a fixed plane; `normal` points from the wall to the particle and
/// `r` is the centre-wall distance. The wall has R* = R_i, m* = m_i and zero velocity (section 7).
template <class T>
DEMPACK_LANES_INLINE ContactGeometryOf<T> wall_geometry_of(const vec3_t<T>& normal, const T& r, const T& ri,
                                                           const T& mi, const vec3_t<T>& vi, const vec3_t<T>& wi,
                                                           double dt) noexcept {
  using V = vec3_t<T>;
  ContactGeometryOf<T> g;
  g.normal = normal;
  g.distance = r;
  g.overlap = ri - r;
  g.radius_i = ri;
  g.radius_j = T(0.0);
  g.radius_eff = ri;
  g.mass_eff = mi;
  g.arm_i = ri - 0.5 * g.overlap;
  g.arm_j = T(0.0);
  g.v_normal = vi.dot(normal);
  const V vt = vi - g.v_normal * normal;
  const V spin = g.arm_i * wi;
  g.v_slip = vt - spin.cross(normal);
  g.w_rel = wi;
  g.dt = dt;
  g.wall = true;
  return g;
}

/// Geometry of the pair (i, j); `d` = x_i - x_j, r = |d| > 0.
inline ContactGeometry pair_geometry(const Vec3& d, double r, double ri, double rj, double mi, double mj,
                                     const Vec3& vi, const Vec3& vj, const Vec3& wi, const Vec3& wj,
                                     double dt) noexcept {
  return pair_geometry_of<double>(d, r, ri, rj, effective(ri, rj), effective(mi, mj), vi, vj, wi, wj, dt);
}

/// Geometry of particle i against a fixed plane (see wall_geometry_of).
inline ContactGeometry wall_geometry(const Vec3& normal, double r, double ri, double mi, const Vec3& vi,
                                     const Vec3& wi, double dt) noexcept {
  return wall_geometry_of<double>(normal, r, ri, mi, vi, wi, dt);
}

}  // namespace dempack
