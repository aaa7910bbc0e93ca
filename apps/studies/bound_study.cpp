// bound_study: the Cramer-Rao bound of information_bound.h at the paper's singular goal (and off the danger
// cylinder), for the noise levels and frame counts of docs/reach.md.
//   bound_study [sigma_px frames]...   (default: 0.1 1500, 0.25 1500, 0.5 1500, 0.1 1, 0.1 25)
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <halleyvs/information_bound.h>
#include <halleyvs/simulation/scenario.h>

int main(int argc, char **argv)
{
  std::vector<std::pair<double, unsigned int>> cases{{0.1, 1500}, {0.25, 1500}, {0.5, 1500}, {0.1, 1}, {0.1, 25}};
  if (argc > 1) {
    cases.clear();
    for (int i = 1; i + 1 < argc; i += 2)
      cases.emplace_back(std::atof(argv[i]), static_cast<unsigned int>(std::atoi(argv[i + 1])));
  }
  const hvs::Scenario sc;
  const vpHomogeneousMatrix off(-0.03, -0.03, 0.5, 0.0, 0.0, 0.0);
  std::printf("pose,sigma_px,frames,rank,smallest_kept_sv,t_mm,r_deg\n");
  for (const auto &c : cases) {
    const hvs::InformationBound g = hvs::informationBound(hvs::targetPoints(sc), sc.desired_pose.matrix(),
                                                          hvs::cameraParameters(sc), c.first, c.second);
    const hvs::InformationBound o =
        hvs::informationBound(hvs::targetPoints(sc), off, hvs::cameraParameters(sc), c.first, c.second);
    std::printf("goal,%g,%u,%u,%.3g,%.4g,%.4g\n", c.first, c.second, g.rank, g.smallest_kept, g.t_mm, g.r_deg);
    std::printf("off-cylinder,%g,%u,%u,%.3g,%.4g,%.4g\n", c.first, c.second, o.rank, o.smallest_kept, o.t_mm, o.r_deg);
  }
  return 0;
}
