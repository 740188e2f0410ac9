#pragma once
// The geometry and kinematics of one contact, computed once and read by every law
// (formulas.md section 0). Conventions follow LIGGGHTS so that the codes can be compared:
//   n points from j to i (from the wall to the particle); overlap > 0 while touching;
//   v_n = (v_i - v_j) . n is negative on approach.
#include <dempack/core/vec3.hpp>

namespace dempack {

struct ContactGeometry {
  Vec3 normal;           ///< unit vector from j (or the wall) to i
  double distance;       ///< centre-centre (or centre-wall) distance r, m
  double overlap;        ///< delta = R_i + R_j - r (wall: R_i - r), m; negative = gap
  double radius_i;       ///< R_i, m
  double radius_j;       ///< R_j, m; 0 for a wall
  double radius_eff;     ///< R* = R_i R_j / (R_i + R_j); R_i for a wall
  double mass_eff;       ///< m* = m_i m_j / (m_i + m_j); m_i for a wall, kg
  double arm_i;          ///< c_i = R_i - delta/2, lever arm of the tangential force on i, m
  double arm_j;          ///< c_j = R_j - delta/2 (0 for a wall)
  double v_normal;       ///< v_n, m/s
  Vec3 v_slip;           ///< v_tr = v_t - (c_i w_i + c_j w_j) x n, slip velocity at the contact, m/s
  Vec3 w_rel;            ///< w_i - w_j (wall: w_i), rad/s
  double dt;             ///< time step, s
  bool wall;             ///< true for a particle-wall contact

  /// Surface gap h = -overlap, m.
  double gap() const noexcept { return -overlap; }
  /// LIGGGHTS' touch test: strict for pairs, gap <= 0 for walls.
  bool touching() const noexcept { return wall ? overlap >= 0 : overlap > 0; }
};

/// R* = R_i R_j / (R_i + R_j), or m* of two masses: the one expression every caller uses, so that
/// a value cached per pair has the bits pair_geometry() computes.
inline double effective(double a, double b) noexcept { return a * b / (a + b); }

/// Geometry of the pair (i, j); `d` = x_i - x_j, r = |d| > 0.
inline ContactGeometry pair_geometry(const Vec3& d, double r, double ri, double rj, double mi, double mj,
                                     const Vec3& vi, const Vec3& vj, const Vec3& wi, const Vec3& wj,
                                     double dt) noexcept {
  ContactGeometry g;
  g.normal = d * (1.0 / r);   // one division, not three (the batch kernel's throughput is in its divider)
  g.distance = r;
  g.overlap = ri + rj - r;
  g.radius_i = ri;
  g.radius_j = rj;
  g.radius_eff = effective(ri, rj);
  g.mass_eff = effective(mi, mj);
  g.arm_i = ri - 0.5 * g.overlap;
  g.arm_j = rj - 0.5 * g.overlap;
  const Vec3 vr = vi - vj;
  g.v_normal = vr.dot(g.normal);
  const Vec3 vt = vr - g.v_normal * g.normal;
  g.v_slip = vt - (g.arm_i * wi + g.arm_j * wj).cross(g.normal);
  g.w_rel = wi - wj;
  g.dt = dt;
  g.wall = false;
  return g;
}

/// Geometry of particle i against a fixed plane; `normal` points from the wall to the particle and
/// `r` is the centre-wall distance. The wall has R* = R_i, m* = m_i and zero velocity (section 7).
inline ContactGeometry wall_geometry(const Vec3& normal, double r, double ri, double mi, const Vec3& vi,
                                     const Vec3& wi, double dt) noexcept {
  ContactGeometry g;
  g.normal = normal;
  g.distance = r;
  g.overlap = ri - r;
  g.radius_i = ri;
  g.radius_j = 0;
  g.radius_eff = ri;
  g.mass_eff = mi;
  g.arm_i = ri - 0.5 * g.overlap;
  g.arm_j = 0;
  g.v_normal = vi.dot(normal);
  const Vec3 vt = vi - g.v_normal * normal;
  g.v_slip = vt - (g.arm_i * wi).cross(normal);
  g.w_rel = wi;
  g.dt = dt;
  g.wall = true;
  return g;
}

}  // namespace dempack
