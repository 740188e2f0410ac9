// Example 3: a whole packing in your own program, against the library alone: the API that
// `dempack pack` is built on.
//
// 300 Gaussian iron spheres (R = 75 um, sigma = 13.33 um) are placed contact-free at porosity 0.75
// and fall under gravity onto the floor of a box with six walls (Hertz + sJKR + vdW, Table 1
// iron, but Young's modulus / 100 and dt = 5e-8 s so that it takes seconds). The program's own
// stop rule: the kinetic energy below 1e-4 of sum m g d and Yade's unbalanced-force ratio below
// 1e-3, both at 3 checks 1 ms apart, or 0.1 s. Then it analyses the bed (porosity, coordination
// number, RDF peak) and prints it.
#include <cstdio>

#include <dempack/analysis/from_simulation.hpp>
#include <dempack/analysis/report.hpp>
#include <dempack/contact/models.hpp>
#include <dempack/setup/insertion.hpp>
#include <dempack/setup/size_distribution.hpp>
#include <dempack/solver/simulation.hpp>
#include <dempack/solver/stop.hpp>

int main() {
  using namespace dempack;
  using Model = HertzSjkrVdwModel;   // Hertz, tangential history, sJKR + van der Waals, CDT rolling

  Material iron = Material::table1_iron();
  iron.young_modulus /= 100;   // softer: larger stable steps (dempack pack checks dt; see setup/time_step.hpp)

  SizeDistribution sizes;
  sizes.distribution = SizeDistributionKind::gaussian;
  sizes.mean_radius = 75e-6;
  sizes.gaussian_sigma = 13.33e-6;
  const std::vector<double> radii = draw_radii(sizes, 300, /*seed*/ 7);

  BoxSpec box;   // the box height follows from the particles' volume and the initial porosity
  box.x = box.y = 1.5e-3;
  box.initial_porosity = 0.75;
  Insertion start = insert_particles(radii, box, iron, /*seed*/ 7);

  SimulationConfig config;
  config.dt = 5e-8;                       // s
  config.gravity = Vec3(0, 0, -9.81);     // m/s^2
  Simulation<Model> sim({iron}, /*wall material*/ 0, std::move(start.particles), start.box, config);

  // A stop rule of our own, built from the library's measures (the ones dempack pack offers as
  // run.stop_kinetic_energy_ratio and run.stop_unbalanced_force).
  const double fall_time = free_fall_time(start.box.extent().z(), 9.81);
  StopRule rule{0.0, fall_time, 0.1, /*unbalanced force*/ 1e-3, /*kinetic energy ratio*/ 1e-4, /*in a row*/ 3};
  const std::uint64_t check_every = 20000;   // steps: 1 ms
  std::uint64_t streak = 0;
  StopReason reason = StopReason::none;
  while (reason == StopReason::none) {
    sim.run(check_every);
    const MotionStats m = motion_stats(sim.particles());
    reason = rule.check_equilibrium(sim.time(), equilibrium(sim, 9.81, m), streak);
    if (reason == StopReason::none && sim.time() >= rule.max_time) reason = StopReason::time_cap;
    std::printf("t = %.3f s  mean speed %.3e m/s  KE %.3e J\n", sim.time(), m.mean_speed, m.kinetic_energy);
  }

  const analysis::AnalysisResult a = analysis::analyze(analysis::packing_from_simulation(sim), analysis::AnalysisOptions{});
  const double d = a.mean_diameter;
  std::printf("stopped by %s at t = %.3f s\n", std::string(to_string(reason)).c_str(), sim.time());
  std::printf("bed porosity        %.4f\n", a.porosity.bed.porosity);
  std::printf("coordination number %.3f (contact when distance < 1.01 (r_i + r_j))\n", a.coordination.pairs_only.all);
  std::printf("RDF first peak      %.3f mean diameters\n", analysis::peak_position(a.rdf, 0.5 * d, 1.5 * d) / d);
  // A settled bed of spheres is looser than random close packing (0.36) and has touched down.
  return a.porosity.bed.porosity > 0.36 && a.porosity.bed.porosity < 0.75 && a.coordination.pairs_only.all > 1 ? 0 : 1;
}
