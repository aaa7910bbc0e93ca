/**
 * @file halleyvs.h
 * @brief Umbrella header of halleyvs: second-order (Halley) image-based visual servoing on ViSP.
 */
#pragma once

#include <halleyvs/circle_target.h>
#include <halleyvs/contour_ellipse_sensor.h>
#include <halleyvs/control_law.h>
#include <halleyvs/controller.h>
#include <halleyvs/controllers.h>
#include <halleyvs/depth_source.h>
#include <halleyvs/ellipse_fit.h>
#include <halleyvs/exception.h>
#include <halleyvs/feature_stack.h>
#include <halleyvs/gaussian_point_sensor.h>
#include <halleyvs/image_dot_sensor.h>
#include <halleyvs/information_bound.h>
#include <halleyvs/dot_renderer.h>
#include <halleyvs/laws.h>
#include <halleyvs/noisy_projection_sensor.h>
#include <halleyvs/numerical_features.h>
#include <halleyvs/point_target.h>
#include <halleyvs/point_features.h>
#include <halleyvs/pose_estimator.h>
#include <halleyvs/reach.h>
#include <halleyvs/robot.h>
#include <halleyvs/run_recorder.h>
#include <halleyvs/run_status.h>
#include <halleyvs/scenario.h>
#include <halleyvs/sensor.h>
#include <halleyvs/servo.h>
#include <halleyvs/simulation.h>
#include <halleyvs/sweep.h>
#include <halleyvs/target.h>
#include <halleyvs/teach_by_showing.h>
#include <halleyvs/trajectory_metrics.h>
#include <halleyvs/version.h>
