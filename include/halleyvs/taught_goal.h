/**
 * @file taught_goal.h
 * @brief A goal taught by showing: the pose cdMo, in the target's frame, of a camera that was shown it, with the
 *        covariance of its error twist; how it is learnt from frames at rest there, fused with a better estimate
 *        carried back from elsewhere, and kept in a small JSON file (ReachTask::teachDesiredPose(), reach_task.h).
 *
 * Two ways to learn it, both from the mean s*_N of N frames at rest at the goal (noise sigma per coordinate, so
 * sigma / sqrt(N) for the mean):
 *
 *   - from the image alone (goalFromImage(), what a classical teach-by-showing gives): the pose that best fits s*_N,
 *     by the pose filter's first-frame rule (ThreePointPoseEstimator::initialize(), pose_estimator.h) with a rough
 *     guess of the goal as its prior (below). At a singular goal s*_N fixes the null twist only to sigma^1/2 N^-1/4
 *     (teach_by_showing.h): 4.3 mm (p75) for 1500 frames at 0.1 px;
 *
 *   - fused (fuseTaughtImage()): a prior pose of the goal cdMo_A with covariance P_A, from a place where every
 *     direction is observable, carried back by the odometry (goal_prediction.h, equation (1)), corrected by s*_N as
 *     one measurement of noise sigma^2 / N: the iterated Kalman correction (Gauss-Newton on the MAP cost),
 *
 *         d_0 = 0;  d_{i+1} = K_i (s*_N - h(exp(d_i)^-1 cdMo_A) + L_i d_i),  K_i = P_A L_i^T (L_i P_A L_i^T + R)^-1,
 *         cdMo = exp(d)^-1 cdMo_A,   P = (I - K L) P_A (I - K L)^T + K R K^T,   R = sigma^2 / N I,
 *
 *     with h the projection and L_i the interaction matrix at exp(d_i)^-1 cdMo_A (pose_estimator.h's conventions).
 *     The image then fixes the five directions it sees, and the prior the null twist.
 *
 * Three points have up to four poses that project exactly onto one image (P3P): a teaching needs to know roughly
 * where the camera is, to some centimetres and degrees (a CAD model of the cell, the robot's position). That rough
 * guess is the prior of the filter's first-frame rule: among the candidates consistent with the image (the AP3P
 * roots and the refinement of the guess on the image), the one nearest the guess. At a singular goal the two roots
 * that nearly coincide go complex under noise half the time (teach_by_showing.h: P(alpha = 0) = 1/2), leaving only
 * the far ones, 119 mm away at the paper's goal; the refinement of the guess is then the candidate of the right
 * family. The guess is regularised with the prior's sigmas of PoseEstimatorParams (5 mm, 0.02 rad), so along the
 * null twist, which the image hardly sees, the refinement keeps part of the guess's own error: the image-only goal
 * is as good as s*_N and the guess together, never better than the guess along the null twist by much.
 *
 * File (saveTaughtGoal(), loadTaughtGoal()): OpenCV's FileStorage JSON, the keys "cdMo" (4 x 4), "covariance"
 * (6 x 6, m^2, m rad, rad^2) and "frames" (the N of s*_N), doubles to 17 significant digits.
 */
#pragma once

#include <array>
#include <string>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpPoint.h>

namespace hvs {

/// A goal taught by showing (see the file comment).
struct TaughtGoal {
  vpHomogeneousMatrix cdMo;       ///< the goal cMo: object frame to the camera frame at the goal
  vpMatrix covariance{6, 6, 0.0}; ///< 6 x 6 covariance of its error twist (pose_estimator.h's convention)
  unsigned int frames = 0;        ///< frames at rest at the goal whose mean s*_N taught it
};

/**
 * @brief The goal from the image alone: the pose filter's first-frame rule on the frames at rest (their mean) with
 *        the rough guess `rough` as its prior (the file comment), and the Monte-Carlo covariance of that rule.
 * @param target object-frame points, in the order of the measurements (at least 3, the first three not collinear).
 * @param frames normalized points (x, y) of each frame at rest, one per target point (at least one frame).
 * @param sigma the noise of one coordinate of one frame (normalized), finite and > 0.
 * @param rough where the goal roughly is: the prior of the first-frame rule (the file comment).
 * Throws hvs::Exception naming the bad value.
 */
TaughtGoal goalFromImage(const std::vector<vpPoint> &target,
                         const std::vector<std::vector<std::array<double, 2>>> &frames, double sigma,
                         const vpHomogeneousMatrix &rough);

/**
 * @brief The prior goal (cdMo_A, P_A) corrected by the mean of `frames` frames at rest at the goal, `mean` (normalized,
 *        one per target point), each coordinate of noise sigma (the file comment's iterated correction, 20 iterations
 *        at most, until the step is below 1e-12).
 * Precondition: P_A 6 x 6 symmetric positive definite; mean.size() == target.size(); sigma finite > 0; frames >= 1;
 * every target point in front of the camera at cdMo_A. Throws hvs::Exception naming the bad value otherwise.
 */
TaughtGoal fuseTaughtImage(const vpHomogeneousMatrix &cdMo_A, const vpMatrix &P_A, const std::vector<vpPoint> &target,
                           const std::vector<std::array<double, 2>> &mean, double sigma, unsigned int frames);

/// Writes `goal` to `path` (JSON, the file comment's keys) through hvs::OutputFile: a file is replaced only once it
/// is complete, a link's target is, a device or a FIFO is written directly. Throws hvs::Exception naming the path
/// and the reason when it cannot be written.
void saveTaughtGoal(const std::string &path, const TaughtGoal &goal);

/// The largest taught goal file loadTaughtGoal() reads (bytes): 64 KiB, some 50 times what saveTaughtGoal() writes.
constexpr std::size_t kMaxTaughtGoalBytes = 1 << 16;

/// Reads a goal saveTaughtGoal() wrote. Throws hvs::Exception naming the path and the key when the file cannot be
/// read or is longer than kMaxTaughtGoalBytes (checked while reading, readFileBounded()), a key is missing or has the
/// wrong size, or a value is not finite (cdMo must be a rigid transformation, the covariance symmetric with a
/// non-negative diagonal).
TaughtGoal loadTaughtGoal(const std::string &path);

} // namespace hvs
