// TrajectoryMetrics (trajectory_metrics.h) against closed forms: a square detour of known length and excursion, a
// constant rotation, and the time from which the tolerances hold; and against the rows of a real run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <visp3/core/vpMath.h>

#include <halleyvs/exception.h>
#include <halleyvs/simulation/reach.h>
#include <halleyvs/simulation/simulation.h>
#include <halleyvs/simulation/trajectory_metrics.h>

namespace {

// cMo of a camera with optical centre c (target frame) and rotation cRo = R.
vpHomogeneousMatrix poseAt(double cx, double cy, double cz, const vpRotationMatrix &R = vpRotationMatrix())
{
  const vpColVector t = -1.0 * (vpMatrix(R) * vpColVector(std::vector<double>{cx, cy, cz}));
  return vpHomogeneousMatrix(vpTranslationVector(t[0], t[1], t[2]), R);
}

hvs::IterationRow row(unsigned int it, const vpHomogeneousMatrix &cMo, double t_mm, double r_deg, double e_px)
{
  hvs::IterationRow r;
  r.iter = it;
  r.cMo = cMo;
  r.t_err_mm = t_mm;
  r.r_err_deg = r_deg;
  r.e_px = e_px;
  return r;
}

} // namespace

// The optical centre goes from (0.1, 0, -0.5) up 0.05 m, across 0.1 m to x = 0, down to the goal (0, 0, -0.5):
// path 0.2 m, straight 0.1 m, excursion 0.05 m; the tolerances hold from row 4 (the last row) on: row 2 is within
// them, row 3 is not.
TEST(TrajectoryMetrics, SquareDetourClosedForm)
{
  const vpHomogeneousMatrix cdMo = poseAt(0.0, 0.0, -0.5);
  hvs::TrajectoryMetrics m(cdMo, 0.04);
  m.push(row(0, poseAt(0.1, 0.0, -0.5), 100.0, 0.0, 4.0));
  m.push(row(1, poseAt(0.1, 0.05, -0.5), 110.0, 0.0, 8.0));
  m.push(row(2, poseAt(0.0, 0.05, -0.5), 0.5, 0.0, 2.0)); // within, but row 3 is not
  m.push(row(3, poseAt(0.0, 0.0, -0.5), 0.9, 0.2, 1.0));  // rotation out of tolerance
  m.push(row(4, poseAt(0.0, 0.0, -0.5), 0.0, 0.0, 0.0));
  const hvs::Trajectory t = m.result();
  EXPECT_NEAR(t.path_mm, 50.0 + 100.0 + 50.0, 1e-9); // up, across, down, then at rest
  EXPECT_NEAR(t.straight_mm, 100.0, 1e-9);
  EXPECT_NEAR(t.excursion_mm, 50.0, 1e-9);
  EXPECT_DOUBLE_EQ(t.time_to_goal_s, 4 * 0.04);
  EXPECT_DOUBLE_EQ(t.peak_e_px, 8.0);
  EXPECT_DOUBLE_EQ(t.mean_e_px, 3.0);
  EXPECT_EQ(t.rows, 5u);
}

// A turn of 1 deg per row about a fixed axis, the centre at rest: rotation_deg is the sum, the path 0.
TEST(TrajectoryMetrics, RotationSumsTheAngles)
{
  hvs::TrajectoryMetrics m(poseAt(0.0, 0.0, -0.5), 0.04);
  for (unsigned int k = 0; k < 10; ++k)
    m.push(row(k, poseAt(0.0, 0.0, -0.5, vpRotationMatrix(vpThetaUVector(0.0, vpMath::rad(k), 0.0))), 5.0, 5.0, 1.0));
  const hvs::Trajectory t = m.result();
  EXPECT_NEAR(t.rotation_deg, 9.0, 1e-9);
  EXPECT_NEAR(t.path_mm, 0.0, 1e-9);
  EXPECT_LT(t.time_to_goal_s, 0.0); // never within the tolerances
}

// On a real run (Reach, noise-free, perfect odometry, which converges through its waypoint): the straight distance
// is the first row's t_err; the largest excursion is the waypoint's distance from the straight path, within the 0.5 mm
// at which Reach counts the waypoint reached; the path is at least the way there and back; the time to the goal is
// that of the first row of the final stretch within the tolerances.
TEST(TrajectoryMetrics, OnARunOfReach)
{
  hvs::Scenario sc;
  sc.noise.sigma_px = 0.0;
  hvs::ReachController reach(sc);
  hvs::TrajectoryMetrics m(sc.desired_pose.matrix(), sc.servo.sampling_time);
  double t0 = -1.0;
  long long first = -1;
  const hvs::RunSummary s = hvs::runServo(sc, reach, {}, [&](const hvs::IterationRow &r) {
    if (t0 < 0.0)
      t0 = r.t_err_mm;
    first = r.t_err_mm <= 1.0 && r.r_err_deg <= 0.1 ? (first < 0 ? r.iter : first) : -1;
    m.push(r);
  });
  ASSERT_EQ(s.status, hvs::RunStatus::Converged) << s.reason;
  const hvs::Trajectory t = m.result();
  const auto centre = [](const vpHomogeneousMatrix &M) {
    return -1.0 * (M.getRotationMatrix().t() * vpColVector(M.getTranslationVector()));
  };
  const vpColVector a = centre(sc.initial_pose.matrix()), b = centre(sc.desired_pose.matrix());
  const vpColVector w = centre(reach.waypoint());
  const vpColVector ab = b - a;
  const double u = std::clamp(vpColVector::dotProd(w - a, ab) / ab.sumSquare(), 0.0, 1.0); // nearest on the segment
  const double away_mm = 1e3 * (w - (a + u * ab)).frobeniusNorm();
  EXPECT_NEAR(t.straight_mm, t0, 1e-9);
  EXPECT_NEAR(t.excursion_mm, away_mm, 0.5);
  EXPECT_GE(t.path_mm, 1e3 * ((w - a).frobeniusNorm() + (b - w).frobeniusNorm()) - 1.0);
  EXPECT_DOUBLE_EQ(t.time_to_goal_s, sc.servo.sampling_time * static_cast<double>(first));
  EXPECT_GT(t.time_to_goal_s, 0.0);
  EXPECT_EQ(t.rows, s.iterations);
}

TEST(TrajectoryMetrics, BadArgumentsAreNamed)
{
  try {
    hvs::TrajectoryMetrics m(vpHomogeneousMatrix(), 0.0);
    FAIL() << "no exception";
  } catch (const hvs::Exception &e) {
    EXPECT_NE(std::string(e.what()).find("got 0"), std::string::npos) << e.what();
  }
}
