# 360 km/h in the open air with car-body vibration: the paper's "train disp" condition.
# As open_air_360_quasi_steady.yaml, with the roof at the pantograph base moving as the
# CRH-type trailer car's vertical model makes it on TB/T 3352 ballastless track (seed 1).
#
# Expected key output: the roof at the pantograph base moves with rms acceleration 0.055 m/s^2
# (`panto track` on this case shows it alone); the contact force barely changes against
# open_air_360_quasi_steady (std 23.58 against 23.57 N): the lumped chain meets the roof only
# through the lower frame's 0.1 N/m spring and 70 N s/m damper, so a roof moving a millimetre
# at 1 Hz pushes it by well under a newton. The paper's large "train disp" effect comes with
# its two-way aerodynamic coupling, which the cfd load model will carry.
run:
  speed_mps: 100.0
  distance_m: 800.0
  output_dt_s: 0.0005
  aero_model: quasi_steady
pantograph:
  include: dsa380
catenary:
  include: paper_eq2
carbody:
  include: crh_trailer
aero:
  strip_support: {cl: -0.05512, area_m2: 0.1}
  bracket: {cl: 0.089636, area_m2: 0.1}
