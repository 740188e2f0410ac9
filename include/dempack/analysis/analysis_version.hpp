#pragma once
// The version of the packing analysis that summary.json's "analysis" object holds ("version"), so
// that a study's report can tell records of one meaning from those of another.

namespace dempack::analysis {

/// 2: a particle's net contact force includes cohesion across gaps (van der Waals before touching),
/// as since commit 021c2f2 (2026-12-16). The field itself was added on 2026-12-18: a record without
/// it may be of either meaning, and a report treats it as older.
inline constexpr int analysis_version = 2;

}  // namespace dempack::analysis
