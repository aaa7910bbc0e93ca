/**
 * @file scenario.h
 * @brief The experiment as data: target, poses, camera, gains, saturation, noise and depth source of
 *        one servo run, loaded from a JSON file (data/paper-fig2.json is the paper's Section V).
 *
 * Every field has the paper's value as its default, so `Scenario{}` is the paper's experiment and a
 * file only needs the keys it changes; an unknown key is an error. The keys, with their types, units, ranges,
 * defaults and options, are the table of scenario_keys.h (scenarioKeys()); docs/scenario.md lists them, and
 * data/scenario.schema.json is their JSON Schema.
 *
 * Validation happens before any work (validateScenario()); each error throws hvs::Exception whose
 * message starts with the key and ends with the bad value, e.g.
 * `servo.lambda: must be a finite number > 0, got -1`.
 */
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpPoint.h>

#include <halleyvs/velocity_loop.h>

namespace hvs {

/// Where the depths Z used in L and in the Hessians come from.
enum class DepthMode {
  True,    ///< "true": the simulator's exact depth of each point (circle: L and H at the true pose)
  Desired, ///< "desired": Z* of each point, constant (circle: L = L*, H = H*)
  Pose     ///< "pose": estimated at each iteration from the noisy image (ThreePointPoseEstimator), as the paper;
           ///< point targets only
};

/// What the camera looks at.
enum class TargetKind {
  Points, ///< "points": image points (x, y) of 3-D points, analytic L and Hessians (point_features.h)
  Circle  ///< "circle": the ellipse (xc, yc, n20, n11, n02) of a 3-D circle, numerical L and Hessians
          ///< (numerical_features.h), measured by an ellipse fit to noisy contour points (ellipse_fit.h)
};

/// How the camera measures the target's features.
enum class MeasurementMode {
  Gaussian, ///< "gaussian": the exact projection plus Gaussian noise of noise.sigma_px (px) on u and v
  Image     ///< "image": 8-bit frames of white dots rendered by vpImageSimulator and tracked by vpDot2
            ///< (image_dot_sensor.h); point targets only
};

/// Where the image sensor's s* comes from.
enum class DesiredSource {
  Image, ///< "image": the mean of desired_frames rendered, tracked frames at the desired pose (teach-by-showing)
  Exact  ///< "exact": the exact projection at the desired pose
};

/// Where Reach's goal comes from (scenario key reach.goal, option --goal).
enum class GoalSource {
  Model, ///< "model": the desired pose cdMo, given (the default)
  Image, ///< "image": estimated from s* alone, taught from frames at rest at the desired pose (goalFromImage())
  Taught ///< "taught": ReachTask::teachDesiredPose() at the desired pose, then the servo from the initial pose
};

/// What Reach's filter predicts the motion between two frames with (scenario key reach.odometry, option --odometry;
/// reach_task.h).
enum class OdometrySource {
  Commanded, ///< "commanded": its own commanded twists, as if the robot executed each at once (the default)
  Declared,  ///< "declared": its commanded twists, with the robot's latency and lag declared (ReachParams)
  Measured   ///< "measured": the robot's measured pose fMc at each frame's exposure (its encoders; robot.h)
};

/// "commanded", "declared" or "measured".
std::string toString(OdometrySource source);
/// The OdometrySource named `name`; throws hvs::Exception naming `key` ("reach.odometry", "--odometry") otherwise.
OdometrySource odometrySourceFromString(const std::string &name, const std::string &key);

/// "true", "desired" or "pose".
std::string toString(DepthMode mode);
/// "model", "image" or "taught".
std::string toString(GoalSource source);
/// The GoalSource named `name`; throws hvs::Exception naming `key` ("reach.goal", "--goal") otherwise.
GoalSource goalSourceFromString(const std::string &name, const std::string &key);

/// "gaussian" or "image".
std::string toString(MeasurementMode mode);

/// Parses "gaussian" or "image". Throws hvs::Exception "<who>: unknown measurement '<text>' (...)".
MeasurementMode measurementModeFromString(const std::string &text, const std::string &who = "measurement");

/// "image" or "exact".
std::string toString(DesiredSource source);

/// Parses "true", "desired" or "pose". Throws hvs::Exception "<who>: unknown depth mode '<text>' (...)".
DepthMode depthModeFromString(const std::string &text, const std::string &who = "depth");

/// "points" or "circle".
std::string toString(TargetKind kind);

/// The LagModel named `name` ("continuous" or "per_frame", velocity_loop.h's toString()); throws hvs::Exception naming
/// `key` ("robot.lag_model", "--lag-model") otherwise.
LagModel lagModelFromString(const std::string &name, const std::string &key);

/// A pose cMo given as translation and theta-u rotation.
struct PoseSpec {
  std::array<double, 3> t{0.0, 0.0, 0.0};          ///< translation (m)
  std::array<double, 3> thetau_deg{0.0, 0.0, 0.0}; ///< theta-u rotation vector (deg)
  vpHomogeneousMatrix matrix() const;              ///< the homogeneous matrix (object frame to camera frame)
};

/// Pinhole camera without distortion: u = u0 + px x, v = v0 + py y.
struct CameraSpec {
  unsigned int width = 640;  ///< image width (px), in [1, 4096]
  unsigned int height = 480; ///< image height (px), in [1, 4096]
  double px = 800.0;         ///< focal length over pixel width (px), > 0
  double py = 800.0;         ///< focal length over pixel height (px), > 0
  double u0 = 320.0;         ///< principal point, column (px)
  double v0 = 240.0;         ///< principal point, row (px)
};

/// A circle target: centre, normal of its plane and radius in the target frame.
struct CircleSpec {
  std::array<double, 3> center{0.0, 0.0, 0.0}; ///< centre (m), finite
  std::array<double, 3> normal{0.0, 0.0, 1.0}; ///< normal of its plane, finite, non-zero (normalized on use)
  double radius = 0.05;                        ///< radius (m), finite, > 0
  /// Points of the contour the camera measures (each with the image noise) and fits the ellipse to, >= 5
  /// (a conic has 5 degrees of freedom). 36 = one every 10 degrees, a coarse edge tracker (vpMeEllipse).
  unsigned int contour_points = 36;
};

/// Gains and timing of the servo (paper Section V).
struct ServoSpec {
  double lambda = 0.5;         ///< gain of every law (1/s), > 0
  double lambda1 = 1.0;        ///< gain of the inner Newton step of K, Ks, Ki (dimensionless), > 0
  double svd_threshold = 1e-4; ///< relative SVD threshold of the pseudo-inverses, in (0, 1)
  double damping = 3e-3;       ///< damping mu of DLS, LM, KDLS, KiDLS (LawParams::damping), finite, >= 0
  double sampling_time = 0.04; ///< simulator sampling time (s), > 0
  /// Number of iterations (>= 1). 1500 x 0.04 s = 60 s = 30 time constants 1/lambda: the exponential
  /// part of every law is over (e^-30), so what remains at the end is the behaviour at the singularity.
  unsigned int iterations = 1500;
  /// Frames measured with the camera at rest at the initial pose before the servo starts, the first frame of
  /// iteration 0 included, >= 1. The pose filter (depth "pose") is initialised from their mean
  /// (ThreePointPoseEstimator::initialize(frames, ...)); 1: from iteration 0's frame alone. The other depth sources
  /// ignore them, but the image noise they draw shifts the stream of the servo's frames.
  unsigned int rest_frames = 1;
};

/// Velocity saturation of vpSimulatorCamera (vpRobot::saturateVelocities scales the whole twist).
struct SaturationSpec {
  double max_translation = 1.0;   ///< max |v_i|, each translation axis (m/s), > 0; the simulator's default
  double max_rotation_deg = 90.0; ///< max |w_i|, each rotation axis (deg/s), > 0; the simulator's default
};

/// Gaussian image noise added to each pixel coordinate of each point.
struct NoiseSpec {
  /// Standard deviation (px), >= 0. The paper gives none; 0.1 px is the typical accuracy of the centroid of
  /// a white dot of some ten pixels in diameter on a black background, the paper's target.
  double sigma_px = 0.1;
  std::uint64_t seed = 1; ///< seed of the noise generator (see simulation.h for the stream scheme)
};

/**
 * @brief image.light (issue 44): the light a lab's camera records, each pixel's gray level (the card, the room and
 *        the dots alike, before the blur and the noise) times the gain g(u, v, frame) = gradient(u, v) vignette(u, v)
 *        flicker(frame) (dot_renderer.h gives each factor's closed form). All at their defaults: no factor, every
 *        frame what it was before the keys existed, byte for byte.
 */
struct LightSpec {
  /// image.light.gain_min, gain_max: the gain at the frame's two ends along the direction (> 0, finite, at most 4),
  /// linear between; 1 and 1: none
  double gain_min = 1.0;
  double gain_max = 1.0; ///< see gain_min
  /// image.light.direction_deg: the direction in which the gain rises from gain_min to gain_max, in the image (deg,
  /// from +u towards +v): 0 left to right, 90 top to bottom
  double direction_deg = 0.0;
  /// image.light.vignetting: the fraction of the light lost at the frame's farthest corner from the principal
  /// point, falling as the square of the distance from it, in [0, 0.9]; 0: none
  double vignetting = 0.0;
  /// image.light.flicker: the amplitude of a flicker of the global gain, 1 + a sin(2 pi f t), t the frame's
  /// exposure time (frame k: k servo.sampling_time), in [0, 0.9]; 0: none
  double flicker = 0.0;
  /// image.light.flicker_hz: its frequency f (Hz), > 0, as the frames see it: a frame is an instant, so a light at a
  /// multiple of the frame rate (100 Hz mains at 25 Hz) shows none; 10 Hz is the beat a 30 Hz camera sees under 50 Hz
  /// mains
  double flicker_hz = 10.0;
  /// Whether any factor is set.
  bool any() const { return gain_min != 1.0 || gain_max != 1.0 || vignetting != 0.0 || flicker != 0.0; }
};

/// The image sensor (measurement "image"): the frames of white disks on a black plane and how they are tracked.
struct ImageSpec {
  /// Radius of each white disk on the target (m), > 0. 3.75 mm is a dot 12 px across at the paper's desired pose
  /// (0.5 m, px = 800): large enough for vpDot2 and for a centroid of some 0.1 px, far from the 96 px between dots.
  double dot_radius = 0.00375;
  /// Standard deviation of the Gaussian noise added to each gray level (0..255), >= 0. The default gives the
  /// tracked centroid a standard deviation of 0.1 px at the desired pose, the Gaussian sensor's default (README,
  /// docs/image-measurement.md: 35 before issue 22, when vpDot2's threshold drifted to about 168).
  double intensity_sigma = 50.0;
  double blur_sigma_px = 0.0;       ///< std of the Gaussian blur of the frame (px), >= 0; 0: no blur
  unsigned int desired_frames = 25; ///< frames averaged at the desired pose to record s* (desired "image"), >= 1
  DesiredSource desired = DesiredSource::Image; ///< where s* comes from
  /// image.centroid: false ("binarised"), vpDot2's centroid of the dot's pixels within its gray levels, the paper's
  /// chain; true ("gray-level"), hvs::DotTracker's first moment of the gray levels above the background
  /// (dot_tracker.h, step 5: without the binarisation's bias, docs/image-measurement.md)
  bool gray_level_centroid = false;
  /// with gray_level_centroid: DotTrackerParams::centroid_edge_fit (image.centroid "gray-level": the fitted edge's
  /// centre first, issue 44); false ("moment"): the first moment alone, as before issue 44
  bool edge_fit = true;
  /// image.card_margin: the dots on a black card that ends this far beyond their edges (m), in (0, 0.1], in front of
  /// a bright room (room_gray): the card is the points' convex hull grown by dot_radius + card_margin
  /// (dot_renderer.h). 0 (the default): no card, the plane black everywhere; written back only when set.
  double card_margin = 0.0;
  /// Whether there is a card (card_margin > 0).
  bool hasCard() const { return card_margin > 0.0; }
  /// image.room_gray: the room's gray level beyond the card (0..255), with card_margin only. The chain's tracker
  /// then holds the gray levels [(room_gray + 256) / 2, 255] (image_dot_sensor.h) instead of [128, 255].
  unsigned int room_gray = 200;
  /// image.room_image: with a card, a picture (a PGM or PNG file, read as 8-bit gray by vpImageIo) on the target's
  /// plane beyond the card instead of the uniform room: a painting on the wall the card hangs on, room_image_width
  /// wide, centred on the points' centroid, its rows along the plane's second axis (dot_renderer.h); beyond it the
  /// uniform room. Empty (the default): none
  std::string room_image;
  double room_image_width = 0.5; ///< image.room_image_width: the picture's width on the plane (m), > 0
  LightSpec light;               ///< image.light: the light the camera records (issue 44)
  /// Whether any factor of the light is set.
  bool hasLight() const { return light.any(); }
};

/**
 * @brief The robot's odometry error: the twist the robot executes is not the one commanded. Drawn once per run:
 *        eps_j ~ N(0, scale_error) (j = 1..6) and a unit axis a (uniform on the sphere); the robot applies
 *        v_applied = blockdiag(R, R) diag(1 + eps) v_commanded, R the rotation of hand_eye_deg about a (a hand-eye
 *        calibration error). The pose filter and every controller only get v_commanded. 0, 0: perfect odometry.
 */
struct OdometrySpec {
  double scale_error = 0.0;  ///< std of the relative scale error of each twist component (fraction), in [0, 0.5]
  double hand_eye_deg = 0.0; ///< angle of the hand-eye rotation error (deg), finite, in [0, 180]
  /// std of the encoders' kinematic error (fraction, finite, in [0, 0.5]): the measured pose's increments carry a
  /// constant relative error kappa_j ~ N(0, kinematic_error) on each component (robot.h)
  double kinematic_error = 0.0;
  /// The encoders' delay (frames, finite, in [-25, 25]): the pose given with a frame is the one read D periods after
  /// its exposure, when the frame reaches the controller ceil(D) periods after it (simulation.h's loop; robot.h); D <
  /// 0: the pose read -D periods before the exposure (older than the frame), the frame given at once
  double delay_frames = 0.0;
};

/// The intrinsics a task is told (its calibration), apart from the camera's own (CameraSpec).
struct TaskCameraSpec {
  double px = 800.0; ///< focal length over pixel width (px), > 0
  double py = 800.0; ///< focal length over pixel height (px), > 0
  double u0 = 320.0; ///< principal point, column (px), finite
  double v0 = 240.0; ///< principal point, row (px), finite
};

/**
 * @brief How Reach (and PBVS) learn their goal (reach_task.h, taught_goal.h), and what they are told of the robot and
 *        the camera. The teaching happens at the desired pose before the run, with its own noise stream and its own
 *        draw of the odometry error; the run's iterations count the servo from the initial pose only. Every error is
 *        measured against the true desired pose.
 */
struct ReachSpec {
  GoalSource goal = GoalSource::Model;                 ///< where the goal comes from
  OdometrySource odometry = OdometrySource::Commanded; ///< what the filter predicts the motion with
  /// The camera's intrinsics as the task is told them (reach.camera); none: the camera's own (a perfect calibration).
  /// The task converts the measured pixels with these.
  std::optional<TaskCameraSpec> camera;
  /// What the task is told of its focal length (ReachParams::focal_sigma): 1 sigma of its relative error, in [0, 0.5];
  /// 0 (the default): known exactly, as the simulated camera is unless reach.camera says otherwise.
  double focal_sigma = 0.0;
  /// What the task is told of its encoders' time offset (ReachParams::time_offset_sigma, s), in [0, 1]; 0 (the
  /// default): stamped with the exposure, as the simulated robot's are unless they are delayed.
  double time_offset_sigma = 0.0;
  unsigned int teach_frames = 500;       ///< frames at rest at the desired pose for s* (image, taught), >= rest_frames
  unsigned int teach_iterations = 40000; ///< the teaching's own limit of iterations (taught), >= 1
};

/// The robot (vpSimulatorCamera) beyond its saturation: its dynamics (velocity_loop.h) and its odometry.
struct RobotSpec {
  OdometrySpec odometry;           ///< its odometry error
  unsigned int latency_frames = 0; ///< a command is executed this many frames after it was computed, in [0, 1000]
  double time_constant_s = 0.0;    ///< the first-order lag of the executed twist (s), finite, in [0, 10]; 0: none
  /// How the lag is applied: continuously, or once per frame and held over the period (velocity_loop.h)
  LagModel lag_model = LagModel::Continuous;
};

/**
 * @brief Something passes between the camera and the target (scenario key occlusions, option --hide): dot `dot` is
 *        hidden from iteration `from` for `frames` iterations, [from, from + frames). A hidden dot is not measured:
 *        the point sensors do not report it, the image sensor paints a black disc over its image and its tracker
 *        reports it hidden (simulation.h). Iteration 0 (and the frames at rest before it) sees every dot: the tracker
 *        and the filters start there.
 */
struct Occlusion {
  unsigned int dot = 0;    ///< the dot (1-based, in the order of target.points); 0: every dot
  unsigned int from = 1;   ///< the first iteration hidden, >= 1 (the CSV's iter)
  unsigned int frames = 1; ///< how many iterations, >= 1
  /// Whether it hides dot `i` (0-based) at iteration `it`.
  bool hides(std::size_t i, unsigned int it) const
  {
    return (dot == 0 || dot == i + 1) && it >= from && it - from < frames;
  }
  /// The same dot, from the same iteration, for as many frames.
  bool operator==(const Occlusion &o) const { return dot == o.dot && from == o.from && frames == o.frames; }
};

/// One experiment. The defaults are the paper's (Section V; noise level and iterations chosen, see above).
struct Scenario {
  TargetKind target = TargetKind::Points; ///< which of target_points and circle is the target
  /// Target points in the target frame (m): the right isosceles triangle of legs 0.06 m. Empty for a circle.
  std::vector<std::array<double, 3>> target_points{{0.0, 0.0, 0.0}, {0.06, 0.0, 0.0}, {0.0, 0.06, 0.0}};
  CircleSpec circle;                                              ///< the target when target == TargetKind::Circle
  PoseSpec desired_pose{{0.0, 0.0, 0.5}, {0.0, 0.0, 0.0}};        ///< cdMo: parallel at 0.5 m, point 1 on the axis
  PoseSpec initial_pose{{0.0022, 0.001, 0.501}, {0.8, 0.4, 0.6}}; ///< cMo at the start: the paper's p_i
  CameraSpec camera;                                              ///< the camera's intrinsics and image size
  ServoSpec servo;                                                ///< the law, its gains and the iterations
  SaturationSpec saturation;                                      ///< the simulator's velocity limits
  NoiseSpec noise;                                                ///< the image noise and its seed
  DepthMode depth = DepthMode::Pose; ///< the paper estimates the depths with a pose estimation
  /// How the features are measured. With "image", noise.sigma_px adds no noise: it is the measurement's nominal
  /// sigma that the pose filter and the classification (StatusCriteria) assume.
  MeasurementMode measurement = MeasurementMode::Gaussian;
  ImageSpec image; ///< the image sensor, when measurement is "image"
  RobotSpec robot; ///< the robot's odometry error (perfect by default)
  ReachSpec reach; ///< how Reach learns its goal
  /// What hides dots for a while (Occlusion), in any order, overlapping or not; none by default. Only the
  /// controllers that take partial frames (Reach, PBVS) run with them.
  std::vector<Occlusion> occlusions;
};

/**
 * @brief Checks every field (ranges, finiteness, >= 3 non-collinear target points or a valid circle, every
 *        point / contour point in front of the camera and inside the image, [0, width) x [0, height) px, at the
 *        initial and at the desired pose (a scenario that cannot start), depth "pose" only with points).
 *
 * Throws hvs::Exception whose message names the key and the bad value.
 */
void validateScenario(const Scenario &scenario);

/**
 * @brief Parses a scenario from JSON text; missing keys keep their defaults, then validateScenario().
 *
 * Throws hvs::Exception on invalid JSON ("<source>: invalid JSON: ..."), an unknown key
 * ("<source>: unknown key 'servo.lamda'"), a wrong type ("<source>: servo.lambda: expected a number,
 * got \"0.5\"") or an invalid value.
 */
Scenario parseScenario(const std::string &json_text, const std::string &source = "scenario");

/// The point target as vpPoints (object frame, in measurement order): what the core's functions take.
std::vector<vpPoint> targetPoints(const Scenario &scenario);

/// The scenario's camera as ViSP's vpCameraParameters (px, py, u0, v0, no distortion).
vpCameraParameters cameraParameters(const Scenario &scenario);
/// The intrinsics Reach is told (reach.camera), or the camera's own when none are given.
vpCameraParameters taskCameraParameters(const Scenario &scenario);

/// The largest scenario file loadScenario() reads (bytes): 4 MiB, some 60 times a scenario of the most target
/// points (1000), each written on lines of its own, and room for the hostile inputs' 1-MB values, which
/// parseScenario() refuses with a short message.
constexpr std::size_t kMaxScenarioBytes = 1 << 22;

/// Reads and parses a scenario file. Throws hvs::Exception if the file cannot be read or is longer than
/// kMaxScenarioBytes (checked while reading: /dev/zero fails at once; readFileBounded()), or as parseScenario().
Scenario loadScenario(const std::string &path);

/// The scenario as JSON text with every key (what loadScenario() reads back to the same values).
std::string scenarioToJson(const Scenario &scenario);

/**
 * @brief Command-line overrides of a scenario: values for options of the table of keys (ScenarioKey::option in
 *        scenario_keys.h: "--lambda", "--iterations", ...), each replacing its key's value. The setter is the key's
 *        type: number() a Number key, integer() an Integer key (any long long: applyOverrides() checks the range),
 *        seed() a Seed key, name() a Name key, occlusions() an OcclusionList key (each [dot, from, frames] any long
 *        long, checked likewise); another option or type throws hvs::Exception.
 */
class ScenarioOverrides
{
public:
  /// One option's value (the member of its type).
  struct Value {
    double number = 0.0;    ///< number()'s
    long long integer = 0;  ///< integer()'s
    std::uint64_t seed = 0; ///< seed()'s
    std::string name;       ///< name()'s
    /// occlusions()'s: [dot, from, frames] each, in the order given, and the text each was read from (for messages)
    std::vector<std::array<long long, 3>> occlusions;
    std::vector<std::string> occlusion_texts; ///< occlusions()'s texts ("2:60:15"), one per entry
    std::string path;                         ///< path()'s
  };
  void number(const std::string &option, double value);           ///< a Number key's option ("--lambda")
  void integer(const std::string &option, long long value);       ///< an Integer key's option ("--iterations")
  void seed(const std::string &option, std::uint64_t value);      ///< a Seed key's option ("--seed")
  void name(const std::string &option, const std::string &value); ///< a Name key's option ("--depth")
  /// An OcclusionList key's option ("--hide"): the whole list, each entry [dot, from, frames] and the text it was
  /// given as (`texts`, one per entry, or empty), which a refusal quotes.
  void occlusions(const std::string &option, const std::vector<std::array<long long, 3>> &value,
                  const std::vector<std::string> &texts = {});
  void path(const std::string &option, const std::string &value); ///< a Path key's option ("--room-image")
  /// The value given to `option`, or nullptr.
  const Value *find(const std::string &option) const;

private:
  std::map<std::string, Value> values_;
};

/// The picture of image.room_image as 8-bit gray (vpImageIo::read: PGM, PNG); throws hvs::Exception naming the key
/// and the file when it cannot be read or is empty.
vpImage<unsigned char> readRoomImage(const std::string &file);

/**
 * @brief Applies the overrides in the order of the table of keys, then validates the result. A bad override throws
 *        hvs::Exception naming the option, e.g. `--lambda: must be a finite number > 0, got nan`.
 */
void applyOverrides(Scenario &scenario, const ScenarioOverrides &overrides);

} // namespace hvs
