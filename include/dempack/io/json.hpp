#pragma once
// The JSON writer and reader, dempack::json: defined in core/json.hpp (analysis/ writes its report
// with it, so it lives below both analysis/ and io/).
#include <dempack/core/json.hpp>
