#pragma once
// Bitwise equality of doubles and vectors: what "same bits" means in the determinism tests (a
// tolerance would hide a changed order of summation; -0.0 and 0.0 differ, NaNs equal themselves).
#include <cstring>

#include <dempack/core/vec3.hpp>

namespace dempack::test {

inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
inline bool same_bits(const Vec3& a, const Vec3& b) {
  return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}

}  // namespace dempack::test
