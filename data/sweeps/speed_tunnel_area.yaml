# What-if over train speed and tunnel section: the paper's 480 m tunnel (data/tunnels/
# paper_480m.yaml) and three-car train, the pantograph under the surrogate's loads
# (data/surrogates/default.h5), speeds 250-420 km/h by 10 km/h times sections 40-120 m^2 by
# 5 m^2: 18 x 17 = 306 points. The base case is the full-order tunnel case, so that
# `--check K` can run any point at full order; under `aero_model: rom` its coupling keys are
# not used.
#
#   panto sweep data/sweeps/speed_tunnel_area.yaml --out out/speed_tunnel_area
#
# Expected output: sweep.csv (one row per point), summary.json, and maps of the contact
# force's std and mean, the EN 50367 margin and the largest pressure change on the train
# (map_*.png). Smaller tunnels and higher speeds raise the air speed at the pantograph, its
# lift and the pressure waves; the trained air speeds (69-160 m/s) cover the map, and points
# outside them are counted under warnings.
sweep:
  case: ../cases/coupled_tunnel_360.yaml
  aero_model: rom
  sampler: grid
  set:
    output.figures: false
    # The integrator's tolerances a hundred times looser than the case's (1e-8, 1e-10): over
    # the 306 points of the tunnel map the contact force's statistics move by at most 0.02 N
    # and no verdict changes (docs/sweeps.md, measured against the same sweep at the case's
    # tolerances), and the sweep takes 42 % less time.
    run.rel_tol: 1.0e-6
    run.abs_tol: 1.0e-8
axes:
  - key: run.speed_mps
    from: 250
    to: 420
    step: 10
    unit: km/h
  - key: tunnel.area_m2
    from: 40
    to: 120
    step: 5
