// Cohesion laws against their formulas (formulas.md 5 and 11), each recomputed here from geometry
// or from the Hamaker potential in another algebraic form and in long double.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include <dempack/contact/cohesion/sjkr.hpp>
#include <dempack/contact/cohesion/sum.hpp>
#include <dempack/contact/cohesion/vdw.hpp>
#include <dempack/contact/models.hpp>

#include "contact/theory.hpp"

using namespace dempack;
using namespace dempack::test;

namespace {

using ld = long double;
constexpr ld pi_ld = std::numbers::pi_v<long double>;

/// Pair geometry of spheres ri, rj at centre distance r along x, at rest.
ContactGeometry pair_at(double r, double ri, double rj) {
  const double m = 1e-8;
  return pair_geometry(Vec3(r, 0, 0), r, ri, rj, m, m, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 1e-9);
}

ContactGeometry wall_at(double r, double ri) {
  return wall_geometry(Vec3(0, 0, 1), r, ri, 1e-8, Vec3::Zero(), Vec3::Zero(), 1e-9);
}

PairProperties props(double hamaker = 21.1e-20, double h_min = 1e-10, double k = 1e5) {
  Material m;
  m.hamaker_constant = hamaker;
  m.min_separation = h_min;
  m.cohesion_energy_density = k;
  return PairProperties::make(m, m);
}

/// Intersection circle of two spheres at distance r: a^2 = R_i^2 - x^2 with x = (r^2 + R_i^2 - R_j^2) / (2 r)
/// the distance from i's centre to the circle's plane.
ld intersection_area(ld r, ld ri, ld rj) {
  const ld x = (r * r + ri * ri - rj * rj) / (2 * r);
  return pi_ld * (ri * ri - x * x);
}

/// Hamaker sphere-sphere potential U(r) (formulas.md 11), J.
ld hamaker_potential(ld a, ld r, ld ri, ld rj) {
  const ld sp = r * r - (ri + rj) * (ri + rj), sm = r * r - (ri - rj) * (ri - rj);
  return -a / 6 * (2 * ri * rj / sp + 2 * ri * rj / sm + std::log(sp / sm));
}

/// -dU/dr of that potential, differentiated by hand: the force on i along n, N.
ld hamaker_force(ld a, ld r, ld ri, ld rj) {
  const ld sp = r * r - (ri + rj) * (ri + rj), sm = r * r - (ri - rj) * (ri - rj);
  return a / 6 * (-4 * ri * rj * r / (sp * sp) - 4 * ri * rj * r / (sm * sm) + 2 * r / sp - 2 * r / sm);
}

/// Sphere-plane potential U(h) = -A/6 [R/h + R/(h + 2R) + ln(h / (h + 2R))] and its -dU/dh.
ld hamaker_wall_potential(ld a, ld h, ld ri) { return -a / 6 * (ri / h + ri / (h + 2 * ri) + std::log(h / (h + 2 * ri))); }
ld hamaker_wall_force(ld a, ld h, ld ri) {
  return a / 6 * (-ri / (h * h) - ri / ((h + 2 * ri) * (h + 2 * ri)) + 1 / h - 1 / (h + 2 * ri));
}

/// Central difference of order h^4 (Richardson of two central differences).
template <class F>
ld derivative(F f, ld x, ld step) {
  const ld d1 = (f(x + step) - f(x - step)) / (2 * step);
  const ld d2 = (f(x + 2 * step) - f(x - 2 * step)) / (4 * step);
  return (4 * d1 - d2) / 3;
}

double rel(ld a, ld b) { return static_cast<double>(std::fabs((a - b) / b)); }

}  // namespace

TEST_CASE("sJKR: F = -k A with A the intersection circle of the undeformed spheres (formulas.md 5, LIGGGHTS sjkr)") {
  // The law's product formula for A against a^2 = R_i^2 - x^2 from the geometry, for equal and
  // unequal spheres at three overlaps. The paper's Eq. 8 lacks the minus: that would be repulsive.
  const auto p = SimplifiedJkr::make(props(), ContactOptions{});
  for (const auto& [ri, rj] : {std::pair{75e-6, 75e-6}, std::pair{75e-6, 120e-6}}) {
    for (const double d_over_r : {1e-4, 1e-3, 1e-2}) {
      const double r = ri + rj - d_over_r * ri;
      const ContactGeometry g = pair_at(r, ri, rj);
      const ld expected = -static_cast<ld>(p.energy_density) * intersection_area(g.distance, ri, rj);
      CAPTURE(ri);
      CAPTURE(rj);
      CAPTURE(d_over_r);
      CHECK(SimplifiedJkr::force(p, g) < 0);
      CHECK(rel(SimplifiedJkr::force(p, g), expected) < 1e-12);
    }
  }
}

TEST_CASE("sJKR at a wall: A = pi (R^2 - r^2), r the centre-wall distance, and sjkr2 areas 4 pi R* delta and 2 pi R delta") {
  ContactOptions o2;
  o2.sjkr2_area = true;
  const auto p1 = SimplifiedJkr::make(props(), ContactOptions{});
  const auto p2 = SimplifiedJkr::make(props(), o2);
  const double ri = 75e-6, rj = 120e-6;
  for (const double d_over_r : {1e-4, 1e-3, 1e-2}) {
    const double delta = d_over_r * ri;
    const ContactGeometry w = wall_at(ri - delta, ri);
    const ld rw = w.distance;
    CHECK(rel(SimplifiedJkr::force(p1, w), -p1.energy_density * pi_ld * (ri * ri - rw * rw)) < 1e-12);
    CHECK(rel(SimplifiedJkr::force(p2, w), -p2.energy_density * 2 * pi_ld * ri * w.overlap) < 1e-12);
    const ContactGeometry g = pair_at(ri + rj - delta, ri, rj);
    const ld r_eff = static_cast<ld>(ri) * rj / (static_cast<ld>(ri) + rj);
    CHECK(rel(SimplifiedJkr::force(p2, g), -p2.energy_density * 4 * pi_ld * r_eff * g.overlap) < 1e-12);
  }
}

TEST_CASE("sJKR acts only while touching: zero at and beyond contact, range 0") {
  const auto p = SimplifiedJkr::make(props(), ContactOptions{});
  const double ri = 75e-6;
  CHECK(SimplifiedJkr::force(p, pair_at(2 * ri, ri, ri)) == 0.0);          // r = R_i + R_j: not touching
  CHECK(SimplifiedJkr::force(p, pair_at(2 * ri + 1e-9, ri, ri)) == 0.0);
  CHECK(SimplifiedJkr::force(p, wall_at(ri + 1e-9, ri)) == 0.0);
  CHECK(SimplifiedJkr::range(p, ri, ri) == 0.0);
}

TEST_CASE("vdW equals the Hamaker sphere-sphere force, Eq. 9, at four gaps (1e-12) and -dU/dr numerically") {
  // Reference: -dU/dr of the Hamaker potential differentiated by hand in r (not in the law's
  // h, S1, S2 form) in long double; then a numerical derivative of U itself.
  const auto p = VanDerWaals::make(props(), ContactOptions{});
  for (const auto& [ri, rj] : {std::pair{75e-6, 75e-6}, std::pair{75e-6, 120e-6}}) {
    for (const double h : {1.5e-10, 1e-9, 3e-9, 9e-9}) {
      const ContactGeometry g = pair_at(ri + rj + h, ri, rj);
      const ld r = g.distance;   // the double actually used, so both sides see the same gap
      const ld f_ref = hamaker_force(p.hamaker_constant, r, ri, rj);
      const ld f_num = derivative([&](ld x) { return -hamaker_potential(p.hamaker_constant, x, ri, rj); }, r,
                                  1e-4L * (r - ri - rj));
      const double f = VanDerWaals::force(p, g);
      CAPTURE(ri);
      CAPTURE(rj);
      CAPTURE(h);
      CHECK(f < 0);
      CHECK(rel(f, f_ref) < 1e-12);
      CHECK(rel(f, f_num) < 1e-8);
    }
  }
}

TEST_CASE("vdW at a wall equals the sphere-plane Hamaker force -2 A R^3 / (3 h^2 (h + 2R)^2) = -dU/dh") {
  const auto p = VanDerWaals::make(props(), ContactOptions{});
  const double ri = 75e-6;
  for (const double h : {1.5e-10, 1e-9, 3e-9, 9e-9}) {
    const ContactGeometry g = wall_at(ri + h, ri);
    const ld hh = g.distance - static_cast<ld>(ri);
    const ld f_ref = hamaker_wall_force(p.hamaker_constant, hh, ri);
    const ld f_num = derivative([&](ld x) { return -hamaker_wall_potential(p.hamaker_constant, x, ri); }, hh, 1e-4L * hh);
    CAPTURE(h);
    CHECK(rel(VanDerWaals::force(p, g), f_ref) < 1e-12);
    CHECK(rel(VanDerWaals::force(p, g), f_num) < 1e-8);
  }
}

TEST_CASE("vdW Derjaguin limit: F -> -A R* / (6 h^2) for h << R (pair), -A R / (6 h^2) at a wall") {
  // The relative deviation from the Derjaguin form is of order h/R: below 1e-4 at h/R = 1e-5,
  // while a factor-of-2 error in R* (R instead of R/2) would be 100%.
  const auto p = VanDerWaals::make(props(), ContactOptions{});
  const double ri = 75e-6, rj = 120e-6, h = 7.5e-10;
  const double r_eff = ri * rj / (ri + rj);
  CHECK(relative_error(VanDerWaals::force(p, pair_at(ri + rj + h, ri, rj)),
                       -p.hamaker_constant * r_eff / (6 * h * h)) < 1e-4);
  CHECK(relative_error(VanDerWaals::force(p, wall_at(ri + h, ri)), -p.hamaker_constant * ri / (6 * h * h)) < 1e-4);
}

TEST_CASE("vdW is finite and continuous at h -> 0 (h_eff = max(h, h_min)), constant through overlap, zero beyond the cut-off") {
  const auto p = VanDerWaals::make(props(), ContactOptions{});
  const double ri = 75e-6, rj = 75e-6, h_min = p.min_separation;
  const double f_min = VanDerWaals::pair_force_at(p.hamaker_constant, h_min, ri, rj);
  // Eq. 10: with A = 24 pi k h_min^2 the force at h_min is about the DMT pull-off 4 pi k R*
  // (formulas.md 11: 1.32e-4 N for a 75 um pair).
  CHECK(relative_error(f_min, -1.32e-4) < 5e-3);
  // Below h_min, through h = 0 and into overlap, the force stays F(h_min): finite and continuous.
  for (const double h : {0.999999 * h_min, 0.5 * h_min, 0.0, -1e-9, -1e-8}) {
    CAPTURE(h);
    const double f = VanDerWaals::force(p, pair_at(ri + rj + h, ri, rj));
    CHECK(std::isfinite(f));
    CHECK(relative_error(f, f_min) < 1e-9);
  }
  CHECK(relative_error(VanDerWaals::force(p, pair_at(ri + rj + 1.000001 * h_min, ri, rj)), f_min) < 1e-5);
  CHECK(relative_error(VanDerWaals::force(p, wall_at(ri - 1e-9, ri)),
                       VanDerWaals::wall_force_at(p.hamaker_constant, h_min, ri)) < 1e-12);
  // The cut-off h_max = 100 h_min (default) leaves 1e-4 of the peak; beyond it the force is zero.
  const double h_max = 100 * h_min;
  CHECK(relative_error(VanDerWaals::range(p, ri, rj), h_max) < 1e-15);
  const double f_in = VanDerWaals::force(p, pair_at(ri + rj + 0.999 * h_max, ri, rj));
  CHECK(f_in < 0);
  CHECK(std::abs(f_in / f_min) < 1.1e-4);
  CHECK(VanDerWaals::force(p, pair_at(ri + rj + 1.001 * h_max, ri, rj)) == 0.0);
  CHECK(VanDerWaals::force(p, wall_at(ri + 1.001 * h_max, ri)) == 0.0);
}

TEST_CASE("CohesionSum<sJKR, vdW>: forces add, range is the larger, names join") {
  using Sum = CohesionSum<SimplifiedJkr, VanDerWaals>;
  const PairProperties pp = props();
  const auto ps = Sum::make(pp, ContactOptions{});
  const auto pj = SimplifiedJkr::make(pp, ContactOptions{});
  const auto pv = VanDerWaals::make(pp, ContactOptions{});
  const double ri = 75e-6, rj = 120e-6;
  for (const double h : {-1e-8, -1e-9, 5e-10, 5e-9}) {
    const ContactGeometry g = pair_at(ri + rj + h, ri, rj);
    CHECK(Sum::force(ps, g) == SimplifiedJkr::force(pj, g) + VanDerWaals::force(pv, g));
  }
  CHECK(Sum::range(ps, ri, rj) == VanDerWaals::range(pv, ri, rj));
  CHECK(Sum::name == "sjkr+vdw");
}

TEST_CASE("ContactModel with vdW: a pair across a gap gets only the cohesion force, along n, and no history") {
  // A non-touching pair within range feels F_vdW(h) along n on i and nothing else (formulas.md 11).
  Material m;
  const auto p = HertzVdwModel::make(m, m);
  const double ri = 75e-6, h = 2e-9;
  const Vec3 n = Vec3(1, 2, 2) / 3.0;
  const double r = 2 * ri + h;
  const double mass = sphere_mass(m.density, ri);
  const ContactGeometry g = pair_geometry(r * n, r, ri, ri, mass, mass, Vec3(0.01, 0, 0), Vec3::Zero(),
                                          Vec3(0, 50, 0), Vec3::Zero(), 1e-9);
  HertzVdwModel::History hist;
  hist.tangential.displacement = Vec3(0, 1e-9, 0);
  const PairForce f = HertzVdwModel::evaluate(p, g, hist);
  CHECK_FALSE(f.touching);
  const double expected = VanDerWaals::pair_force_at(m.hamaker_constant, g.gap(), ri, ri);
  CHECK(relative_error(f.normal_force, expected) < 1e-14);
  CHECK((f.force - expected * n).norm() < 1e-14 * std::abs(expected));
  CHECK(f.torque_i.norm() == 0.0);
  CHECK(f.torque_j.norm() == 0.0);
  CHECK(hist.tangential.displacement.norm() == 0.0);   // reset on separation (default)
}
