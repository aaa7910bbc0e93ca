#include <halleyvs/simulation/task_view.h>

namespace hvs {

TaskView::TaskView(const Scenario &sc) : measured_(sc.reach.odometry == OdometrySource::Measured)
{
  if (const std::optional<TaskCameraSpec> &c = sc.reach.camera) {
    recalibrate_ = true;
    a_ = {sc.camera.px / c->px, (sc.camera.u0 - c->u0) / c->px, sc.camera.py / c->py, (sc.camera.v0 - c->v0) / c->py};
  }
}

std::vector<std::array<double, 2>> TaskView::read(const std::vector<std::array<double, 2>> &xy) const
{
  if (!recalibrate_)
    return xy;
  std::vector<std::array<double, 2>> out(xy.size());
  for (std::size_t i = 0; i < xy.size(); ++i)
    out[i] = {a_[0] * xy[i][0] + a_[1], a_[2] * xy[i][1] + a_[3]};
  return out;
}

vpColVector TaskView::feed(ReachTask &task, const std::vector<std::array<double, 2>> &xy,
                           const vpHomogeneousMatrix *fMc)
{
  points_.resize(xy.size());
  for (std::size_t i = 0; i < xy.size(); ++i) {
    points_[i].set_x(recalibrate_ ? a_[0] * xy[i][0] + a_[1] : xy[i][0]);
    points_[i].set_y(recalibrate_ ? a_[2] * xy[i][1] + a_[3] : xy[i][1]);
  }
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

} // namespace hvs
