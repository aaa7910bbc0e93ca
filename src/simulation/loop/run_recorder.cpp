#include <halleyvs/simulation/run_recorder.h>

#include <algorithm>
#include <cmath>

#include <visp3/core/vpMath.h>

#include <halleyvs/format_number.h>

namespace hvs {

RunRecorder::RunRecorder(const Scenario &sc, const Target &target, const RunOptions &options, const RowCallback &on_row)
    : sc_(sc), target_(target), options_(options), on_row_(on_row), cdMo_(sc.desired_pose.matrix()),
      pixel_scale_(target.pixelScales(sc.camera, cdMo_)), tracker_(options.criteria, sc.noise.sigma_px)
{
  row_.e.resize(target.featureCount());
  row_.Z.resize(target.depthCount());
  row_.Z_err.resize(target.depthCount());
}

void RunRecorder::stop(const Stop &stop, unsigned int it, const vpHomogeneousMatrix &cMo)
{
  if (sum_.iterations == 0)
    target_.poseErrors(cdMo_, cMo, sum_.t_err_mm, sum_.r_err_deg);
  sum_.status = stop.status;
  sum_.reason = stop.reason + " at iteration " + std::to_string(it);
  stopped_ = true;
}

void RunRecorder::finish(const Stop &stop, unsigned int it, const vpHomogeneousMatrix &cMo)
{
  if (stop.status != RunStatus::Converged) {
    this->stop(stop, it, cMo);
    return;
  }
  const RunStatus s = tracker_.decided() == RunStatus::Converged ? RunStatus::Converged : RunStatus::WrongPose;
  this->stop({s, stop.reason + (s == RunStatus::Converged ? std::string()
                                                          : "; the true error is " + formatNumber(sum_.t_err_mm) +
                                                                " mm, " + formatNumber(sum_.r_err_deg) + " deg")},
             it, cMo);
}

bool RunRecorder::record(unsigned int it, const LawResult &res, const ServoState &state, const vpHomogeneousMatrix &cMo,
                         const DepthEstimate &d, bool saturated)
{
  IterationRow &row = row_;
  row.iter = it;
  for (unsigned int k = 0; k < 6; ++k)
    row.v[k] = res.v[k];
  const std::size_t k_features = row.e.size();
  double e2 = 0.0, epx2 = 0.0;
  for (std::size_t i = 0; i < k_features; ++i) {
    row.e[i] = state.s[static_cast<unsigned int>(i)] - state.s_star[static_cast<unsigned int>(i)];
    e2 += row.e[i] * row.e[i];
    const double p = row.e[i] * pixel_scale_[i];
    epx2 += p * p;
  }
  row.e_norm = std::sqrt(e2);
  row.e_px = std::sqrt(epx2 / static_cast<double>(k_features));
  row.rank = res.rank;
  row.sv.fill(0.0);
  for (unsigned int k = 0; k < std::min(6u, res.singular_values.size()); ++k)
    row.sv[k] = res.singular_values[k];
  target_.poseErrors(cdMo_, cMo, row.t_err_mm, row.r_err_deg);
  target_.depths(cMo, z_true_);
  for (std::size_t i = 0; i < row.Z.size(); ++i) {
    row.Z[i] = d.Z[i];
    row.Z_err[i] = d.Z[i] - z_true_[i];
    sum_.max_depth_err_mm = std::max(sum_.max_depth_err_mm, 1000.0 * std::fabs(row.Z_err[i]));
  }
  row.saturated = saturated;
  row.cMo = cMo;
  if (!row.visible.empty()) {
    sum_.hidden_frames.resize(row.visible.size(), 0);
    for (std::size_t i = 0; i < row.visible.size(); ++i)
      sum_.hidden_frames[i] += row.visible[i] ? 0 : 1;
    sum_.partial_frames += std::find(row.visible.begin(), row.visible.end(), false) != row.visible.end() ? 1 : 0;
  }

  sum_.iterations = it + 1;
  sum_.t_err_mm = row.t_err_mm;
  sum_.r_err_deg = row.r_err_deg;
  sum_.e_norm = row.e_norm;
  sum_.e_px = row.e_px;
  sum_.rank6_iterations += row.rank == 6 ? 1 : 0;
  const bool within = row.t_err_mm <= options_.criteria.t_tol_mm && row.r_err_deg <= options_.criteria.r_tol_deg;
  first_within_ = within ? (first_within_ < 0 ? static_cast<long long>(it) : first_within_) : -1;
  sum_.time_to_goal_s = first_within_ < 0 ? -1.0 : static_cast<double>(first_within_) * sc_.servo.sampling_time;
  sum_.saturated_iterations += row.saturated ? 1 : 0;
  sum_.peak_v_mps =
      std::max(sum_.peak_v_mps, std::sqrt(row.v[0] * row.v[0] + row.v[1] * row.v[1] + row.v[2] * row.v[2]));
  sum_.peak_w_dps = std::max(sum_.peak_w_dps,
                             vpMath::deg(std::sqrt(row.v[3] * row.v[3] + row.v[4] * row.v[4] + row.v[5] * row.v[5])));
  if (on_row_)
    on_row_(row);

  // Classification.
  if (e_px_initial_ < 0.0)
    e_px_initial_ = row.e_px;
  double blow_up = std::max(options_.criteria.diverge_factor * e_px_initial_, options_.criteria.diverge_floor_px);
  if (planned_px_) // an excursion the controller planned: the rule is the plan's, not the image-based laws'
    blow_up = std::max(blow_up, 2.0 * *planned_px_);
  if (row.e_px > blow_up) {
    stop({RunStatus::Diverged,
          "the image error grew to " + formatNumber(row.e_px) + " px (bound " + formatNumber(blow_up) + " px)"},
         it, cMo);
    return true;
  }
  tracker_.push(row.t_err_mm, row.r_err_deg, row.e_px);
  if (options_.stop_early) {
    const RunStatus s = tracker_.decided();
    if (s != RunStatus::MaxIterations) {
      stop({s, "stopped early: " + toString(s)}, it, cMo);
      return true;
    }
  }
  return false;
}

void RunRecorder::noteRecoveries(std::optional<unsigned int> recoveries)
{
  row_.recoveries = recoveries;
  sum_.recoveries = recoveries;
}

void RunRecorder::noteVisibility(const std::vector<bool> &visible)
{
  row_.visible = visible;
}

RunSummary RunRecorder::summary() const
{
  RunSummary out = sum_;
  if (!stopped_)
    out.status = tracker_.final();
  return out;
}

} // namespace hvs
