/**
 * @file goal_prediction.h
 * @brief What a pose filter's covariance predicts of the error at the goal, before the camera goes there: the rule
 *        by which hvs::ReachTask leaves its waypoint (reach_task.h).
 *
 * The error twist e of an estimate (pose_estimator.h: cMo_true = exp(e)^-1 cMo_est) has covariance P at the
 * current pose cMo. The camera then moves by M = cMo cdMo^-1 to the goal cdMo. Three things decide the error there:
 *
 *   1. the error carried along:       e_goal = Ad(M^-1) e                        (the filter's own predict step)
 *   2. the trip's odometry error:     each component j of xi = log(M) executed with a constant relative error
 *                                     eps_j ~ N(0, s^2): the error twist gains diag(xi) eps (the model of
 *                                     apps/studies/waypoint_study.cpp)
 *
 *          P_carried = Ad(M^-1) P Ad(M^-1)^T + s^2 diag(xi_1^2, ..., xi_6^2)                                (1)
 *
 *   3. the image at the goal, `frames` frames of N points of noise sigma (normalized), each seeing L e_goal:
 *
 *          P_goal = P_carried - K L P_carried,   K = P_carried L^T (L P_carried L^T + sigma^2 / frames I)^-1    (2)
 *
 *      (the Kalman update of those frames averaged, equal to (P_carried^-1 + frames L^T L / sigma^2)^-1). At a
 *      singular goal L has rank 5: the image corrects five directions, and along the null twist P_goal keeps what
 *      (1) carried there.
 *
 * The frames seen on the way are not counted, so (2) overstates the error a little. One sigma of the translation
 * and of the rotation is sqrt(trace) of each 3 x 3 block (as informationBound(), information_bound.h).
 */
#pragma once

#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpPoint.h>

namespace hvs {

/// One sigma of a pose error: sqrt(trace) of the translation and of the rotation blocks of its covariance.
struct PoseSigma {
  double t_mm = 0.0;  ///< translation (mm)
  double r_deg = 0.0; ///< rotation (deg)
};

/// PoseSigma of a 6 x 6 error-twist covariance (m^2, rad^2). Precondition: 6 x 6.
PoseSigma poseSigma(const vpMatrix &P);

/**
 * @brief Equation (1): the covariance P of the error twist at cMo carried to cdMo, plus the odometry error of the
 *        trip, a constant relative error of 1 sigma `odometry_error` on each component of log(cMo cdMo^-1).
 * Precondition: P is 6 x 6; odometry_error finite and >= 0.
 */
vpMatrix carryToGoal(const vpMatrix &P, const vpHomogeneousMatrix &cMo, const vpHomogeneousMatrix &cdMo,
                     double odometry_error);

/// The stacked interaction matrix L (2N x 6, pointInteractionMatrix() of each point) of the target at cdMo.
/// Precondition: at least one target point, all in front of the camera at cdMo.
vpMatrix goalInteractionMatrix(const std::vector<vpPoint> &target, const vpHomogeneousMatrix &cdMo);

/**
 * @brief Equation (2): P (6 x 6, at the goal) after `frames` frames of the goal's image, whose interaction matrix is L
 *        (k x 6, goalInteractionMatrix()), each feature measured with noise sigma (normalized coordinates). With
 *        frames = 0, P itself.
 * Precondition: P 6 x 6 symmetric positive semi-definite; L k x 6 with k >= 1; sigma finite and > 0.
 */
vpMatrix fuseGoalImage(const vpMatrix &P, const vpMatrix &L, double sigma, unsigned int frames);

/// Equation (2) for the target's image at cdMo: fuseGoalImage(P, goalInteractionMatrix(target, cdMo), sigma, frames).
vpMatrix fuseGoalImage(const vpMatrix &P, const std::vector<vpPoint> &target, const vpHomogeneousMatrix &cdMo,
                       double sigma, unsigned int frames);

} // namespace hvs
