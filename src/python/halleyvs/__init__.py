"""halleyvs: second-order (Halley) image-based visual servoing on ViSP, from Python.

The C++ library of M. Marey and F. Chaumette's laws ("A tentative to reach a visual singular
configuration using Halley's method") with numpy float64 arrays in and out: point interaction
matrices and Hessians, the control laws, hvs::Servo, the pose filter, the Cramer-Rao bound and
the simulation (run_servo, run_sweep). Poses are (4, 4) homogeneous matrices; twists are
(vx, vy, vz, wx, wy, wz) in the camera frame (m/s, rad/s), ViSP's conventions.

Errors: a broken contract (wrong shape, NaN, Z <= 0, an unknown name) raises ValueError with the
C++ message; a failure inside ViSP raises RuntimeError.
"""

from ._halleyvs import (  # noqa: F401
    __version__,
    CameraSpec,
    CircleSpec,
    DotTracker,
    DotTrackerParams,
    ImageSpec,
    InformationBound,
    Law,
    LawResult,
    NoiseSpec,
    OdometrySpec,
    PoseEstimatorParams,
    PoseSpec,
    ReachParams,
    ReachSpec,
    ReachTask,
    RobotSpec,
    RunSummary,
    SaturationSpec,
    Scenario,
    Servo,
    ServoResult,
    ServoSpec,
    SweepResult,
    TaskCameraSpec,
    ThreePointPoseEstimator,
    controller_names,
    information_bound,
    law_names,
    load_scenario,
    load_taught_goal,
    make_law,
    paper_scenario,
    parse_scenario,
    point_hessian_x,
    point_hessian_y,
    point_interaction_matrix,
    run_servo,
    run_sweep,
    save_taught_goal,
    scenario_keys,
    stack_point_features,
    summary_csv_header,
    sweep_csv_header,
)
