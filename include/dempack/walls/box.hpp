#pragma once
// A box of six fixed planar walls (LIGGGHTS fix wall/gran primitive xplane/yplane/zplane, one
// per face; formulas.md section 7): the type Box, defined in core/box.hpp (every layer uses it).
#include <dempack/core/box.hpp>
