// hvs-bench: the cost of each control law, of ViSP's vpServo for the same classical laws, of the point
// features, of one pose-filter update and of one closed-loop iteration, on Google Benchmark.
//
//   hvs-bench                                             # everything, console table
//   hvs-bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
//             --benchmark_format=json > bench.json        # (one line) what the README's table is made from
//   /usr/bin/python3 apps/hvs-bench/ratios.py bench.json  # the table of ratios
//   apps/hvs-bench/callgrind.sh build-bench 'BM_Law/C/initial' '*LawC::compute*'  # instruction counts
//
// Benchmarks (all on the paper's scenario, hvs::Scenario{}):
//   BM_Law/<name>/<state>      hvs::makeLaw(name)->compute(state), the state already built
//   BM_vpServo/<D|C|M>/<state> vpServo::computeControlLaw() for the same law on the same state, the three
//                              vpFeaturePoints updated by buildFrom(x, y, Z) before each call, as a user's loop does
//   BM_PointHessians           hvs::stackPointFeatures() of three points: s, the 6 x 6 L and the six Hessians
//   BM_Pose                    one hvs::ThreePointPoseEstimator::update() (the depth estimation step of the loop)
//   BM_LoopIteration/<name>/<depth>  one iteration of hvs::runServo() (projection, noise, depth, law, row,
//                              saturation, simulator step; no file output), depth "true" (the simulator's Z) or
//                              "pose" (the pose filter); see loopIteration() for how it is timed.
//   BM_LoopIteration/<name>/image  the same with measurement "image" (depth true): each frame rendered by
//                              vpImageSimulator, noised, and its three dots tracked by vpDot2 (image_dot_sensor.h).
//   BM_LoopIteration/<name>/circle  the same on the centered circle (data/centered-circle.json: the paper's poses,
//                              a circle target, depth true): 36 contour points, the ellipse fit, and numerical L
//                              (and H for the laws that use them, ControlLaw::usesHessians()) at every iteration.
// where <state> is
//   initial  the camera at the paper's initial pose (rank 6, e about 12 px), exact image, true depths;
//   desired  the camera at the paper's singular desired pose (L* of rank 5), the image moved by a fixed
//            pattern of 0.1 px (what the loop sees there under noise, e != 0), true depths.
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <time.h> // NOLINT(modernize-deprecated-headers): clock_gettime() is POSIX, declared here only

#include <benchmark/benchmark.h>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpPoint.h>
#include <visp3/visual_features/vpFeaturePoint.h>
#include <visp3/vs/vpServo.h>

#include <halleyvs/control_law.h>
#include <halleyvs/point_features.h>
#include <halleyvs/pose_estimator.h>
#include <halleyvs/simulation/scenario.h>
#include <halleyvs/simulation/simulation.h>

namespace {

// ---------------------------------------------------------------------------------------------------
// The two states.

struct BenchState {
  std::string name;
  std::vector<hvs::ImagePoint> current; // measured x, y and the depth used
  std::vector<hvs::ImagePoint> desired; // exact, at the desired pose
  hvs::ServoState servo;                // built from the two above
};

std::vector<hvs::ImagePoint> projectPoints(const hvs::Scenario &sc, const vpHomogeneousMatrix &cMo)
{
  std::vector<hvs::ImagePoint> pts;
  for (const auto &p : sc.target_points) {
    vpPoint P(p[0], p[1], p[2]);
    P.track(cMo);
    pts.push_back({P.get_x(), P.get_y(), P.get_Z()});
  }
  return pts;
}

BenchState makeState(const std::string &name, bool at_desired)
{
  const hvs::Scenario sc;
  BenchState st;
  st.name = name;
  st.desired = projectPoints(sc, sc.desired_pose.matrix());
  st.current = projectPoints(sc, at_desired ? sc.desired_pose.matrix() : sc.initial_pose.matrix());
  if (at_desired) {
    // A fixed image perturbation of 0.1 px per coordinate, in varied directions.
    const double d[3][2] = {{0.1, -0.1}, {-0.1, -0.1}, {0.1, 0.1}};
    for (std::size_t i = 0; i < st.current.size(); ++i) {
      st.current[i].x += d[i % 3][0] / sc.camera.px;
      st.current[i].y += d[i % 3][1] / sc.camera.py;
    }
  }
  const hvs::PointFeatures c = hvs::stackPointFeatures(st.current);
  const hvs::PointFeatures s = hvs::stackPointFeatures(st.desired);
  st.servo = {c.s, s.s, c.L, s.L, c.H, s.H};
  return st;
}

const std::vector<BenchState> &states()
{
  static const std::vector<BenchState> all = {makeState("initial", false), makeState("desired", true)};
  return all;
}

// ---------------------------------------------------------------------------------------------------
// The laws, and vpServo for D, C and M.

void lawCompute(benchmark::State &bs, const std::string &law_name, const BenchState &st)
{
  const std::unique_ptr<hvs::ControlLaw> law = hvs::makeLaw(law_name, hvs::lawParams(hvs::Scenario{}));
  const hvs::ServoState &state = st.servo;
  unsigned int rank = 0;
  for (auto _ : bs) {
    hvs::LawResult r = law->compute(state);
    benchmark::DoNotOptimize(r.v.data);
    rank = r.rank;
    benchmark::ClobberMemory();
  }
  bs.counters["rank"] = rank;
}

void vpServoCompute(benchmark::State &bs, vpServo::vpServoIteractionMatrixType type, const BenchState &st)
{
  const std::size_t n = st.current.size();
  std::vector<vpFeaturePoint> p(n), pd(n);
  vpServo task;
  task.setServo(vpServo::EYEINHAND_CAMERA);
  task.setInteractionMatrixType(type, vpServo::PSEUDO_INVERSE);
  task.setLambda(hvs::Scenario{}.servo.lambda);
  task.setPseudoInverseThreshold(hvs::Scenario{}.servo.svd_threshold);
  for (std::size_t i = 0; i < n; ++i) {
    p[i].buildFrom(st.current[i].x, st.current[i].y, st.current[i].Z);
    pd[i].buildFrom(st.desired[i].x, st.desired[i].y, st.desired[i].Z);
    task.addFeature(p[i], pd[i]);
  }
  for (auto _ : bs) {
    for (std::size_t i = 0; i < n; ++i)
      p[i].buildFrom(st.current[i].x, st.current[i].y, st.current[i].Z);
    vpColVector v = task.computeControlLaw();
    benchmark::DoNotOptimize(v.data);
    benchmark::ClobberMemory();
  }
  bs.counters["rank"] = task.getTaskRank();
}

// ---------------------------------------------------------------------------------------------------
// Point features and the pose filter.

void pointHessians(benchmark::State &bs)
{
  const std::vector<hvs::ImagePoint> &pts = states()[0].current;
  for (auto _ : bs) {
    hvs::PointFeatures f = hvs::stackPointFeatures(pts);
    benchmark::DoNotOptimize(f.H.data());
    benchmark::ClobberMemory();
  }
}

// One update of the filter: initialised on the image of the paper's initial pose with the desired pose as
// prior (as runServo does at iteration 0), then updated with the twist law C gives there and the same image
// at each call, as the loop does when the camera hardly moves between frames. The cost of an update does not
// depend on the values (one Gauss-Newton iteration, fixed sizes).
void poseUpdate(benchmark::State &bs)
{
  const hvs::Scenario sc;
  std::vector<vpPoint> target;
  for (const auto &p : sc.target_points)
    target.emplace_back(p[0], p[1], p[2]);
  hvs::PoseEstimatorParams ep;
  ep.sigma_image = sc.noise.sigma_px / std::sqrt(sc.camera.px * sc.camera.py); // as runServo
  hvs::ThreePointPoseEstimator est(target, ep);
  const BenchState &st = states()[0];
  std::vector<std::array<double, 2>> xy;
  for (const hvs::ImagePoint &p : st.current)
    xy.push_back({p.x, p.y});
  est.initialize(xy, sc.desired_pose.matrix());
  const vpColVector v = hvs::makeLaw("C")->compute(st.servo).v;
  for (auto _ : bs) {
    vpHomogeneousMatrix cMo = est.update(v, sc.servo.sampling_time, xy);
    benchmark::DoNotOptimize(cMo.data);
    benchmark::ClobberMemory();
  }
}

// ---------------------------------------------------------------------------------------------------
// One closed-loop iteration.
//
// runServo() runs a whole servo run, so one benchmark iteration is one run of the paper's scenario
// (1500 iterations, 0.1 px noise), with the default RunOptions (no early stop). Its row callback reads the
// clocks at the first row and at the last one: in between lie exactly rows - 1 full iterations of the loop
// (the end of iteration n: classification, saturation, simulator step; then iteration n + 1: pose of the
// camera, projection, noise, depth, s, L and H, law, row). So neither the set-up of a run nor the filter's
// initialisation on the first frame (200 Monte-Carlo re-solutions) is in the per-iteration time, and the
// clocks are read twice per run only. Counters:
//   per_iteration       mean CPU time of one loop iteration (s, this thread), the figure to compare with the
//                       CPU time of BM_Law (a shared machine's load inflates wall-clock times)
//   per_iteration_real  the same in wall-clock time (s)
//   rows                rows delivered per run (1500 unless the run diverged)
// and items_per_second counts rows per second of whole runs, set-up and first frame included.
struct Clocks {
  double cpu = 0.0, real = 0.0; // s
  static Clocks now()
  {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    const auto wall = std::chrono::steady_clock::now().time_since_epoch();
    return {static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec),
            std::chrono::duration<double>(wall).count()};
  }
};

// The scenario of BM_LoopIteration/<law>/<variant>: the paper's with depth true or pose, or the centered circle
// (the defaults with a circle target are data/centered-circle.json).
hvs::Scenario loopScenario(const std::string &variant)
{
  hvs::Scenario sc;
  sc.depth = variant == "pose" ? hvs::DepthMode::Pose : hvs::DepthMode::True;
  if (variant == "image")
    sc.measurement = hvs::MeasurementMode::Image;
  if (variant == "circle") {
    sc.target = hvs::TargetKind::Circle;
    sc.target_points.clear();
  }
  return sc;
}

void loopIteration(benchmark::State &bs, const std::string &law_name, const std::string &variant)
{
  const hvs::Scenario sc = loopScenario(variant);
  const std::unique_ptr<hvs::ControlLaw> law = hvs::makeLaw(law_name, hvs::lawParams(sc));
  const unsigned int last_row = sc.servo.iterations - 1;
  Clocks first, last;
  bool have_last = false;
  const hvs::RowCallback tick = [&](const hvs::IterationRow &row) {
    if (row.iter == 0)
      first = Clocks::now();
    else if (row.iter == last_row) {
      last = Clocks::now();
      have_last = true;
    }
  };
  double cpu_sum = 0.0, real_sum = 0.0;
  unsigned long long rows = 0;
  for (auto _ : bs) {
    have_last = false;
    const hvs::RunSummary sum = hvs::runServo(sc, *law, {}, tick);
    rows += sum.iterations;
    if (!have_last) {
      bs.SkipWithError(
          ("the run of " + law_name + " stopped after " + std::to_string(sum.iterations) + " iterations: " + sum.reason)
              .c_str());
      break;
    }
    cpu_sum += (last.cpu - first.cpu) / last_row;
    real_sum += (last.real - first.real) / last_row;
  }
  bs.SetItemsProcessed(static_cast<std::int64_t>(rows));
  bs.counters["per_iteration"] = benchmark::Counter(cpu_sum, benchmark::Counter::kAvgIterations);
  bs.counters["per_iteration_real"] = benchmark::Counter(real_sum, benchmark::Counter::kAvgIterations);
  bs.counters["rows"] = benchmark::Counter(static_cast<double>(rows), benchmark::Counter::kAvgIterations);
}

void registerAll()
{
  for (const std::string &name : hvs::lawNames())
    for (const BenchState &st : states())
      benchmark::RegisterBenchmark(("BM_Law/" + name + "/" + st.name).c_str(), lawCompute, name, st);
  const std::pair<const char *, vpServo::vpServoIteractionMatrixType> classical[] = {
      {"D", vpServo::DESIRED}, {"C", vpServo::CURRENT}, {"M", vpServo::MEAN}};
  for (const auto &c : classical)
    for (const BenchState &st : states())
      benchmark::RegisterBenchmark((std::string("BM_vpServo/") + c.first + "/" + st.name).c_str(), vpServoCompute,
                                   c.second, st);
  benchmark::RegisterBenchmark("BM_PointHessians", pointHessians);
  benchmark::RegisterBenchmark("BM_Pose", poseUpdate);
  for (const std::string variant : {"true", "pose", "circle", "image"})
    for (const std::string &name : hvs::lawNames())
      benchmark::RegisterBenchmark(("BM_LoopIteration/" + name + "/" + variant).c_str(), loopIteration, name, variant)
          ->Unit(benchmark::kMillisecond);
}

} // namespace

int main(int argc, char **argv)
{
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv))
    return 2;
  try {
    registerAll();
    benchmark::RunSpecifiedBenchmarks();
  } catch (const std::exception &e) {
    std::cerr << "hvs-bench: " << e.what() << std::endl;
    return 1;
  }
  benchmark::Shutdown();
  return 0;
}
