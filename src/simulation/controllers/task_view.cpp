#include <halleyvs/simulation/task_view.h>

namespace hvs {

TaskView::TaskView(const Scenario &sc) : measured_(sc.reach.odometry == OdometrySource::Measured)
{
  if (const std::optional<TaskCameraSpec> &c = sc.reach.camera) {
    recalibrate_ = true;
    a_ = {sc.camera.px / c->px, (sc.camera.u0 - c->u0) / c->px, sc.camera.py / c->py, (sc.camera.v0 - c->v0) / c->py};
  }
}

std::array<double, 2> TaskView::read(const std::array<double, 2> &xy) const
{
  return recalibrate_ ? std::array<double, 2>{a_[0] * xy[0] + a_[1], a_[2] * xy[1] + a_[3]} : xy;
}

std::vector<std::array<double, 2>> TaskView::read(const std::vector<std::array<double, 2>> &xy) const
{
  std::vector<std::array<double, 2>> out(xy.size());
  for (std::size_t i = 0; i < xy.size(); ++i)
    out[i] = read(xy[i]);
  return out;
}

vpColVector TaskView::feed(ReachTask &task, const std::vector<std::array<double, 2>> &xy,
                           const vpHomogeneousMatrix *fMc, const std::vector<bool> *visible)
{
  points_.resize(xy.size());
  for (std::size_t i = 0; i < xy.size(); ++i) {
    const std::array<double, 2> q = read(xy[i]);
    points_[i].set_x(q[0]);
    points_[i].set_y(q[1]);
  }
  if (visible != nullptr)
    return fMc ? task.computeControlLaw(points_, *visible, *fMc) : task.computeControlLaw(points_, *visible);
  return fMc ? task.computeControlLaw(points_, *fMc) : task.computeControlLaw(points_);
}

ReachParams robotReachParams(const Scenario &sc, ReachParams p)
{
  p.odometry_error =
      sc.reach.odometry == OdometrySource::Measured ? sc.robot.odometry.kinematic_error : sc.robot.odometry.scale_error;
  if (sc.reach.odometry == OdometrySource::Declared) {
    p.latency_frames = sc.robot.latency_frames;
    p.time_constant = sc.robot.time_constant_s;
  }
  return p;
}

ReachParams toldParams(const Scenario &sc, ReachParams p)
{
  p.focal_sigma = sc.reach.focal_sigma;
  p.time_offset_sigma = sc.reach.time_offset_sigma;
  if (sc.reach.odometry == OdometrySource::Measured)
    p.encoder_error = p.odometry_error; // the simulation's convention: odometry_error is the error of the motion used
  return p;
}

} // namespace hvs
