#include <halleyvs/simulation/controllers.h>

#include <halleyvs/exception.h>
#include <halleyvs/excerpt.h>
#include <halleyvs/simulation/reach.h>
#include <halleyvs/simulation/simulation.h>
#include <halleyvs/simulation/task_view.h>

namespace hvs {

namespace {

// A law and the LawController over it, owned together.
class OwnedLawController final : public Controller
{
public:
  explicit OwnedLawController(std::unique_ptr<ControlLaw> law) : law_(std::move(law)), c_(*law_) {}
  LawResult step(const ServoState &state) override { return c_.step(state); }
  bool usesHessians() const override { return c_.usesHessians(); }
  std::string name() const override { return c_.name(); }

private:
  std::unique_ptr<ControlLaw> law_;
  LawController c_;
};

} // namespace

std::vector<std::string> controllerNames()
{
  std::vector<std::string> names = lawNames();
  names.emplace_back("Reach");
  names.emplace_back("PBVS");
  return names;
}

bool takesPartialFrames(const std::string &name)
{
  return name == "Reach" || name == "PBVS";
}

std::unique_ptr<Controller> makeController(const std::string &name, const Scenario &sc)
{
  if (name == "Reach" || name == "PBVS") {
    // Its own gains (reach.h): the scenario's lambda is the image-based laws'. The odometry error and the declared
    // dynamics are the robot's specification (task_view.h).
    ReachParams p = robotReachParams(sc, ReachParams{});
    if (name == "PBVS") { // no waypoint; the caps and gain before issue 29
      p.plan_waypoint = false;
      p.waypoint_fraction = 0.0;
      p.waypoint_depth = 0.0;
      p.lambda = 1.0;
      p.max_speed = 0.03;
      p.max_rot_deg = 2.0;
    }
    return std::make_unique<ReachController>(sc, p, name);
  }
  for (const std::string &n : lawNames())
    if (n == name) {
      if (!sc.occlusions.empty()) // a law needs every point in every frame (Reach and PBVS returned above)
        throw Exception(vpException::badValue, partialFramesRefusal(name, sc));
      return std::make_unique<OwnedLawController>(makeLaw(name, lawParams(sc)));
    }
  std::string valid;
  for (const std::string &n : controllerNames())
    valid += (valid.empty() ? "" : ", ") + n;
  throw Exception(vpException::badValue,
                  "hvs::makeController: unknown controller '" + excerpt(name) + "' (expected " + valid + ")");
}

} // namespace hvs
