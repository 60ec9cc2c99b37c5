# The panhead entering the paper's tunnel at 360 km/h, bodies fixed, with the Spalart-Allmaras
# closure (SA-neg) and Spalding's wall function: flow_panhead_tunnel_360.yaml (the laminar
# section fed by the 1D train-tunnel flow; its comments say how the inflow, outflow and top
# follow the tunnel) on the mesh of flow_panhead_open_360_sa_wall_function.yaml, 8 wall layers
# growing by 1.25 from first cells of 0.5 mm. The coupled tunnel cases' flow.
#
#   panto flow data/cases/flow_panhead_tunnel_360_sa_wall_function.yaml --out out/panhead_tunnel_wf
panhead:
  include: panhead_default
flow:
  mesh:
    source: panhead
    panhead:
      layers: 8
      layer_growth: 1.25
  gas:
    viscosity_law: sutherland
  turbulence:
    model: sa_neg
    wall_treatment: wall_function
    # The mean flow's update takes the eddy viscosity its iteration started with: the first
    # cells' nu~ comes from the law of the wall, so the extra evaluation gauss_seidel spends on
    # a wall-resolved layer buys nothing here (docs/design_notes.md, "nu~ beside the mean flow").
    coupling: jacobi
    freestream_ratio: 3
  freestream:                     # reference scales only: the states come from the tunnel
    velocity_mps: 100.0
    pressure_pa: 101325
    temperature_k: 288.15
  inflow:
    source: tunnel
    tunnel_case: paper_tunnel_360.yaml
    time_offset_s: 1.55
  boundary:
    inflow: [inlet]
    inflow_imposes: density
    outflow: [outlet]
    farfield: [top]
    slip: [roof]
    wall: [strip_front, strip_rear, bracket]
    relaxation_per_s: 200        # as in flow_panhead_tunnel_360.yaml
  numerics:
    second_order: true
    limiter: venkatakrishnan
  time:
    scheme: bdf2_dual_time
    dt_s: 5.0e-5
    end_time_s: 0.15
    inner_solver: newton_krylov
    krylov_dimension: 8
    # Three Newton steps at most, not the open-air case's two: in the tunnel's 110-118 m/s a
    # fifth of the coupled passage's steps ended at two before the residual fell to 0.05, and
    # their inexact loads cost coupling iterations. Over 80 m inside the tunnel (0.8 s, one
    # thread) three took 1.07 iterations a window against 1.32, 4.6 % of the steps at the cap
    # against 19 %, and 11.5 % fewer residual evaluations (docs/verification.md, "Speed").
    max_inner: 3
    inner_tolerance: 0.05
    extrapolate_guess: true
  output:
    force_groups: [strip_front, strip_rear, bracket]
    reference_length_m: 0.05
    statistics_start_s: 0.08      # inside the tunnel, after the jump has swept the domain
    fields_every_s: 0.025
