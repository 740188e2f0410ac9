#pragma once
// What the force loops read per listed pair and per particle at the walls besides the particles'
// motion: each contact's reach, parameters, R*, m* and normal-law constant. They change only when
// the list is rebuilt (or a state read back), so they are computed then, not per contact per step.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <dempack/contact/concepts.hpp>
#include <dempack/contact/geometry.hpp>
#include <dempack/core/particle_system.hpp>
#include <dempack/neighbor/verlet_list.hpp>
#include <dempack/solver/force_data.hpp>
#include <dempack/solver/force_loop.hpp>
#include <dempack/walls/box.hpp>

namespace dempack {

/// Per listed pair, list order.
template <ContactLaw Model>
struct PairCache {
  using Params = typename Model::Params;

  std::vector<double> reach_squared;   ///< (R_i + R_j + model range)^2, m^2
  std::vector<std::uint32_t> param;    ///< index of the pair's parameters in the flat table
  std::vector<double> radius_eff;      ///< R*, m
  std::vector<double> mass_eff;        ///< m*, kg
  std::vector<double> constant;        ///< the normal law's per-pair constant (normal_constant)

  /// For the pairs of `list`. reach(i, j): the pair's reach, m, oriented by id (the same bits
  /// whatever the index order); param_of(i, j): its index into `table`.
  template <class Reach, class ParamOf>
  void refresh(const ParticleSystem& p, const VerletList& list, const Params* table, Reach&& reach,
               ParamOf&& param_of) {
    const std::size_t pairs = list.size();
    reach_squared.resize(pairs);
    param.resize(pairs);
    radius_eff.resize(pairs);
    mass_eff.resize(pairs);
    constant.resize(pairs);
    for (std::size_t k = 0; k < pairs; ++k) {
      const std::uint32_t i = list.i()[k], j = list.j()[k];
      const double r = reach(i, j);
      reach_squared[k] = r * r;
      param[k] = param_of(i, j);
      radius_eff[k] = effective(p.radius[i], p.radius[j]);   // as pair_geometry() computes them
      mass_eff[k] = effective(p.mass[i], p.mass[j]);
      constant[k] = normal_constant<Model>(table[param[k]], radius_eff[k], mass_eff[k]);
    }
  }

  PairInputs<Params> inputs(const VerletList& list, const Incidence& incidence, const Params* table,
                            bool uniform) const noexcept {
    return {list.i().data(),   list.j().data(),   reach_squared.data(),      table,
            param.data(),      radius_eff.data(), mass_eff.data(),           constant.data(),
            incidence.slot_i.data(), incidence.slot_j.data(), uniform};
  }
};

/// Per particle (current order), its contacts with the six walls.
template <ContactLaw Model>
struct WallCache {
  using Params = typename Model::Params;

  std::vector<std::uint32_t> param;      ///< index of (its material, the wall material) in the flat table
  std::vector<double> reach;             ///< R_i + model range at a wall, m
  std::vector<double> constant;          ///< the normal law's constant at a wall (R* = R_i, m* = m_i)
  /// Bit w: wall w may come within reach before the next list build. Most particles of a bed
  /// have none, and the loops skip them.
  std::vector<std::uint8_t> candidates;
  /// Per particle + 1: the first WallRecord of its candidate walls (records exist for these only).
  std::vector<std::uint32_t> record_begin;
  /// The particles with a candidate wall or a wall history in use (WallInputs::near_wall), and
  /// per particle + 1 how many of them precede it.
  std::vector<std::uint32_t> near_wall, near_wall_before;

  /// param_of(material): the index of (material, wall material) into `table`.
  template <class ParamOf>
  void refresh(const ParticleSystem& p, const Params* table, ParamOf&& param_of) {
    const std::size_t n = p.size();
    param.resize(n);
    reach.resize(n);
    constant.resize(n);
    for (std::size_t q = 0; q < n; ++q) {
      param[q] = param_of(p.material[q]);
      const Params& prm = table[param[q]];
      reach[q] = p.radius[q] + Model::range(prm, p.radius[q], 0.0);
      constant[q] = normal_constant<Model>(prm, p.radius[q], p.mass[q]);
    }
  }

  /// The candidates: walls within reach + skin (m) of the positions the skin check measures from,
  /// since a particle moves less than skin / 2 from them before the next build. `touched`: the
  /// walls whose history is in use, per particle (a wall is touched only if it is a candidate, so
  /// until the next build no particle outside near_wall gets one).
  void refresh_candidates(const Box& box, const std::vector<Vec3>& reference, double skin,
                          const std::vector<std::uint8_t>& touched) {
    const std::size_t n = reference.size();
    candidates.assign(n, 0);
    record_begin.assign(n + 1, 0);
    near_wall.clear();
    near_wall_before.assign(n + 1, 0);
    for (std::size_t q = 0; q < n; ++q) {
      for (int w = 0; w < Box::wall_count; ++w)
        if (!(box.wall_distance(w, reference[q]) > reach[q] + skin))
          candidates[q] = static_cast<std::uint8_t>(candidates[q] | (1u << w));
      record_begin[q + 1] = record_begin[q] + static_cast<std::uint32_t>(std::popcount(unsigned{candidates[q]}));
      if ((candidates[q] | touched[q]) != 0) near_wall.push_back(static_cast<std::uint32_t>(q));
      near_wall_before[q + 1] = static_cast<std::uint32_t>(near_wall.size());
    }
  }

  std::size_t record_count() const noexcept { return record_begin.empty() ? 0 : record_begin.back(); }

  WallInputs<Params> inputs(const Params* table, bool uniform) const noexcept {
    return {table,           param.data(),        reach.data(),     constant.data(),        uniform,
            param.size(),    candidates.data(),   record_begin.data(), near_wall.data(), near_wall_before.data()};
  }
};

}  // namespace dempack
