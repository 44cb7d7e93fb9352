"""robot_localization's vocabulary: its 15 state variables, its four input
types and what each message carries, and the parameters its filter nodes
read (``ros_filter.cpp``, ROS 2 ``declare_parameter`` calls and ROS 1
``nhLocal_.param`` calls), with the type each is read as.
"""

from __future__ import annotations

#: The state vector, in the order of every ``_config`` and covariance.
VARIABLES = ("x", "y", "z", "roll", "pitch", "yaw", "vx", "vy", "vz", "vroll", "vpitch", "vyaw", "ax", "ay", "az")
POSE = VARIABLES[:6]
POSITION = VARIABLES[:3]
ORIENTATION = VARIABLES[3:6]
TWIST = VARIABLES[6:12]
LINEAR_VELOCITY = VARIABLES[6:9]
ANGULAR_VELOCITY = VARIABLES[9:12]
ACCELERATION = VARIABLES[12:]
#: What ``two_d_mode`` replaces with zero in every measurement (``forceTwoD``).
TWO_D_FIXED = ("z", "roll", "pitch", "vz", "vroll", "vpitch", "az")
#: A differentiated pose (``_differential``) is fused as these velocities.
DIFFERENTIATED = dict(zip(POSE, TWIST))

#: The input types: the message each reads and the variables it carries.
#: (Pairs, not a dict literal: two of robot_localization's names are also
#: names of observa's kinds, which no module outside a kind may key by.)
FAMILIES = dict((
    ("odom", ("nav_msgs/Odometry", POSE + TWIST)),
    ("pose", ("geometry_msgs/PoseWithCovarianceStamped", POSE)),
    ("twist", ("geometry_msgs/TwistWithCovarianceStamped", TWIST)),
    ("imu", ("sensor_msgs/Imu", ORIENTATION + ANGULAR_VELOCITY + ACCELERATION)),
))  # fmt: skip

#: Parameters of an input ``<family>N``, by suffix, with the type read.
INPUT_SUFFIXES = dict((
    ("odom", {"_config": "bools", "_queue_size": "int", "_nodelay": "bool", "_differential": "bool",
             "_relative": "bool", "_pose_use_child_frame": "bool", "_pose_rejection_threshold": "double",
             "_twist_rejection_threshold": "double"}),
    ("pose", {"_config": "bools", "_queue_size": "int", "_nodelay": "bool", "_differential": "bool",
              "_relative": "bool", "_rejection_threshold": "double"}),
    ("twist", {"_config": "bools", "_queue_size": "int", "_nodelay": "bool", "_rejection_threshold": "double"}),
    ("imu", {"_config": "bools", "_queue_size": "int", "_nodelay": "bool", "_differential": "bool",
            "_relative": "bool", "_pose_rejection_threshold": "double", "_twist_rejection_threshold": "double",
            "_linear_acceleration_rejection_threshold": "double",
            "_angular_velocity_rejection_threshold": "double",
            "_remove_gravitational_acceleration": "bool"}),
))  # fmt: skip

#: The node's own parameters and the type each is read as.
NODE_PARAMS = {
    "frequency": "double", "sensor_timeout": "double", "two_d_mode": "bool", "transform_time_offset": "double",
    "transform_timeout": "double", "print_diagnostics": "bool", "debug": "bool", "debug_out_file": "string",
    "gravitational_acceleration": "double", "map_frame": "string", "odom_frame": "string",
    "base_link_frame": "string", "base_link_frame_output": "string", "base_link_output_frame": "string",
    "world_frame": "string", "tf_prefix": "string", "publish_tf": "bool", "publish_acceleration": "bool",
    "permit_corrected_publication": "bool", "predict_to_current_time": "bool", "smooth_lagged_data": "bool",
    "history_length": "double", "reset_on_time_jump": "bool", "use_control": "bool", "stamped_control": "bool",
    "control_timeout": "double", "control_config": "bools6", "acceleration_limits": "doubles6",
    "acceleration_gains": "doubles6", "deceleration_limits": "doubles6", "deceleration_gains": "doubles6",
    "dynamic_process_noise_covariance": "bool", "initial_state": "doubles15", "disabled_at_startup": "bool",
    "process_noise_covariance": "covariance", "initial_estimate_covariance": "covariance", "invert_tf": "bool",
    # the UKF's sigma-point spread
    "alpha": "double", "kappa": "double", "beta": "double",
    # every ROS 2 node's
    "use_sim_time": "bool",
}  # fmt: skip

#: Keys that mark a mapping as a filter node's parameters.
FILTER_MARKS = ("two_d_mode", "world_frame", "base_link_frame", "process_noise_covariance",
                "initial_estimate_covariance", "sensor_timeout")  # fmt: skip
#: Keys that mark navsat_transform's parameters (it feeds a filter, estimates nothing).
NAVSAT_MARKS = ("magnetic_declination_radians", "yaw_offset", "zero_altitude", "broadcast_utm_transform",
                "broadcast_cartesian_transform", "publish_filtered_gps", "use_odometry_yaw", "wait_for_datum",
                "datum", "delay", "use_local_cartesian")  # fmt: skip
#: robot_localization's defaults where observa reads the value.
DEFAULTS = {"frequency": 30.0, "two_d_mode": False, "gravitational_acceleration": 9.80665, "map_frame": "map",
            "odom_frame": "odom", "base_link_frame": "base_link", "use_control": False}  # fmt: skip
#: ``initial_estimate_covariance``'s default diagonal (``filter_base.cpp``).
INITIAL_COVARIANCE_DEFAULT = 1e-9
#: ``process_noise_covariance``'s default diagonal (``filter_base.cpp``), per second.
PROCESS_NOISE_DEFAULT = (0.05, 0.05, 0.06, 0.03, 0.03, 0.06, 0.025, 0.025, 0.04, 0.01, 0.01, 0.02, 0.01, 0.01, 0.015)
#: The SI unit of each variable.
UNITS = {**dict.fromkeys(POSITION, "m"), **dict.fromkeys(ORIENTATION, "rad"), **dict.fromkeys(LINEAR_VELOCITY, "m/s"),
         **dict.fromkeys(ANGULAR_VELOCITY, "rad/s"), **dict.fromkeys(ACCELERATION, "m/s²")}  # fmt: skip
