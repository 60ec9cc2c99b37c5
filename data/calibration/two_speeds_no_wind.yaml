# A calibration over two speeds: the no-wind case at 300 and 360 km/h, three pantograph
# parameters fitted to the contact force's mean, standard deviation, maximum and minimum at
# each speed together.
#
# The "measurements" are panto's own, rounded: the statistics of open_air_360_no_wind.yaml at
# pantograph.static_uplift_n = 90 N, pantograph.masses_kg[0] = 8 kg and
# pantograph.dampings_ns_per_m[2] = 60 N s/m (the DSA380 set has 70 N, 7.12 kg, 70 N s/m), so
# the answer is known; the sigmas are those of a good measurement campaign (0.5 N on the mean
# and standard deviation, 2 N on the extremes). What one speed and two speeds determine:
# docs/calibration.md.
#
#   panto calibrate data/calibration/two_speeds_no_wind.yaml --out out/two_speeds
cases:
  - case: ../cases/open_air_360_no_wind.yaml
    set: {run.speed_mps: 83.333333333333333, output.figures: false}   # 300 km/h
    measured:
      contact_force_mean: {value: 90.12, sigma: 0.5}
      contact_force_std: {value: 23.14, sigma: 0.5}
      contact_force_max: {value: 171.1, sigma: 2.0}
      contact_force_min: {value: 48.8, sigma: 2.0}
  - case: ../cases/open_air_360_no_wind.yaml
    set: {output.figures: false}                                       # 360 km/h
    measured:
      contact_force_mean: {value: 90.13, sigma: 0.5}
      contact_force_std: {value: 23.32, sigma: 0.5}
      contact_force_max: {value: 182.6, sigma: 2.0}
      contact_force_min: {value: 45.5, sigma: 2.0}
parameters:
  pantograph.static_uplift_n: {start: 70, min: 40, max: 150}
  pantograph.masses_kg[0]: {start: 7.12, min: 3, max: 12}
  pantograph.dampings_ns_per_m[2]: {start: 70, min: 10, max: 200}
