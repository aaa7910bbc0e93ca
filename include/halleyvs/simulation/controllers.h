/**
 * @file controllers.h
 * @brief The controllers by name, for the apps: the paper's laws (makeLaw(), as LawController) and the stateful
 *        controllers (reach.h): "Reach" (through a well-conditioned waypoint) and "PBVS" (pose-based control
 *        driven by the pose filter, no waypoint).
 */
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <halleyvs/simulation/controller.h>
#include <halleyvs/simulation/scenario.h>

namespace hvs {

/// lawNames(), then "Reach", "PBVS".
std::vector<std::string> controllerNames();

/// Whether the controller called `name` takes partial frames (scenario key occlusions): Reach and PBVS; every law of
/// lawNames() needs every point in every frame.
bool takesPartialFrames(const std::string &name);

/**
 * @brief A fresh controller called `name` (one of controllerNames()) for one run of `scenario`, with the gains of
 *        lawParams(scenario). Throws hvs::Exception listing the valid names otherwise, for a stateful controller
 *        on a circle target, or for a law that needs every point in every frame (all but Reach and PBVS) on a
 *        scenario with occlusions (partialFramesRefusal()).
 */
std::unique_ptr<Controller> makeController(const std::string &name, const Scenario &scenario);

} // namespace hvs
