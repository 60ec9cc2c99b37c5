# Laminar vortex shedding behind a cylinder in a channel: benchmark 2D-2 of Schäfer and Turek
# (1996), Re = U_mean D / nu = 100, run compressible at a mean Mach number of 0.1.
#
# Geometry as in the benchmark: channel 2.2 m x 0.41 m, cylinder of D = 0.1 m centred at
# (0.2, 0.2) m, slightly off the channel's centre line so that shedding starts by itself.
# Inflow: the parabolic profile of mean U = 34.32 m/s (maximum 1.5 U); air at 293.15 K and
# 101325 kPa, so M = U / c = 0.1. The viscosity is raised to rho U D / 100 to give Re = 100.
# The benchmark's accepted intervals (cd_max 3.22-3.24, cl_max 0.99-1.01, St 0.295-0.305) are
# checked in docs/verification.md, widened by 2 % for compressibility.
#
#   panto flow data/cases/flow_cylinder_2d2.yaml --out out/cylinder
#
# runs 80 convective times (t U / D = 80); the statistics are taken over the last 30.
flow:
  mesh:
    source: cylinder_channel
  gas:
    viscosity_law: constant
    viscosity_pa_s: 0.041329191   # rho U D / Re with rho = 1.204118 kg/m^3
  freestream:
    velocity_mps: 34.323198       # 0.1 times the speed of sound at 293.15 K
    pressure_pa: 101325
    temperature_k: 293.15
  boundary:
    inflow: [inlet]
    inflow_profile: parabolic
    outflow: [outlet]
    wall: [cylinder, bottom, top]
    # Non-reflecting inflow and outflow: at M = 0.1 the shedding radiates sound, which fixed
    # velocity and pressure would trap in the channel (its quarter-wave harmonics lie near the
    # drag's frequency). K = 0.25 c / L with c = 343 m/s and L = 2.2 m.
    relaxation_per_s: 39
  numerics:
    second_order: true
    limiter: none                 # the flow is smooth; a limiter would clip the wake's extrema
  time:
    scheme: bdf2_dual_time
    dt_s: 1.0e-4                  # about 100 steps per shedding period
    end_time_s: 0.23307852        # 80 D / U
    pseudo_cfl: 20
    max_inner: 60                 # 30 leaves a 4 % phase lag in the shedding (docs/verification.md)
    inner_tolerance: 5.0e-3
  output:
    force_groups: [cylinder]
    reference_length_m: 0.1
    statistics_start_s: 0.1456741 # the last 30 convective times
    probes_m: [0.15, 0.2, 0.25, 0.2]  # the benchmark's pressure points before and behind
    fields_every_s: 0.02
