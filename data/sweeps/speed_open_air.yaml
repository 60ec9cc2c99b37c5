# The pantograph in the open air over train speed, 250-420 km/h by 10 km/h (18 points), under
# the surrogate's loads (data/surrogates/default.h5), the paper's catenary (eq. 2); the base
# case is the full-order open-air case (Table 1's two-way coupling), so that `--check K` can
# run any point at full order.
#
#   panto sweep data/sweeps/speed_open_air.yaml --out out/speed_open_air
#
# Expected output: sweep.csv, summary.json and lines.png: the contact force's mean, mean +- 3
# sigma and std against EN 50367's limits, which rise with v^2 (the std peaks near 310 km/h;
# why is not yet studied); the panhead lift's std grows with the dynamic pressure.
sweep:
  case: ../cases/coupled_open_360.yaml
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
