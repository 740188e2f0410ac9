#pragma once
// The study's estimate of its time left, for its progress line. Kept apart from the runner (which
// owns the clock and the children) so that it can be tested with made-up numbers.
//
// A run's wall time is the mean of the finished ones (this session's and the earlier records').
// Before any run has finished there is only what the running runs say of themselves: the time
// to their time cap at their present pace (thermo.csv), an upper bound, because a settled bed
// stops well before the cap; the label says so.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

namespace dempack::study {

/// A run in progress: seconds since it started (this session), and at its present pace the wall
/// seconds to its time cap and those of a whole run, step 0 to the cap (NaN while it has reported
/// none). The whole run, not elapsed + to cap, bounds a run not yet started: a resumed run has
/// been going for only part of its length.
struct RunningRun {
  double elapsed_s = 0;
  double to_cap_s = NAN;
  double whole_to_cap_s = NAN;
};

struct TimeLeft {
  double seconds = NAN;      ///< NaN: nothing to estimate from yet
  bool upper_bound = false;  ///< true: from the runs' time to their caps (no run finished yet)
};

/// `finished_runs` runs took `finished_seconds` together; `running` are under way; `left` have not
/// started; `jobs` run side by side. The runs left go, one by one, to whichever job is free first
/// (as the study launches them), and the estimate is when the last job ends: a study of fewer
/// runs than jobs takes as long as its longest run, not the sum over the jobs.
inline TimeLeft estimate_time_left(std::size_t finished_runs, double finished_seconds,
                                   const std::vector<RunningRun>& running, std::size_t left, std::size_t jobs) {
  const bool from_mean = finished_runs > 0;
  const double per_run = from_mean ? finished_seconds / double(finished_runs) : NAN;
  std::vector<double> job_ends(std::max({jobs, running.size(), std::size_t{1}}), 0.0);
  double whole_total = 0;
  for (std::size_t k = 0; k < running.size(); ++k) {
    const RunningRun& r = running[k];
    double l = from_mean ? std::max(0.0, per_run - r.elapsed_s) : r.to_cap_s;
    if (std::isfinite(r.to_cap_s)) l = std::min(l, r.to_cap_s);   // it cannot outlast its cap
    if (!std::isfinite(l)) return {NAN, !from_mean};
    job_ends[k] = l;
    whole_total += r.whole_to_cap_s;
  }
  // Runs not yet started take the mean, or else a whole run to the cap at the running ones' pace.
  const double per_left = from_mean ? per_run : (running.empty() ? NAN : whole_total / double(running.size()));
  if (left > 0 && !std::isfinite(per_left)) return {NAN, !from_mean};
  for (std::size_t n = 0; n < left; ++n) *std::min_element(job_ends.begin(), job_ends.end()) += per_left;
  return {*std::max_element(job_ends.begin(), job_ends.end()), !from_mean};
}

/// "40 s", "25 min", "3.2 h"; "unknown" for NaN.
inline std::string duration_text(double s) {
  if (!std::isfinite(s)) return "unknown";
  char buf[64];
  if (s < 90) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 5400) std::snprintf(buf, sizeof buf, "%.0f min", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

/// The progress line's words for it: "about 3.2 h left", "at most 5.0 h left (to the time cap)",
/// "time left unknown until a run reports".
inline std::string time_left_text(const TimeLeft& t) {
  if (!std::isfinite(t.seconds)) return "time left unknown until a run reports";
  return (t.upper_bound ? "at most " : "about ") + duration_text(t.seconds) + " left" +
         (t.upper_bound ? " (to the time cap)" : "");
}

}  // namespace dempack::study
