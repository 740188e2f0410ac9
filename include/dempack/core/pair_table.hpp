#pragma once
// A symmetric table of per-material-pair parameters, built once at set-up.
#include <cstddef>
#include <vector>

#include <dempack/core/material.hpp>

namespace dempack {

template <class P>
class PairTable {
 public:
  PairTable() = default;

  /// Builds P for every pair (i, j) of `materials` with `make(material_i, material_j)`.
  template <class Make>
  PairTable(const std::vector<Material>& materials, Make make) : n_(materials.size()) {
    table_.reserve(n_ * n_);
    for (std::size_t i = 0; i < n_; ++i)
      for (std::size_t j = 0; j < n_; ++j) table_.push_back(make(materials[i], materials[j]));
  }

  const P& operator()(std::size_t i, std::size_t j) const noexcept { return table_[index(i, j)]; }
  std::size_t size() const noexcept { return n_; }
  /// Where (i, j) is in data(): row by row, as the force loops index the table.
  std::size_t index(std::size_t i, std::size_t j) const noexcept { return i * n_ + j; }
  const P* data() const noexcept { return table_.data(); }

 private:
  std::size_t n_ = 0;
  std::vector<P> table_;
};

}  // namespace dempack
