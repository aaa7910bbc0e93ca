// sstar_study: how precisely s* taught from N noisy frames defines the paper's singular goal (teach_by_showing.h,
// docs/teach-by-showing.md). For each noise level and N, M teachings s*_N = s* + w are drawn; for each, the pose that
// best fits s*_N near the goal is found over ViSP's projection (tests/teach_fit.h: the cost profile along the null
// twist n on |alpha| <= min(4 c, 0.1), minimised over the 5 other directions), and its distance alpha = n^T xi along
// n (cdMc = exp(xi)) and its total error are set against the closed form: |alpha| = c sqrt(max(0, z)), and, per draw,
// alpha^2 = max(0, 2 h_p^T w / |h_p|^2), its next order, and the pose L*^+ (w - alpha^2 / 2 h) + alpha n on the
// branch the fit found. It also prints the mirror pose, the other exact fit of s* along the goal's valley.
//   sstar_study [--draws M] [--sigma-px a,b,...] [--frames a,b,...] [--seed S]
//   (defaults: 1000 draws, 0.1,0.25,0.5 px, 1,100,10000 frames, seed 1; at 0.1 px and 100 frames also a row with the
//   N frames averaged explicitly, to check the direct draw of the mean from N(0, sigma^2 / N))
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <visp3/core/vpMath.h>

#include <halleyvs/information_bound.h>
#include <halleyvs/simulation/scenario.h>
#include <halleyvs/simulation/sweep.h>
#include <halleyvs/teach_by_showing.h>

#include "study_lists.h"
#include "teach_fit.h"

namespace {

using hvs_studies::parseList;
using hvs_studies::rms;

double mean(const std::vector<double> &v)
{
  double s = 0.0;
  for (double x : v)
    s += x;
  return s / static_cast<double>(v.size());
}

// The search range along n: 4 c, but at most 0.1 (5.1 deg of tilt). Beyond alpha ~ -0.135 the goal's valley of
// small image change runs into the other solution of the three-point pose problem (the mirror pose, mirrorPose()),
// which reproduces s* exactly; fits there are not "the goal, badly defined" but another pose.
constexpr double kBasin = 0.1;

struct Row {
  double sigma_px;
  unsigned int frames;
  bool explicit_mean;
};

} // namespace

int main(int argc, char **argv)
{
  unsigned int draws = 1000;
  std::uint64_t seed = 1;
  std::vector<double> sigmas{0.1, 0.25, 0.5}, frames{1, 100, 10000};
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--draws"))
      draws = static_cast<unsigned int>(std::atoi(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--sigma-px"))
      sigmas = parseList(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--frames"))
      frames = parseList(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--seed"))
      seed = std::strtoull(argv[i + 1], nullptr, 10);
    else {
      std::fprintf(stderr, "sstar_study: unknown option '%s'\n", argv[i]);
      return 2;
    }
  }
  if (draws < 2) {
    std::fprintf(stderr, "sstar_study: --draws must be >= 2\n");
    return 2;
  }
  const hvs::Scenario sc;
  const vpHomogeneousMatrix cdMo = sc.desired_pose.matrix();
  const std::vector<vpPoint> pts = hvs_teach::target(sc.target_points);
  const hvs::TeachingAmbiguity amb = hvs::teachingAmbiguity(hvs::targetPoints(sc), sc.desired_pose.matrix());
  Eigen::VectorXd sv;
  const hvs_teach::Vector6 n = hvs_teach::nullTwist(pts, cdMo, &sv);
  const Eigen::Matrix<double, 6, 5> V = hvs_teach::rangeTwists(pts, cdMo);
  Eigen::VectorXd s_star;
  Eigen::MatrixXd J;
  hvs_teach::project(pts, cdMo, s_star, J);
  double dot = 0.0;
  for (unsigned int i = 0; i < 6; ++i)
    dot += n[i] * amb.null_twist[i];
  std::printf("null twist n (v m, w rad per unit alpha): %.6f %.6f %.6f %.6f %.6f %.6f (n . n_library = %.15f)\n", n[0],
              n[1], n[2], n[3], n[4], n[5], dot);
  std::printf("singular values of L* (ViSP): %.4g %.4g %.4g %.4g %.4g %.3g; |h_p| = %.6g; tilt %.6f rad, "
              "camera centre %.6f m per unit alpha; |h| = %.6g\n",
              sv[0], sv[1], sv[2], sv[3], sv[4], sv[5], std::sqrt(amb.h_perp.sumSquare()), amb.tilt_per_alpha,
              amb.translation_per_alpha, std::sqrt(amb.h.sumSquare()));
  {
    // The mirror pose: follow the valley of the exact s* from the goal towards -alpha, then the lowest point beyond
    // the goal's basin, refined by golden section.
    std::vector<std::pair<double, hvs_teach::ProfilePoint>> chain;
    hvs_teach::Vector6 prev = hvs_teach::Vector6::Zero();
    for (double a = 0.0; a >= -0.3; a -= 0.005) {
      chain.emplace_back(a, hvs_teach::profileAt(pts, cdMo, s_star, n, V, a, prev));
      prev = chain.back().second.xi;
    }
    std::size_t best = 0;
    for (std::size_t i = 0; i < chain.size(); ++i)
      if (chain[i].first < -kBasin && (best == 0 || chain[i].second.cost < chain[best].second.cost))
        best = i;
    double lo = chain[best].first - 0.005, hi = chain[best].first + 0.005;
    hvs_teach::ProfilePoint p = chain[best].second, top = chain[best].second;
    for (const auto &q : chain)
      if (q.first > chain[best].first && q.second.cost > top.cost)
        top = q.second;
    for (int it = 0; it < 60; ++it) {
      const double a1 = lo + (hi - lo) / 3.0, a2 = hi - (hi - lo) / 3.0;
      const hvs_teach::ProfilePoint p1 = hvs_teach::profileAt(pts, cdMo, s_star, n, V, a1, p.xi),
                                    p2 = hvs_teach::profileAt(pts, cdMo, s_star, n, V, a2, p.xi);
      (p1.cost < p2.cost ? hi : lo) = p1.cost < p2.cost ? a2 : a1;
      p = p1.cost < p2.cost ? p1 : p2;
    }
    const std::array<double, 2> e = hvs_teach::poseError(hvs_teach::poseOf(p.xi));
    std::printf("mirror pose (the other exact fit of s*): alpha %.4f, cost %.2e, t %.1f mm, r %.2f deg, xi %.4f %.4f "
                "%.4f %.4f %.4f %.4f; highest residual on the valley from the goal to it: %.3g px\n",
                n.dot(p.xi), p.cost, e[0], e[1], p.xi[0], p.xi[1], p.xi[2], p.xi[3], p.xi[4], p.xi[5],
                std::sqrt(top.cost / 6.0) * sc.camera.px);
  }
  std::vector<Row> rows;
  for (double s : sigmas)
    for (double f : frames) {
      rows.push_back({s, static_cast<unsigned int>(f), false});
      if (s == 0.1 && f == 100)
        rows.push_back({s, 100, true});
    }
  const double z0 = 0.5 * std::erfc(-0.01 / std::sqrt(2.0)); // P(|alpha| < 0.1 c) = Phi(0.01)
  std::printf("\n|alpha| / c (c = sqrt(2 sigma / (|h_p| sqrt N))), closed form / measured; %u draws per row\n", draws);
  std::printf("| sigma (px) | N | mean | p75 | p95 | RMS | P(|alpha| < 0.1 c) | per-draw median / max "
              "| |alpha| - alpha_cf | / c | per-draw median / max | |alpha| - alpha_2 | / c | rho_2 | fits at the "
              "range's end |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<std::string> physical;
  for (const Row &row : rows) {
    const double sigma = row.sigma_px / std::sqrt(sc.camera.px * sc.camera.py);
    const double c = hvs::teachingAlphaScale(amb, sigma, row.frames);
    const double rho = hvs::teachingNextOrderRatio(amb, sigma, row.frames);
    std::mt19937_64 rng(seed + 1000003ull * row.frames + static_cast<std::uint64_t>(1e4 * row.sigma_px) +
                        (row.explicit_mean ? 77ull : 0ull));
    std::vector<double> a, diff, excess, tilt, centre, t, r, t_cf, r_cf;
    unsigned int zero = 0, edge = 0;
    for (unsigned int m = 0; m < draws; ++m) {
      const Eigen::VectorXd w = hvs_teach::teachingError(rng, s_star.size(), sigma, row.frames, row.explicit_mean);
      const hvs_teach::Fit fit = hvs_teach::fitAlongNull(pts, cdMo, s_star + w, n, V, std::min(4.0 * c, kBasin));
      const double alpha = fit.alpha;
      edge += fit.at_edge ? 1u : 0u;
      vpColVector wv(static_cast<unsigned int>(w.size()));
      for (Eigen::Index i = 0; i < w.size(); ++i)
        wv[static_cast<unsigned int>(i)] = w[i];
      const double alpha_cf = std::sqrt(hvs::teachingAlphaSquared(amb, wv));
      a.push_back(std::fabs(alpha) / c);
      diff.push_back(std::fabs(std::fabs(alpha) - alpha_cf) / c);
      excess.push_back(std::fabs(std::fabs(alpha) - std::sqrt(hvs::teachingAlphaSquaredNextOrder(amb, wv))) / c);
      zero += std::fabs(alpha) < 0.1 * c ? 1u : 0u;
      tilt.push_back(vpMath::deg(std::fabs(alpha) * amb.tilt_per_alpha));
      centre.push_back(1e3 * std::fabs(alpha) * amb.translation_per_alpha);
      const std::array<double, 2> e = hvs_teach::poseError(hvs_teach::poseOf(fit.xi));
      t.push_back(e[0]);
      r.push_back(e[1]);
      const vpColVector xi_cf = hvs::teachingPose(amb, wv, alpha < 0.0 ? -1 : 1);
      const std::array<double, 2> e_cf = hvs_teach::poseError(vpExponentialMap::direct(xi_cf, 1.0));
      t_cf.push_back(e_cf[0]);
      r_cf.push_back(e_cf[1]);
    }
    const std::string label = std::to_string(row.frames) + (row.explicit_mean ? " (explicit mean)" : "");
    std::printf("| %g | %s | %.4f / %.4f | %.4f / %.4f | %.4f / %.4f | %.4f / %.4f | %.3f / %.3f | %.2g / %.2g | %.2g "
                "/ %.2g | %.2g | %u |\n",
                row.sigma_px, label.c_str(), hvs::teachingAlphaMean(), mean(a), hvs::teachingAlphaQuantile(0.75),
                hvs::percentile(a, 0.75), hvs::teachingAlphaQuantile(0.95), hvs::percentile(a, 0.95),
                hvs::teachingAlphaRms(), rms(a), z0, static_cast<double>(zero) / draws, hvs::percentile(diff, 0.5),
                *std::max_element(diff.begin(), diff.end()), hvs::percentile(excess, 0.5),
                *std::max_element(excess.begin(), excess.end()), rho, edge);
    char buf[512];
    const double c_tilt = vpMath::deg(c * amb.tilt_per_alpha), c_mm = 1e3 * c * amb.translation_per_alpha;
    const double q75 = hvs::teachingAlphaQuantile(0.75), q95 = hvs::teachingAlphaQuantile(0.95);
    const hvs::InformationBound crb =
        hvs::informationBound(hvs::targetPoints(sc), cdMo, hvs::cameraParameters(sc), row.sigma_px, row.frames);
    std::snprintf(buf, sizeof buf,
                  "| %g | %s | %.4g / %.4g | %.4g / %.4g (cf); %.4g / %.4g | %.4g / %.4g (cf); %.4g / %.4g | "
                  "%.4g / %.4g | %.4g / %.4g | %.4g / %.4g |",
                  row.sigma_px, label.c_str(), c_tilt, c_mm, q75 * c_tilt, q95 * c_tilt, hvs::percentile(tilt, 0.75),
                  hvs::percentile(tilt, 0.95), q75 * c_mm, q95 * c_mm, hvs::percentile(centre, 0.75),
                  hvs::percentile(centre, 0.95), hvs::percentile(t_cf, 0.95), hvs::percentile(t, 0.95),
                  hvs::percentile(r_cf, 0.95), hvs::percentile(r, 0.95), crb.t_mm, crb.r_deg);
    physical.emplace_back(buf);
  }
  std::printf("\nIn physical terms: c as tilt (deg) / camera centre (mm); |alpha| along n as tilt (deg) and camera "
              "centre (mm), p75 / p95, closed form (cf) and measured; p95 of the total error of the best-fitting pose "
              "(closed form on the fit's branch / measured); the Cramer-Rao bound of the 5 other directions "
              "(informationBound(), sqrt of the trace: RMS)\n");
  std::printf("| sigma (px) | N | c: tilt (deg) / centre (mm) | tilt p75 / p95 (deg) | centre p75 / p95 (mm) "
              "| total t p95 (mm) | total r p95 (deg) | Cramer-Rao (mm / deg) |\n"
              "|---|---|---|---|---|---|---|---|\n");
  for (const std::string &line : physical)
    std::printf("%s\n", line.c_str());
  return 0;
}
