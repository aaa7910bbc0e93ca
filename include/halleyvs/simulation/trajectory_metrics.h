/**
 * @file trajectory_metrics.h
 * @brief How a run got where it ended: time to the goal, path of the optical centre, its largest excursion from the
 *        straight path, and the image error along the way; from the rows of runServo() (IterationRow::cMo, the true
 *        pose, and e_px).
 *
 * With c_k the optical centre at row k in the target frame (c = -R^T t of cMo) and c* the desired one:
 *
 *     path_mm      = sum_k |c_{k+1} - c_k|                       (mm)
 *     rotation_deg = sum_k angle(R_k R_{k+1}^T)                  (deg)
 *     straight_mm  = |c_0 - c*|                                  (mm)
 *     excursion_mm = max_k distance(c_k, segment [c_0, c*])      (mm)
 *     time_to_goal_s = dt * (first k from which every row to the last is within t_tol_mm and r_tol_deg); < 0 when
 *                      the last row is not within them
 *     peak_e_px, mean_e_px = max and mean over the rows of e_px (px)
 */
#pragma once

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>

#include <halleyvs/simulation/run_status.h>

namespace hvs {

/// The metrics of the file comment.
struct Trajectory {
  double time_to_goal_s = -1.0; ///< time of the first row from which the tolerances hold to the end (s, from row 0)
  double path_mm = 0.0;         ///< length of the optical centre's path (mm)
  double rotation_deg = 0.0;    ///< sum of the rotation angles between rows (deg)
  double straight_mm = 0.0;     ///< distance from the first optical centre to the desired one (mm)
  double excursion_mm = 0.0;    ///< largest distance of the optical centre from the straight segment (mm)
  double peak_e_px = 0.0;       ///< largest RMS image error of a row (px)
  double mean_e_px = 0.0;       ///< mean RMS image error over the rows (px)
  unsigned int rows = 0;        ///< rows pushed
};

/// Accumulates the metrics of one run, row by row (a RowCallback can push into it).
class TrajectoryMetrics
{
public:
  /// cdMo: the desired pose; dt: the sampling time (s), > 0; tolerances as StatusCriteria's (mm, deg), > 0.
  TrajectoryMetrics(const vpHomogeneousMatrix &cdMo, double dt, double t_tol_mm = 1.0, double r_tol_deg = 0.1);
  /// One row, in order.
  void push(const IterationRow &row);
  /// The metrics of the rows pushed so far.
  Trajectory result() const;

private:
  vpColVector c_star_, c0_, c_prev_;
  vpRotationMatrix R_prev_;
  double dt_, t_tol_, r_tol_, e_sum_ = 0.0;
  long long first_within_ = -1;
  Trajectory t_;
};

} // namespace hvs
