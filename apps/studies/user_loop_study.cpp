// A user's loop as written outside the project (issue 43): hvs::ReachTask linked from halleyvs::core alone, a
// vpSimulatorCamera moved 20 substeps a period, on two scenes the tests do not use (kite: four points at 0.52 m;
// wide: three at 0.6 m), ReachParams at its defaults unless told otherwise. The counts of docs/reach.md, "Defaults
// that describe a lab". Usage:
//   build/apps/studies/user_loop_study SCENE MODE FIRST_SEED RUNS [key=value ...]
// SCENE: kite or wide. MODE: commanded (an exact camera, each twist executed 0.5 % off per component, no pose read)
// or measured (3 frames of latency, a 0.1 s lag, the execution 0.5 % off, encoders reading each increment 0.5 % off
// per component, the measured pose given). key=value: focal_sigma, encoder_error, time_offset_sigma (the task's
// ReachParams), eps and kappa (the truth: the execution's and the encoders' per-component error), pose_lag (frames:
// the pose given with a frame read that many periods before its exposure; negative: the frame given that many periods
// late with the pose read then). Prints one line per seed (the stage, the frames, the true error, the time offset
// learnt, the innovation monitor, the stage text) and the counts: within 1 mm / 0.1 deg, within 5 mm, reached, false
// reached (reported reached at some frame outside 1 mm / 0.1 deg at the end), arrived, unconfirmed, other.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/robot/vpSimulatorCamera.h>

#include <halleyvs/reach_task.h>

int main(int argc, char **argv)
{
  if (argc < 5) {
    std::fprintf(stderr, "usage: loop SCENE MODE SEED0 N [key=value ...]\n");
    return 2;
  }
  const std::string scene = argv[1], mode = argv[2];
  const unsigned int seed0 = std::atoi(argv[3]), n = std::atoi(argv[4]);
  std::map<std::string, double> kv;
  for (int i = 5; i < argc; ++i) {
    std::string a = argv[i];
    const auto eq = a.find('=');
    kv[a.substr(0, eq)] = std::atof(a.substr(eq + 1).c_str());
  }
  const auto get = [&](const char *k, double d) { return kv.count(k) ? kv[k] : d; };
  std::vector<vpPoint> pts;
  vpHomogeneousMatrix cdMo;
  if (scene == "kite") {
    pts = {vpPoint(0, 0, 0), vpPoint(0.07, -0.015, 0), vpPoint(0.015, 0.065, 0), vpPoint(0.06, 0.07, 0)};
    cdMo.buildFrom(0, 0, 0.52, vpMath::rad(-5), vpMath::rad(7), vpMath::rad(-20));
  } else {
    pts = {vpPoint(0, 0, 0), vpPoint(0.09, 0.02, 0), vpPoint(0.03, 0.075, 0)};
    cdMo.buildFrom(0, 0, 0.6, vpMath::rad(9), vpMath::rad(3), vpMath::rad(35));
  }
  const vpCameraParameters cam(780, 780, 330, 250);
  const double sigma = 0.1, dt = 0.04;
  unsigned int within1 = 0, within5 = 0, reached = 0, false_reached = 0, arrived = 0, unconfirmed = 0, other = 0;
  for (unsigned int seed = seed0; seed < seed0 + n; ++seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> N(0.0, 1.0);
    hvs::ReachParams p;
    if (kv.count("focal_sigma"))
      p.focal_sigma = kv["focal_sigma"];
    if (kv.count("encoder_error"))
      p.encoder_error = kv["encoder_error"];
    if (kv.count("time_offset_sigma"))
      p.time_offset_sigma = kv["time_offset_sigma"];
    hvs::ReachTask task(p);
    task.setTarget(pts);
    task.setCameraParameters(cam);
    task.setImageNoise(sigma);
    task.setSamplingTime(dt);
    task.setDesiredPose(cdMo);
    const bool measured = mode == "measured";
    const double eps_s = get("eps", 0.005), kappa_s = get("kappa", 0.005);
    double eps[6], kappa[6];
    for (int k = 0; k < 6; ++k) {
      eps[k] = 1.0 + eps_s * N(rng);
      kappa[k] = 1.0 + kappa_s * N(rng);
    }
    const unsigned int latency = measured ? 3 : 0;
    const double tau = measured ? 0.1 : 0.0;
    const int pose_lag = static_cast<int>(get("pose_lag", 0));
    const vpHomogeneousMatrix cMo0 =
        vpHomogeneousMatrix(0.007 * N(rng), 0.007 * N(rng), 0.007 * N(rng), vpMath::rad(0.6 * N(rng)),
                            vpMath::rad(0.6 * N(rng)), vpMath::rad(0.6 * N(rng))) *
        cdMo;
    vpSimulatorCamera robot;
    robot.setSamplingTime(dt / 20);
    robot.setPosition(cMo0.inverse());
    std::deque<vpColVector> queue(latency, vpColVector(6, 0.0));
    vpColVector vel(6, 0.0);
    const vpHomogeneousMatrix fMw(0.4, 0.1, 0.7, 0.2, -0.5, 0.1);
    vpHomogeneousMatrix fMc = fMw * robot.getPosition();
    std::deque<vpHomogeneousMatrix> fMc_hist;     // the encoders' poses, newest last
    std::deque<std::vector<vpImagePoint>> frames; // frames exposed, for a pose newer than the frame
    hvs::ReachStage stage = hvs::ReachStage::Rest;
    bool ever_reached = false;
    unsigned int f = 0;
    for (; f < 15000; ++f) {
      const vpHomogeneousMatrix cMo = robot.getPosition().inverse();
      std::vector<vpImagePoint> cogs;
      for (vpPoint q : pts) {
        q.track(cMo);
        vpImagePoint ip;
        vpMeterPixelConversion::convertPoint(cam, q.get_x(), q.get_y(), ip);
        ip.set_uv(ip.get_u() + sigma * N(rng), ip.get_v() + sigma * N(rng));
        cogs.push_back(ip);
      }
      fMc_hist.push_back(fMc);
      frames.push_back(cogs);
      vpColVector v(6, 0.0);
      if (measured) {
        // pose_lag > 0: the pose given is pose_lag frames older than the frame; < 0: the frame waits -pose_lag frames
        // for the pose read then (newer than it).
        const unsigned int need = static_cast<unsigned int>(std::abs(pose_lag)) + 1;
        if (fMc_hist.size() < need) {
          v = 0.0;
        } else if (pose_lag >= 0) {
          v = task.computeControlLaw(frames.back(), fMc_hist[fMc_hist.size() - 1 - pose_lag]);
        } else {
          v = task.computeControlLaw(frames[frames.size() - need], fMc_hist.back());
        }
        while (fMc_hist.size() > 8)
          fMc_hist.pop_front();
        while (frames.size() > 8)
          frames.pop_front();
      } else {
        v = task.computeControlLaw(cogs);
      }
      stage = task.getStage();
      ever_reached = ever_reached || stage == hvs::ReachStage::Reached;
      if (stage == hvs::ReachStage::Reached || stage == hvs::ReachStage::Arrived ||
          stage == hvs::ReachStage::Unconfirmed || stage == hvs::ReachStage::DwellLimit)
        break;
      queue.push_back(v);
      vpColVector u = queue.front();
      queue.pop_front();
      for (int k = 0; k < 6; ++k)
        u[k] *= eps[k];
      const vpHomogeneousMatrix before = robot.getPosition();
      for (int s = 0; s < 20; ++s) {
        const double h = dt / 20;
        if (tau > 0.0)
          vel = u + std::exp(-h / tau) * (vel - u);
        else
          vel = u;
        robot.setVelocity(vpRobot::CAMERA_FRAME, vel);
      }
      vpColVector xi = vpExponentialMap::inverse(before.inverse() * robot.getPosition(), 1.0);
      for (int k = 0; k < 6; ++k)
        xi[k] *= kappa[k];
      fMc = fMc * vpExponentialMap::direct(xi, 1.0);
    }
    const vpColVector e = vpExponentialMap::inverse(robot.getPosition().inverse() * cdMo.inverse(), 1.0);
    const double t = 1e3 * std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    const double r = vpMath::deg(std::sqrt(e[3] * e[3] + e[4] * e[4] + e[5] * e[5]));
    const bool in1 = t <= 1.0 && r <= 0.1;
    within1 += in1;
    within5 += t <= 5.0;
    reached += stage == hvs::ReachStage::Reached;
    false_reached += ever_reached && !in1;
    arrived += stage == hvs::ReachStage::Arrived;
    unconfirmed += stage == hvs::ReachStage::Unconfirmed;
    other += !(stage == hvs::ReachStage::Reached || stage == hvs::ReachStage::Arrived ||
               stage == hvs::ReachStage::Unconfirmed);
    std::printf(
        "seed %u: %s after %u frames, %.3f mm %.4f deg; offset %.2f +- %.2f ms, flagged at %u (worst %.3g); %s\n", seed,
        hvs::toString(stage).c_str(), f, t, r, 1e3 * task.getCalibration().time_offset,
        1e3 * task.getCalibration().time_offset_sigma, task.getConsistency().flagged_at,
        task.getConsistency().worst_ratio, task.hasPoseEstimate() ? task.getStageText().c_str() : "-");
  }
  std::printf("%s %s: runs %u, within 1 mm/0.1 deg %u, within 5 mm %u, reached %u, false reached %u, arrived %u, "
              "unconfirmed %u, other %u\n",
              scene.c_str(), mode.c_str(), n, within1, within5, reached, false_reached, arrived, unconfirmed, other);
}
