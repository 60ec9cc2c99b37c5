# The panhead entering the paper's tunnel at 360 km/h, bodies fixed: the section of
# data/geometry/panhead_default.yaml fed by the 1D train-tunnel flow of paper_tunnel_360.yaml
# (480 m, 70 m^2 tunnel, three-car train). The pantograph reaches the portal 1.6 s into that
# passage, where the air it meets jumps from 100 m/s to the annulus flow of about 113 m/s; this
# case runs 0.15 s of flow from 1.55 s, so the jump comes at t = 0.05 s.
#
#   panto flow data/cases/flow_panhead_tunnel_360.yaml --out out/panhead_tunnel
#
# The inflow imposes the 1D model's relative speed and density, the outflow its pressure, and
# the top is a far field at its state: the tunnel's ceiling is not drawn (the 1D model's
# cross-section average already carries the blockage, and the window starts outside the
# tunnel). For a window wholly inside, the ceiling can be drawn as a slip wall:
#   --set flow.boundary.farfield=[] --set flow.boundary.slip=[roof,top]
#   --set flow.mesh.panhead.top_m=3.1   (crown of a 70 m^2 tunnel about 3.1 m above the roof)
panhead:
  include: panhead_default
flow:
  mesh:
    source: panhead
  gas:
    viscosity_law: sutherland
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
    # Faster than the open-air case's 40: the outside state changes at the portal, and the
    # boundaries must follow it within a few milliseconds.
    relaxation_per_s: 200
  numerics:
    second_order: true
    limiter: venkatakrishnan
  time:
    scheme: bdf2_dual_time
    dt_s: 5.0e-5
    end_time_s: 0.15
    inner_solver: newton_krylov     # as flow_panhead_open_360.yaml
    krylov_dimension: 8
    max_inner: 2
    inner_tolerance: 0.05
    extrapolate_guess: true
  output:
    force_groups: [strip_front, strip_rear, bracket]
    reference_length_m: 0.05
    statistics_start_s: 0.08      # inside the tunnel, after the jump has swept the domain
    fields_every_s: 0.025
