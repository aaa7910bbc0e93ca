// hvs::ReachTask in a loop of the user's own, from the installed halleyvs::core: the paper's target, its singular goal
// and its initial pose, exact images of a vpSimulatorCamera. Exits non-zero unless the camera ends within 1e-3 mm and
// 1e-4 deg of the goal after going through every stage.
#include <cmath>
#include <iostream>
#include <vector>

#include <visp3/core/vpMath.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/robot/vpSimulatorCamera.h>

#include <halleyvs/reach_task.h>

int main()
{
  const std::vector<vpPoint> points = {vpPoint(0, 0, 0), vpPoint(0.06, 0, 0), vpPoint(0, 0.06, 0)};
  const vpHomogeneousMatrix cdMo(0, 0, 0.5, 0, 0, 0);
  const vpHomogeneousMatrix cMo0(0.0022, 0.001, 0.501, vpMath::rad(0.8), vpMath::rad(0.4), vpMath::rad(0.6));
  const vpCameraParameters cam(800, 800, 320, 240);

  hvs::ReachParams params;
  params.focal_sigma = 0.0; // the camera is the simulated one exactly (a lab's: keep the 1 % default and give fMc)
  hvs::ReachTask task(params);
  task.setTarget(points);
  task.setCameraParameters(cam);
  task.setImageNoise(0.01);
  task.setSamplingTime(0.04);
  task.setDesiredPose(cdMo);

  vpSimulatorCamera robot;
  robot.setSamplingTime(0.04);
  robot.setPosition(cMo0.inverse());
  for (int it = 0; it < 1500; ++it) {
    const vpHomogeneousMatrix cMo = robot.getPosition().inverse();
    std::vector<vpImagePoint> cogs(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      vpPoint p = points[i];
      p.track(cMo);
      vpMeterPixelConversion::convertPoint(cam, p.get_x(), p.get_y(), cogs[i]);
    }
    robot.setVelocity(vpRobot::CAMERA_FRAME, task.computeControlLaw(cogs));
  }
  const vpHomogeneousMatrix cdMc = cdMo * robot.getPosition();
  const double t_mm = 1e3 * cdMc.getTranslationVector().frobeniusNorm();
  const double r_deg = vpMath::deg(vpThetaUVector(cdMc.getRotationMatrix()).getTheta());
  std::cout << "ReachTask from halleyvs::core: " << hvs::toString(task.getStage()) << ", " << t_mm << " mm, " << r_deg
            << " deg from the goal" << std::endl;
  return task.getStage() == hvs::ReachStage::Reached && t_mm < 1e-3 && r_deg < 1e-4 ? 0 : 1;
}
