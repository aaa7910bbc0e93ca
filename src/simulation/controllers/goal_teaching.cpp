#include <halleyvs/simulation/goal_teaching.h>

#include <array>
#include <memory>
#include <vector>

#include <visp3/core/vpMath.h>

#include <halleyvs/exception.h>
#include <halleyvs/simulation/robot.h>
#include <halleyvs/simulation/sensor.h>
#include <halleyvs/simulation/target.h>
#include <halleyvs/simulation/task_view.h>

namespace hvs {

vpHomogeneousMatrix roughGuess(const vpHomogeneousMatrix &cdMo)
{
  return vpHomogeneousMatrix(0.01, -0.01, 0.01, vpMath::rad(3), vpMath::rad(-2), vpMath::rad(1)) * cdMo;
}

namespace {

// The noise the filter is told (px): the scenario's, floored at 0.01 px (the filter needs a noise > 0).
double filterNoisePx(const Scenario &sc)
{
  return std::max(sc.noise.sigma_px, 0.01);
}

} // namespace

void configureTask(ReachTask &task, const Scenario &sc)
{
  if (sc.measurement == MeasurementMode::Image) // dots: the filter measures the centroids of their discs' images
    task.setTarget(targetPoints(sc), std::vector<double>(targetPoints(sc).size(), sc.image.dot_radius));
  else
    task.setTarget(targetPoints(sc));
  task.setCameraParameters(taskCameraParameters(sc)); // as the task is told them (reach.camera)
  task.setImageSize(sc.camera.width, sc.camera.height);
  task.setImageNoise(filterNoisePx(sc));
  task.setSamplingTime(sc.servo.sampling_time);
  vpColVector v_max(6);
  for (unsigned int i = 0; i < 3; ++i) {
    v_max[i] = sc.saturation.max_translation;
    v_max[i + 3] = vpMath::rad(sc.saturation.max_rotation_deg);
  }
  task.setVelocityLimits(v_max);
}

GoalTeaching teachGoal(const Scenario &scenario, const ReachParams &params)
{
  if (scenario.target != TargetKind::Points || scenario.reach.goal == GoalSource::Model)
    throw Exception(vpException::badValue, "hvs::teachGoal: needs a point target and reach.goal image or taught");
  Scenario sc = scenario;
  sc.initial_pose = sc.desired_pose; // the camera is shown the goal
  sc.occlusions.clear();             // before the run: the occlusions count the run's iterations
  const vpHomogeneousMatrix cdMo = sc.desired_pose.matrix();
  const std::unique_ptr<Target> target = makeTarget(sc);
  const std::unique_ptr<Sensor> sensor = makeSensor(sc, *target, kTeachingStream);
  (void)sensor->teach(cdMo);   // the sensor's protocol: s* first (its own, unused here)
  SimulatedRobot robot(sc, 0); // the robot of a run on stream 0 (hvs-servo's, hvs-fig2's): its odometry error
  const std::vector<vpPoint> points = targetPoints(sc);
  const vpCameraParameters cam = taskCameraParameters(sc); // the goal is the task's, in its own calibration

  GoalTeaching out;
  out.source = sc.reach.goal;
  Measurement m;
  if (sc.reach.goal == GoalSource::Image) {
    std::vector<std::vector<std::array<double, 2>>> frames;
    for (unsigned int k = 0; k < sc.reach.teach_frames; ++k) {
      if (const auto stop = sensor->measure(robot.cMo(), m))
        throw Exception(vpException::badValue, "hvs::teachGoal: no frame at the desired pose: " + stop->reason);
      frames.push_back(TaskView(sc).read(m.xy));
    }
    out.goal =
        goalFromImage(points, frames, filterNoisePx(sc) / std::sqrt(cam.get_px() * cam.get_py()), roughGuess(cdMo));
    out.done = true;
    out.stage = "image";
    out.iterations = sc.reach.teach_frames;
  } else {
    ReachParams p = params;
    if (!p.plan_waypoint && p.waypoint_fraction == 0.0 && p.waypoint_depth == 0.0) { // PBVS: the teaching needs
      p.plan_waypoint = ReachParams{}.plan_waypoint;                                 // Reach's waypoint
      p.waypoint_fraction = ReachParams{}.waypoint_fraction;
      p.waypoint_depth = ReachParams{}.waypoint_depth;
    }
    p.teach_frames = std::max(sc.reach.teach_frames, p.rest_frames);
    ReachTask task(p);
    configureTask(task, sc);
    task.teachDesiredPose(roughGuess(cdMo));
    TaskView view(sc);
    for (unsigned int it = 0; it < sc.reach.teach_iterations; ++it) {
      if (const auto stop = sensor->measure(robot.cMo(), m)) {
        out.stage = "stopped: " + stop->reason;
        break;
      }
      const vpColVector v = view.feed(task, m.xy, view.measured() ? &robot.measuredPose() : nullptr);
      out.iterations = it + 1;
      if (task.getStage() == ReachStage::Taught || task.getStage() == ReachStage::DwellLimit ||
          task.getStage() == ReachStage::Unconfirmed)
        break;
      robot.apply(robot.saturate(v).v);
    }
    if (out.stage.empty())
      out.stage = toString(task.getStage());
    out.done = task.getStage() == ReachStage::Taught;
    if (out.done)
      out.goal = task.getTaughtGoal();
  }
  if (out.done) {
    target->poseErrors(cdMo, out.goal.cdMo, out.t_err_mm, out.r_err_deg);
    out.sigma = poseSigma(out.goal.covariance);
  }
  return out;
}

} // namespace hvs
