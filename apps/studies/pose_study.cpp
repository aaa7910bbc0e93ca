// Closed-loop study of the pose estimators on the paper's scenario (not a ctest; prints tables).
//   pose_study [--seeds N] [--steps N] [--profile geodesic|lawc] [--sigmas 0,0.1,0.5] [--init-frames N]
//              [--qt M] [--qr RAD] [--qrel F] [--iterations N] [--init-samples N] [--exec-noise]
//              [--methods filter,naive-ap3p,pred+1vvs,pred+vvs-conv] [--vvs-damping A] [--trace]
// Depth errors |Z_est - Z_true| pooled over the 3 points, all steps and all seeds, in mm.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "pose_harness.h"

namespace {

std::vector<std::string> split(const std::string &s)
{
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    out.push_back(item);
  return out;
}

} // namespace

int main(int argc, char **argv)
{
  using namespace hvs_pose;
  unsigned int seeds = 10;
  RunConfig cfg;
  std::vector<double> sigmas = {0.0, 0.1, 0.5};
  std::vector<Method> methods = {Method::Filter, Method::Naive, Method::Vvs1, Method::VvsConv};
  bool exec_noise = false;
  bool trace = false; // per-step filter errors of the first seed, every 50 steps
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "pose_study: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--seeds")
      seeds = static_cast<unsigned int>(std::stoul(next()));
    else if (a == "--steps")
      cfg.steps = static_cast<unsigned int>(std::stoul(next()));
    else if (a == "--profile")
      cfg.profile = next() == "lawc" ? Profile::LawC : Profile::Geodesic;
    else if (a == "--sigmas") {
      sigmas.clear();
      for (const std::string &s : split(next()))
        sigmas.push_back(std::stod(s));
    } else if (a == "--init-frames")
      cfg.init_frames = static_cast<unsigned int>(std::stoul(next()));
    else if (a == "--qt")
      cfg.params.process_noise_t = std::stod(next());
    else if (a == "--qr")
      cfg.params.process_noise_r = std::stod(next());
    else if (a == "--qrel")
      cfg.params.process_noise_rel = std::stod(next());
    else if (a == "--iterations")
      cfg.params.iterations = static_cast<unsigned int>(std::stoul(next()));
    else if (a == "--init-samples")
      cfg.params.init_samples = static_cast<unsigned int>(std::stoul(next()));
    else if (a == "--vvs-damping")
      cfg.vvs_damping = std::stod(next());
    else if (a == "--window")
      cfg.window = static_cast<unsigned int>(std::stoul(next()));
    else if (a == "--trace")
      trace = true;
    else if (a == "--exec-noise")
      exec_noise = true;
    else if (a == "--methods") {
      methods.clear();
      for (const std::string &m : split(next()))
        for (Method c : {Method::Filter, Method::Naive, Method::Vvs1, Method::VvsConv, Method::Window})
          if (m == methodName(c))
            methods.push_back(c);
    } else {
      std::fprintf(stderr, "pose_study: unknown option %s (see the comment at the top of pose_study.cpp)\n", a.c_str());
      return 2;
    }
  }
  if (exec_noise) {
    cfg.exec_noise_t = cfg.params.process_noise_t;
    cfg.exec_noise_r = cfg.params.process_noise_r;
  }
  std::printf("profile %s, %u steps, %u seeds, init frames %u, qt %g m, qr %g rad, qrel %g, iterations %u, "
              "init samples %u, exec noise %s\n",
              cfg.profile == Profile::Geodesic ? "geodesic" : "lawC", cfg.steps, seeds, cfg.init_frames,
              cfg.params.process_noise_t, cfg.params.process_noise_r, cfg.params.process_noise_rel,
              cfg.params.iterations, cfg.params.init_samples, exec_noise ? "yes" : "no");
  std::printf("%-6s %-14s | depth err mm: %8s %8s %8s | first200 p95 last200 p95 | t mm p95 | r deg p95 | "
              "init mm | NEES mean\n",
              "sigma", "method", "median", "p95", "max");
  for (double sigma : sigmas) {
    for (Method m : methods) {
      std::vector<double> all, first, last, t, r, nees, init;
      for (unsigned int s = 0; s < seeds; ++s) {
        RunConfig c = cfg;
        c.sigma_px = sigma;
        c.seed = 1000 + s;
        const RunResult res = run(m, c);
        if (trace && s == 0)
          for (std::size_t k = 0; k < res.t_err.size(); k += 50)
            std::printf("  step %4zu depth err mm %.4f %.4f %.4f  t mm %.4f  r deg %.4f  NEES %.2f\n", k + 1,
                        1e3 * res.depth_err[3 * k], 1e3 * res.depth_err[3 * k + 1], 1e3 * res.depth_err[3 * k + 2],
                        1e3 * res.t_err[k], vpMath::deg(res.r_err[k]), res.nees.empty() ? 0.0 : res.nees[k]);
        all.insert(all.end(), res.depth_err.begin(), res.depth_err.end());
        const std::size_t n = res.depth_err.size(), w = std::min<std::size_t>(600, n);
        first.insert(first.end(), res.depth_err.begin(), res.depth_err.begin() + static_cast<long>(w));
        last.insert(last.end(), res.depth_err.end() - static_cast<long>(w), res.depth_err.end());
        t.insert(t.end(), res.t_err.begin(), res.t_err.end());
        r.insert(r.end(), res.r_err.begin(), res.r_err.end());
        nees.insert(nees.end(), res.nees.begin(), res.nees.end());
        init.push_back(res.init_depth_err);
      }
      double nees_mean = 0.0;
      for (double x : nees)
        nees_mean += x / static_cast<double>(std::max<std::size_t>(1, nees.size()));
      std::printf("%-6.2f %-14s | %22.4f %8.4f %8.4f | %11.4f %11.4f | %8.4f | %9.4f | %7.4f | %s\n", sigma,
                  methodName(m), 1e3 * quantile(all, 0.5), 1e3 * quantile(all, 0.95), 1e3 * quantile(all, 1.0),
                  1e3 * quantile(first, 0.95), 1e3 * quantile(last, 0.95), 1e3 * quantile(t, 0.95),
                  vpMath::deg(quantile(r, 0.95)), 1e3 * quantile(init, 0.5),
                  nees.empty() ? "-" : std::to_string(nees_mean).c_str());
    }
  }
  return 0;
}
