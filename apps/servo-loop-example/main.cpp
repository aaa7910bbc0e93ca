// ViSP's tutorial-ibvs-4pts loop (four points, simulated free-flying camera) with vpServo replaced by hvs::Servo
// and one setLaw("Ki") line: the second-order law of Marey & Chaumette in a loop written for vpServo.
// Option: --iterations N (default 150, the tutorial's). Prints the final error and pose error.
#include <iostream>

#include <CLI/CLI.hpp>

#include <visp3/robot/vpSimulatorCamera.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/vs/vpServo.h>

#include <halleyvs/servo.h>

int main(int argc, char **argv)
{
  unsigned int iterations = 150;
  CLI::App app{"ViSP's tutorial-ibvs-4pts loop with hvs::Servo and law Ki"};
  app.add_option("--iterations", iterations, "number of iterations (0.04 s each)")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  try {
    vpHomogeneousMatrix cdMo(0, 0, 0.75, 0, 0, 0);
    vpHomogeneousMatrix cMo(0.15, -0.1, 1., vpMath::rad(10), vpMath::rad(-10), vpMath::rad(50));

    vpPoint point[4];
    point[0].setWorldCoordinates(-0.1, -0.1, 0);
    point[1].setWorldCoordinates(0.1, -0.1, 0);
    point[2].setWorldCoordinates(0.1, 0.1, 0);
    point[3].setWorldCoordinates(-0.1, 0.1, 0);

    hvs::Servo task;
    task.setServo(vpServo::EYEINHAND_CAMERA);
    task.setInteractionMatrixType(vpServo::CURRENT);
    task.setLambda(0.5);
    task.setLaw("Ki"); // lambda 0.5, lambda1 1, threshold 1e-4: the paper's gains

    vpFeaturePoint p[4], pd[4];
    for (unsigned int i = 0; i < 4; i++) {
      point[i].track(cdMo);
      vpFeatureBuilder::create(pd[i], point[i]);
      point[i].track(cMo);
      vpFeatureBuilder::create(p[i], point[i]);
      task.addFeature(p[i], pd[i]);
    }

    vpHomogeneousMatrix wMc, wMo;
    vpSimulatorCamera robot;
    robot.setSamplingTime(0.040);
    robot.getPosition(wMc);
    wMo = wMc * cMo;

    for (unsigned int iter = 0; iter < iterations; iter++) {
      robot.getPosition(wMc);
      cMo = wMc.inverse() * wMo;
      for (unsigned int i = 0; i < 4; i++) {
        point[i].track(cMo);
        vpFeatureBuilder::create(p[i], point[i]);
      }
      vpColVector v = task.computeControlLaw();
      robot.setVelocity(vpRobot::CAMERA_FRAME, v);
    }

    task.kill();

    robot.getPosition(wMc);
    cMo = wMc.inverse() * wMo;
    const vpHomogeneousMatrix cdMc = cdMo * cMo.inverse();
    std::cout << "law " << task.getLaw() << " after " << iterations
              << " iterations: last |e| = " << task.getError().frobeniusNorm() << ", rank " << task.getTaskRank()
              << ", translation error = " << cdMc.getTranslationVector().frobeniusNorm() * 1000 << " mm"
              << ", rotation error = " << vpMath::deg(vpThetaUVector(cdMc.getRotationMatrix()).getTheta()) << " deg"
              << std::endl;
  } catch (const vpException &e) {
    std::cerr << "hvs-servo-loop-example: " << e.getStringMessage() << std::endl;
    return 1;
  }
  return 0;
}
