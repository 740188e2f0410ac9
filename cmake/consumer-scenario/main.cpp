// Built against an installed dempack's scenario component: parses a TOML scenario and validates it.
#include <cstdio>

#include <dempack/io/scenario.hpp>

int main() {
  const dempack::Scenario s = dempack::Scenario::parse_toml("[particles]\ncount = 200\n[model]\nnormal = \"hooke\"\n");
  s.validate();
  std::printf("scenario: %llu particles, model %s + %s\n", static_cast<unsigned long long>(s.particles.count),
              s.model.normal.c_str(), s.model.cohesion.c_str());
  return s.particles.count == 200 && s.model.normal == "hooke" ? 0 : 1;
}
