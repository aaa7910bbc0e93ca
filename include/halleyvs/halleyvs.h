/**
 * @file halleyvs.h
 * @brief Umbrella header of the core of halleyvs (target halleyvs::core): what a robot loop needs for second-order
 *        (Halley) image-based visual servoing on ViSP. The simulation's headers are under <halleyvs/simulation/>
 *        (target halleyvs::simulation); the core never includes them.
 */
#pragma once

#include <halleyvs/circle_image.h>
#include <halleyvs/control_law.h>
#include <halleyvs/dot_tracker.h>
#include <halleyvs/ellipse_fit.h>
#include <halleyvs/exception.h>
#include <halleyvs/feature_stack.h>
#include <halleyvs/format_number.h>
#include <halleyvs/goal_prediction.h>
#include <halleyvs/information_bound.h>
#include <halleyvs/laws.h>
#include <halleyvs/numerical_features.h>
#include <halleyvs/point_features.h>
#include <halleyvs/pose_estimator.h>
#include <halleyvs/servo.h>
#include <halleyvs/taught_goal.h>
#include <halleyvs/reach_task.h>
#include <halleyvs/teach_by_showing.h>
#include <halleyvs/velocity_loop.h>
#include <halleyvs/declared_dynamics.h>
#include <halleyvs/version.h>
