# The panhead in the open air at 360 km/h, bodies fixed: the 2D section of
# data/geometry/panhead_default.yaml (two strips with supports, the bracket below) 1.45 m above
# the car roof, in a uniform 100 m/s stream of sea-level air.
#
#   panto flow data/cases/flow_panhead_open_360.yaml --out out/panhead_open
#
# writes the lift and drag of strip+support, bracket and panhead in newtons (the 2D forces per
# span times the spans of the geometry file), their statistics and dominant frequencies.
# The strips' Reynolds number is about 3e5: the flow is treated as under-resolved laminar
# (docs/design_notes.md); the sharp edges fix the separation.
panhead:
  include: panhead_default
flow:
  mesh:
    source: panhead
  gas:
    viscosity_law: sutherland
  freestream:
    velocity_mps: 100.0          # 360 km/h
    pressure_pa: 101325
    temperature_k: 288.15
  boundary:
    inflow: [inlet]
    inflow_imposes: density
    outflow: [outlet]
    farfield: [top]
    # The roof as a slip wall: the 2D section does not model the roof's own boundary layer,
    # whose thickness depends on the train ahead of the pantograph.
    slip: [roof]
    wall: [strip_front, strip_rear, bracket]
    relaxation_per_s: 40          # about 0.5 c / L over the 4 m domain: non-reflecting
  numerics:
    second_order: true
    limiter: venkatakrishnan
  time:
    scheme: bdf2_dual_time
    dt_s: 5.0e-5                  # about 65 steps per period of the strips' shedding (~300 Hz)
    end_time_s: 0.1
    # Newton-Krylov from a start extrapolated in time: one Newton step of up to 8 GMRES vectors,
    # a second if the unsteady residual has not fallen to 0.05 of the previous state's. Against
    # a converged reference this leaves, of the error of the earlier 1e-4 s step with three
    # Newton steps, a fifth in the strips' lift, a third in the drag and three quarters in the
    # bracket's lift, for 22 % fewer residual evaluations (bench/inner_accuracy.cc,
    # docs/verification.md).
    inner_solver: newton_krylov
    krylov_dimension: 8
    max_inner: 2
    inner_tolerance: 0.05
    extrapolate_guess: true
  output:
    force_groups: [strip_front, strip_rear, bracket]
    reference_length_m: 0.05      # the strip's height
    statistics_start_s: 0.03      # after the start-up transient (6 passes of the air over the panhead)
    fields_every_s: 0.01
