#pragma once
// analysis::Packing and analysis::ContactRecord, the input of every analysis: defined in
// core/packing.hpp (io/'s readers make them too), with the conventions all analyses share.
#include <dempack/core/packing.hpp>
