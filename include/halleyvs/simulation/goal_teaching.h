/**
 * @file goal_teaching.h
 * @brief The simulation's teaching of Reach's goal at the desired pose, before the run (scenario key reach.goal):
 *        - image: `teach_frames` frames at rest at the desired pose, and the goal from their mean alone
 *          (goalFromImage(), taught_goal.h): what a classical teach-by-showing gives;
 *        - taught: ReachTask::teachDesiredPose() there, in a loop of its own, at most `teach_iterations` iterations:
 *          its own image noise (stream kTeachingStream) and the robot of a run on stream 0 (hvs-servo's and
 *          hvs-fig2's runs: the same odometry error as the run's robot; a sweep's runs draw their own), started at the
 *          desired pose.
 *
 * Both start from the same rough guess of the goal, roughGuess() of the desired pose (17 mm and 3.7 deg off): the
 * prior of the filter's first frames (taught_goal.h). The learnt goal is measured against the true desired
 * pose for the report; nothing of the truth goes into the task.
 */
#pragma once

#include <cstdint>
#include <string>

#include <halleyvs/reach_task.h>
#include <halleyvs/simulation/scenario.h>
#include <halleyvs/taught_goal.h>

namespace hvs {

/// The noise stream of the teaching (the runs use 0 and the sweep's run indices, far below).
inline constexpr std::uint64_t kTeachingStream = 0x7EAC000000000000ULL;

/// The rough guess of the goal: cMo_rough = M cdMo, M the translation (10, -10, 10) mm and the rotation of theta-u
/// (3, -2, 1) deg (17 mm and 3.7 deg).
vpHomogeneousMatrix roughGuess(const vpHomogeneousMatrix &cdMo);

/**
 * @brief Configures `task` from the scenario as the simulation's Reach does (reach.h): the point target, the camera,
 *        the image noise (floored at 0.01 px: the filter needs a noise > 0), the sampling time and the robot's
 *        saturation as its velocity limits. The goal is the caller's. Precondition: a valid scenario, point target.
 */
void configureTask(ReachTask &task, const Scenario &sc);

/// What the teaching gave.
struct GoalTeaching {
  GoalSource source = GoalSource::Image; ///< image or taught
  bool done = false;                     ///< the goal was learnt (image: always; taught: stage taught in time)
  std::string stage;                     ///< taught: the task's stage at the end ("taught", "dwell-limit", "dwell")
  unsigned int iterations = 0;           ///< frames the teaching took
  TaughtGoal goal;                       ///< the learnt goal (when done)
  double t_err_mm = 0.0;                 ///< the learnt goal's translation error against the true desired pose (mm)
  double r_err_deg = 0.0;                ///< the learnt goal's rotation error against the true desired pose (deg)
  PoseSigma sigma;                       ///< the learnt goal's own 1 sigma (its covariance)
};

/**
 * @brief Teaches the goal of `sc` at its desired pose, with the task's parameters `p` (the waypoint's defaults when
 *        p has none, as PBVS). Precondition: a valid scenario with a point target and reach.goal image or taught.
 */
GoalTeaching teachGoal(const Scenario &sc, const ReachParams &p);

} // namespace hvs
