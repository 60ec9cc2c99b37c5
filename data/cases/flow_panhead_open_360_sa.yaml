# The panhead in the open air at 360 km/h, bodies fixed, with the Spalart-Allmaras closure
# (SA-neg) on wall layers at y+ < 1: the section and the stream of flow_panhead_open_360.yaml,
# whose laminar flow's mean lifts do not converge with the mesh (docs/verification.md).
#
#   panto flow data/cases/flow_panhead_open_360_sa.yaml --out out/panhead_open_sa
#
# 30 quadrilateral layers growing by 1.25 in the bodies' 10 mm rings: first cells of 3.1 um,
# the first cells' centres at y+ 0.18-0.28 on average and 0.63-0.70 at most on the three bodies
# (summary.json reports them). 10 290 cells. The run covers 1 s of statistics after 0.05 s of
# start-up, the time issue 28 asks for to see whether the section's flow switches between its
# states: about 0.27 s of wall time a step on one thread, so about 1.5 h (5564 s measured;
# docs/verification.md, "The panhead with SA on the case's mesh for 1 s").
panhead:
  include: panhead_default
flow:
  mesh:
    source: panhead
    panhead:
      layers: 30
      layer_growth: 1.25
  gas:
    viscosity_law: sutherland
  turbulence:
    model: sa_neg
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
    # The factorised first-order operator: the 3 um wall cells beside 6 mm ones defeat LU-SGS.
    preconditioner: sparse_lu
    factorise_every: 20
    inner_solver: newton_krylov
    krylov_dimension: 20
    # One Newton step a physical step. Its residual stalls in 200 corner cells (docs), but
    # the loads do not: against 30 Newton steps of 20 vectors, one leaves 0.7-1.4 N RMS in the
    # strips' and bracket's lift and the drag over 40 steps (bench/inner_accuracy.cc), against
    # their 150-290 N fluctuations and the 2.5-7.7 N that halving the step changes; six (2.1 s
    # a step) leave 0.02 N. A step counts as converged when that one Newton step took the
    # unsteady residual to a quarter of the previous state's, which almost none do.
    max_inner: 1
    inner_tolerance: 0.25
    extrapolate_guess: true
  output:
    force_groups: [strip_front, strip_rear, bracket]
    reference_length_m: 0.05
    statistics_start_s: 0.05
    fields_every_s: 0.05
