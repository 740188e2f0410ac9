#pragma once
// What the whole analysis of a packing is asked for (analysis/report.hpp), and its limits: one
// check for the library, the scenario's [analysis] table and `dempack analyze`'s flags, each of
// which names the options by its own keys.
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>

#include <dempack/core/error.hpp>

namespace dempack::analysis {

/// How a front end names each option in its errors (a scenario key, a command-line flag).
struct AnalysisOptionNames {
  std::string_view contact_factor = "analysis.contact_factor";
  std::string_view margin_diameters = "analysis.margin_diameters";
  std::string_view rdf_max_diameters = "analysis.rdf_max_diameters";
  std::string_view rdf_bin_diameters = "analysis.rdf_bin_diameters";
  std::string_view profile_bin_diameters = "analysis.profile_bin_diameters";
  std::string_view surface_window_diameters = "analysis.surface_window_diameters";
  std::string_view force_bins = "analysis.force_bins";
};

/// Lengths are in mean diameters of the packing.
struct AnalysisOptions {
  double contact_factor = 1.01;            ///< contact when distance < f (r_i + r_j) (the paper's 1.01)
  double margin_diameters = 2;             ///< bulk porosity box: margin from walls, floor, surface
  double rdf_max_diameters = 5;            ///< g(r) up to this r
  double rdf_bin_diameters = 0.02;         ///< g(r) bin width
  double profile_bin_diameters = 0.05;     ///< phi(z) bin width
  double surface_window_diameters = 1;     ///< phi(z) smoothing window that defines h_bed
  std::size_t force_bins = 50;             ///< bins of each force histogram
  bool write_particles = true;             ///< write particles.csv

  /// Largest number of bins of a histogram or of g(r): more is a typing error, not a resolution.
  static constexpr double max_bins = 1e6;

  void validate(const AnalysisOptionNames& n = {}) const {
    // Past 2 the "contact" reaches beyond the first neighbour shell of any packing of spheres, and
    // the search cost grows with its cube.
    require(contact_factor >= 1 && contact_factor <= 2, n.contact_factor, contact_factor, "must be in [1, 2]");
    require(margin_diameters >= 0 && std::isfinite(margin_diameters), n.margin_diameters, margin_diameters,
            "must be >= 0");
    require(rdf_max_diameters > 0 && std::isfinite(rdf_max_diameters), n.rdf_max_diameters, rdf_max_diameters,
            "must be > 0");
    require(rdf_bin_diameters > 0 && rdf_bin_diameters < rdf_max_diameters, n.rdf_bin_diameters, rdf_bin_diameters,
            "must be in (0, " + std::string(n.rdf_max_diameters) + ")");
    require(rdf_max_diameters / rdf_bin_diameters <= max_bins, n.rdf_bin_diameters, rdf_bin_diameters,
            "gives more than 1e6 bins of g(r) up to " + std::string(n.rdf_max_diameters) + " = " +
                format_value(rdf_max_diameters));
    require(profile_bin_diameters > 0 && std::isfinite(profile_bin_diameters), n.profile_bin_diameters,
            profile_bin_diameters, "must be > 0");
    require(surface_window_diameters >= 0 && std::isfinite(surface_window_diameters), n.surface_window_diameters,
            surface_window_diameters, "must be >= 0");
    require(force_bins >= 1 && static_cast<double>(force_bins) <= max_bins, n.force_bins,
            static_cast<double>(force_bins), "must be in [1, 1e6]");
  }
};

}  // namespace dempack::analysis
