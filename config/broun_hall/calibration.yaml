# Thesis distance model for the simulated C920 at 1280x720, fitted by `kidnap_recovery
# calibrate calibration_samples.csv`: exact projections of a 0.60 m marker at 2-14 m and
# -33..33 deg (the whole image width), rounded to whole pixels as a person counting them would.
model: thesis
r: 977.8745773271273
image_width: 1280
taylor:
  right:
  - -0.6604809841792191
  - 0.034382488770421854
  - 0.047473340530065855
  left:
  - -0.660480984179221
  - -0.03438248877042466
  - 0.04747334053006361
sigma_distance: 0.04530473170506739
sigma_bearing: 0.00024724232118515595
outlier_ratio: 2.0
residuals:
  angle_samples: 299.0
  distance_samples: 299.0
  sigma_bearing_right: 0.00024174281349067782
  sigma_bearing_left: 0.00025262213461147657
  sigma_distance: 0.04530473170506739
  max_relative_distance_error: 0.010269292794285916
