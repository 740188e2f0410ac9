#pragma once
// The beds `dempack bench` (and bench/bench_*.cpp) time the solver on: the paper's case (Tayeb et
// al. 2015: 4500 monosized 75 um iron spheres in a 6 mm x 6 mm box of six walls).
//   dilute: the contact-free start at porosity 0.75, placed at random (seeded, portable) by the
//           library's placement (setup/placement.hpp);
//   dense:  that bed settled under gravity and saved as text (data/dense_bed_4500.txt), made by
//           `dempack bench --make-dense-bed FILE` with make_dense_bed() below.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <dempack/contact/models.hpp>
#include <dempack/core/error.hpp>
#include <dempack/core/material.hpp>
#include <dempack/core/particle_system.hpp>
#include <dempack/io/packing_reader.hpp>
#include <dempack/setup/placement.hpp>
#include <dempack/setup/random.hpp>
#include <dempack/solver/simulation.hpp>
#include <dempack/walls/box.hpp>
#include <dempack/io/input_file.hpp>

namespace dempack::bench {

/// The paper's case.
struct PaperCase {
  std::size_t count = 4500;
  double radius = 75e-6;           ///< m
  double side = 6e-3;              ///< box edge in x and y, m
  double porosity = 0.75;          ///< of the box at the start: fixes the box height
  double gap_fraction = 0.01;      ///< minimum surface gap at the start, fraction of the diameter

  /// Box height H = V_solid / ((1 - porosity) side^2): 0.884 mm for the paper's numbers.
  double height() const {
    const double solid = static_cast<double>(count) * 4.0 / 3.0 * pi * radius * radius * radius;
    return solid / ((1.0 - porosity) * side * side);
  }
  Box box() const { return Box{Vec3::Zero(), Vec3(side, side, height())}; }
};

struct Bed {
  ParticleSystem particles;
  Box box;
};

/// Contact-free random placement of the paper's case (place_spheres, setup/placement.hpp, with the
/// case's gap fraction, drawing from Rng(seed)), at rest, ids 0..N-1. Same seed, same bed, on
/// every platform.
inline Bed dilute_bed(const Material& m, std::uint64_t seed = 1, const PaperCase& c = {}) {
  Bed bed{ParticleSystem{}, c.box()};
  const std::vector<double> radii(c.count, c.radius);
  PlacementSpec spec;
  spec.gap_fraction = c.gap_fraction;
  spec.order = PlacementOrder::as_given;
  Rng rng(seed);
  const Placement placed = place_spheres(radii, bed.box, rng, spec);
  if (!placed.complete()) throw std::runtime_error("dilute bed: could not place every sphere");
  for (std::size_t k = 0; k < radii.size(); ++k) bed.particles.add(placed.position[k], radii[k], m);
  return bed;
}

/// Reads a bed: text, one sphere per line `x y z r` or `id x y z r` (m), '#' comments, the box
/// from `box` or from a `# box xlo xhi ylo yhi zlo zhi` line. The spheres start at rest.
inline Bed read_bed(const std::filesystem::path& file, const Material& m, std::optional<Box> box = std::nullopt) {
  io::PackingReadOptions o;
  o.box = box;
  const io::PackingSource src = io::read_packing_file(file, o);
  Bed bed{ParticleSystem{}, src.packing.box};
  for (std::size_t k = 0; k < src.packing.size(); ++k) {
    bed.particles.add(src.packing.position[k], src.packing.radius[k], m);
    bed.particles.id.back() = src.packing.id[k];
  }
  return bed;
}

/// The bed repeated nx x ny times side by side in x and y, the walls between the copies removed:
/// the same depth, structure and contacts per particle at nx ny times the size, for timing the
/// solver against the size of the system (`dempack bench --tile NX NY`). Where two copies meet,
/// spheres that each touched the wall there now touch each other, with an overlap of the order of
/// their wall overlaps (a few nm on the dense bed). Ids: copy k = ix + nx iy holds id + k N,
/// N = the largest id + 1. Velocities and spins are copied.
inline Bed tiled(const Bed& bed, int nx, int ny, const Material& m) {
  if (nx == 1 && ny == 1) return bed;
  const Vec3 extent = bed.box.hi - bed.box.lo;
  std::uint64_t n_ids = 0;
  for (const std::uint32_t id : bed.particles.id) n_ids = std::max<std::uint64_t>(n_ids, std::uint64_t{id} + 1);
  if (n_ids * static_cast<std::uint64_t>(nx) * static_cast<std::uint64_t>(ny) > std::numeric_limits<std::uint32_t>::max())
    throw InputError("--tile", std::to_string(nx) + " " + std::to_string(ny), "too many spheres for 32-bit ids");
  Bed out{ParticleSystem{}, Box{bed.box.lo, bed.box.lo + Vec3(nx * extent.x(), ny * extent.y(), extent.z())}};
  const ParticleSystem& p = bed.particles;
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      const Vec3 shift(ix * extent.x(), iy * extent.y(), 0.0);
      const auto offset = static_cast<std::uint32_t>(static_cast<std::uint64_t>(ix + nx * iy) * n_ids);
      for (std::size_t q = 0; q < p.size(); ++q) {
        out.particles.add(p.position[q] + shift, p.radius[q], m, 0, p.velocity[q], p.omega[q]);
        out.particles.id.back() = p.id[q] + offset;
      }
    }
  return out;
}

/// Reads initial velocities and spins into a bed: one line `id vx vy vz wx wy wz` (m/s, rad/s) per
/// sphere, ids as in the bed file, '#' comments. A sphere not listed stays at rest; an unknown or
/// repeated id, a short line or a token that is not a finite number is refused (InputError).
inline void read_velocities(const std::filesystem::path& file, Bed& bed) {
  std::ifstream in = io::open_input_file("--velocities", file, "velocities file");
  std::map<std::uint32_t, std::size_t> index;
  for (std::size_t q = 0; q < bed.particles.size(); ++q) index[bed.particles.id[q]] = q;
  std::vector<bool> seen(bed.particles.size(), false);
  std::string line;
  for (std::size_t n = 1; std::getline(in, line); ++n) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream is(line);
    std::vector<std::string> t;
    for (std::string w; is >> w;) t.push_back(w);
    if (t.empty()) continue;
    const std::string where = file.string() + " line " + std::to_string(n);
    if (t.size() != 7) throw InputError(where, line, "expected `id vx vy vz wx wy wz`");
    char* end = nullptr;
    const unsigned long long id = std::strtoull(t[0].c_str(), &end, 10);
    const auto it = *end == '\0' ? index.find(static_cast<std::uint32_t>(id)) : index.end();
    if (it == index.end()) throw InputError(where + " id", t[0], "is not an id of the bed");
    if (seen[it->second]) throw InputError(where + " id", t[0], "appears twice");
    seen[it->second] = true;
    double v[6];
    for (int k = 0; k < 6; ++k) {
      v[k] = std::strtod(t[static_cast<std::size_t>(k) + 1].c_str(), &end);
      if (*end != '\0' || !std::isfinite(v[k])) throw InputError(where, t[static_cast<std::size_t>(k) + 1], "not a finite number");
    }
    bed.particles.velocity[it->second] = Vec3(v[0], v[1], v[2]);
    bed.particles.omega[it->second] = Vec3(v[3], v[4], v[5]);
  }
}

/// Writes a bed as text: a comment header, the box line, then `id x y z r` with 17 digits.
/// `flag` names the option that chose the file, for the message when it cannot be written.
inline void write_bed(const std::filesystem::path& file, const Bed& bed, const std::string& comment,
                      const std::string& flag) {
  std::ofstream os(file);
  if (!os) throw InputError(flag, file.string(), "cannot be written");
  os << "# " << comment << "\n";
  os << "# id x y z r (m), at rest\n";
  os << std::setprecision(17);
  os << "# box " << bed.box.lo.x() << " " << bed.box.hi.x() << " " << bed.box.lo.y() << " " << bed.box.hi.y() << " "
     << bed.box.lo.z() << " " << bed.box.hi.z() << "\n";
  // In id order, so that the file does not depend on the solver's internal order.
  std::vector<std::size_t> by_id(bed.particles.size());
  for (std::size_t q = 0; q < bed.particles.size(); ++q) by_id[q] = q;
  std::sort(by_id.begin(), by_id.end(), [&](std::size_t a, std::size_t b) { return bed.particles.id[a] < bed.particles.id[b]; });
  for (std::size_t q : by_id) {
    const Vec3& x = bed.particles.position[q];
    os << bed.particles.id[q] << " " << x.x() << " " << x.y() << " " << x.z() << " " << bed.particles.radius[q] << "\n";
  }
  if (!os) throw std::runtime_error("write_bed: writing " + file.string() + " failed");
}

/// Where the dense bed lives: $DEMPACK_DATA_DIR, else data/ of the source tree (found from the
/// program: build/<preset>/bin/../../../data), else ./data.
inline std::optional<std::filesystem::path> find_dense_bed(const std::string& name = "dense_bed_4500.txt") {
  std::vector<std::filesystem::path> dirs;
  if (const char* env = std::getenv("DEMPACK_DATA_DIR")) dirs.emplace_back(env);
#ifdef DEMPACK_SOURCE_DIR
  dirs.emplace_back(std::filesystem::path(DEMPACK_SOURCE_DIR) / "data");
#endif
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back(exe.parent_path() / ".." / ".." / ".." / "data");
  dirs.emplace_back("data");
  for (const auto& d : dirs)
    if (std::filesystem::is_regular_file(d / name, ec)) return std::filesystem::weakly_canonical(d / name, ec);
  return std::nullopt;
}

/// The file name of the saved dense bed settled under normal law `normal` (a name of the model
/// table): dense_bed_4500.txt for hertz, dense_bed_4500_<normal>.txt for any other.
inline std::string dense_bed_name(std::string_view normal) {
  return normal == "hertz" ? std::string("dense_bed_4500.txt") : "dense_bed_4500_" + std::string(normal) + ".txt";
}

/// Mean speed (m/s).
inline double mean_speed(const ParticleSystem& p) {
  double s = 0;
  for (const auto& v : p.velocity) s += v.norm();
  return p.size() ? s / static_cast<double>(p.size()) : 0.0;
}

/// One stage of the settling protocol.
struct SettleStage {
  double young_modulus;   ///< Pa
  double restitution;
  double dt;              ///< s
  std::uint64_t max_steps;
  double stop_mean_speed; ///< m/s: the stage ends early below it (0: never)
};

/// The dense bed: the dilute paper case settled under gravity in stages. A softened material
/// (Y / 1000, e = 0.3) with a 25x larger step does the fall and most of the settling; three
/// stages stiffen it by 10x each (the overlaps shrink to the real ones without a kick); the last
/// is Table 1 iron at dt = 1e-8 s. Velocities are then zeroed. Progress goes to `log`. `Model`
/// is the law the bed settles under (HertzModel for data/dense_bed_4500.txt, HookeModel for
/// data/dense_bed_4500_hooke.txt: Hooke's stiffness at these overlaps is far above Hertz's, so a
/// Hertz-settled bed is not at rest under Hooke).
template <class Model = HertzModel>
Bed make_dense_bed(std::uint64_t seed, std::ostream& log, int threads_hint = 0) {
  (void)threads_hint;
  const Material iron = Material::table1_iron();
  Bed bed = dilute_bed(iron, seed);
  const std::vector<SettleStage> stages = {
      {iron.young_modulus * 1e-3, 0.3, 2.5e-7, 400000, 2e-4},
      {iron.young_modulus * 1e-2, 0.3, 8e-8, 20000, 0},
      {iron.young_modulus * 1e-1, 0.3, 2.5e-8, 20000, 0},
      {iron.young_modulus, iron.restitution, 1e-8, 30000, 0},
  };
  for (const SettleStage& st : stages) {
    Material m = iron;
    m.young_modulus = st.young_modulus;
    m.restitution = st.restitution;
    // Masses follow the (unchanged) density; only the contact stiffness and damping change.
    SimulationConfig config;
    config.dt = st.dt;
    Simulation<Model> sim({m}, 0, bed.particles, bed.box, config);
    std::uint64_t done = 0;
    const std::uint64_t chunk = 10000;
    while (done < st.max_steps) {
      const std::uint64_t n = std::min(chunk, st.max_steps - done);
      sim.run(n);
      done += n;
      const double v = mean_speed(sim.particles());
      log << "  Y = " << st.young_modulus << " Pa, dt = " << st.dt << " s: step " << done << ", t = " << sim.time()
          << " s, mean speed " << v << " m/s, contacts " << sim.diagnostics().contacts.pairs << " + "
          << sim.diagnostics().contacts.walls << " walls, max overlap/R " << sim.diagnostics().contacts.max_overlap_ratio
          << "\n";
      if (st.stop_mean_speed > 0 && v < st.stop_mean_speed) break;
    }
    bed.particles = sim.particles();
  }
  for (auto& v : bed.particles.velocity) v.setZero();
  for (auto& w : bed.particles.omega) w.setZero();
  for (auto& f : bed.particles.force) f.setZero();
  for (auto& t : bed.particles.torque) t.setZero();
  return bed;
}

}  // namespace dempack::bench
