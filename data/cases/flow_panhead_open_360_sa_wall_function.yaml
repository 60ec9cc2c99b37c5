# The panhead in the open air at 360 km/h, bodies fixed, with the Spalart-Allmaras closure
# (SA-neg) and Spalding's wall function on the laminar default's mesh with finer wall layers:
# 8 quadrilateral layers growing by 1.25 in the bodies' 10 mm rings, first cells of 0.5 mm (the
# OpenFOAM peer's, ../shared/peers/openfoam-panhead), their centres at y+ 30-130 on the
# three bodies (summary.json reports them). 7 606 cells.
#
#   panto flow data/cases/flow_panhead_open_360_sa_wall_function.yaml --out out/panhead_open_wf
#
# Beside flow_panhead_open_360_sa.yaml (wall layers resolved to y+ < 1, 10 290 cells, a sparse
# LU a step): the cells' aspect ratios stay near twelve, so the laminar default's LU-SGS
# Newton-Krylov converges its steps, and a step costs about a third of the wall-resolved one
# (docs/verification.md, "SA with the wall function on the panhead").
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
  freestream:
    velocity_mps: 100.0          # 360 km/h
    pressure_pa: 101325
    temperature_k: 288.15
  boundary:
    inflow: [inlet]
    inflow_imposes: density
    outflow: [outlet]
    farfield: [top]
    slip: [roof]                  # as in flow_panhead_open_360.yaml
    wall: [strip_front, strip_rear, bracket]
    relaxation_per_s: 40
  numerics:
    second_order: true
    limiter: venkatakrishnan
  time:
    scheme: bdf2_dual_time
    dt_s: 5.0e-5
    end_time_s: 1.05
    inner_solver: newton_krylov
    krylov_dimension: 8
    max_inner: 2
    inner_tolerance: 0.05
    extrapolate_guess: true
  output:
    force_groups: [strip_front, strip_rear, bracket]
    reference_length_m: 0.05
    statistics_start_s: 0.05
    fields_every_s: 0.05
