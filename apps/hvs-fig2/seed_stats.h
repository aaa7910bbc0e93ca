// Medians and spreads of many runs, per law and depth mode: the table of seeds-summary.csv.
#pragma once

#include <algorithm>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <halleyvs/simulation/simulation.h>
#include <halleyvs/simulation/sweep.h>

namespace hvs_apps {

struct SeedGroup {
  std::string law, depth;
  std::vector<hvs::RunSummary> runs;
};

using hvs::percentile; // R's type 7, in the library (halleyvs/sweep.h) with the sweep's other statistics

// One row per group: median, 10th and 90th percentiles of the final errors and of the peaks, the fraction
// of iterations at rank 6, and the count of each status; with lost_tracking (image measurement), a column counts
// the runs that lost a dot, and with dwell_limit (Reach among the laws) two last ones: those that dwelt their longest,
// and those whose task arrived at its estimate of the goal without confirming the tolerance (RunSummary::stage
// "arrived"; counted in their status too) (kept out of the other tables, which stay as they were).
inline std::string seedSummaryCsv(const std::vector<SeedGroup> &groups, double sigma_px, bool lost_tracking = false,
                                  bool dwell_limit = false)
{
  std::ostringstream os;
  os << "law,depth,sigma_px,runs";
  for (const char *m : {"t_err_mm", "r_err_deg", "e_px", "rank6_fraction", "peak_v_mps", "peak_w_dps"})
    os << ',' << m << "_median," << m << "_p10," << m << "_p90";
  os << ",converged,local-minimum,wrong-pose,diverged,max-iterations" << (lost_tracking ? ",lost-tracking" : "")
     << (dwell_limit ? ",dwell-limit,arrived" : "") << '\n';
  for (const auto &g : groups) {
    os << g.law << ',' << g.depth << ',' << hvs::formatNumber(sigma_px) << ',' << g.runs.size();
    auto stat = [&](auto get) {
      std::vector<double> v;
      for (const auto &r : g.runs)
        v.push_back(get(r));
      os << ',' << hvs::formatNumber(percentile(v, 0.5)) << ',' << hvs::formatNumber(percentile(v, 0.1)) << ','
         << hvs::formatNumber(percentile(v, 0.9));
    };
    stat([](const hvs::RunSummary &r) { return r.t_err_mm; });
    stat([](const hvs::RunSummary &r) { return r.r_err_deg; });
    stat([](const hvs::RunSummary &r) { return r.e_px; });
    stat([](const hvs::RunSummary &r) {
      return r.iterations ? static_cast<double>(r.rank6_iterations) / r.iterations : 0.0;
    });
    stat([](const hvs::RunSummary &r) { return r.peak_v_mps; });
    stat([](const hvs::RunSummary &r) { return r.peak_w_dps; });
    for (auto s : hvs::kRunStatuses)
      if ((s != hvs::RunStatus::LostTracking || lost_tracking) && (s != hvs::RunStatus::DwellLimit || dwell_limit))
        os << ','
           << std::count_if(g.runs.begin(), g.runs.end(), [&](const hvs::RunSummary &r) { return r.status == s; });
    if (dwell_limit)
      os << ','
         << std::count_if(g.runs.begin(), g.runs.end(), [](const hvs::RunSummary &r) { return r.stage == "arrived"; });
    os << '\n';
  }
  return os.str();
}

} // namespace hvs_apps
