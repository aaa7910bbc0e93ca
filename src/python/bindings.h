// The parts of the Python module halleyvs._halleyvs, one file each (module.cpp calls them in this order).
#pragma once

#include <pybind11/pybind11.h>

namespace hvs_py {

void bindFeatures(pybind11::module_ &m);   ///< features.cpp: point features and Hessians
void bindLaws(pybind11::module_ &m);       ///< laws.cpp: law_names, make_law, Law, LawResult
void bindServo(pybind11::module_ &m);      ///< servo.cpp: Servo
void bindReachTask(pybind11::module_ &m);  ///< reach_task.cpp: ReachTask, ReachParams
void bindPose(pybind11::module_ &m);       ///< pose.cpp: ThreePointPoseEstimator, information_bound
void bindSimulation(pybind11::module_ &m); ///< simulation.cpp: Scenario, run_servo, run_sweep
void bindDotTracker(pybind11::module_ &m); ///< dot_tracker.cpp: DotTracker, DotTrackerParams

/// `frames` as the library's unsigned count; raises ValueError unless 1 <= frames < 2^32.
unsigned int framesArg(long long frames);

} // namespace hvs_py
