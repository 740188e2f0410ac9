// The solver's force bookkeeping checked against statics: in a column of spheres at rest on the
// floor, each contact carries the weight of the spheres above it (Newton's third law through the
// gather, with the right sign on each side of every pair); the diagnostics count what touches.
// Two spheres held by van der Waals (or simplified JKR) alone rest at the overlap where Hertz balances its plateau, and
// set rolling on each other they slow at the rate of the CDT torque.
// Also: bad set-up input is refused before any work.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <dempack/contact/models.hpp>
#include <dempack/core/error.hpp>
#include <dempack/solver/simulation.hpp>

#include "solver/beds.hpp"

using namespace dempack;
using namespace dempack::test;

TEST_CASE("a column of three spheres at rest: every contact carries the weight above it") {
  Material m = soft_material();
  m.restitution = 0.1;   // strong damping: the column comes to rest within the run
  const double g = 9.81;
  const double r[3] = {40e-6, 75e-6, 110e-6};   // top to bottom; ids 0 (top) to 2 (bottom)
  const Box box{Vec3(-1e-3, -1e-3, 0), Vec3(1e-3, 1e-3, 2e-3)};
  ParticleSystem p;
  // Stacked on the z axis, just touching.
  const double z2 = r[2], z1 = z2 + r[2] + r[1], z0 = z1 + r[1] + r[0];
  p.add(Vec3(0, 0, z0), r[0], m);
  p.add(Vec3(0, 0, z1), r[1], m);
  p.add(Vec3(0, 0, z2), r[2], m);
  SimulationConfig config;
  config.dt = 2e-7;
  config.gravity = Vec3(0, 0, -g);
  Simulation<HertzSjkrModel> sim({m}, 0, p, box, config);
  sim.run(20000);   // 4 ms: the contact oscillations die out

  const auto& q = sim.particles();
  std::vector<double> weight(3);
  for (std::size_t k = 0; k < 3; ++k) weight[q.id[k]] = q.mass[k] * g;
  std::map<std::pair<long, long>, Vec3> force_on_upper;   // (upper id, lower id or -1 - wall)
  sim.for_each_contact([&](std::size_t i, long j, const PairForce& f) {
    if (j < 0) {
      force_on_upper[{q.id[i], j}] = f.force;
      return;
    }
    const auto js = static_cast<std::size_t>(j);
    const bool i_above = q.position[i].z() > q.position[js].z();
    force_on_upper[{i_above ? q.id[i] : q.id[js], i_above ? q.id[js] : q.id[i]}] = i_above ? f.force : Vec3(-f.force);
  });
  REQUIRE(force_on_upper.size() == 3);
  const double tol = 1e-6;
  // The contact force (elastic, damping and cohesion together) balances the weight above.
  const Vec3 top = force_on_upper.at({0, 1}), middle = force_on_upper.at({1, 2});
  const Vec3 floor = force_on_upper.at({2, -1 - 4});   // wall 4 is the lower z plane
  CHECK(top.z() == doctest::Approx(weight[0]).epsilon(tol));
  CHECK(middle.z() == doctest::Approx(weight[0] + weight[1]).epsilon(tol));
  CHECK(floor.z() == doctest::Approx(weight[0] + weight[1] + weight[2]).epsilon(tol));
  CHECK(std::abs(top.x()) + std::abs(top.y()) < 1e-12 * weight[0]);
  // And the solver's net force on each sphere (contacts + gravity) is zero.
  for (std::size_t k = 0; k < 3; ++k) CHECK(q.force[k].norm() < tol * weight[q.id[k]]);

  const auto& d = sim.diagnostics();
  CHECK(d.contacts.pairs == 2);
  CHECK(d.contacts.walls == 1);
  // The largest overlap ratio is that of a contact, measured from the positions.
  double ratio = 0;
  for (std::size_t a = 0; a < 3; ++a) {
    ratio = std::max(ratio, (q.radius[a] - q.position[a].z()) / q.radius[a]);
    for (std::size_t b = a + 1; b < 3; ++b) {
      const double overlap = q.radius[a] + q.radius[b] - (q.position[a] - q.position[b]).norm();
      ratio = std::max(ratio, overlap / std::min(q.radius[a], q.radius[b]));
    }
  }
  CHECK(d.contacts.max_overlap_ratio == doctest::Approx(ratio).epsilon(1e-9));
  CHECK(d.contacts.max_overlap_ratio > 0);
}

TEST_CASE("diagnostics: the contact counts are the touching contacts for_each_contact reports") {
  const Material m = soft_material();
  const Box box{Vec3::Zero(), Vec3(1e-3, 1e-3, 1e-3)};
  BedSpec spec;
  spec.count = 250;
  spec.speed = 0.3;
  spec.seed = 3;
  SimulationConfig config;
  config.dt = 4e-7;
  Simulation<HertzSjkrVdwModel> sim({m}, 0, random_bed(spec, box, m), box, config);
  sim.run(1500);
  std::uint64_t pairs = 0, walls = 0;
  sim.for_each_contact([&](std::size_t, long j, const PairForce& f) {
    if (f.touching) ++(j >= 0 ? pairs : walls);
  });
  CHECK(pairs > 50);
  CHECK(sim.diagnostics().contacts.pairs == pairs);
  CHECK(sim.diagnostics().contacts.walls == walls);
  CHECK(sim.diagnostics().listed_pairs >= pairs);
  // Skin: 0 asks for the automatic one, stored in the configuration.
  CHECK(sim.config().skin == doctest::Approx(default_skin_fraction * spec.r_min).epsilon(0.01));
}

TEST_CASE("bad set-up input is refused with an InputError naming the field") {
  const Material m = soft_material();
  const Box box{Vec3::Zero(), Vec3(1e-3, 1e-3, 1e-3)};
  ParticleSystem p;
  p.add(Vec3(5e-4, 5e-4, 5e-4), 50e-6, m);
  p.add(Vec3(2e-4, 5e-4, 5e-4), 50e-6, m);
  const auto message = [&](SimulationConfig c, ParticleSystem q, std::uint16_t wall, Box b) {
    try {
      Simulation<HertzModel> sim({m}, wall, std::move(q), b, c);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  SimulationConfig good;
  CHECK(message(good, p, 0, box).empty());
  SimulationConfig c = good;
  c.dt = 0;
  CHECK(message(c, p, 0, box).find("dt") != std::string::npos);
  c = good;
  c.skin = -1e-6;
  CHECK(message(c, p, 0, box).find("skin") != std::string::npos);
  CHECK(message(good, p, 3, box).find("wall_material") != std::string::npos);
  ParticleSystem dup = p;
  dup.id[1] = 0;
  CHECK(message(good, dup, 0, box).find("particle id") != std::string::npos);
  ParticleSystem bad_material = p;
  bad_material.material[1] = 7;
  CHECK(message(good, bad_material, 0, box).find("material") != std::string::npos);
  CHECK(message(good, p, 0, Box{Vec3::Zero(), Vec3(1e-3, 0, 1e-3)}).find("box") != std::string::npos);
  ParticleSystem outside = p;
  outside.position[1].z() = 1.2e-3;
  CHECK(message(good, outside, 0, box) ==
        "particle id 1 position z = 0.0012: centre outside the box [0, 0.001] m");
  // Two spheres at one centre (a line repeated in a packing file): refused, naming both ids.
  ParticleSystem same = p;
  same.position[1] = same.position[0];
  CHECK(message(good, same, 0, box) ==
        "particle ids 0 and 1 centre distance = 0: must be > 0 (two spheres at the same centre)");
  // The integrator's inverse mass must be the laws' mass; an inertia only positive.
  ParticleSystem wrong_inverse = p;
  wrong_inverse.inv_mass[1] *= 2;
  CHECK(message(good, wrong_inverse, 0, box).find("particle id 1 inv_mass") == 0);
  ParticleSystem no_inertia = p;
  no_inertia.inv_inertia[0] = 0;
  CHECK(message(good, no_inertia, 0, box).find("particle id 0 inv_inertia = 0: must be > 0") == 0);
  ParticleSystem hollow = p;   // another inertia than a solid sphere's: accepted
  hollow.inv_inertia[0] *= 0.6;
  CHECK(message(good, hollow, 0, box).empty());
}

namespace {

/// Two Table 1 iron spheres of 75 um (e = 0.3) started at rest 1 nm apart, inside the vdW range,
/// with no gravity, run 60 us: some 30 periods of the contact's oscillation (2 us), which the
/// damping removes.
Simulation<HertzVdwModel> vdw_pair_at_rest(Material& m) {
  m.restitution = 0.3;
  const double r = 75e-6;
  ParticleSystem p;
  p.add(Vec3(-r - 0.5e-9, 0, 0), r, m);
  p.add(Vec3(r + 0.5e-9, 0, 0), r, m);
  SimulationConfig config;
  config.dt = 1e-9;
  config.gravity = Vec3::Zero();
  Simulation<HertzVdwModel> sim({m}, 0, p, Box{Vec3(-1e-3, -1e-3, -1e-3), Vec3(1e-3, 1e-3, 1e-3)}, config);
  sim.run(60000);
  return sim;
}

}  // namespace

TEST_CASE("two spheres held by van der Waals alone come to rest where the Hertz force balances its plateau") {
  // In contact the vdW pull is its plateau F = A_H R* / (6 h_min^2) (to O(h_min / R)), so the pair
  // settles at the overlap where 4/3 Y* sqrt(R*) delta^(3/2) = F, delta = (3 F / (4 Y* sqrt(R*)))^(2/3):
  // 2.8e-9 m for two Table 1 iron spheres of 75 um. No gravity; damping (e = 0.3) removes the
  // oscillation; the spheres start at rest 1 nm apart, inside the attraction's range.
  Material m;   // Table 1 iron
  const Simulation<HertzVdwModel> sim = vdw_pair_at_rest(m);
  const double r = 75e-6;
  const auto& q = sim.particles();
  const double overlap = 2 * r - (q.position[0] - q.position[1]).norm();
  const double r_eff = r / 2, y_eff = m.young_modulus / (2 * (1 - m.poisson_ratio * m.poisson_ratio));
  const double pull = m.hamaker_constant * r_eff / (6 * m.min_separation * m.min_separation);
  const double expected = std::pow(3 * pull / (4 * y_eff * std::sqrt(r_eff)), 2.0 / 3.0);
  CAPTURE(overlap);
  CAPTURE(expected);
  CHECK(overlap == doctest::Approx(expected).epsilon(1e-4));
  CHECK(std::abs(q.velocity[0].x()) < 1e-9);   // at rest (m/s)
  // The contact's net normal force: elastic and vdW cancel.
  int contacts = 0;
  sim.for_each_contact([&](std::size_t, long j, const PairForce& f) {
    if (j < 0) return;
    ++contacts;
    CHECK(std::abs(f.normal_force) < 1e-6 * pull);
  });
  CHECK(contacts == 1);
}

TEST_CASE("two spheres held by simplified JKR alone come to rest where Hertz balances k A") {
  // sJKR pulls with k A while the spheres overlap, A the area of the undeformed spheres'
  // intersection circle (formulas.md 5), pi delta (4R - delta) / 4 for two equal spheres. At rest
  // 4/3 Y* sqrt(R*) delta^(3/2) = k A(delta). The Table 1 k (0.28 J/m^3) would hold them at 1e-30 m,
  // so k = 1e8 J/m^3 here: delta near 0.7 nm. They start at rest, 1.3x that overlap (the far turning
  // point stays in contact: sJKR has no force beyond it), and damping (e = 0.3) removes the swing.
  Material m;   // Table 1 iron
  m.restitution = 0.3;
  m.cohesion_energy_density = 1e8;
  const double r = 75e-6;
  const double r_eff = r / 2, y_eff = m.young_modulus / (2 * (1 - m.poisson_ratio * m.poisson_ratio));
  const double k = m.cohesion_energy_density;
  // delta = (3 k A / (4 Y* sqrt(R*) delta))^2, a contraction here (A / delta changes by delta / 4R).
  double expected = 0;
  double next = std::pow(3 * k * pi * r / (4 * y_eff * std::sqrt(r_eff)), 2.0);
  for (int it = 0; it < 50 && next != expected; ++it) {
    expected = next;
    next = std::pow(3 * k * pi * (4 * r - expected) / (16 * y_eff * std::sqrt(r_eff)), 2.0);
  }
  REQUIRE(expected > 5e-10);
  REQUIRE(expected < 1e-9);
  ParticleSystem p;
  p.add(Vec3(-r + 0.65 * expected, 0, 0), r, m);
  p.add(Vec3(r - 0.65 * expected, 0, 0), r, m);
  SimulationConfig config;
  config.dt = 1e-9;
  config.gravity = Vec3::Zero();
  Simulation<HertzSjkrModel> sim({m}, 0, p, Box{Vec3(-1e-3, -1e-3, -1e-3), Vec3(1e-3, 1e-3, 1e-3)}, config);
  sim.run(60000);
  const auto& q = sim.particles();
  const double overlap = 2 * r - (q.position[0] - q.position[1]).norm();
  CAPTURE(overlap);
  CAPTURE(expected);
  CHECK(overlap == doctest::Approx(expected).epsilon(1e-4));
  CHECK(std::abs(q.velocity[0].x()) < 1e-9);   // at rest (m/s)
  const double pull = k * pi * expected * (4 * r - expected) / 4;   // N
  int contacts = 0;
  sim.for_each_contact([&](std::size_t, long j, const PairForce& f) {
    if (j < 0) return;
    ++contacts;
    CHECK(std::abs(f.normal_force) < 1e-6 * pull);   // elastic and cohesive cancel
  });
  CHECK(contacts == 1);
}

TEST_CASE("rolling friction between two spheres: counter-rotating, they slow at d(w_i - w_j)/dt = -2 mu_r F R* / I") {
  // Two spheres held together by van der Waals (as above), set rolling on each other without
  // slip: w_i = -w_j about an axis across the line of centres. The CDT torque mu_r F R* (F the
  // elastic normal force, here the vdW pull it balances) acts against w_i - w_j on i and with it on
  // j, so the relative spin falls linearly, at 2 mu_r F R* / I (formulas.md 6, the paper's Eq. 12
  // with omega_ij = omega_i - omega_j). A sign error in w_i - w_j would make it grow.
  Material m;   // Table 1 iron, mu_r = 2e-4
  const Simulation<HertzVdwModel> settle = vdw_pair_at_rest(m);   // at rest in contact (the test above)
  const double r = 75e-6;
  const Box box = settle.box();
  SimulationConfig config = settle.config();
  const auto& q = settle.particles();
  const double overlap = 2 * r - (q.position[0] - q.position[1]).norm();
  const double w0 = 10;   // rad/s, about y
  ParticleSystem rolling;
  rolling.add(q.position[0], r, m, 0, Vec3::Zero(), Vec3(0, w0, 0));
  rolling.add(q.position[1], r, m, 0, Vec3::Zero(), Vec3(0, -w0, 0));
  Simulation<HertzVdwModel> sim({m}, 0, rolling, box, config);
  const int steps = 100000;   // 1e-4 s
  sim.run(steps);
  const auto& p = sim.particles();
  const double r_eff = r / 2, y_eff = m.young_modulus / (2 * (1 - m.poisson_ratio * m.poisson_ratio));
  const double force = 4.0 / 3.0 * y_eff * std::sqrt(r_eff) * std::pow(overlap, 1.5);   // k_n delta
  const double inertia = 0.4 * p.mass[0] * r * r;
  const double expected = 2 * w0 - 2 * m.rolling_friction * force * r_eff / inertia * steps * config.dt;
  const double w_rel = p.omega[0].y() - p.omega[1].y();
  CAPTURE(w_rel);
  CAPTURE(expected);
  REQUIRE(expected > 0.5 * w0);   // still rolling at the end: the torque has not switched off
  CHECK(w_rel == doctest::Approx(expected).epsilon(2e-3));
  CHECK(p.omega[0].y() == doctest::Approx(-p.omega[1].y()).epsilon(1e-9));   // no slip: they stay opposite
  CHECK(std::abs(p.omega[0].x()) + std::abs(p.omega[0].z()) < 1e-9 * w0);
}
