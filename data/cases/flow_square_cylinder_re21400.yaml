# Turbulent vortex shedding behind a square cylinder at Re = U D / nu = 21 400: the experiment
# of Lyn, Einav, Rodi and Park (1995), the standard test of URANS closures on a sharp-edged
# bluff body (the panhead's strips and bracket are sharp-edged too). Measured: Strouhal number
# 0.132, mean drag coefficient 2.1; URANS with one-equation closures commonly gives 0.125-0.145
# and 1.9-2.3, the range docs/verification.md checks against.
#
# Air at 293.15 K and 101325 Pa at M = 0.1 (34.32 m/s), D = 10 mm, the viscosity set to
# rho U D / Re; SA-neg with TMR's free-stream nu~ = 3 nu. Far field 10 D ahead and 10 D either
# side (5 % blockage, Lyn's channel had 7 %), outflow 20 D behind.
#
#   panto flow data/cases/flow_square_cylinder_re21400.yaml --out out/square_cylinder
#
# runs 150 convective times (t U / D); summary.json reports strouhal, cd_mean and cl_rms over
# the last 100 (about 13 shedding periods). Finer and coarser meshes and a halved step are
# chosen with --set flow.mesh.square.* and flow.time.dt_s; scripts/square_cylinder_ladder.sh
# runs the three meshes and the halved step and checks them. About 1.5 h on one thread
# (docs/verification.md, "The square cylinder": two coarser meshes and a halved step so far).
flow:
  mesh:
    source: square_cylinder
    square:
      side_m: 0.01
      upstream_m: 0.1
      downstream_m: 0.2
      half_height_m: 0.1
      cells_side: 32
      corner_cell_m: 1.0e-4
      layers: 22
      first_cell_m: 5.0e-6        # y+ about 1 on the sides
      ring_thickness_m: 2.0e-3
      near_size_m: 8.0e-4
      wake_length_m: 0.08
      far_size_m: 6.0e-3
  gas:
    viscosity_law: constant
    viscosity_pa_s: 1.93125e-5    # rho U D / Re with rho = 1.204118 kg/m^3
  turbulence:
    model: sa_neg
    freestream_ratio: 3
  freestream:
    velocity_mps: 34.323198       # 0.1 times the speed of sound at 293.15 K
    pressure_pa: 101325
    temperature_k: 293.15
  boundary:
    farfield: [inlet, top, bottom]
    outflow: [outlet]
    wall: [cylinder]
  numerics:
    second_order: true
    # The shear layers leave the corners as near-discontinuities: without a limiter a coarser
    # mesh of this case reached a negative pressure at the rear corner after 8 ms.
    limiter: venkatakrishnan
    # Kept from the third inner iteration on: recomputed every iteration it switched back and
    # forth and most steps ended at max_inner (docs/verification.md, "The square cylinder").
    freeze_limiter_after: 3
  time:
    scheme: bdf2_dual_time
    preconditioner: sparse_lu     # 5 um wall cells beside 0.1-0.5 mm ones along the sides
    inner_solver: newton_krylov
    krylov_dimension: 20
    factorise_every: 20           # the factorisation was most of an inner iteration's cost
    dt_s: 2.5e-5                  # about 90 steps per shedding period
    end_time_s: 0.04370163        # 150 D / U
    pseudo_cfl: 30
    max_inner: 10
    inner_tolerance: 1.0e-3
  output:
    force_groups: [cylinder]
    reference_length_m: 0.01
    statistics_start_s: 0.01456721  # the last 100 convective times
    fields_every_s: 0.01
