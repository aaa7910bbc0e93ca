// reach_noise_study: Reach deciding from its own covariance (issue 21; reach_task.h), per image noise level, over
// seeds FIRST..FIRST+N-1 from the paper's initial pose, pose depth, 0.5 % odometry scale error, Gaussian measurement,
// at most ITERATIONS iterations (the run ends when the task reports the goal reached, or at its dwell limit):
//   - converged count (1 mm / 0.1 deg held for the last 50 iterations) with its 95 % Wilson interval, and the other
//     statuses;
//   - median iterations used, frames dwelt and time to the goal (s), with their largest;
//   - median final errors, and their efficiency: the median over the runs of the final error divided by the
//     Cramer-Rao bound at the goal for the frames that run used (informationBound(), the same noise);
//   - whether the filter's numbers are honest: the mean NEES e^T P^-1 e (e the filter's true error twist, P its
//     covariance; chi-square with 6 degrees of freedom if honest) when it leaves the waypoint and at the end, with the
//     95 % band of a mean of N such, and the RMS over the runs of the final true error over the predicted 1 sigma
//     (t_err / pred_t, r_err / pred_r: 1 if honest);
//   - with GOAL image or taught (reach.goal, goal_teaching.h): the learnt goal's error against the true desired pose
//     (median and largest), the teaching's iterations; every final error is against the true desired pose.
//   - with FILTER scale, the filter estimates the odometry's scale errors in its state (ReachParams::estimate_scale)
//     instead of adding their variance per trip (trip, the default).
//   reach_noise_study [SEEDS [FIRST [NOISES [ITERATIONS [ODOMETRY [GOAL [FILTER]]]]]]]
//   (default 20 1 0.1,0.25,0.5 40000 0.005 model trip)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <visp3/core/vpExponentialMap.h>

#include <halleyvs/information_bound.h>
#include <halleyvs/simulation/controllers.h>
#include <halleyvs/simulation/reach.h>
#include <halleyvs/simulation/simulation.h>
#include <halleyvs/simulation/sweep.h>

#include "study_lists.h"

namespace {

using hvs_studies::parseList;
using hvs_studies::rms;

double median(const std::vector<double> &v)
{
  return v.empty() ? NAN : hvs::percentile(v, 0.5);
}

double largest(const std::vector<double> &v)
{
  return v.empty() ? NAN : *std::max_element(v.begin(), v.end());
}

double mean(const std::vector<double> &v)
{
  double s = 0.0;
  for (double x : v)
    s += x;
  return v.empty() ? NAN : s / static_cast<double>(v.size());
}

// The filter's NEES: e^T P^-1 e, e = log(cMo_est cMo_true^-1) (pose_estimator.h's error twist).
double nees(const vpHomogeneousMatrix &est, const vpHomogeneousMatrix &truth, const vpMatrix &P)
{
  const vpColVector e = vpExponentialMap::inverse(est * truth.inverse(), 1.0);
  const vpColVector w = P.inverseByLU() * e;
  return vpColVector::dotProd(e, w);
}

// The q-quantile of chi-square with k degrees of freedom (Wilson-Hilferty; within 0.1 % for k >= 30).
double chi2Quantile(double k, double z)
{
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
}

} // namespace

int main(int argc, char **argv)
{
  const unsigned int seeds = argc > 1 ? static_cast<unsigned int>(std::atoi(argv[1])) : 20;
  const unsigned int first = argc > 2 ? static_cast<unsigned int>(std::atoi(argv[2])) : 1;
  const std::vector<double> noises = parseList(argc > 3 ? argv[3] : "0.1,0.25,0.5");
  const unsigned int iterations = argc > 4 ? static_cast<unsigned int>(std::atoi(argv[4])) : 40000;
  const double odometry = argc > 5 ? std::atof(argv[5]) : 0.005;
  const hvs::GoalSource goal = hvs::goalSourceFromString(argc > 6 ? argv[6] : "model", "GOAL");
  const bool scale = argc > 7 && std::string(argv[7]) == "scale";
  std::printf("seeds %u..%u; paper's initial pose, pose depth, %g %% odometry, at most %u iterations, goal %s, "
              "odometry %s\n\n",
              first, first + seeds - 1, 100.0 * odometry, iterations, hvs::toString(goal).c_str(),
              scale ? "scale errors in the filter's state" : "variance added per trip");
  std::printf(
      "| noise (px) | converged [95 %% Wilson] | other statuses | iterations: median, max | dwell frames: "
      "median, max | time to goal (s): median, max | median t / r (mm / deg) | efficiency t / r | mean NEES "
      "leaving the waypoint / at the end [95 %% band] | RMS t_err / pred_t, r_err / pred_r | learnt goal t (mm): "
      "median, max | learnt goal r (deg): median, max | teaching iterations: median |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const double noise : noises) {
    std::vector<double> t, r, its, dwell, ttg, eff_t, eff_r, nees_w, nees_g, zt, zr, goal_t, goal_r, teach_its;
    std::map<std::string, unsigned int> others;
    std::size_t converged = 0;
    for (unsigned int k = first; k < first + seeds; ++k) {
      hvs::Scenario sc;
      sc.depth = hvs::DepthMode::Pose;
      sc.noise.sigma_px = noise;
      sc.noise.seed = k;
      sc.robot.odometry.scale_error = odometry;
      sc.servo.iterations = iterations;
      sc.reach.goal = goal;
      hvs::ReachParams params; // as makeController("Reach", sc), with the filter's odometry model chosen
      params.odometry_error = sc.robot.odometry.scale_error;
      params.estimate_scale = scale;
      hvs::ReachController reach(sc, params);
      int stage = reach.stage();
      vpHomogeneousMatrix last;
      const hvs::RunSummary s = hvs::runServo(sc, reach, {}, [&](const hvs::IterationRow &row) {
        last = row.cMo;
        if (stage == static_cast<int>(hvs::ReachStage::Dwell) &&
            reach.stage() == static_cast<int>(hvs::ReachStage::ToGoal))
          nees_w.push_back(nees(reach.estimate(), row.cMo, reach.task().getPoseCovariance()));
        stage = reach.stage();
      });
      if (const auto &g = reach.teaching(); g && g->done) {
        goal_t.push_back(g->t_err_mm);
        goal_r.push_back(g->r_err_deg);
        teach_its.push_back(g->iterations);
      }
      t.push_back(s.t_err_mm);
      r.push_back(s.r_err_deg);
      its.push_back(s.iterations);
      dwell.push_back(reach.task().getDwellFrames());
      if (s.status == hvs::RunStatus::Converged) {
        ++converged;
        ttg.push_back(s.time_to_goal_s);
      } else {
        ++others[hvs::toString(s.status)];
      }
      if (noise > 0.0) {
        const hvs::InformationBound b = hvs::informationBound(hvs::targetPoints(sc), sc.desired_pose.matrix(),
                                                              hvs::cameraParameters(sc), noise, s.iterations);
        eff_t.push_back(s.t_err_mm / b.t_mm);
        eff_r.push_back(s.r_err_deg / b.r_deg);
      }
      if (reach.task().hasPoseEstimate()) {
        nees_g.push_back(nees(reach.estimate(), last, reach.task().getPoseCovariance()));
        const hvs::PoseSigma p = reach.task().getPredictedError();
        zt.push_back(s.t_err_mm / p.t_mm);
        zr.push_back(s.r_err_deg / p.r_deg);
      }
    }
    std::string other;
    for (const auto &[name, n] : others)
      other += (other.empty() ? "" : ", ") + std::to_string(n) + " " + name;
    const hvs::Interval ci = hvs::wilsonInterval(converged, seeds);
    const auto band = [](std::size_t n) {
      char buf[64];
      const double k = 6.0 * static_cast<double>(n);
      std::snprintf(buf, sizeof buf, "[%.2f, %.2f]", chi2Quantile(k, -1.959963984540054) / static_cast<double>(n),
                    chi2Quantile(k, 1.959963984540054) / static_cast<double>(n));
      return std::string(buf);
    };
    std::printf("| %g | %zu/%u [%.2f, %.2f] | %s | %.0f, %.0f | %.0f, %.0f | %.1f, %.1f | %.3g / %.3g | %.2f / %.2f | "
                "%.2f (%zu runs) %s / %.2f %s | %.2f, %.2f | %.3g, %.3g | %.3g, %.3g | %.0f |\n",
                noise, converged, seeds, ci.lo, ci.hi, other.empty() ? "-" : other.c_str(), median(its), largest(its),
                median(dwell), largest(dwell), median(ttg), largest(ttg), median(t), median(r), median(eff_t),
                median(eff_r), mean(nees_w), nees_w.size(), band(nees_w.size()).c_str(), mean(nees_g),
                band(nees_g.size()).c_str(), rms(zt), rms(zr), median(goal_t), largest(goal_t), median(goal_r),
                largest(goal_r), median(teach_its));
    std::fflush(stdout);
  }
  return 0;
}
