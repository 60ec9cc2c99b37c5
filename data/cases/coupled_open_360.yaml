# The paper's open-air verification case at 360 km/h with two-way coupling (Table 1, "two-way
# coupling"): the panhead's 2D flow with the Spalart-Allmaras closure and Spalding's wall
# function (the mesh, numerics and flow step of flow_panhead_open_360_sa_wall_function.yaml) and
# the DSA380 pantograph on the eq. 2 catenary, advanced together window by window. The flow runs
# alone for 20 ms first, past its impulsive start.
#
# Expected key output: summary.json's coupling block (windows, mean iterations per window,
# none at the cap), the lift on strip+support and bracket from the flow, the contact force
# statistics; snapshots.h5 with one sample per window.
run:
  speed_mps: 100.0
  distance_m: 800.0
  output_dt_s: 0.0005
  stats_skip_m: 20.0
  aero_model: cfd
  inflow: open_air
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
coupling:
  mode: tight
  # Two flow steps a window: the structure's prediction is then close enough that most windows
  # converge in one pass, and a repeated pass is what costs (docs/design_notes.md).
  window_s: 0.0001
  tolerance: 0.001
  max_iterations: 8
  acceleration: iqn_ils
  # The laminar section of the earlier rows of docs/paper_comparison.md:
  # --set coupling.flow_case=data/cases/flow_panhead_open_360.yaml
  flow_case: flow_panhead_open_360_sa_wall_function.yaml
  warmup_s: 0.02
  checkpoint_every: 1000          # windows: every 0.1 s
