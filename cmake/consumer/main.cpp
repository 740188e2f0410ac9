// Built against an installed dempack, the core target alone: one head-on Hertz impact, checked
// against the input restitution.
#include <cmath>
#include <cstdio>

#include <dempack/dempack.hpp>
#include <dempack/solver/impact.hpp>

#ifdef TOMLPLUSPLUS_H
#error "dempack/dempack.hpp (the core) included toml++"
#endif

int main() {
  dempack::ImpactSetup s;
  const auto r = dempack::run_impact<dempack::HertzModel>(s);
  std::printf("dempack %s: restitution %.6f (input %.2f)\n", dempack::version_string, r.restitution,
              s.material.restitution);
  return std::abs(r.restitution - s.material.restitution) < 1e-3 ? 0 : 1;
}
