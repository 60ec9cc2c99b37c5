# The paper's tunnel case at 360 km/h with car-body vibration (Tables 2-5, "train disp"):
# a three-car train passes the 480 m, 70 m^2 tunnel over an 800 m run; the pantograph on the
# middle car meets the air of the 1D train-tunnel flow (run.inflow: tunnel), with the
# quasi-steady loads of open_air_360_quasi_steady.yaml scaled by the local dynamic pressure.
#
# Expected key output: `panto tunnel` on this case gives the nose-entry compression wave at
# the wall probes and the pressure changes on the train; `panto run` the contact force with
# the lift rising inside the tunnel, where the annulus air is faster than the train.
run:
  speed_mps: 100.0
  distance_m: 800.0
  output_dt_s: 0.0005
  aero_model: quasi_steady
  inflow: tunnel
pantograph:
  include: dsa380
catenary:
  include: paper_eq2
carbody:
  include: crh_trailer
tunnel:
  include: paper_480m
train:
  include: crh_three_car
aero:
  strip_support: {cl: -0.05512, area_m2: 0.1}
  bracket: {cl: 0.089636, area_m2: 0.1}
