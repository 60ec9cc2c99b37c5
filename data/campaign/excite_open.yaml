# A training run of the default aerodynamic surrogate: the panhead's 2D flow
# (flow_panhead_open_360.yaml's mesh, numerics and step) in the open air, its strip+support and
# bracket moved by independent multisines over the band the passages excite (2-40 Hz), at
# the air speed run.speed_mps (scripts/train_default_rom.sh sets it per run). No pantograph:
# `panto excite` advances the flow window by window under the prescribed motion and writes
# snapshots.h5 for `panto rom fit`.
#
# Expected key output: summary.json's lift statistics per body (the strips' shedding near
# 300 Hz at 100 m/s, scaling with the speed), snapshots.h5 with one sample per window.
run:
  speed_mps: 100.0
  aero_model: cfd
  inflow: open_air
coupling:
  window_s: 0.0001
  flow_case: ../cases/flow_panhead_open_360.yaml
  warmup_s: 0.05
excitation:
  kind: multisine
  duration_s: 0.5
  ramp_s: 0.02
  period_s: 0.5
  f_min_hz: 2.0
  f_max_hz: 40.0
  # Above what passages reach (about 0.05-0.15 m/s), so that the air's damping stands out of
  # the shedding's noise; 0.5 m/s at 100 m/s is an angle of 0.3 degrees, still linear.
  strip_velocity_rms_mps: 0.5
  bracket_velocity_rms_mps: 0.5
  seed: 1
