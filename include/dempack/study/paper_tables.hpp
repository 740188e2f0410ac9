#pragma once
// Tables 2-7 of Tayeb et al. 2015 as printed (porosity and coordination number per model, cohesion
// condition, radius and size distribution; mean net contact force), for reports to show beside
// dempack's values. The same text is data/paper_tables.csv (a test checks that they agree).
#include <cmath>
#include <cstdlib>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dempack::study {

/// table,model,cohesion,radius_um,distribution,quantity,value
inline constexpr std::string_view paper_tables_csv = R"CSV(table,model,cohesion,radius_um,distribution,quantity,value
2,hertz,cohesion,75,monosized,porosity,0.615
2,hertz,cohesion,75,monosized,coordination_number,4.04
2,hertz,cohesion,75,uniform,porosity,0.695
2,hertz,cohesion,75,uniform,coordination_number,3.50
2,hertz,cohesion,75,gaussian,porosity,0.713
2,hertz,cohesion,75,gaussian,coordination_number,3.14
2,hertz,cohesion,85,monosized,porosity,0.656
2,hertz,cohesion,85,monosized,coordination_number,4.84
2,hertz,cohesion,85,uniform,porosity,0.685
2,hertz,cohesion,85,uniform,coordination_number,4.49
2,hertz,cohesion,85,gaussian,porosity,0.660
2,hertz,cohesion,85,gaussian,coordination_number,4.01
2,hertz,cohesion,100,monosized,porosity,0.583
2,hertz,cohesion,100,monosized,coordination_number,5.27
2,hertz,cohesion,100,uniform,porosity,0.615
2,hertz,cohesion,100,uniform,coordination_number,5.29
2,hertz,cohesion,100,gaussian,porosity,0.637
2,hertz,cohesion,100,gaussian,coordination_number,5.14
2,hertz,cohesion,110,monosized,porosity,0.575
2,hertz,cohesion,110,monosized,coordination_number,5.41
2,hertz,cohesion,110,uniform,porosity,0.505
2,hertz,cohesion,110,uniform,coordination_number,5.56
2,hertz,cohesion,110,gaussian,porosity,0.557
2,hertz,cohesion,110,gaussian,coordination_number,5.37
2,hertz,cohesion,120,monosized,porosity,0.485
2,hertz,cohesion,120,monosized,coordination_number,5.36
2,hertz,cohesion,120,uniform,porosity,0.574
2,hertz,cohesion,120,uniform,coordination_number,5.46
2,hertz,cohesion,120,gaussian,porosity,0.487
2,hertz,cohesion,120,gaussian,coordination_number,5.45
3,hooke,cohesion,75,monosized,porosity,0.599
3,hooke,cohesion,75,monosized,coordination_number,4.00
3,hooke,cohesion,75,uniform,porosity,0.695
3,hooke,cohesion,75,uniform,coordination_number,3.59
3,hooke,cohesion,75,gaussian,porosity,0.724
3,hooke,cohesion,75,gaussian,coordination_number,3.11
3,hooke,cohesion,85,monosized,porosity,0.656
3,hooke,cohesion,85,monosized,coordination_number,4.83
3,hooke,cohesion,85,uniform,porosity,0.685
3,hooke,cohesion,85,uniform,coordination_number,4.50
3,hooke,cohesion,85,gaussian,porosity,0.643
3,hooke,cohesion,85,gaussian,coordination_number,4.00
3,hooke,cohesion,100,monosized,porosity,0.566
3,hooke,cohesion,100,monosized,coordination_number,5.25
3,hooke,cohesion,100,uniform,porosity,0.615
3,hooke,cohesion,100,uniform,coordination_number,5.25
3,hooke,cohesion,100,gaussian,porosity,0.476
3,hooke,cohesion,100,gaussian,coordination_number,5.13
3,hooke,cohesion,110,monosized,porosity,0.525
3,hooke,cohesion,110,monosized,coordination_number,5.50
3,hooke,cohesion,110,uniform,porosity,0.505
3,hooke,cohesion,110,uniform,coordination_number,5.55
3,hooke,cohesion,110,gaussian,porosity,0.591
3,hooke,cohesion,110,gaussian,coordination_number,5.43
3,hooke,cohesion,120,monosized,porosity,0.476
3,hooke,cohesion,120,monosized,coordination_number,5.33
3,hooke,cohesion,120,uniform,porosity,0.574
3,hooke,cohesion,120,uniform,coordination_number,5.47
3,hooke,cohesion,120,gaussian,porosity,0.651
3,hooke,cohesion,120,gaussian,coordination_number,5.36
4,hertz,none,75,monosized,porosity,0.454
4,hertz,none,75,monosized,coordination_number,4.05
4,hertz,none,75,uniform,porosity,0.485
4,hertz,none,75,uniform,coordination_number,3.55
4,hertz,none,75,gaussian,porosity,0.505
4,hertz,none,75,gaussian,coordination_number,3.46
4,hertz,none,85,monosized,porosity,0.436
4,hertz,none,85,monosized,coordination_number,4.85
4,hertz,none,85,uniform,porosity,0.478
4,hertz,none,85,uniform,coordination_number,4.48
4,hertz,none,85,gaussian,porosity,0.493
4,hertz,none,85,gaussian,coordination_number,4.08
4,hertz,none,100,monosized,porosity,0.415
4,hertz,none,100,monosized,coordination_number,5.28
4,hertz,none,100,uniform,porosity,0.422
4,hertz,none,100,uniform,coordination_number,5.27
4,hertz,none,100,gaussian,porosity,0.439
4,hertz,none,100,gaussian,coordination_number,5.12
4,hertz,none,110,monosized,porosity,0.430
4,hertz,none,110,monosized,coordination_number,5.33
4,hertz,none,110,uniform,porosity,0.421
4,hertz,none,110,uniform,coordination_number,5.47
4,hertz,none,110,gaussian,porosity,0.437
4,hertz,none,110,gaussian,coordination_number,5.35
4,hertz,none,120,monosized,porosity,0.429
4,hertz,none,120,monosized,coordination_number,5.43
4,hertz,none,120,uniform,porosity,0.426
4,hertz,none,120,uniform,coordination_number,5.50
4,hertz,none,120,gaussian,porosity,0.438
4,hertz,none,120,gaussian,coordination_number,5.38
5,hooke,none,75,monosized,porosity,0.407
5,hooke,none,75,monosized,coordination_number,4.01
5,hooke,none,75,uniform,porosity,0.483
5,hooke,none,75,uniform,coordination_number,3.52
5,hooke,none,75,gaussian,porosity,0.458
5,hooke,none,75,gaussian,coordination_number,3.60
5,hooke,none,85,monosized,porosity,0.439
5,hooke,none,85,monosized,coordination_number,4.82
5,hooke,none,85,uniform,porosity,0.460
5,hooke,none,85,uniform,coordination_number,4.44
5,hooke,none,85,gaussian,porosity,0.472
5,hooke,none,85,gaussian,coordination_number,4.00
5,hooke,none,100,monosized,porosity,0.419
5,hooke,none,100,monosized,coordination_number,5.28
5,hooke,none,100,uniform,porosity,0.427
5,hooke,none,100,uniform,coordination_number,5.31
5,hooke,none,100,gaussian,porosity,0.453
5,hooke,none,100,gaussian,coordination_number,5.13
5,hooke,none,110,monosized,porosity,0.427
5,hooke,none,110,monosized,coordination_number,5.37
5,hooke,none,110,uniform,porosity,0.452
5,hooke,none,110,uniform,coordination_number,5.44
5,hooke,none,110,gaussian,porosity,0.448
5,hooke,none,110,gaussian,coordination_number,5.33
5,hooke,none,120,monosized,porosity,0.419
5,hooke,none,120,monosized,coordination_number,5.36
5,hooke,none,120,uniform,porosity,0.435
5,hooke,none,120,uniform,coordination_number,5.55
5,hooke,none,120,gaussian,porosity,0.436
5,hooke,none,120,gaussian,coordination_number,5.46
6,hertz,cohesion,75,monosized,mean_net_contact_force_N,1.91e-7
6,hertz,cohesion,75,uniform,mean_net_contact_force_N,3.00e-7
6,hertz,cohesion,75,gaussian,mean_net_contact_force_N,2.20e-6
6,hertz,none,75,monosized,mean_net_contact_force_N,1.94e-7
6,hertz,none,75,uniform,mean_net_contact_force_N,2.87e-7
6,hertz,none,75,gaussian,mean_net_contact_force_N,2.25e-7
6,hertz,cohesion,85,monosized,mean_net_contact_force_N,3.75e-7
6,hertz,cohesion,85,uniform,mean_net_contact_force_N,4.86e-7
6,hertz,cohesion,85,gaussian,mean_net_contact_force_N,4.13e-7
6,hertz,none,85,monosized,mean_net_contact_force_N,3.76e-7
6,hertz,none,85,uniform,mean_net_contact_force_N,4.74e-7
6,hertz,none,85,gaussian,mean_net_contact_force_N,4.22e-7
6,hertz,cohesion,100,monosized,mean_net_contact_force_N,8.50e-7
6,hertz,cohesion,100,uniform,mean_net_contact_force_N,1.07e-6
6,hertz,cohesion,100,gaussian,mean_net_contact_force_N,9.22e-7
6,hertz,none,100,monosized,mean_net_contact_force_N,8.60e-7
6,hertz,none,100,uniform,mean_net_contact_force_N,1.03e-6
6,hertz,none,100,gaussian,mean_net_contact_force_N,9.09e-7
6,hertz,cohesion,110,monosized,mean_net_contact_force_N,1.41e-6
6,hertz,cohesion,110,uniform,mean_net_contact_force_N,1.59e-6
6,hertz,cohesion,110,gaussian,mean_net_contact_force_N,1.52e-6
6,hertz,none,110,monosized,mean_net_contact_force_N,1.41e-6
6,hertz,none,110,uniform,mean_net_contact_force_N,1.59e-6
6,hertz,none,110,gaussian,mean_net_contact_force_N,1.50e-6
6,hertz,cohesion,120,monosized,mean_net_contact_force_N,2.30e-6
6,hertz,cohesion,120,uniform,mean_net_contact_force_N,2.41e-6
6,hertz,cohesion,120,gaussian,mean_net_contact_force_N,2.30e-6
6,hertz,none,120,monosized,mean_net_contact_force_N,2.23e-6
6,hertz,none,120,uniform,mean_net_contact_force_N,2.40e-6
6,hertz,none,120,gaussian,mean_net_contact_force_N,2.30e-6
7,hooke,cohesion,75,monosized,mean_net_contact_force_N,1.96e-7
7,hooke,cohesion,75,uniform,mean_net_contact_force_N,2.93e-7
7,hooke,cohesion,75,gaussian,mean_net_contact_force_N,2.23e-7
7,hooke,none,75,monosized,mean_net_contact_force_N,2.00e-7
7,hooke,none,75,uniform,mean_net_contact_force_N,2.85e-7
7,hooke,none,75,gaussian,mean_net_contact_force_N,2.23e-7
7,hooke,cohesion,85,monosized,mean_net_contact_force_N,3.92e-7
7,hooke,cohesion,85,uniform,mean_net_contact_force_N,4.94e-7
7,hooke,cohesion,85,gaussian,mean_net_contact_force_N,4.30e-7
7,hooke,none,85,monosized,mean_net_contact_force_N,3.94e-7
7,hooke,none,85,uniform,mean_net_contact_force_N,5.46e-7
7,hooke,none,85,gaussian,mean_net_contact_force_N,4.10e-7
7,hooke,cohesion,100,monosized,mean_net_contact_force_N,8.75e-7
7,hooke,cohesion,100,uniform,mean_net_contact_force_N,1.00e-6
7,hooke,cohesion,100,gaussian,mean_net_contact_force_N,9.28e-7
7,hooke,none,100,monosized,mean_net_contact_force_N,8.61e-7
7,hooke,none,100,uniform,mean_net_contact_force_N,1.03e-6
7,hooke,none,100,gaussian,mean_net_contact_force_N,8.87e-7
7,hooke,cohesion,110,monosized,mean_net_contact_force_N,1.50e-6
7,hooke,cohesion,110,uniform,mean_net_contact_force_N,1.59e-6
7,hooke,cohesion,110,gaussian,mean_net_contact_force_N,1.45e-6
7,hooke,none,110,monosized,mean_net_contact_force_N,1.39e-6
7,hooke,none,110,uniform,mean_net_contact_force_N,1.58e-6
7,hooke,none,110,gaussian,mean_net_contact_force_N,1.49e-6
7,hooke,cohesion,120,monosized,mean_net_contact_force_N,2.24e-6
7,hooke,cohesion,120,uniform,mean_net_contact_force_N,2.35e-6
7,hooke,cohesion,120,gaussian,mean_net_contact_force_N,2.31e-6
7,hooke,none,120,monosized,mean_net_contact_force_N,2.19e-6
7,hooke,none,120,uniform,mean_net_contact_force_N,2.44e-6
7,hooke,none,120,gaussian,mean_net_contact_force_N,2.48e-6)CSV";

struct PaperValue {
  int table = 0;
  std::string model, cohesion, radius_um, distribution, quantity;
  double value = NAN;
};

/// The rows of paper_tables_csv (header excluded).
inline const std::vector<PaperValue>& paper_values() {
  static const std::vector<PaperValue> rows = [] {
    std::vector<PaperValue> out;
    std::string_view text = paper_tables_csv;
    bool header = true;
    while (!text.empty()) {
      const auto nl = text.find('\n');
      const std::string_view line = text.substr(0, nl);
      text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
      if (line.empty() || std::exchange(header, false)) continue;
      std::vector<std::string> cell;
      std::size_t start = 0;
      for (std::size_t k = 0; k <= line.size(); ++k)
        if (k == line.size() || line[k] == ',') cell.emplace_back(line.substr(start, k - start)), start = k + 1;
      if (cell.size() != 7) continue;
      out.push_back({std::atoi(cell[0].c_str()), cell[1], cell[2], cell[3], cell[4], cell[5], std::strtod(cell[6].c_str(), nullptr)});
    }
    return out;
  }();
  return rows;
}

/// The paper's value for one cell, or NaN when it has none. `cohesion` is "cohesion" or "none",
/// `radius_um` as printed ("75"), `quantity` one of porosity, coordination_number,
/// mean_net_contact_force_N.
inline PaperValue paper_value(std::string_view model, std::string_view cohesion, std::string_view radius_um,
                              std::string_view distribution, std::string_view quantity) {
  for (const auto& r : paper_values())
    if (r.model == model && r.cohesion == cohesion && r.radius_um == radius_um && r.distribution == distribution &&
        r.quantity == quantity)
      return r;
  return {};
}

}  // namespace dempack::study
