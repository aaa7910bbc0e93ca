// The lab simulator (docs/lab-simulator.md): the paper's singular goal reached in a ViSP loop with a lab's
// imperfections as options; the loop to copy is apps/tutorials/reach-loop. As ViSP's tutorials are written: the
// camera's frames rendered by vpImageSimulator (three white dots on black, the paper's target; with --card-margin M
// the black is a card that ends M mm beyond the dots' edges, as a printed card does, in front of a bright room of
// gray level 200; with --noise S, Gaussian camera noise of std S gray levels on every pixel, rounded and clamped to
// 0..255, seeded by --seed), the dots tracked by
// hvs::DotTracker (vpDot2 with prediction, held gray levels and the target's rigidity), hvs::ReachTask (linked from
// halleyvs::core alone), and a vpRobot:
//   --robot camera    vpSimulatorCamera (default): a free-flying camera that executes the twist exactly;
//   --robot viper850  vpSimulatorViper850(false), headless: the model of a real 6-dof arm, with its joints and their
//                     limits, driven through the same setVelocity(vpRobot::CAMERA_FRAME, v) as the real one; its
//                     thread integrates the joints in real time, so the loop is paced by vpTime::wait.
// What the task's filter predicts the motion with (--odometry): measured, the robot's own pose read at each frame's
// exposure and given to computeControlLaw(cogs, fMc) (the arm: its joints' getPosition(ARTICULAR_FRAME), the forward
// kinematics get_fMe() and the hand-eye get_eMc(); the free camera: its getPosition()), whatever the robot's latency
// and lag; commanded, the task's own twists (the ideal robot); or declared, the task's own twists through the robot's
// dynamics as the task is told them (ReachParams::latency_frames = --latency, time_constant = --lag). Default:
// measured, on both robots: from the measured motion the task learns the camera's focal scale and the encoders' time
// offset (ReachParams::focal_sigma, time_offset_sigma, at their defaults); commanded or declared it cannot, is told the
// focal length within focal_sigma's 1 %, says at once that it cannot confirm the tolerance, goes to its estimate of
// the goal and ends there `arrived` with the bound it promises, rather than claim it reached. The robot
// executes each twist --latency L frames late through a first-order lag of --lag T s (hvs::VelocityLoop; default 0 and
// 0: as sent), applied continuously, or with
// --lag-per-frame once per frame (v_n = v_{n-1} + (1 - exp(-dt / T)) (u_n - v_{n-1}), held over the period:
// velocity_loop.h's LagModel::PerFrame), a robot whose controller smooths its command at the frame rate; the task is
// told the same latency and lag either way. Options: --iterations N (at most, default 5000, 0.04 s each),
// --robot camera|viper850, --odometry measured|commanded|declared, --card-margin MM, --noise STD, --seed N,
// --latency L, --lag S, --lag-per-frame. The loop ends when the task reports the goal reached (or arrived at it
// unconfirmed, or unconfirmed), and the robot stops. Prints the stage changes, the final pose error against the
// project's tolerance (1 mm, 0.1 deg), what the task was told against the truth and, for the arm, each joint's
// excursion against its limits. Exits 1 if a dot is lost or the arm cannot reach the initial pose. A lab's calibration
// errors (issue 36), what the task is told a little wrong:
//   --focal-error PCT  the task is told px and py (1 + PCT / 100) times the camera's (ReachTask::setCameraParameters;
//                      the frames are rendered with the true camera, the tracker works in pixels); -50 <= PCT <= 50;
//   --u0-error PX, --v0-error PX  the principal point it is told, PX pixels off the camera's (|PX| <= 100);
//   --encoder-delay D  (a real number, 0 <= D <= 25 frames; --robot camera and --odometry measured only) the pose given
//                      with a frame is the robot's D periods after that frame's exposure: encoders read when the image
//                      reaches the task, not stamped with its exposure. The frame then reaches the task ceil(D)
//                      periods after its exposure, so the loop has ceil(D) frames of image latency on top of the
//                      robot's --latency (the twist computed from frame n is sent at t_{n + ceil(D)}), and the task is
//                      not told (in measured mode its prediction is the measured increments, whose timing it takes to
//                      be the frames'). For a fractional D the pose read at t_n + D dt is the free camera's true
//                      pose then: fMc(t_k) exp(f dt v_k), k = n + floor(D), f = D - floor(D), v_k the constant twist
//                      vpSimulatorCamera executed over period k (log of that period's motion). The arm's real-time
//                      thread keeps no such record: --robot viper850 refuses the option.
// Occlusions (--hide DOT:FROM:FRAMES, repeatable): a black disc over dot DOT's image (0: every dot) from iteration
// FROM for FRAMES frames; the tracker reports the dot hidden (DotTracker::getVisible()) and the task corrects with
// the dots it still sees (ReachTask::computeControlLaw(cogs, visible[, fMc])). Prints each dot's frames hidden.
// What the tracker sees (apps/common/tracker_view.h: each dot's centroid, window, border and state on the frame):
//   --save-frames DIR  writes DIR/frame-init.png (the frame of initTracking()), DIR/frame-NNNNN.png (NNNNN the
//                      iteration) every --save-every N iterations (default 25) and at every iteration where a dot was
//                      re-detected or fell back to vpDot2's centroid, the frame where a dot was lost as
//                      frame-NNNNN-lost.png (the last centroids on it), and DIR/frames.csv: one row per dot of each
//                      frame-init / frame-NNNNN.png (frame,dot,u,v,state,reason; u, v the centroid drawn, px). DIR is
//                      created; nothing else is written (apps/common/frame_folder.h);
//   --display          shows every frame so in a vpDisplayX window (needs an X display: exits 1 naming it if none).
// Without them it writes nothing.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <iostream>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <visp3/core/vpConfig.h>
#if defined(VISP_HAVE_X11)
#include <visp3/gui/vpDisplayX.h>
#endif

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpRxyzVector.h>
#include <visp3/core/vpTime.h>
#include <visp3/robot/vpImageSimulator.h>
#include <visp3/robot/vpSimulatorCamera.h>
#include <visp3/robot/vpSimulatorViper850.h>

#include <halleyvs/dot_tracker.h>
#include <halleyvs/exception.h>
#include <halleyvs/reach_task.h>
#include <halleyvs/velocity_loop.h>

#include "../common/frame_folder.h"
#include "../common/tracker_view.h"

namespace {

// The target's texture: a 10 cm square of the target plane, 500 x 500 texels, black with a white disc of radius 4 mm
// at each point. vpImageSimulator maps texel column c to the fraction c / (width - 1) of the square's side (its first
// and last texels sit on the square's edges), so the texels are placed so too: with (c + 0.5) / width the target
// would look 0.2 % larger, and the camera end 1 mm too far.
// With a card (card_margin > 0, m): the texels further than kDotRadius + card_margin from the triangle of the points
// (outside it) are the room's, kRoom; so is the frame beyond the square.
const double kSide = 0.10, kOrigin = -0.02, kDotRadius = 0.004;
const unsigned int kTexels = 500;
const unsigned char kRoom = 200;

// The distance from (X, Y) to the triangle abc (0 inside).
double triangleDistance(double X, double Y, const std::vector<vpPoint> &t)
{
  auto cross = [](double ax, double ay, double bx, double by) { return ax * by - ay * bx; };
  bool inside = true;
  double d = 1e9;
  const double area = cross(t[1].get_oX() - t[0].get_oX(), t[1].get_oY() - t[0].get_oY(), t[2].get_oX() - t[0].get_oX(),
                            t[2].get_oY() - t[0].get_oY());
  for (std::size_t k = 0; k < 3; ++k) {
    const vpPoint &a = t[k], &b = t[(k + 1) % 3];
    const double ex = b.get_oX() - a.get_oX(), ey = b.get_oY() - a.get_oY(), px = X - a.get_oX(), py = Y - a.get_oY();
    inside = inside && cross(ex, ey, px, py) * area >= 0.0;
    const double s = std::clamp((px * ex + py * ey) / (ex * ex + ey * ey), 0.0, 1.0);
    d = std::min(d, std::hypot(px - s * ex, py - s * ey));
  }
  return inside ? 0.0 : d;
}

vpImage<unsigned char> targetTexture(const std::vector<vpPoint> &points, double card_margin)
{
  vpImage<unsigned char> T(kTexels, kTexels, 0);
  const double m_per_texel = kSide / (kTexels - 1);
  for (unsigned int r = 0; r < kTexels; ++r)
    for (unsigned int c = 0; c < kTexels; ++c) {
      const double X = kOrigin + c * m_per_texel, Y = kOrigin + r * m_per_texel;
      if (card_margin > 0.0 && triangleDistance(X, Y, points) > kDotRadius + card_margin)
        T[r][c] = kRoom;
      for (const vpPoint &p : points)
        if (std::hypot(X - p.get_oX(), Y - p.get_oY()) <= kDotRadius)
          T[r][c] = 255;
    }
  return T;
}

// The robot behind one interface: the true camera pose, the velocity command, the pacing.
class Robot
{
public:
  virtual ~Robot() = default;
  virtual vpHomogeneousMatrix cMo() = 0;
  /// What the robot reports of the camera's pose in its base frame, fMc (vpRobot::getPosition() and the hand-eye eMc).
  virtual vpHomogeneousMatrix fMc() = 0;
  virtual void setVelocity(const vpColVector &v) = 0;
  virtual void endIteration() {}
};

class FreeCamera final : public Robot
{
public:
  FreeCamera(const vpHomogeneousMatrix &cMo0, double dt)
  {
    robot_.setSamplingTime(dt);
    robot_.setPosition(cMo0.inverse()); // the object at the world's origin
  }
  vpHomogeneousMatrix cMo() override { return robot_.getPosition().inverse(); }
  vpHomogeneousMatrix fMc() override { return robot_.getPosition(); } // wMc: its world is its base
  void setVelocity(const vpColVector &v) override { robot_.setVelocity(vpRobot::CAMERA_FRAME, v); }

private:
  vpSimulatorCamera robot_;
};

class Viper850 final : public Robot
{
public:
  Viper850(const vpHomogeneousMatrix &cMo0, double dt) : robot_(false), dt_(dt)
  {
    robot_.setSamplingTime(dt);
    robot_.init(vpViper850::TOOL_PTGREY_FLEA2_CAMERA, vpCameraParameters::perspectiveProjWithoutDistortion);
    robot_.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
    // The target 0.6 m in front of the arm's base at the height of its shoulder, its z axis down (the camera above it,
    // looking down): every joint at least 22 deg from its limits at the goal and at the waypoint (joints 2 and 3
    // nearest).
    robot_.set_fMo(vpHomogeneousMatrix(vpTranslationVector(0.6, 0.0, 0.0), vpRotationMatrix(vpRxyzVector(M_PI, 0, 0))));
    if (!robot_.initialiseCameraRelativeToObject(cMo0))
      throw std::runtime_error("the Viper850 cannot reach the initial pose (no joint solution)");
    qmin_ = robot_.getJointMin();
    qmax_ = robot_.getJointMax();
    robot_.getPosition(vpRobot::ARTICULAR_FRAME, q_lo_);
    q_hi_ = q_lo_;
    t_ = vpTime::measureTimeMs();
  }
  vpHomogeneousMatrix cMo() override { return robot_.get_cMo(); }
  vpHomogeneousMatrix fMc() override
  {
    vpColVector q; // the joints' encoders, then the arm's forward kinematics and its hand-eye transform
    robot_.getPosition(vpRobot::ARTICULAR_FRAME, q);
    vpHomogeneousMatrix fMe, eMc;
    robot_.get_fMe(q, fMe);
    robot_.get_eMc(eMc);
    return fMe * eMc;
  }
  void setVelocity(const vpColVector &v) override { robot_.setVelocity(vpRobot::CAMERA_FRAME, v); }
  void endIteration() override
  {
    vpTime::wait(t_, 1000.0 * dt_); // the arm's thread integrates in real time: one command per sampling period
    t_ = vpTime::measureTimeMs();
    vpColVector q;
    robot_.getPosition(vpRobot::ARTICULAR_FRAME, q);
    for (unsigned int j = 0; j < 6; ++j) {
      q_lo_[j] = std::min(q_lo_[j], q[j]);
      q_hi_[j] = std::max(q_hi_[j], q[j]);
    }
  }
  void printExcursions() const
  {
    for (unsigned int j = 0; j < 6; ++j)
      std::cout << "joint " << j + 1 << ": [" << vpMath::deg(q_lo_[j]) << ", " << vpMath::deg(q_hi_[j])
                << "] deg, excursion " << vpMath::deg(q_hi_[j] - q_lo_[j]) << " deg, limits [" << vpMath::deg(qmin_[j])
                << ", " << vpMath::deg(qmax_[j]) << "] deg" << std::endl;
  }

private:
  vpSimulatorViper850 robot_;
  double dt_, t_ = 0.0;
  vpColVector qmin_, qmax_, q_lo_, q_hi_;
};

// x as std::ostream writes it (6 significant digits, no trailing zeros).
std::string text(double x)
{
  std::ostringstream out;
  out << x;
  return out.str();
}

} // namespace

int main(int argc, char **argv)
{
  unsigned int iterations = 5000, seed = 1, latency = 0;
  double card_margin_mm = 0.0, noise = 0.0, lag = 0.0;
  double focal_error_pct = 0.0, u0_error = 0.0, v0_error = 0.0, encoder_delay = 0.0;
  std::string robot_name = "camera", odometry, save_dir;
  unsigned int save_every = 25;
  bool display = false, lag_per_frame = false;
  std::vector<std::string> hides;
  CLI::App app{"Reach the paper's singular goal with hvs::ReachTask, rendered frames, hvs::DotTracker and a vpRobot"};
  app.add_option("--iterations", iterations, "largest number of iterations (0.04 s each)")->check(CLI::PositiveNumber);
  app.add_option("--robot", robot_name, "camera (vpSimulatorCamera) or viper850 (vpSimulatorViper850, headless)")
      ->check(CLI::IsMember({"camera", "viper850"}));
  app.add_option("--odometry", odometry,
                 "measured (the robot's pose given to the task each frame), commanded (the task's own twists) or "
                 "declared (its twists through the --latency and --lag it is told); default: measured on viper850, "
                 "commanded on camera")
      ->check(CLI::IsMember({"measured", "commanded", "declared"}));
  app.add_option("--card-margin", card_margin_mm,
                 "the dots on a black card ending this far beyond their edges (mm) in a bright room; 0: a black plane")
      ->check(CLI::Range(0.0, 50.0));
  app.add_option("--noise", noise, "camera noise: std of each pixel's gray level (0..255)")
      ->check(CLI::Range(0.0, 64.0));
  app.add_option("--seed", seed, "the camera noise's seed");
  app.add_option("--latency", latency, "frames between a twist's computation and its execution")
      ->check(CLI::Range(0u, 25u));
  app.add_option("--lag", lag, "time constant of the robot's first-order velocity lag (s)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_flag("--lag-per-frame", lag_per_frame,
               "the robot applies its lag once per frame, held over the period, instead of continuously (needs --lag)");
  app.add_option("--focal-error", focal_error_pct,
                 "the task is told px and py (1 + PCT / 100) times the camera's (%, -50..50)")
      ->check(CLI::Range(-50.0, 50.0));
  app.add_option("--u0-error", u0_error, "the task is told the principal point's u0 this far off (px)")
      ->check(CLI::Range(-100.0, 100.0));
  app.add_option("--v0-error", v0_error, "the task is told the principal point's v0 this far off (px)")
      ->check(CLI::Range(-100.0, 100.0));
  app.add_option("--encoder-delay", encoder_delay,
                 "the pose given with a frame is the robot's this many periods after its exposure (frames, real, "
                 "-25..25, negative: before it, a pose older than the frame; --robot camera and --odometry measured)")
      ->check(CLI::Range(-25.0, 25.0));
  app.add_option("--save-frames", save_dir,
                 "write what the tracker sees (PNG frames with each dot's centroid, window and state, frames.csv) "
                 "into this folder, created if missing");
  app.add_option("--save-every", save_every,
                 "with --save-frames: every N-th frame, and every frame where a dot was re-detected or fell back")
      ->check(CLI::PositiveNumber);
  app.add_option(
      "--hide", hides,
      "DOT:FROM:FRAMES, repeatable: something passes in front of dot DOT (1..3; 0: every dot) from iteration "
      "FROM for FRAMES frames (a black disc over it)");
  app.add_flag("--display", display, "show what the tracker sees live in a vpDisplayX window (needs an X display)");
  bool moment_centroid = false;
  app.add_flag("--moment-centroid", moment_centroid,
               "the tracker's first moment of the gray levels instead of the fitted edge's centre "
               "(DotTrackerParams::centroid_edge_fit false: the default before issue 44)");
  CLI11_PARSE(app, argc, argv);
  if (odometry.empty())
    odometry = "measured";
  const auto refuse = [](const std::string &why) {
    std::cerr << "hvs-lab-simulator: " << why << std::endl;
    return 2;
  };
  if (lag_per_frame && lag == 0.0)
    return refuse("--lag-per-frame: the robot has no lag to apply per frame (--lag 0); give --lag T > 0");
  if (encoder_delay != 0.0 && odometry != "measured")
    return refuse("--encoder-delay " + text(encoder_delay) +
                  ": it delays the measured pose given with each frame, but --odometry is " + odometry +
                  " (give --odometry measured)");
  if (encoder_delay != 0.0 && robot_name == "viper850")
    return refuse("--encoder-delay " + text(encoder_delay) +
                  ": not implemented for --robot viper850 (its real-time thread keeps no record of the poses between "
                  "two readings); use --robot camera");
  struct Occlusion {
    unsigned int dot, from, frames; // dot 0: every dot
  };
  std::vector<Occlusion> occlusions;
  for (const std::string &h : hides) {
    unsigned int d = 0, f = 0, n = 0;
    char tail = 0;
    if (std::sscanf(h.c_str(), "%u:%u:%u%c", &d, &f, &n, &tail) != 3 || d > 3 || n == 0) {
      std::cerr << "hvs-lab-simulator: --hide: expected DOT:FROM:FRAMES (DOT 0..3, FRAMES >= 1), got '" << h << "'"
                << std::endl;
      return 2;
    }
    occlusions.push_back({d, f, n});
  }

  try {
    const double dt = 0.04;
    // The paper's target and goal: a right isosceles triangle of 6 cm sides, parallel at 0.5 m, point 1 on the axis.
    const std::vector<vpPoint> points = {vpPoint(0, 0, 0), vpPoint(0.06, 0, 0), vpPoint(0, 0.06, 0)};
    const vpHomogeneousMatrix cdMo(0, 0, 0.5, 0, 0, 0);
    // Its initial pose, 8.1 mm and 1.1 deg from the goal: p_i = (2.2, 1, 501) mm, (0.8, 0.4, 0.6) deg.
    const vpHomogeneousMatrix cMo0(0.0022, 0.001, 0.501, vpMath::rad(0.8), vpMath::rad(0.4), vpMath::rad(0.6));
    const vpCameraParameters cam(800, 800, 320, 240);
    // What the task is told of the camera (--focal-error, --u0-error, --v0-error): the frames keep the true one.
    const double focal_scale = 1.0 + focal_error_pct / 100.0;
    const vpCameraParameters told(focal_scale * cam.get_px(), focal_scale * cam.get_py(), cam.get_u0() + u0_error,
                                  cam.get_v0() + v0_error);

    // What the task is told of the robots: both are ViSP's simulated ones, whose getPosition() is the model's own pose
    // (reach_task.h's table: encoder_error 0.0005; the default 0.005 is an arm whose kinematics nobody calibrated).
    hvs::ReachParams params;
    params.encoder_error = 0.0005;
    if (odometry == "declared") { // the robot's dynamics as the task is told them
      params.latency_frames = latency;
      params.time_constant = lag;
    }
    hvs::ReachTask task(params);
    // The dots as discs: the filter measures the centroid of each disc's image, as vpDot2 does (reach_task.h).
    task.setTarget(points, std::vector<double>(points.size(), kDotRadius));
    task.setCameraParameters(told);
    task.setImageSize(640, 480);
    task.setImageNoise(0.1); // the std the filter assumes for a tracked centroid (px)
    task.setSamplingTime(dt);
    task.setDesiredPose(cdMo);

    // The camera's view of the target plane, as vpImageSimulator renders it.
    std::vector<vpPoint> corners = {vpPoint(kOrigin, kOrigin, 0), vpPoint(kOrigin + kSide, kOrigin, 0),
                                    vpPoint(kOrigin + kSide, kOrigin + kSide, 0), vpPoint(kOrigin, kOrigin + kSide, 0)};
    vpImageSimulator sim;
    sim.setInterpolationType(vpImageSimulator::BILINEAR_INTERPOLATION);
    const double card_margin = 1e-3 * card_margin_mm;
    sim.init(targetTexture(points, card_margin), corners);
    vpImage<unsigned char> I(480, 640, 0);
    std::mt19937 rng(seed);
    std::normal_distribution<double> gauss(0.0, 1.0);
    const auto render = [&](const vpHomogeneousMatrix &cMo) {
      I = card_margin > 0.0 ? kRoom : 0;
      sim.setCameraPosition(cMo);
      sim.getImage(I, cam);
      if (noise > 0.0)
        for (unsigned int k = 0; k < I.getSize(); ++k)
          I.bitmap[k] = static_cast<unsigned char>(std::clamp(std::lround(I.bitmap[k] + noise * gauss(rng)), 0L, 255L));
    };
    // What the robot does with the twists it is sent.
    hvs::VelocityLoop dynamics(latency, lag, dt, 8,
                               lag_per_frame ? hvs::LagModel::PerFrame : hvs::LagModel::Continuous);

    std::unique_ptr<Robot> robot;
    Viper850 *arm = nullptr;
    if (robot_name == "viper850") {
      auto v = std::make_unique<Viper850>(cMo0, dt);
      arm = v.get();
      robot = std::move(v);
    } else {
      robot = std::make_unique<FreeCamera>(cMo0, dt);
    }

    // The dots, initialised where the target's points project in the first frame (a user clicks them instead).
    render(robot->cMo());
    std::vector<vpImagePoint> seeds(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      vpPoint p = points[i];
      p.track(robot->cMo());
      vpMeterPixelConversion::convertPoint(cam, p.get_x(), p.get_y(), seeds[i]);
    }
    hvs::DotTrackerParams tracker_params;
    tracker_params.centroid_edge_fit = !moment_centroid;
    hvs::DotTracker tracker(tracker_params); // gray levels learnt from the seeds; a lost dot throws naming it
    tracker.initTracking(I, seeds);

    // What the tracker sees, saved (--save-frames) and shown (--display): apps/common/tracker_view.h.
    std::optional<hvs_apps::FrameFolder> folder;
    if (!save_dir.empty())
      folder.emplace(save_dir);
#if defined(VISP_HAVE_X11)
    std::unique_ptr<vpDisplayX> window;
#endif
    vpImage<vpRGBa> view;
    if (display) {
      const char *x = std::getenv("DISPLAY");
      if (x == nullptr || *x == '\0')
        throw std::runtime_error("--display: no X display (DISPLAY is not set); --save-frames DIR saves the same "
                                 "frames headless");
#if defined(VISP_HAVE_X11)
      hvs_apps::drawTrackerView(I, tracker, "initial frame", view);
      try {
        window = std::make_unique<vpDisplayX>(view, 0, 0, "hvs-lab-simulator: what the tracker sees");
      } catch (const vpException &e) {
        throw std::runtime_error(std::string("--display: cannot open the X display '") + x +
                                 "': " + e.getStringMessage());
      }
#else
      throw std::runtime_error("--display: this ViSP has no X11 display (vpDisplayX)");
#endif
    }
    std::string csv = "frame,dot,u,v,state,reason\n";
    unsigned int saved = 0;
    // The frame I as the tracker saw it: drawn, shown, and saved as frame-<label><suffix>.png when `due` or when a dot
    // was re-detected or fell back in it; frames.csv gets its dots unless a suffix is given.
    const auto show = [&](const std::string &label, bool due, const std::string &suffix, const std::string &title) {
      const std::vector<hvs::DotStatus> &status = tracker.getStatus();
      const bool event = std::any_of(status.begin(), status.end(),
                                     [](const hvs::DotStatus &d) { return d.redetected || d.centroid_fallback; });
      const bool save = folder && (due || event);
      if (!save && !display)
        return;
      hvs_apps::drawTrackerView(I, tracker, title, view);
#if defined(VISP_HAVE_X11)
      if (window) {
        vpDisplay::display(view);
        vpDisplay::flush(view);
      }
#endif
      if (!save)
        return;
      folder->writePng("frame-" + label + suffix + ".png", view);
      ++saved;
      if (!suffix.empty())
        return; // frames.csv: the frames tracked
      for (std::size_t i = 0; i < tracker.getDotCount(); ++i) {
        const hvs::DotStatus d = i < status.size() ? status[i] : hvs::DotStatus();
        std::string reason = d.fallback_reason;
        for (std::size_t k = reason.find('"'); k != std::string::npos; k = reason.find('"', k + 2))
          reason.insert(k, 1, '"');
        std::ostringstream row;
        row.precision(10);
        row << label << ',' << i + 1 << ',' << tracker.getDot(i).getCog().get_u() << ','
            << tracker.getDot(i).getCog().get_v() << ',' << hvs_apps::toString(hvs_apps::dotState(d)) << ",\"" << reason
            << "\"\n";
        csv += row.str();
      }
    };
    const auto number = [](unsigned int it) {
      char text[16];
      std::snprintf(text, sizeof text, "%05u", it);
      return std::string(text);
    };
    show("init", true, "", "initial frame (initTracking)");
    const auto finish = [&]() {
      if (!folder)
        return;
      folder->write("frames.csv", csv);
      std::cout << "saved " << saved << " frames to " << save_dir << " (frames.csv: their centroids and states)"
                << std::endl;
    };

    std::vector<unsigned int> hidden_frames(points.size(), 0); // frames each dot was reported hidden
    // An occluder (--hide): a black disc over each hidden dot's image (its imaged radius + 3 px).
    const auto occlude = [&](unsigned int it, const vpHomogeneousMatrix &cMo) {
      for (const Occlusion &o : occlusions)
        if (it >= o.from && it < o.from + o.frames)
          for (std::size_t i = 0; i < points.size(); ++i) {
            if (o.dot != 0 && o.dot != i + 1)
              continue;
            vpPoint p = points[i];
            p.track(cMo);
            vpImagePoint c;
            vpMeterPixelConversion::convertPoint(cam, p.get_x(), p.get_y(), c);
            const double r = cam.get_px() * kDotRadius / p.get_Z() + 3.0;
            for (int v = static_cast<int>(c.get_v() - r); v <= static_cast<int>(c.get_v() + r) + 1; ++v)
              for (int u = static_cast<int>(c.get_u() - r); u <= static_cast<int>(c.get_u() + r) + 1; ++u)
                if (u >= 0 && v >= 0 && u < static_cast<int>(I.getWidth()) && v < static_cast<int>(I.getHeight()) &&
                    std::hypot(u - c.get_u(), v - c.get_v()) <= r)
                  I[static_cast<unsigned int>(v)][static_cast<unsigned int>(u)] = 0;
          }
    };
    hvs::ReachStage stage = task.getStage();
    bool confirmable = task.canConfirm();
    unsigned int done = 0, exposed = 0, given = 0; // iterations run; frames exposed, and given to the task
    // --encoder-delay D: the frames tracked, waiting to reach the task ceil(D) periods after their exposure, and the
    // robot's last two poses on the period grid (the pose D periods after an exposure lies between them).
    struct Tracked {
      std::vector<vpImagePoint> cogs;
      std::vector<bool> visible;
      vpHomogeneousMatrix fMc; // the pose read at the exposure (used without a delay)
    };
    const unsigned int delay_frames = static_cast<unsigned int>(std::ceil(std::max(0.0, encoder_delay)));
    const double delay_whole = std::floor(encoder_delay), delay_fraction = encoder_delay - delay_whole;
    // D < 0 (a pose older than its frame): the pose at t_it + D dt, m = floor(-D) whole periods and a fraction back.
    const unsigned int older_whole = encoder_delay < 0.0 ? static_cast<unsigned int>(std::floor(-encoder_delay)) : 0;
    std::deque<Tracked> arriving;
    std::deque<vpHomogeneousMatrix> grid; // fMc at t_{it-1} and t_it
    const auto send = [&](const vpColVector &v) {
      // The robot's own dynamics: the mean twist it executes over this period (exactly its motion, exp(dt v)).
      robot->setVelocity(dynamics.ideal() ? v : vpExponentialMap::inverse(dynamics.step(v), dt));
      robot->endIteration();
    };
    for (unsigned int it = 0; it < iterations; ++it) {
      // The frame's exposure: the robot's pose read with it (the arm's thread moves on while the frame is rendered and
      // tracked: a pose read after that, 0.03 m/s times some milliseconds later, is not the frame's).
      const vpHomogeneousMatrix fMc_exposure = robot->fMc();
      const vpHomogeneousMatrix cMo = robot->cMo();
      if (encoder_delay != 0.0) {
        grid.push_back(fMc_exposure);
        if (grid.size() > older_whole + 2)
          grid.pop_front();
      }
      render(cMo);
      occlude(it, cMo);
      std::vector<vpImagePoint> cogs;
      try {
        cogs = tracker.track(I);
      } catch (const hvs::Exception &e) {
        show(number(it), true, "-lost", "frame " + std::to_string(it) + ": a dot lost (the last centroids drawn)");
        finish();
        throw;
      }
      show(number(it), it % save_every == 0, "", "frame " + std::to_string(it));
      arriving.push_back({cogs, tracker.getVisible(), fMc_exposure});
      ++exposed;
      if (arriving.size() <= delay_frames) { // no frame has reached the task yet: the robot is sent nothing
        send(vpColVector(6, 0.0));
        continue;
      }
      const Tracked frame = arriving.front();
      arriving.pop_front();
      ++given;
      // The pose read when the frame reaches the task: the exposure's, or (--encoder-delay D) the robot's at
      // t_n + D dt, n = it - ceil(D): t_it itself for a whole D, else between t_{it-1} and t_it along period it-1's
      // constant twist.
      vpHomogeneousMatrix fMc = frame.fMc;
      if (encoder_delay < 0.0) { // between t_{it-m-1} and t_{it-m} (before the run: at rest where it started)
        const std::size_t hi = grid.size() > older_whole ? grid.size() - 1 - older_whole : 0;
        fMc = grid[hi];
        if (delay_fraction > 0.0 && hi > 0) {
          const vpColVector v_period = vpExponentialMap::inverse(grid[hi - 1].inverse() * grid[hi], dt);
          fMc = grid[hi - 1] * vpExponentialMap::direct(v_period, delay_fraction * dt);
        }
      } else if (encoder_delay > 0.0) {
        fMc = grid.back();
        if (delay_fraction > 0.0) {
          const vpColVector v_period = vpExponentialMap::inverse(grid.front().inverse() * grid.back(), dt);
          fMc = grid.front() * vpExponentialMap::direct(v_period, delay_fraction * dt);
        }
      }
      // The dots the tracker measured in this frame: the task corrects with those and predicts the others.
      const std::vector<bool> &visible = frame.visible;
      for (std::size_t i = 0; i < visible.size(); ++i)
        hidden_frames[i] += visible[i] ? 0 : 1;
      const vpColVector v = odometry == "measured" ? task.computeControlLaw(frame.cogs, visible, fMc)
                                                   : task.computeControlLaw(frame.cogs, visible);
      done = it + 1;
      if (task.getStage() != stage || task.canConfirm() != confirmable) {
        stage = task.getStage();
        confirmable = task.canConfirm();
        std::cout << "iteration " << it << ": " << task.getStageText() << std::endl;
      }
      if (stage == hvs::ReachStage::Reached || stage == hvs::ReachStage::DwellLimit ||
          stage == hvs::ReachStage::Unconfirmed || stage == hvs::ReachStage::Arrived) {
        robot->setVelocity(vpColVector(6, 0.0)); // the task is done: the robot stops
        break;
      }
      send(v);
    }

    const vpHomogeneousMatrix cdMc = cdMo * robot->cMo().inverse();
    const vpColVector e = vpExponentialMap::inverse(cdMc, 1.0);
    const double t_mm = 1e3 * cdMc.getTranslationVector().frobeniusNorm();
    const double r_deg = vpMath::deg(std::sqrt(e[3] * e[3] + e[4] * e[4] + e[5] * e[5]));
    finish();
    unsigned int fallbacks = tracker.getFallbacks();
    std::cout << "frames hidden per dot:";
    for (unsigned int h : hidden_frames)
      std::cout << " " << h;
    std::cout << std::endl;
    std::cout << "tracker: " << tracker.getRecoveries() << " re-detections, " << fallbacks
              << " centroids kept at vpDot2's (the gray-level window not one dot on a uniform background)" << std::endl;
    std::cout << "robot " << robot_name << " (odometry " << odometry << ") after " << done << " iterations ("
              << hvs::toString(stage) << "): translation error = " << t_mm << " mm, rotation error = " << r_deg
              << " deg: " << (t_mm <= 1.0 && r_deg <= 0.1 ? "converged" : "not converged")
              << " (tolerance 1 mm and 0.1 deg)" << std::endl;
    if (stage == hvs::ReachStage::Arrived) { // what it promises, not confirmed (reach_task.h)
      const hvs::PoseSigma b = task.getAchievedBound();
      std::cout << "arrived at the goal as estimated, not confirmed: it promises " << b.t_mm << " mm, " << b.r_deg
                << " deg at " << task.getParams().sigmas << " sigma (" << task.getConfirmNote() << ")" << std::endl;
    }
    if (task.hasPoseEstimate()) { // what the filter learnt of its calibration (reach_task.h)
      const hvs::ReachCalibration c = task.getCalibration();
      std::cout << "calibration learnt: focal scale " << c.focal_scale << " +- " << c.focal_scale_sigma
                << (c.focal_estimated ? "" : " (not estimated: the stated focal_sigma)") << " (truth "
                << 1.0 / focal_scale << "); time offset " << 1e3 * c.time_offset << " +- " << 1e3 * c.time_offset_sigma
                << " ms" << (c.offset_estimated ? "" : " (not estimated)") << std::endl;
    }
    const hvs::MotionConsistency &mc = task.getConsistency();
    if (!mc.consistent) // why the task did not report reached (reach_task.h's innovation monitor)
      std::cout << "the motion model was inconsistent with the image from frame " << mc.flagged_at
                << " (the worst window's NIS " << mc.worst_ratio << " times its bound)" << std::endl;
    // What the task was told against the truth (a run's log says its conditions).
    std::cout << "camera told: px " << told.get_px() << " py " << told.get_py() << " u0 " << told.get_u0() << " v0 "
              << told.get_v0() << "; true: px " << cam.get_px() << " py " << cam.get_py() << " u0 " << cam.get_u0()
              << " v0 " << cam.get_v0() << " (focal error " << focal_error_pct << " %, principal point off by ("
              << u0_error << ", " << v0_error << ") px)" << std::endl;
    std::cout << "measured pose: "
              << (odometry != "measured"
                      ? std::string("not given")
                      : "read " + text(std::fabs(encoder_delay)) + " frames (" +
                            text(1e3 * std::fabs(encoder_delay) * dt) + " ms) " +
                            (encoder_delay < 0.0 ? "before" : "after") +
                            " each frame's exposure, told 0; the frames reach the task " +
                            std::to_string(delay_frames) + " frames after their exposure (" + std::to_string(given) +
                            " of " + std::to_string(exposed) + " frames given)")
              << std::endl;
    std::cout << "dynamics told: "
              << (odometry == "declared" ? "latency " + std::to_string(task.getParams().latency_frames) +
                                               " frames, lag " + text(task.getParams().time_constant) + " s"
                                         : std::string("none (") + odometry + ")")
              << "; true: latency " << latency << " frames, lag " << lag << " s applied "
              << (lag_per_frame ? "once per frame" : "continuously") << std::endl;
    if (arm)
      arm->printExcursions();
  } catch (const vpException &e) {
    std::cerr << "hvs-lab-simulator: " << e.getStringMessage() << std::endl;
    return 1;
  } catch (const std::exception &e) {
    std::cerr << "hvs-lab-simulator: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
