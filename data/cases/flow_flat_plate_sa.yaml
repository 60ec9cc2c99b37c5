# The zero-pressure-gradient flat plate of the NASA Turbulence Modeling Resource (TMR): the
# Spalart-Allmaras verification case. M = 0.2, Re = 5e6 per metre, T = 300 K (540 R), a plate
# 2 m long behind a symmetry plane a third of a metre long, the top boundary 1 m above.
# TMR's grid-converged SA values: skin friction 0.0027055 at x = 0.97 m, drag coefficient
# 0.002856 on the plate's length (docs/verification.md).
#
#   panto flow data/cases/flow_flat_plate_sa.yaml --out out/flat_plate     (about 5 min)
#
# The flow is marched to its steady state in twenty steps of 0.05 s (each 1.7 plate lengths
# of flow), Newton-Krylov preconditioned with the factorised first-order operator: the
# residual falls seven orders. summary.json reports skin_friction_at_x0_97, drag_coefficient,
# the plate's y+ and the residual's first and last norms. This mesh is the middle one of the
# refinement ladder (scripts/flat_plate_ladder.sh: 1.5 times coarser and finer, chosen with
# --set flow.mesh.flat_plate.*; docs/verification.md has its table).
flow:
  mesh:
    source: flat_plate
    flat_plate:
      cells_plate: 96
      cells_upstream: 24
      cells_y: 64
      first_cell_m: 2.0e-6        # y+ of the first cells' centres about 0.2
      leading_edge_cell_m: 5.0e-4
  gas:
    viscosity_law: sutherland
    viscosity_pa_s: 1.716e-5      # at 273.15 K: 1.8459e-5 Pa s at 300 K
  turbulence:
    model: sa_neg
    freestream_ratio: 3           # TMR: nu~ = 3 nu in the free stream
  freestream:
    velocity_mps: 69.44379        # M = 0.2 at 300 K
    pressure_pa: 114453.05        # rho = 1.329072 kg/m^3: Re = 5e6 per metre
    temperature_k: 300
  boundary:
    farfield: [inlet, top]
    outflow: [outlet]
    symmetry: [symmetry]
    wall: [plate]                 # adiabatic
  numerics:
    second_order: true
    limiter: none                 # smooth flow
  time:
    scheme: bdf2_dual_time
    # LU-SGS, as sweep or as preconditioner, does not converge the 2 um wall cells' steps
    # (aspect ratios above 1e4); the assembled operator does (docs/design_notes.md). The pseudo
    # CFL sets the preconditioner's (and nu~'s) local time step.
    preconditioner: sparse_lu
    inner_solver: newton_krylov
    krylov_dimension: 30
    dt_s: 0.05
    end_time_s: 1.0
    pseudo_cfl: 30
    max_inner: 10
    inner_tolerance: 1.0e-3
  output:
    force_groups: [plate]
    reference_length_m: 2         # the drag coefficient on the plate's length
    statistics_start_s: 0.99      # the final state
    skin_friction_x_m: [0.97]
