# The paper's Table 1 "fitted results" of the measured contact force at 360 km/h in the open
# air (maximum 242.67 N, minimum 121.70 N, mean 183.65 N; no standard deviation is given),
# fitted with the built-in default case: the DSA380 lumped chain on the eq. 2 catenary with
# quasi-steady lift from the paper's Table 2. The published DSA380 set has a static uplift of
# 70 N, which gives a mean near 91 N; the measured 183.65 N asks for much more.
#
# Fitted: the static uplift, the bracket's lift coefficient (an aerodynamic scale: the
# panhead's net lift is cl * 0.1 m^2 * 6125 Pa less the strips' 33.76 N) and the catenary's
# unevenness amplitude (eq. 2's a). The result (docs/calibration.md): the three statistics
# see the uplift and the lift only through their sum, which the calibration reports as a
# non-identifiable combination, and the model's force is skewed upwards (its maximum further
# above the mean than its minimum below) where the measurement is symmetric, so no values
# within the bounds reproduce all three.
#
# The paper states no uncertainty for the fitted measurement. The sigmas here are a choice:
# 1 % of the mean, and 5 N on the extremes (a maximum and a minimum move by several newtons
# from one record to the next).
#
#   panto calibrate data/calibration/paper_table1_open_air_360.yaml --out out/table1
cases:
  - case: ../cases/open_air_360_quasi_steady.yaml
    set: {output.figures: false}
    measured:
      contact_force_mean: {value: 183.65, sigma: 1.84}
      contact_force_max: {value: 242.67, sigma: 5.0}
      contact_force_min: {value: 121.70, sigma: 5.0}
parameters:
  pantograph.static_uplift_n: {start: 150, min: 50, max: 300}
  aero.bracket.cl: {start: 0.09, min: -0.5, max: 0.5}
  catenary.unevenness_amplitude_m: {start: 0.0055, min: 0.001, max: 0.02}
