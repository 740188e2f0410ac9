#pragma once
// The input of every analysis: a set of spheres in a box, whoever made it (dempack, LIGGGHTS, a text
// file). Analysis only reads a Packing; it never depends on the solver. In core/ because io/ (the
// readers) makes Packings and analysis/ reads them, and neither includes the other;
// analysis/packing.hpp includes it. The names stay in dempack::analysis.
//
// Conventions shared by all analyses:
//   - gravity points along -z: the floor is box.lo.z, the free surface is towards box.hi.z;
//   - the box faces are the container walls (wall w as in walls/box.hpp: axis w / 2, lower face
//     for even w);
//   - a contact record's j is a particle index (j >= 0) or -1 - w for wall w.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <dempack/core/box.hpp>
#include <dempack/core/error.hpp>
#include <dempack/core/vec3.hpp>

namespace dempack::analysis {

/// One touching contact as the solver saw it.
struct ContactRecord {
  std::uint32_t i = 0;            ///< index (not id) of the first particle
  std::int64_t j = 0;             ///< index of the second particle, or -1 - w for wall w
  double normal_force = 0;        ///< signed normal force on i along n (repulsive > 0), N
  Vec3 force = Vec3::Zero();      ///< total contact force on i (normal + tangential), N; on j it is -force

  bool is_wall() const noexcept { return j < 0; }
  int wall() const noexcept { return static_cast<int>(-1 - j); }
};

struct Packing {
  Box box;                                   ///< container walls, m
  std::vector<std::uint32_t> id;             ///< stable ids (any unique numbers)
  std::vector<Vec3> position;                ///< centres, m
  std::vector<double> radius;                ///< m
  /// Per particle: the sum of its contact forces (no gravity), N. When absent but `contacts` is
  /// given, the analyses sum the records instead.
  std::optional<std::vector<Vec3>> net_contact_force;
  /// Every touching contact once (pairs with i < j or in any order, each pair once).
  std::optional<std::vector<ContactRecord>> contacts;

  std::size_t size() const noexcept { return position.size(); }

  void add(const Vec3& x, double r, std::optional<std::uint32_t> particle_id = std::nullopt) {
    id.push_back(particle_id ? *particle_id : static_cast<std::uint32_t>(id.size()));
    position.push_back(x);
    radius.push_back(r);
  }

  double mean_radius() const {
    double s = 0;
    for (double r : radius) s += r;
    return radius.empty() ? 0.0 : s / static_cast<double>(radius.size());
  }
  double mean_diameter() const { return 2.0 * mean_radius(); }
  double max_radius() const {
    double m = 0;
    for (double r : radius) m = std::max(m, r);
    return m;
  }

  /// Throws InputError for the first inconsistency: array sizes, a radius that is not > 0, a centre
  /// outside the box, a contact record pointing nowhere.
  void validate() const {
    box.validate();
    require(!position.empty(), "packing.particles", 0, "no particles");
    require(id.size() == position.size() && radius.size() == position.size(), "packing.arrays",
            static_cast<double>(position.size()), "id, position and radius must have the same length");
    for (std::size_t k = 0; k < size(); ++k) {
      const std::string who = "particle " + std::to_string(id[k]);
      require(radius[k] > 0 && std::isfinite(radius[k]), who + " radius", radius[k], "must be > 0");
      box.require_inside(who, position[k]);
    }
    if (net_contact_force)
      require(net_contact_force->size() == size(), "packing.net_contact_force",
              static_cast<double>(net_contact_force->size()), "must have one entry per particle");
    if (contacts)
      for (const ContactRecord& c : *contacts) {
        require(c.i < size(), "contact.i", c.i, "no such particle index");
        require(c.j >= -Box::wall_count && c.j < static_cast<std::int64_t>(size()) && c.j != c.i, "contact.j",
                static_cast<double>(c.j), "must be another particle index or -1 - wall");
      }
  }
};

}  // namespace dempack::analysis
