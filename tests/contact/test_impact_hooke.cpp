// Binary impacts with the linear (Hooke) law, integrated by the solver, against the damped linear
// oscillator: restitution and contact duration do not depend on the impact speed.
#include <doctest/doctest.h>

#include <dempack/contact/models.hpp>
#include <dempack/solver/impact.hpp>

#include "contact/theory.hpp"

using namespace dempack;
using namespace dempack::test;

namespace {

struct HookeCase {
  double stiffness, m_eff, zeta, r_eff;
};

/// Theory for the set-up: k_n from LIGGGHTS' first form (formulas.md 3) with the pair's or the
/// wall's R* and m*, and the damping ratio that the input e asks for.
HookeCase hooke_case(const ImpactSetup& s) {
  const double m = sphere_mass(s.material.density, s.radius);
  const double y = young_eff_same(s.material.young_modulus, s.material.poisson_ratio);
  double r_eff = s.wall ? s.radius : 0.5 * s.radius;
  double m_eff = s.wall ? m : 0.5 * m;
  if (s.radius_j > 0) {   // an unequal pair
    const double mj = sphere_mass(s.material.density, s.radius_j);
    r_eff = s.radius * s.radius_j / (s.radius + s.radius_j);
    m_eff = m * mj / (m + mj);
  }
  return {hooke_stiffness(r_eff, m_eff, y, s.material.characteristic_velocity), m_eff,
          damping_ratio_for(s.material.restitution), r_eff};
}

ImpactSetup head_on(double speed, double restitution, bool wall) {
  ImpactSetup s;
  s.speed = speed;
  s.wall = wall;
  s.material.restitution = restitution;
  const HookeCase c = hooke_case(s);
  const double t = hooke_duration(c.stiffness, c.m_eff, c.zeta);
  s.dt = t / 1000;
  s.start_gap = 0.01 * speed * t;
  return s;
}

}  // namespace

TEST_CASE("Hooke: restitution and duration pi/(omega_0 sqrt(1 - beta^2)) of the damped linear oscillator") {
  // gamma_n = -2 beta sqrt(m* k_n) is critical damping times zeta = -beta, so the contact lasts
  // pi / (omega_0 sqrt(1 - beta^2)) and e_out = exp(beta pi / sqrt(1 - beta^2)) = e_in, at any
  // speed. The paper's printed gamma_n (formulas.md 13.4) is 3.6x larger and fails both.
  for (const bool wall : {false, true}) {
    for (const double e : {0.3, 0.5, 0.75, 0.9, 1.0}) {
      for (const double v : {0.01, 0.1, 1.0}) {
        const ImpactSetup s = head_on(v, e, wall);
        const HookeCase c = hooke_case(s);
        const ImpactResult r = run_impact<HookeModel>(s);
        CAPTURE(wall);
        CAPTURE(e);
        CAPTURE(v);
        REQUIRE(r.separated);
        CHECK(relative_error(r.restitution, e) < 5e-3);
        CHECK(relative_error(r.contact_duration, hooke_duration(c.stiffness, c.m_eff, c.zeta)) < 5e-3);
      }
    }
  }
}

TEST_CASE("Hooke: peak overlap of the elastic spring equals Hertz's at the characteristic velocity") {
  // The LIGGGHTS k_n is built so that a linear spring hit at V has Hertz's delta_max: with
  // V = impact speed, delta_max = v sqrt(m*/k_n) = (15 m* V^2 / (16 Y* sqrt(R*)))^(2/5).
  for (const bool wall : {false, true}) {
    for (const double v : {0.1, 1.0}) {
      ImpactSetup s = head_on(v, 1.0, wall);
      s.material.characteristic_velocity = v;
      const HookeCase c = hooke_case(s);
      s.dt = hooke_duration(c.stiffness, c.m_eff, 0.0) / 1000;
      const ImpactResult r = run_impact<HookeModel>(s);
      const double m = sphere_mass(s.material.density, s.radius);
      const double y = young_eff_same(s.material.young_modulus, s.material.poisson_ratio);
      const double r_eff = wall ? s.radius : 0.5 * s.radius;
      const double m_eff = wall ? m : 0.5 * m;
      CAPTURE(wall);
      CAPTURE(v);
      CHECK(relative_error(r.max_overlap, hertz_max_overlap(r_eff, m_eff, y, v)) < 5e-3);
      CHECK(relative_error(r.energy_after, r.energy_before) < 1e-6);
    }
  }
}

TEST_CASE("formulas.md 3 and 12: Hooke numbers of a Table 1 iron pair, R = 75 um, V = 1 m/s") {
  // LIGGGHTS 3.8 runs: k_n = 2.825e5 N/m, contact 4.95e-7 s (pair), 5.69e-7 s (wall), e = 0.7498.
  const ImpactSetup pair_setup = head_on(0.1, 0.75, false);
  const HookeCase pair = hooke_case(pair_setup);
  CHECK(relative_error(pair.stiffness, 2.825e5) < 2e-4);   // the theory helper against LIGGGHTS' number
  // The library's k_n (the per-pair constant the solver caches) against the same numbers: the pair,
  // and the wall contact (R* = R, m* = m): 2^(3/5) of the pair's k_n, 4.28e5 N/m.
  const auto params = HookeModel::make(pair_setup.material, pair_setup.material);
  CHECK(relative_error(HookeModel::pair_constant(params, pair.r_eff, pair.m_eff), 2.825e5) < 2e-4);
  const HookeCase wall = hooke_case(head_on(0.1, 0.75, true));
  CHECK(relative_error(HookeModel::pair_constant(params, wall.r_eff, wall.m_eff), 2.825e5 * std::pow(2.0, 0.6)) < 2e-4);
  const ImpactResult r = run_impact<HookeModel>(pair_setup);
  CHECK(relative_error(r.contact_duration, 4.95e-7) < 1e-3);
  CHECK(relative_error(r.restitution, 0.75) < 5e-3);
  const ImpactResult w = run_impact<HookeModel>(head_on(0.1, 0.75, true));
  CHECK(relative_error(w.contact_duration, 5.69e-7) < 2e-3);
}

TEST_CASE("Hooke impact of unequal spheres, 75 and 120 um: k_n from the pair's R* and m* (the solver caches it per pair)") {
  // k_n = (16/15)^(4/5) (Y* sqrt(R*))^(4/5) (m* V^2)^(1/5) and t = pi / (omega_0 sqrt(1 - beta^2)),
  // omega_0 = sqrt(k_n / m*), with the unequal pair's R* and m*.
  for (const double e : {1.0, 0.5}) {
    CAPTURE(e);
    ImpactSetup s = head_on(0.1, e, false);
    s.radius_j = 120e-6;
    const HookeCase c = hooke_case(s);
    const double t = hooke_duration(c.stiffness, c.m_eff, c.zeta);
    s.dt = t / 1000;
    s.start_gap = 0.01 * s.speed * t;
    const ImpactResult r = run_impact<HookeModel>(s);
    REQUIRE(r.separated);
    CHECK(relative_error(r.restitution, e) < 2e-3);
    CHECK(relative_error(r.contact_duration, t) < 2e-3);
  }
}
