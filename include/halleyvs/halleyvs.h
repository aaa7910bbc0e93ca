/**
 * @file halleyvs.h
 * @brief Umbrella header of halleyvs: second-order (Halley) image-based visual servoing on ViSP.
 */
#pragma once

#include <halleyvs/control_law.h>
#include <halleyvs/ellipse_fit.h>
#include <halleyvs/exception.h>
#include <halleyvs/laws.h>
#include <halleyvs/numerical_features.h>
#include <halleyvs/point_features.h>
#include <halleyvs/pose_estimator.h>
#include <halleyvs/scenario.h>
#include <halleyvs/servo.h>
#include <halleyvs/simulation.h>
#include <halleyvs/sweep.h>
#include <halleyvs/version.h>
