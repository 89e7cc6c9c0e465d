# The built-in localizer (scripts/localizer, launch/localizer.launch localizer:=builtin).
# amcl's parameter names and meanings; config/amcl.yaml has the same values for ROS navigation's
# amcl (localizer:=amcl). Tuned on the simulated TurtleBot 2 in Broun Hall (bench/localizer.py).

# Odometry: alphas are variances per squared motion (Probabilistic Robotics); amcl's older "diff"
# reads them as standard deviations. 0.05 leaves room above the simulated drift (about 2 cm/m,
# 1 deg/rad, 1 % scale) for a real Kobuki's.
odom_model_type: diff-corrected
odom_alpha1: 0.05
odom_alpha2: 0.05
odom_alpha3: 0.05
odom_alpha4: 0.05
odom_frame_id: odom
base_frame_id: base_footprint
global_frame_id: map

# Laser: a Hokuyo URG-04LX (about 1 cm noise) against a 5 cm map; sigma_hit 0.05 instead of amcl's
# 0.2 is what brings tracking within 5 cm along the featureless hallways.
laser_model_type: likelihood_field
laser_max_beams: 60
laser_z_hit: 0.95
laser_z_rand: 0.05
laser_sigma_hit: 0.05
laser_likelihood_max_dist: 2.0
laser_min_range: -1.0
laser_max_range: -1.0

# Filter: amcl's defaults but update_min_d: updating every 0.1 m instead of 0.2 m keeps the heading
# within 1 degree on the turns (bench/localizer.py).
min_particles: 100
max_particles: 5000
kld_err: 0.01
kld_z: 0.99
update_min_d: 0.1
update_min_a: 0.5236
resample_interval: 2
recovery_alpha_slow: 0.0
recovery_alpha_fast: 0.0

# Interface
initial_pose_x: 0.0
initial_pose_y: 0.0
initial_pose_a: 0.0
initial_cov_xx: 0.25
initial_cov_yy: 0.25
initial_cov_aa: 0.068539
transform_tolerance: 0.2
tf_broadcast: true
use_map_topic: true
first_map_only: false
