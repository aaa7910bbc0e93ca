// A user's own ViSP servo loop calling a halleyvs law: a simulated free-flying camera, three points,
// vpFeaturePoints for the current and desired images, and hvs::makeLaw("Ki") in place of vpServo.
// Starts from the paper's initial pose, near its singular desired pose.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/robot/vpSimulatorCamera.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeaturePoint.h>

#include <halleyvs/halleyvs.h>

namespace {

// Projects the object points seen from cMo into feature points (x, y and the depth Z).
std::vector<vpFeaturePoint> project(std::vector<vpPoint> &points, const vpHomogeneousMatrix &cMo)
{
  std::vector<vpFeaturePoint> features(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    points[i].track(cMo);
    vpFeatureBuilder::create(features[i], points[i]);
  }
  return features;
}

} // namespace

int main(int argc, char **argv)
{
  int iterations = 1500;
  std::string law_name = "Ki";
  CLI::App app{"Servo loop with a halleyvs control law on ViSP's simulated camera"};
  app.add_option("--iterations", iterations, "number of iterations (0.04 s each)")->check(CLI::PositiveNumber);
  app.add_option("--law", law_name, "control law: D, C, M, G, N, K, Ks or Ki");
  CLI11_PARSE(app, argc, argv);

  try {
    // The paper's target: a right isosceles triangle of side 0.06 m.
    std::vector<vpPoint> points = {vpPoint(0, 0, 0), vpPoint(0.06, 0, 0), vpPoint(0, 0.06, 0)};
    // Desired pose: parallel at 0.5 m, point 1 on the optical axis (singular). Initial pose: the paper's.
    const vpHomogeneousMatrix cdMo(vpTranslationVector(0, 0, 0.5), vpThetaUVector(0, 0, 0));
    const vpHomogeneousMatrix cMo0(vpTranslationVector(0.0022, 0.001, 0.501),
                                   vpThetaUVector(vpMath::rad(0.8), vpMath::rad(0.4), vpMath::rad(0.6)));

    vpSimulatorCamera robot;
    robot.setSamplingTime(0.04);
    const vpHomogeneousMatrix wMo = robot.getPosition() * cMo0;

    // Desired features, their interaction matrix and Hessians: computed once.
    const hvs::PointFeatures desired = hvs::stackPointFeatures(project(points, cdMo));

    hvs::LawParams params; // the paper's gains: lambda = 0.5, lambda1 = 1, threshold 1e-4
    const std::unique_ptr<hvs::ControlLaw> law = hvs::makeLaw(law_name, params);

    hvs::ServoState state;
    state.s_star = desired.s;
    state.L_star = desired.L;
    state.H_star = desired.H;
    double error = 0;
    for (int it = 0; it < iterations; ++it) {
      const vpHomogeneousMatrix cMo = robot.getPosition().inverse() * wMo;
      const hvs::PointFeatures current = hvs::stackPointFeatures(project(points, cMo));
      state.s = current.s;
      state.L = current.L;
      state.H = current.H;

      const hvs::LawResult result = law->compute(state);
      robot.setVelocity(vpRobot::CAMERA_FRAME, result.v);

      error = (state.s - state.s_star).frobeniusNorm();
      if (it % (iterations / 10 > 0 ? iterations / 10 : 1) == 0)
        std::cout << "iteration " << it << "  |e| = " << error << "  rank = " << result.rank << std::endl;
    }
    const vpHomogeneousMatrix cMo = robot.getPosition().inverse() * wMo;
    const vpHomogeneousMatrix cdMc = cdMo * cMo.inverse();
    std::cout << "law " << law->name() << " after " << iterations << " iterations: |e| = " << error
              << ", translation error = " << cdMc.getTranslationVector().frobeniusNorm() * 1000 << " mm"
              << ", rotation error = " << vpMath::deg(vpThetaUVector(cdMc.getRotationMatrix()).getTheta()) << " deg"
              << std::endl;
  } catch (const vpException &e) {
    std::cerr << "hvs-servo-loop-example: " << e.getStringMessage() << std::endl;
    return 1;
  }
  return 0;
}
