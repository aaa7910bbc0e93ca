// Tutorial (docs/tutorial-reach-loop.md): the paper's singular goal in your ViSP loop: a robot (vpSimulatorCamera, or
// with --robot viper850 ViSP's Viper850 in real time), frames, hvs::DotTracker, hvs::ReachTask given the measured pose
// fMc, its stage in one switch. On your lab replace FrameSource and Robot: the loop stays. Exit 0 if reached.
#include <cmath>
#include <iostream>
#include <memory>
#include <visp3/core/vpRxyzVector.h>
#include <visp3/core/vpTime.h>
#include <visp3/robot/vpImageSimulator.h>
#include <visp3/robot/vpSimulatorCamera.h>
#include <visp3/robot/vpSimulatorViper850.h>
#include <halleyvs/dot_tracker.h>
#include <halleyvs/reach_task.h>

namespace {
const std::vector<vpPoint> kPoints = // the paper's target: a right isosceles triangle of 6 cm sides, dots of 4 mm
    {vpPoint(0, 0, 0), vpPoint(0.06, 0, 0), vpPoint(0, 0.06, 0)};
const double kDotRadius = 0.004, kDt = 0.04;       // m; s (25 Hz)
const vpCameraParameters kCam(800, 800, 320, 240); // px, py, u0, v0 of a 640 x 480 image
// The source of frames. Here vpImageSimulator renders the target (white dots on black, 10 cm square, 500 texels a side,
// texel c at c / 499 of the side as ViSP maps it) from the simulated camera's true pose; a grabber ignores that pose.
struct FrameSource {
  FrameSource()
  {
    const double side = 0.10, origin = -0.02;
    vpImage<unsigned char> T(500, 500, 0);
    for (unsigned int r = 0; r < 500; ++r)
      for (unsigned int c = 0; c < 500; ++c)
        for (const vpPoint &p : kPoints)
          if (std::hypot(origin + c * side / 499 - p.get_oX(), origin + r * side / 499 - p.get_oY()) <= kDotRadius)
            T[r][c] = 255;
    sim_.setInterpolationType(vpImageSimulator::BILINEAR_INTERPOLATION);
    sim_.init(T, {vpPoint(origin, origin, 0), vpPoint(origin + side, origin, 0),
                  vpPoint(origin + side, origin + side, 0), vpPoint(origin, origin + side, 0)});
  }
  vpImage<unsigned char> grab(const vpHomogeneousMatrix &cMo)
  {
    vpImage<unsigned char> I(480, 640, 0);
    sim_.setCameraPosition(cMo);
    sim_.getImage(I, kCam);
    return I;
  }
  vpImageSimulator sim_;
};

// The robot: a camera twist in, the camera's pose fMc in its base frame out. cMo(): the simulation's truth, not an
// arm's.
struct Robot {
  Robot(const vpHomogeneousMatrix &cMo0, bool viper850)
  {
    camera_.setSamplingTime(kDt);
    camera_.setPosition(cMo0.inverse()); // the free camera: the object at its world's origin
    if (!viper850)
      return;
    arm_ = std::make_unique<vpSimulatorViper850>(false);
    arm_->setSamplingTime(kDt);
    arm_->init(vpViper850::TOOL_PTGREY_FLEA2_CAMERA, vpCameraParameters::perspectiveProjWithoutDistortion);
    arm_->setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
    // The target 0.6 m in front of the base at the shoulder's height, the camera above it looking down.
    arm_->set_fMo(vpHomogeneousMatrix(vpTranslationVector(0.6, 0, 0), vpRotationMatrix(vpRxyzVector(M_PI, 0, 0))));
    if (!arm_->initialiseCameraRelativeToObject(cMo0))
      throw vpException(vpException::fatalError, "the Viper850 cannot reach the initial pose");
  }
  vpHomogeneousMatrix fMc()
  {
    if (!arm_)
      return camera_.getPosition();
    vpColVector q;
    vpHomogeneousMatrix fMc;
    arm_->getPosition(vpRobot::ARTICULAR_FRAME, q); // the joints' encoders
    arm_->get_fMc(q, fMc);                          // the forward kinematics fMe times the hand-eye eMc
    return fMc;
  }
  vpHomogeneousMatrix cMo() { return arm_ ? arm_->get_cMo() : camera_.getPosition().inverse(); }
  void setVelocity(const vpColVector &v)
  {
    if (!arm_)
      return camera_.setVelocity(vpRobot::CAMERA_FRAME, v);
    arm_->setVelocity(vpRobot::CAMERA_FRAME, v);
    vpTime::wait(t_, 1000.0 * kDt); // the arm's thread moves in real time: one command a period
    t_ = vpTime::measureTimeMs();
  }
  vpSimulatorCamera camera_;
  std::unique_ptr<vpSimulatorViper850> arm_;
  double t_ = 0.0;
};
} // namespace

int main(int argc, char **argv)
{
  const bool arm = argc == 3 && std::string(argv[1]) == "--robot" && std::string(argv[2]) == "viper850";
  if (argc != 1 && !arm) {
    std::cerr << "usage: " << argv[0] << " [--robot viper850]" << std::endl;
    return 2;
  }
  try {
    const vpHomogeneousMatrix cdMo(0, 0, 0.5, 0, 0, 0); // the goal: point 1 on the optical axis, the target at 0.5 m
    const vpHomogeneousMatrix cMo0(0.0022, 0.001, 0.501, vpMath::rad(0.8), vpMath::rad(0.4), vpMath::rad(0.6));
    Robot robot(cMo0, arm);
    FrameSource camera;
    hvs::ReachParams told; // what you know of your arm (reach_task.h's table): ViSP's simulated robots read their pose
    told.encoder_error = 0.0005; // from their own model; an arm nobody calibrated keeps the default, 0.005
    hvs::ReachTask task(told);   // configured once, then one computeControlLaw() per frame
    task.setTarget(kPoints, std::vector<double>(kPoints.size(), kDotRadius)); // the dots as discs
    task.setCameraParameters(kCam);
    task.setImageSize(640, 480);
    task.setImageNoise(0.1); // px: the std of a tracked centroid
    task.setSamplingTime(kDt);
    task.setDesiredPose(cdMo);
    std::vector<vpImagePoint> seeds; // a pixel inside each dot of the first frame (a user clicks them: getClick())
    for (vpPoint p : kPoints) {
      p.track(cMo0);
      seeds.emplace_back(kCam.get_v0() + kCam.get_py() * p.get_y(), kCam.get_u0() + kCam.get_px() * p.get_x());
    }
    hvs::DotTracker tracker;
    tracker.initTracking(camera.grab(robot.cMo()), seeds);
    hvs::ReachStage stage = task.getStage();
    for (bool done = false; !done && task.getFrames() < 5000;) {
      const vpHomogeneousMatrix fMc = robot.fMc(); // the pose at the frame's exposure
      const std::vector<vpImagePoint> cogs = tracker.track(camera.grab(robot.cMo())); // throws if a dot stays lost
      const vpColVector v = task.computeControlLaw(cogs, tracker.getVisible(), fMc);
      if (task.getStage() != stage)
        std::cout << "frame " << task.getFrames() - 1 << ": " << hvs::toString(stage = task.getStage()) << "\n";
      switch (stage) {
      case hvs::ReachStage::Rest:       // frames at rest: the pose filter starts from their mean
      case hvs::ReachStage::ToWaypoint: // to where the image sees every direction
      case hvs::ReachStage::Dwell:      // there until the goal is predicted within the tolerance
      case hvs::ReachStage::ToGoal:     // to the goal, holding it until the rule of Reached holds
        robot.setVelocity(v);
        break;
      case hvs::ReachStage::Reached:     // the goal reached, by the task's own estimate and covariance
      case hvs::ReachStage::Taught:      // (teachDesiredPose() only) the goal learnt, the camera back at it
      case hvs::ReachStage::Arrived:     // at its best estimate, not confirmable: getAchievedBound() is its promise
      case hvs::ReachStage::DwellLimit:  // (teachDesiredPose() only) the waypoint could not teach enough
      case hvs::ReachStage::Unconfirmed: // at the goal as estimated, but the motion model disagreed with the image
        robot.setVelocity(vpColVector(6, 0.0));
        done = true;
        break;
      }
    }
    const vpHomogeneousMatrix cdMc = cdMo * robot.cMo().inverse(); // the truth, which only a simulation has
    const double t_mm = 1e3 * cdMc.getTranslationVector().frobeniusNorm();
    const double r_deg = vpMath::deg(vpThetaUVector(cdMc.getRotationMatrix()).getTheta());
    std::cout << hvs::toString(stage) << ": translation error " << t_mm << " mm, rotation " << r_deg << " deg\n";
    return stage == hvs::ReachStage::Reached && t_mm <= 1.0 && r_deg <= 0.1 ? 0 : 1;
  } catch (const vpException &e) { // hvs::Exception is one: a lost dot, a broken contract
    std::cerr << argv[0] << ": " << e.getStringMessage() << std::endl;
    return 1;
  }
}
