# The paper's tunnel case at 360 km/h without car-body vibration ("no train disp"), full order: the panhead's 2D flow fed by the 1D
# train-tunnel flow (relative air speed, pressure and density at the pantograph over the
# passage), its strips, supports and bracket moving with the DSA380 pantograph on the eq. 2
# catenary, coupled tightly window by window (Tables 2-5, Figures 5-8).
#
# Expected key output: summary.json's coupling block (windows, iterations per window, none at
# the cap), the lift on strip+support and bracket from the flow as the pantograph passes the
# portals, the contact force statistics; snapshots.h5 for the reduced models. About 71 min on
# two cores for the 800 m (4266 s measured; the laminar section's 2108 s, docs/verification.md
# "Speed"); docs/paper_comparison.md sets the whole passage beside the paper's Tables 2-5.
run:
  speed_mps: 100.0
  distance_m: 800.0
  output_dt_s: 0.0005
  stats_skip_m: 20.0
  aero_model: cfd
  inflow: tunnel
pantograph:
  include: dsa380
  # The paper's pantograph, not the published DSA380 set's 70 N: with no wind the lumped
  # chain's mean contact force is its static uplift, and the paper's "no wind loads" mean is
  # 162.42 N (Table 1). With 70 N the laminar 2D section's net downforce (about -90 N at
  # 360 km/h) would exceed the uplift and pull the pantograph off the wire.
  static_uplift_n: 162.42
catenary:
  include: paper_eq2
carbody:
  model: none
tunnel:
  include: paper_480m
train:
  include: crh_three_car
coupling:
  mode: tight
  # Two flow steps a window: the structure's prediction is then close enough that most windows
  # converge in one pass, and a repeated pass is what costs (docs/design_notes.md).
  window_s: 0.0001
  tolerance: 0.001
  max_iterations: 8
  acceleration: iqn_ils
  # SA-neg with Spalding's wall function (8 wall layers from 0.5 mm first cells); its inflow is
  # replaced by this run's. The laminar section of the earlier rows of docs/paper_comparison.md:
  # --set coupling.flow_case=data/cases/flow_panhead_tunnel_360.yaml
  flow_case: flow_panhead_tunnel_360_sa_wall_function.yaml
  warmup_s: 0.02
  checkpoint_every: 1000          # windows: every 0.1 s
