#include <halleyvs/simulation/simulation.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <limits>
#include <mutex>
#include <random>
#include <set>
#include <sstream>

#include <sys/stat.h>
#include <unistd.h>

#include <visp3/core/vpCircle.h>
#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/robot/vpRobot.h>
#include <visp3/robot/vpSimulatorCamera.h>

#include <halleyvs/simulation/depth_source.h>
#include <halleyvs/exception.h>
#include <halleyvs/excerpt.h>
#include <halleyvs/simulation/robot.h>
#include <halleyvs/simulation/run_recorder.h>
#include <halleyvs/simulation/scenario_keys.h>
#include <halleyvs/simulation/sensor.h>
#include <halleyvs/simulation/target.h>

namespace hvs {

// ---------------------------------------------------------------------------------------------------
LawParams lawParams(const Scenario &sc)
{
  LawParams p;
  p.lambda = sc.servo.lambda;
  p.lambda1 = sc.servo.lambda1;
  p.svd_threshold = sc.servo.svd_threshold;
  p.damping = sc.servo.damping;
  return p;
}

std::size_t featureCount(const Scenario &sc)
{
  return makeTarget(sc)->featureCount();
}

std::size_t depthCount(const Scenario &sc)
{
  return makeTarget(sc)->depthCount();
}

vpColVector targetFeatures(const Scenario &sc, const vpHomogeneousMatrix &cMo)
{
  return makeTarget(sc)->features(cMo);
}

std::vector<double> featurePixelScales(const Scenario &sc)
{
  return makeTarget(sc)->pixelScales(sc.camera, sc.desired_pose.matrix());
}

bool targetInFront(const Scenario &sc, const vpHomogeneousMatrix &cMo)
{
  return makeTarget(sc)->inFront(cMo);
}

void poseErrors(const Scenario &sc, const vpHomogeneousMatrix &cdMo, const vpHomogeneousMatrix &cMo, double &t_mm,
                double &r_deg)
{
  makeTarget(sc)->poseErrors(cdMo, cMo, t_mm, r_deg);
}

vpImage<unsigned char> renderDots(const Scenario &sc, const vpHomogeneousMatrix &cMo, double dot_radius_m)
{
  vpImage<unsigned char> I(sc.camera.height, sc.camera.width, 0);
  if (sc.target == TargetKind::Circle) {
    if (!targetInFront(sc, cMo))
      return I;
    // Inside the ellipse: (p - c)^T Q^-1 (p - c) <= 1 with Q = 4 [n20 n11; n11 n02], in pixels.
    const vpColVector s = targetFeatures(sc, cMo);
    const double uc = sc.camera.u0 + sc.camera.px * s[0], vc = sc.camera.v0 + sc.camera.py * s[1];
    const double qa = 4 * s[2] * sc.camera.px * sc.camera.px, qb = 4 * s[3] * sc.camera.px * sc.camera.py,
                 qc = 4 * s[4] * sc.camera.py * sc.camera.py, det = qa * qc - qb * qb;
    // Only the ellipse's bounding box, |du| <= sqrt(qa), |dv| <= sqrt(qc) (every other pixel stays 0): the cost is
    // the target's area, not the image's.
    const double hu = std::sqrt(std::max(0.0, qa)) + 1.0, hv = std::sqrt(std::max(0.0, qc)) + 1.0;
    const auto lo = [](double x) { return !(x > 0.0) ? 0u : static_cast<unsigned int>(std::min(x, 4.0e9)); };
    const unsigned int i0 = lo(vc - hv), i1 = std::min(sc.camera.height, lo(vc + hv + 1.0));
    const unsigned int j0 = lo(uc - hu), j1 = std::min(sc.camera.width, lo(uc + hu + 1.0));
    for (unsigned int i = i0; i < i1; ++i)
      for (unsigned int j = j0; j < j1; ++j) {
        int inside = 0;
        for (int a = 0; a < 4; ++a)
          for (int b = 0; b < 4; ++b) {
            const double du = j - 0.375 + 0.25 * b - uc, dv = i - 0.375 + 0.25 * a - vc;
            inside += (qc * du * du - 2 * qb * du * dv + qa * dv * dv) <= det;
          }
        I[i][j] = static_cast<unsigned char>((255 * inside + 8) / 16);
      }
    return I;
  }
  for (const auto &p : sc.target_points) {
    vpPoint P(p[0], p[1], p[2]);
    P.track(cMo);
    if (!(P.get_Z() > 0.0))
      continue;
    const double u = sc.camera.u0 + sc.camera.px * P.get_x(), v = sc.camera.v0 + sc.camera.py * P.get_y();
    const double ru = sc.camera.px * dot_radius_m / P.get_Z(), rv = sc.camera.py * dot_radius_m / P.get_Z();
    const int i0 = std::max(0, static_cast<int>(std::floor(v - rv - 1))),
              i1 = std::min(static_cast<int>(sc.camera.height) - 1, static_cast<int>(std::ceil(v + rv + 1)));
    const int j0 = std::max(0, static_cast<int>(std::floor(u - ru - 1))),
              j1 = std::min(static_cast<int>(sc.camera.width) - 1, static_cast<int>(std::ceil(u + ru + 1)));
    for (int i = i0; i <= i1; ++i)
      for (int j = j0; j <= j1; ++j) {
        int inside = 0;
        for (int a = 0; a < 4; ++a)
          for (int b = 0; b < 4; ++b) {
            // Pixel (i, j) covers [j - 0.5, j + 0.5] x [i - 0.5, i + 0.5] (pixel centres at integers, as ViSP).
            const double du = (j - 0.375 + 0.25 * b - u) / ru, dv = (i - 0.375 + 0.25 * a - v) / rv;
            inside += du * du + dv * dv <= 1.0;
          }
        const int value = std::min(255, I[i][j] + (255 * inside + 8) / 16);
        I[i][j] = static_cast<unsigned char>(value);
      }
  }
  return I;
}

std::string partialFramesRefusal(const std::string &law, const Scenario &sc)
{
  return "occlusions: law " + law +
         " needs every point in every frame; only Reach and PBVS take partial frames (ReachTask::computeControlLaw("
         "points, visible)): remove the occlusions or run Reach, got " +
         excerpt(valueText(scenarioKey("occlusions"), sc));
}

// ---------------------------------------------------------------------------------------------------
namespace {

// The recorder's summary, with the controller's own stage at the end (Controller::endStage()).
RunSummary summaryOf(const RunRecorder &recorder, const Controller &controller)
{
  RunSummary m = recorder.summary();
  m.stage = controller.endStage();
  return m;
}

} // namespace

RunSummary runServo(const Scenario &sc, Controller &controller, const RunOptions &options, const RowCallback &on_row)
{
  validateScenario(sc);
  if (!sc.occlusions.empty() && !controller.takesPartialFrames())
    throw Exception(vpException::badValue, partialFramesRefusal(controller.name(), sc));
  const vpHomogeneousMatrix cdMo = sc.desired_pose.matrix();
  const std::unique_ptr<Target> target = makeTarget(sc);
  const std::unique_ptr<Sensor> sensor = makeSensor(sc, *target, options.noise_stream);
  const std::unique_ptr<DepthSource> depth = makeDepthSource(sc, *target);
  SimulatedRobot robot(sc, options.noise_stream);
  RunRecorder recorder(sc, *target, options, on_row);

  ServoState state; // the controller's input; its desired part is the same at every iteration
  target->linearizeDesired(sensor->teach(cdMo), cdMo, state);
  Measurement m;
  DepthEstimate d;
  vpColVector v_sent(6, 0.0);
  // Frames that reach the controller late (robot.odometry.delay_frames: robot.h): each frame's features and depths,
  // queued at its exposure for frameLatency() periods.
  struct Arriving {
    ServoState state;
    DepthEstimate d;
    std::vector<bool> visible; // the dots the sensor measured in it (occlusions; empty: every dot)
  };
  std::deque<Arriving> arriving;
  Arriving current;
  // The frames at rest before the servo (servo.rest_frames - 1; iteration 0's frame is the last of them).
  for (unsigned int k = 1; k < sc.servo.rest_frames; ++k) {
    if (const std::optional<Stop> stop = sensor->measure(robot.cMo(), m)) {
      recorder.stop(*stop, 0, robot.cMo());
      return summaryOf(recorder, controller);
    }
    depth->atRest(m);
  }
  for (unsigned int it = 0; it < sc.servo.iterations; ++it) {
    // 1. The true pose: for the sensor, the "true" depths and the recorder's errors only.
    const vpHomogeneousMatrix cMo = robot.cMo();
    // 2.-4. Measure, depths, linearize.
    std::optional<Stop> stop = sensor->measure(cMo, m);
    recorder.noteRecoveries(m.recoveries);
    if (robot.frameLatency() == 0) // a late frame's visibility is noted when it reaches the controller (5.)
      recorder.noteVisibility(m.visible);
    if (!stop)
      stop = depth->estimate(it, m, cMo, v_sent, d);
    if (!stop) {
      state.s = m.s; // assigned in place: same sizes at every iteration, no allocation
      stop = target->linearize(m, d, controller.usesHessians(), state);
    }
    if (stop) {
      recorder.stop(*stop, it, cMo);
      break;
    }
    // 4b. A frame that reaches the controller late: the one exposed frameLatency() periods ago, if any yet (until
    // then the robot is sent nothing, and no row is recorded).
    const ServoState *given = &state;
    const DepthEstimate *given_d = &d;
    const std::vector<bool> *given_visible = &m.visible;
    if (robot.frameLatency() > 0) {
      arriving.push_back({state, d, m.visible});
      if (arriving.size() <= robot.frameLatency()) {
        v_sent = vpColVector(6, 0.0);
        robot.apply(v_sent);
        continue;
      }
      current = std::move(arriving.front());
      arriving.pop_front();
      given = &current.state;
      given_d = &current.d;
      given_visible = &current.visible;
      recorder.noteVisibility(*given_visible); // the row's frame's, not this exposure's
    }
    // 5. Control (with the robot's encoders read at this frame's exposure, for a controller that takes them; read as
    // the frame reaches it when it comes late).
    if (controller.usesMeasuredPose())
      controller.measurePose(robot.delayedReading()); // the reading at the exposure + D periods (robot.h)
    if (!given_visible->empty())
      controller.measureVisibility(*given_visible);
    const LawResult res = controller.step(*given);
    recorder.notePrediction(controller.predictedError());
    recorder.notePlannedExcursion(controller.plannedImageError());
    bool finite = res.v.size() == 6;
    for (unsigned int k = 0; k < res.v.size() && finite; ++k)
      finite = std::isfinite(res.v[k]);
    if (!finite) {
      recorder.stop({RunStatus::Diverged, "the law returned a non-finite twist"}, it, cMo);
      break;
    }
    // 6. Record, classify, move.
    const SaturatedTwist sent = robot.saturate(res.v);
    if (recorder.record(it, res, *given, cMo, *given_d, sent.saturated))
      break;
    if (const std::optional<Stop> end = controller.finished()) {
      recorder.finish(*end, it, cMo);
      break;
    }
    robot.apply(sent.v);
    v_sent = sent.v;
  }
  return summaryOf(recorder, controller);
}

RunSummary runServo(const Scenario &sc, const ControlLaw &law, const RunOptions &options, const RowCallback &on_row)
{
  LawController controller(law);
  return runServo(sc, controller, options, on_row);
}

// ---------------------------------------------------------------------------------------------------
std::string csvHeader(const Scenario &sc, bool predictions)
{
  const std::size_t n_features = featureCount(sc), n_points = depthCount(sc);
  std::string h = "iter,vx,vy,vz,wx,wy,wz";
  for (std::size_t k = 1; k <= n_features; ++k)
    h += ",e" + std::to_string(k);
  h += ",rank,t_err_mm,r_err_deg";
  for (int k = 1; k <= 6; ++k)
    h += ",sv" + std::to_string(k);
  for (std::size_t k = 1; k <= n_points; ++k)
    h += ",Z" + std::to_string(k);
  for (std::size_t k = 1; k <= n_points; ++k)
    h += ",Zerr" + std::to_string(k);
  h += ",saturated,e_norm,e_px";
  if (sc.measurement == MeasurementMode::Image && sc.target == TargetKind::Points)
    h += ",recoveries";
  if (predictions)
    h += ",pred_t_mm,pred_r_deg";
  if (!sc.occlusions.empty())
    for (std::size_t k = 1; k <= n_points; ++k)
      h += ",visible" + std::to_string(k);
  return h;
}

std::vector<double> csvValues(const IterationRow &r)
{
  std::vector<double> out;
  out.reserve(1 + r.v.size() + r.e.size() + 3 + r.sv.size() + r.Z.size() + r.Z_err.size() + 4);
  out.push_back(r.iter);
  out.insert(out.end(), r.v.begin(), r.v.end());
  out.insert(out.end(), r.e.begin(), r.e.end());
  out.push_back(r.rank);
  out.push_back(r.t_err_mm);
  out.push_back(r.r_err_deg);
  out.insert(out.end(), r.sv.begin(), r.sv.end());
  out.insert(out.end(), r.Z.begin(), r.Z.end());
  out.insert(out.end(), r.Z_err.begin(), r.Z_err.end());
  out.push_back(r.saturated ? 1.0 : 0.0);
  out.push_back(r.e_norm);
  out.push_back(r.e_px);
  if (r.recoveries)
    out.push_back(static_cast<double>(*r.recoveries));
  if (r.predicted)
    out.insert(out.end(), r.predicted->begin(), r.predicted->end());
  for (bool seen : r.visible)
    out.push_back(seen ? 1.0 : 0.0);
  return out;
}

std::string csvRow(const IterationRow &r)
{
  // formatNumber() of a whole number below 1e10 (iter, rank, saturated, recoveries) is its decimal digits, as
  // std::to_string.
  std::string s;
  bool first = true;
  for (double x : csvValues(r)) {
    if (!first)
      s += ',';
    s += formatNumber(x);
    first = false;
  }
  return s;
}

std::string summaryCsvHeader()
{
  return "status,iterations,t_err_mm,r_err_deg,e_norm,e_px,rank6_iterations,saturated_iterations,peak_v_mps,"
         "peak_w_dps,max_depth_err_mm";
}

std::string summaryCsvFields(const RunSummary &m)
{
  return toString(m.status) + "," + std::to_string(m.iterations) + "," + formatNumber(m.t_err_mm) + "," +
         formatNumber(m.r_err_deg) + "," + formatNumber(m.e_norm) + "," + formatNumber(m.e_px) + "," +
         std::to_string(m.rank6_iterations) + "," + std::to_string(m.saturated_iterations) + "," +
         formatNumber(m.peak_v_mps) + "," + formatNumber(m.peak_w_dps) + "," + formatNumber(m.max_depth_err_mm);
}

} // namespace hvs
