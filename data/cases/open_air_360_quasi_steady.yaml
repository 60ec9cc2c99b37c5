# 360 km/h in the open air with quasi-steady aerodynamic loads: the built-in default case
# (`panto run` with no case file runs this one).
#
# Lift = cl * area * 0.5 rho u^2 with u = 100 m/s, rho = 1.225 kg/m^3 (q = 6125 Pa).
# Where the coefficients come from: the paper gives no per-body open-air lift, so
#  - strip + support: cl*area = -33.76 N / q, the paper's Table 2 mean for the strips and
#    supports at 360 km/h (no car-body vibration), area 0.1 m^2 (two strips of about 1.25 m
#    by 0.04 m), cl = -0.05512. The paper prints +33.76 N, but its Table 2 counts uplift as
#    negative ("Negative values indicate uplift forces"); panto counts it positive, so the
#    strips are pushed down;
#  - bracket: chosen so that the panhead's net lift equals +21.14 N (up), the rise of the mean
#    contact force from "no wind loads" to "bidirectional coupling" in Table 1
#    (183.56 - 162.42 N): 21.14 + 33.76 = 54.90 N, area 0.1 m^2, cl = 0.089636 (Table 2's
#    bracket in the tunnel: 81.01 N up).
# Expected: mean contact force about 70 + 21.1 N.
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
  model: none
aero:
  strip_support: {cl: -0.05512, area_m2: 0.1}
  bracket: {cl: 0.089636, area_m2: 0.1}
