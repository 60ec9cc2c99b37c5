# A training run of the Spalart-Allmaras surrogate: the coupled cases' own flow
# (flow_panhead_open_360_sa_wall_function.yaml: SA-neg with the wall function), in the open
# air, its strip+support and bracket moved by independent multisines over the band the
# passages excite (2-40 Hz), at the air speed run.speed_mps (scripts/train_default_rom.sh sets
# it per run, FLOW=sa_wall_function). No pantograph: `panto excite` advances the flow window by
# window under the prescribed motion and writes snapshots.h5 for `panto rom fit`.
#
# The motion is the passages' own size, 0.1 m/s RMS per body (excite_open.yaml, the laminar
# campaign's, takes 0.5): at 0.5 m/s the bodies drift 30 mm apart at the multisine's lowest
# lines and the SA section's lift answers below the shedding's band with twice the slow
# variance the motion part and the gap explain (docs/rom.md, "The SA campaign"), which the
# surrogate then carries as flow noise and which overdrove the pantograph by 74 % in strip
# displacement; at 0.1 m/s the slow band is the flow's own (0.0015 m^2 RMS at 115 m/s against
# 0.0030 at 0.5).
#
# Expected key output: summary.json's lift statistics per body (at 115 m/s the strips'
# shedding near 390 Hz, their lift 17 +- 304 N, the bracket's 3 +- 75 N), snapshots.h5 with
# one sample per window.
run:
  speed_mps: 100.0
  aero_model: cfd
  inflow: open_air
coupling:
  window_s: 0.0001
  flow_case: ../cases/flow_panhead_open_360_sa_wall_function.yaml
  warmup_s: 0.05
excitation:
  kind: multisine
  duration_s: 0.5
  ramp_s: 0.02
  period_s: 0.5
  f_min_hz: 2.0
  f_max_hz: 40.0
  strip_velocity_rms_mps: 0.1
  bracket_velocity_rms_mps: 0.1
  seed: 1
