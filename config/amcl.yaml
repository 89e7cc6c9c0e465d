# ROS navigation's amcl (launch/localizer.launch localizer:=amcl): the values of
# config/localizer.yaml for every parameter the two share, so swapping localizers changes nothing
# else. The remaining keys are amcl's own; the likelihood_field model does not read laser_z_short,
# laser_z_max or laser_lambda_short.
odom_model_type: diff-corrected
odom_alpha1: 0.05
odom_alpha2: 0.05
odom_alpha3: 0.05
odom_alpha4: 0.05
odom_frame_id: odom
base_frame_id: base_footprint
global_frame_id: map

laser_model_type: likelihood_field
laser_max_beams: 60
laser_z_hit: 0.95
laser_z_rand: 0.05
laser_sigma_hit: 0.05
laser_likelihood_max_dist: 2.0
laser_min_range: -1.0
laser_max_range: -1.0

min_particles: 100
max_particles: 5000
kld_err: 0.01
kld_z: 0.99
update_min_d: 0.1
update_min_a: 0.5236
resample_interval: 2
recovery_alpha_slow: 0.0
recovery_alpha_fast: 0.0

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

# amcl only
gui_publish_rate: 10.0
save_pose_rate: 0.5
laser_z_short: 0.1
laser_z_max: 0.05
laser_lambda_short: 0.1
