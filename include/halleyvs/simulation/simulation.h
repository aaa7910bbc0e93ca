/**
 * @file simulation.h
 * @brief One closed-loop run of a control law on the simulated eye-in-hand camera of a Scenario, its
 *        per-iteration rows, the classification of how it ended, and the files the apps write.
 *
 * The loop (runServo()) is a pipeline of parts, one file each. Before the first iteration the sensor records s*
 * (Sensor::teach()) and the target linearizes it (L*, H*). Then at iteration n = 0, 1, ...:
 *   1. pose: the true cMo = wMc^-1 of vpSimulatorCamera (SimulatedRobot, robot.h; wMo = identity, the run starts
 *      at the initial pose); only the sensor, the "true" depth source and the recorder read it;
 *   2. measure: the sensor (sensor.h) gives s and the image points: exact projection plus Gaussian noise, a
 *      circle's noisy contour and the ellipse fitted to it, or a rendered frame tracked by vpDot2;
 *   3. depths: the depth source (depth_source.h): the simulator's Z, the constant Z*, or the pose filter
 *      (ThreePointPoseEstimator, initialised at n = 0 with the desired pose as prior, then predicted with the
 *      twist sent at n - 1);
 *   4. linearize: the target (target.h) gives L and H at the measurement and those depths: analytic for points,
 *      numerical for a circle (at the depth source's pose; L*, H* with "desired"; H left zero for a controller
 *      that does not read it);
 *   5. control: v = controller.step(state) (controller.h; a law through LawController). With encoders read late
 *      (robot.odometry.delay_frames D > 0, robot.h) the frame reaches the controller ceil(D) periods after its
 *      exposure: the state of steps 2-4 is queued, the controller steps on the one exposed ceil(D) iterations ago
 *      with the encoders' reading at that exposure + D periods (SimulatedRobot::delayedReading()), and until the
 *      first frame arrives the robot is sent nothing and no row is recorded (the rows' pose errors are the pose's
 *      now, their features the frame's). With D < 0 (a pose older than its frame) the frame reaches it at once,
 *      with the reading D periods before its exposure;
 *   6. record and move: the row of iteration n is delivered and classified (RunRecorder, run_recorder.h); v is
 *      saturated exactly as vpSimulatorCamera does (vpRobot::saturateVelocities, one scale for the whole twist)
 *      and applied, with the robot's odometry error (robot.odometry, robot.h); the depth source gets the
 *      commanded, saturated twist, never the applied one.
 * A part that cannot go on (a point out of the image, a lost dot, a failed fit, a non-finite depth or twist) ends
 * the run with its Stop.
 *
 * Occlusions (scenario key occlusions, point targets): at the iterations an occlusion gives, the sensor does not
 * measure the hidden dots (sensor.h: the point sensors report their last measured point, the image sensor paints a
 * black disc over them and its tracker reports them hidden); Measurement::visible says which dots were measured, and
 * the loop gives it to the pose filter ("pose" depths: the visible points correct, the motion predicts the rest) and
 * to the controller (Controller::measureVisibility(): Reach and PBVS give it to ReachTask::computeControlLaw(points,
 * visible)). Every other law needs every point in every frame: runServo() refuses the scenario for them
 * (partialFramesRefusal()). The rows' e, e_px, L and Z read what the sensor reported for a hidden dot; the CSV gets
 * the columns visible1..visibleN (1: measured).
 *
 * The pose errors are those of cdMc = cdMo * cMo^-1; for a circle, whose image does not change when the camera
 * turns about the circle's axis, of the closest pose modulo that rotation (poseErrors()).
 *
 * Noise stream: the generator of a run is std::mt19937_64 seeded with
 * splitmix64(splitmix64(noise.seed) ^ RunOptions::noise_stream). Each iteration draws, for each point
 * in order, two 53-bit uniforms (u1 in (0, 1], u2 in [0, 1)) and turns them by Box-Muller into
 * (n_u, n_v) = sqrt(-2 ln u1) (cos 2 pi u2, sin 2 pi u2). A circle draws a pair per contour point instead.
 * std::normal_distribution is not used: its algorithm is implementation-defined, this is not, so a seed gives the same
 * CSV with any standard library. The draws do not depend on the law, so all laws of one seed see the same noise.
 */
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>

#include <halleyvs/control_law.h>
#include <halleyvs/format_number.h>
#include <halleyvs/output_file.h> // the apps write their results through hvs::OutputFile
#include <halleyvs/simulation/controller.h>
#include <halleyvs/simulation/run_status.h>
#include <halleyvs/simulation/scenario.h>

namespace hvs {

/**
 * @brief Runs `controller` on `scenario` (see the file comment): the loop of the parts sensor.h, depth_source.h,
 *        target.h, controller.h, robot.h and run_recorder.h.
 *
 * Precondition: scenario valid (validateScenario() is called and throws hvs::Exception otherwise); without occlusions,
 * or a controller that takes partial frames (Controller::takesPartialFrames(); throws hvs::Exception otherwise).
 */
RunSummary runServo(const Scenario &scenario, Controller &controller, const RunOptions &options = {},
                    const RowCallback &on_row = {});

/// The refusal of a scenario with occlusions for a controller that needs every point (`law`, its name): "occlusions:
/// law C needs every point in every frame; only Reach and PBVS take partial frames ..., got [[2, 60, 15]]".
std::string partialFramesRefusal(const std::string &law, const Scenario &scenario);

/// runServo() of the stateless `law` (LawController). Its gains are its own (build it with lawParams()).
RunSummary runServo(const Scenario &scenario, const ControlLaw &law, const RunOptions &options = {},
                    const RowCallback &on_row = {});

/// The scenario's gains as LawParams (lambda, lambda1, svd_threshold, damping).
LawParams lawParams(const Scenario &scenario);

/// Number k of features of the scenario's target: 2N for N points, 5 for a circle.
std::size_t featureCount(const Scenario &scenario);
/// Number of depths of a row (IterationRow::Z): N for N points, 1 for a circle (its centre).
std::size_t depthCount(const Scenario &scenario);

/// The exact features s of the target seen from cMo, no noise: (x1, y1, ..., xN, yN) as vpFeaturePoint, or
/// (xc, yc, n20, n11, n02) as vpFeatureEllipse. Precondition: every (contour) point in front of the camera.
vpColVector targetFeatures(const Scenario &scenario, const vpHomogeneousMatrix &cMo);

/**
 * @brief The pixel scale of each feature, for IterationRow::e_px, from the desired features s*.
 *
 * Points: (px, py, px, py, ...). Ellipse: (px, py, f / sqrt(n20*), f / sqrt(m*), f / sqrt(n02*)) with
 * f = sqrt(px py) and m* = (n20* + n02*) / 2: a circle of image radius r has n20 = r^2 / 4, so a change dn20 moves
 * its contour by dr = dn20 / sqrt(n20) (likewise a shear dn11 stretches its diagonals by dn11 / sqrt(m)).
 */
std::vector<double> featurePixelScales(const Scenario &scenario);

/// Whether every target point is in front of the camera at cMo (Z > 0); for a circle, every point of the
/// circle (CameraCircle::smallestDepth() > 0), as validateScenario() checks it.
bool targetInFront(const Scenario &scenario, const vpHomogeneousMatrix &cMo);

/**
 * @brief Translation (mm) and rotation (deg) of cdMc = cdMo * cMo^-1. For a circle target, of the pose closest
 *        in rotation among those the image cannot tell from cMo (cMo turned about the circle's axis by any phi):
 *        phi in closed form, the maximum of trace(R_d R_phi^T R^T).
 */
void poseErrors(const Scenario &scenario, const vpHomogeneousMatrix &cdMo, const vpHomogeneousMatrix &cMo,
                double &t_err_mm, double &r_err_deg);

/**
 * @brief The camera image of the target seen from cMo: black background, each point a white disc of
 *        radius dot_radius_m (metres, on the target), anti-aliased by 4 x 4 supersampling; a circle target is
 *        drawn as its white filled ellipse.
 */
vpImage<unsigned char> renderDots(const Scenario &scenario, const vpHomogeneousMatrix &cMo,
                                  double dot_radius_m = 0.004);

// ---- Writing results (locale-independent, byte-identical for identical values) ----

/// Header of the per-iteration CSV: iter,vx..wz,e1..ek,rank,t_err_mm,r_err_deg,sv1..sv6,Z1..Zn,
/// Zerr1..Zerrn (m),saturated,e_norm,e_px, for k = featureCount() and n = depthCount(); in image mode
/// (measurement "image") then recoveries (IterationRow::recoveries); with `predictions` (a controller that
/// predicts, Controller::predicts(): Reach, PBVS) pred_t_mm,pred_r_deg (IterationRow::predicted); with occlusions
/// (scenario key occlusions) last visible1..visibleN (IterationRow::visible).
std::string csvHeader(const Scenario &scenario, bool predictions = false);
/// The values of one row in the order of csvHeader(): what csvRow() formats and the Python module's run_servo()
/// returns as columns (iter, rank, saturated and recoveries as whole numbers; recoveries and the predictions when
/// the row has them).
std::vector<double> csvValues(const IterationRow &row);
/// One row of that CSV (no trailing newline): formatNumber() of each of csvValues().
std::string csvRow(const IterationRow &row);

/// Columns of a summary: status,iterations,t_err_mm,r_err_deg,e_norm,e_px,rank6_iterations,
/// saturated_iterations,peak_v_mps,peak_w_dps,max_depth_err_mm.
std::string summaryCsvHeader();
/// A summary's values in the order of summaryCsvHeader().
std::string summaryCsvFields(const RunSummary &summary);

} // namespace hvs
