// Example 1: two spheres colliding, through the C++ API.
//
// Two Table 1 iron spheres (R = 75 um) approach head-on at 0.1 m/s relative speed with the
// paper's Hertz law (tangential history, CDT rolling, no cohesion). The program steps the
// simulation, watches the overlap, and prints the restitution and contact time it measured next
// to what theory predicts: e = the material's restitution (the damped Hertz law returns it
// exactly) and the elastic Hertz duration 2.87 (m*^2 / (R* Y*^2 v))^(1/5) as a lower bound.
//
// Copy this file to start your own program: build a ParticleSystem, choose a ContactModel, make a
// Simulation and step it. Build with CMake: find_package(dempack CONFIG REQUIRED) and link
// dempack::dempack.
#include <cmath>
#include <cstdio>

#include <dempack/contact/models.hpp>
#include <dempack/core/pair_properties.hpp>
#include <dempack/solver/simulation.hpp>

int main() {
  using namespace dempack;
  using Model = HertzModel;   // ContactModel<Hertz, TangentialHistory, NoCohesion, RollingCdt>

  const Material iron = Material::table1_iron();
  const double radius = 75e-6;   // m
  const double speed = 0.1;      // relative approach speed, m/s
  const double gap = 5e-9;       // initial surface gap, m

  // Two spheres on the x axis, each moving towards the other at half the relative speed.
  ParticleSystem particles;
  particles.add(Vec3(-radius - gap / 2, 0, 0), radius, iron, 0, Vec3(+speed / 2, 0, 0));
  particles.add(Vec3(+radius + gap / 2, 0, 0), radius, iron, 0, Vec3(-speed / 2, 0, 0));

  // A box large enough that its six walls never touch the spheres; no gravity for a clean impact.
  Box box;
  box.lo = Vec3(-1e-3, -1e-3, -1e-3);
  box.hi = Vec3(1e-3, 1e-3, 1e-3);
  SimulationConfig config;
  config.dt = 1e-9;   // s: about 750 steps per contact
  config.gravity = Vec3::Zero();

  Simulation<Model> sim({iron}, /*wall material*/ 0, std::move(particles), box, config);

  const auto overlap = [&] {
    const auto& p = sim.particles();
    return p.radius[0] + p.radius[1] - (p.position[0] - p.position[1]).norm();
  };
  double t_first = -1, t_last = -1, max_overlap = 0;
  for (int step = 0; step < 20000 && t_last < 0; ++step) {
    sim.step();
    const double d = overlap();
    if (d > 0 && t_first < 0) t_first = sim.time();
    if (d <= 0 && t_first >= 0) t_last = sim.time();
    if (d > max_overlap) max_overlap = d;
  }

  const auto& p = sim.particles();
  const double v_after = (p.velocity[1] - p.velocity[0]).x();   // separation speed
  const double restitution = v_after / speed;

  // Theory: R* = R/2, m* = m/2 for two equal spheres.
  const PairProperties pp = PairProperties::make(iron, iron);
  const double r_eff = radius / 2, m_eff = p.mass[0] / 2;
  const double t_hertz = 2.868 * std::pow(m_eff * m_eff / (r_eff * pp.young_eff * pp.young_eff * speed), 0.2);

  std::printf("model               %s\n", Model::name().c_str());
  std::printf("restitution         %.5f   (input %.2f)\n", restitution, iron.restitution);
  std::printf("contact time        %.4g s (elastic Hertz %.4g s; damping lengthens it)\n", t_last - t_first, t_hertz);
  std::printf("max overlap         %.4g m (%.2g of the radius)\n", max_overlap, max_overlap / radius);
  return std::abs(restitution - iron.restitution) < 1e-2 * iron.restitution ? 0 : 1;
}
