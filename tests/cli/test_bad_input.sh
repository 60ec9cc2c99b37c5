#!/usr/bin/env bash
# Bad input to `panto`: each case must exit 2 with exactly one line on stderr naming the key or
# file, and must leave no run directory that looks complete (no summary.json).
# Usage: test_bad_input.sh PANTO SOURCE_DIR
set -u
panto=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
passes=0

# expect_bad NAME EXPECTED_SUBSTRING ARGS...
expect_bad() {
  local name=$1 expected=$2
  shift 2
  local out="$work/out_$name"
  if [ "$1" = run ] || [ "$1" = track ] || [ "$1" = tunnel ] || [ "$1" = flow ]; then set -- "$@" --out "$out"; fi
  [ "$1" = excite ] && out="$work/ex"
  "$panto" "$@" >"$work/stdout" 2>"$work/stderr"
  local rc=$?
  local lines
  lines=$(wc -l <"$work/stderr")
  local problems=""
  [ "$rc" -eq 2 ] || problems+=" exit=$rc (want 2)"
  [ "$lines" -eq 1 ] || problems+=" stderr has $lines lines (want 1)"
  grep -qF -- "$expected" "$work/stderr" || problems+=" stderr lacks '$expected'"
  [ ! -e "$out/summary.json" ] || problems+=" $out/summary.json exists"
  if [ -n "$problems" ]; then
    echo "FAIL $name:$problems"
    sed 's/^/    stderr: /' "$work/stderr"
    failures=$((failures + 1))
  else
    echo "ok   $name: $(cat "$work/stderr")"
    passes=$((passes + 1))
  fi
}

cat >"$work/broken.yaml" <<'YAML'
run:
  speed_mps: [100
YAML
cat >"$work/typo.yaml" <<'YAML'
run:
  speed_mps: 100
  distanse_m: 800
YAML
cat >"$work/type.yaml" <<'YAML'
run: {speed_mps: fast}
YAML
cat >"$work/mass.yaml" <<'YAML'
pantograph: {include: dsa380, masses_kg: [7.12, -6.0, 5.8]}
YAML
cat >"$work/speed.yaml" <<'YAML'
run: {speed_mps: -100}
YAML
cat >"$work/dt.yaml" <<'YAML'
run: {output_dt_s: -0.001}
YAML
printf 'time_s,velocity_mps\n0,0\n10,0\n' >"$work/roof_nodisp.csv"
cat >"$work/roof.yaml" <<YAML
carbody: {model: file, file: $work/roof_nodisp.csv}
YAML
cat >"$work/loads.yaml" <<YAML
run: {aero_model: prescribed}
aero: {prescribed_file: $work/no_such_loads.csv}
YAML

vib="$src/data/cases/open_air_360_vibration.yaml"
expect_bad negative_wavelength "carbody.track.wavelength_min_m = -2: must be > 0" track "$vib" --set carbody.track.wavelength_min_m=-2
expect_bad inverted_band "must exceed carbody.track.wavelength_min_m" track "$vib" --set carbody.track.wavelength_max_m=1
expect_bad unknown_spectrum "must be one of chinese_ballastless, german_low, german_high, table, harmonic (did you mean 'german_low'?)" track "$vib" --set carbody.track.spectrum=german_lo
expect_bad lever_arm "the pantograph must stand on the car" run "$vib" --set carbody.vehicle.pantograph_offset_m=20
expect_bad track_needs_vehicle "panto track needs carbody.model = vehicle" track "$src/data/cases/open_air_360_no_wind.yaml"
tun="$src/data/cases/paper_tunnel_360.yaml"
expect_bad long_train "train.length_m = 900: a train longer than the run" tunnel "$tun" --set train.length_m=900
expect_bad small_tunnel "the train must be smaller than the tunnel" tunnel "$tun" --set tunnel.area_m2=10
expect_bad probe_outside "tunnel.probes_m: probe at 600 m lies outside the tunnel" run "$tun" --set "tunnel.probes_m=[100, 600]"
expect_bad negative_length "tunnel.length_m = -480: must be > 0" tunnel "$tun" --set tunnel.length_m=-480
expect_bad negative_nose "train.nose_length_m = -10: must be > 0" tunnel "$tun" --set train.nose_length_m=-10
expect_bad tunnel_needs_tunnel "panto tunnel needs run.inflow = tunnel" tunnel "$src/data/cases/open_air_360_no_wind.yaml"
art="$src/data/cases/open_air_360_no_wind_articulated.yaml"
expect_bad unreachable_height "pantograph.articulated.working_height_m = 6: the linkage cannot bring the strips there" run "$art" --set pantograph.articulated.working_height_m=6
expect_bad articulated_masses "pantograph.articulated.masses_kg: needs 6 values, has 2" run "$art" --set "pantograph.articulated.masses_kg=[1, 2]"
expect_bad missing_table "no_such_table.csv: no such file" track "$vib" --set carbody.track.spectrum=table --set "carbody.track.table_file=$work/no_such_table.csv"
if [ -e "$work/out_missing_table" ]; then
  echo "FAIL missing_table: the output directory was created"; failures=$((failures + 1))
else
  echo "ok   missing_table: no output directory"; passes=$((passes + 1))
fi
expect_bad missing_case "no_such_case.yaml" run "$work/no_such_case.yaml"
expect_bad broken_yaml "broken.yaml:3:1: YAML syntax error" run "$work/broken.yaml"
expect_bad unknown_key "did you mean 'run.distance_m'?" run "$work/typo.yaml"
expect_bad wrong_type "run.speed_mps = 'fast': expected a number" run "$work/type.yaml"
expect_bad negative_mass "pantograph.masses_kg[1] = -6: must be > 0" run "$work/mass.yaml"
expect_bad negative_speed "run.speed_mps = -100: must be > 0" run "$work/speed.yaml"
expect_bad negative_dt "run.output_dt_s = -0.001: must be > 0" run "$work/dt.yaml"
expect_bad csv_missing_column "missing column 'displacement_m'" run "$work/roof.yaml"
expect_bad missing_loads_file "no_such_loads.csv: no such file" run "$work/loads.yaml"
expect_bad bad_set "did you mean 'run.speed_mps'?" run --set run.sped_mps=3
expect_bad bad_choice "must be one of none, prescribed, quasi_steady" run --set run.aero_model=cfdd
expect_bad unknown_option "--frobnicate" run --frobnicate
expect_bad validate_typo "did you mean 'run.distance_m'?" validate "$work/typo.yaml"

# panto flow: a small channel, then broken variants of it.
cat >"$work/channel.yaml" <<'YAML'
flow:
  mesh: {source: rectangle, rectangle: {length_m: 1.0, height_m: 0.2, cells_x: 10, cells_y: 4}}
  boundary: {inflow: [left], outflow: [right], wall: [bottom, top]}
  time: {dt_s: 1.0e-4, end_time_s: 3.0e-4}
YAML
sed 's/wall: \[bottom, top\]/wall: [bottom]/' "$work/channel.yaml" >"$work/no_top.yaml"
sed 's/wall: \[bottom, top\]/wall: [bottom, top, lid]/' "$work/channel.yaml" >"$work/lid.yaml"
sed 's/source: rectangle, /source: file, file: no_such.msh, /' "$work/channel.yaml" >"$work/no_msh.yaml"
# A Gmsh 2.2 mesh of two triangles, the second one inverted.
cat >"$work/inverted.msh" <<'MSH'
$MeshFormat
2.2 0 8
$EndMeshFormat
$PhysicalNames
2
1 1 "wall"
2 2 "fluid"
$EndPhysicalNames
$Nodes
4
1 0 0 0
2 1 0 0
3 1 1 0
4 0 1 0
$EndNodes
$Elements
6
1 1 2 1 1 1 2
2 1 2 1 1 2 3
3 1 2 1 1 3 4
4 1 2 1 1 4 1
5 2 2 2 1 1 2 3
6 2 2 2 1 1 4 3
$EndElements
MSH
cat >"$work/inverted.yaml" <<YAML
flow:
  mesh: {source: file, file: $work/inverted.msh}
  boundary: {wall: [wall]}
  time: {dt_s: 1.0e-4, end_time_s: 3.0e-4}
YAML
expect_bad flow_missing_group "group 'top' has no condition" flow "$work/no_top.yaml"
expect_bad flow_unknown_group "has no boundary group 'lid'" flow "$work/lid.yaml"
expect_bad flow_negative_viscosity "flow.gas.viscosity_pa_s = -1" flow "$work/channel.yaml" --set flow.gas.viscosity_pa_s=-1
expect_bad flow_negative_limiter_freeze "flow.numerics.freeze_limiter_after = -1" flow "$work/channel.yaml" --set flow.numerics.freeze_limiter_after=-1
expect_bad flow_missing_msh "no_such.msh: no such mesh file" flow "$work/no_msh.yaml"
expect_bad flow_inverted_cell "is inverted" flow "$work/inverted.yaml"
expect_bad flow_probe_outside "probe 0 at (5, 5) m is outside the mesh" flow "$work/channel.yaml" --set "flow.output.probes_m=[5, 5]"
expect_bad flow_odd_probes "give x, y pairs" flow "$work/channel.yaml" --set "flow.output.probes_m=[0.5]"
expect_bad flow_end_before_dt "flow.time.end_time_s = 1e-05" flow "$work/channel.yaml" --set flow.time.end_time_s=1e-5
# The turbulence closure and the flat plate's mesh and stations.
plate="$src/data/cases/flow_flat_plate_sa.yaml"
expect_bad flow_turbulence_model "flow.turbulence.model = 'foo': must be one of none, sa, sa_neg" flow "$plate" --set flow.turbulence.model=foo
expect_bad flow_turbulence_rk3 "needs flow.time.scheme bdf2_dual_time" flow "$plate" --set flow.time.scheme=rk3
expect_bad flow_turbulence_inviscid "needs a viscous gas" flow "$plate" --set flow.gas.viscosity_pa_s=0
expect_bad flow_plate_first_cell "flow.mesh.flat_plate.first_cell_m = 0.1: must be below" flow "$plate" --set flow.mesh.flat_plate.first_cell_m=0.1
expect_bad flow_preconditioner "flow.time.preconditioner = 'ilu': must be one of lu_sgs, sparse_lu" flow "$plate" --set flow.time.preconditioner=ilu
expect_bad flow_factorise_every "flow.time.factorise_every = 0: must be >= 1" flow "$plate" --set flow.time.factorise_every=0
expect_bad flow_jump_growth "flow.time.jump_growth = 0.5: must be 0 (never take an update back) or > 1" flow "$plate" --set flow.time.jump_growth=0.5
expect_bad flow_wall_function_laminar "flow.turbulence.wall_treatment = wall_function: needs flow.turbulence.model sa or sa_neg" flow "$plate" --set flow.turbulence.model=none --set flow.turbulence.wall_treatment=wall_function
expect_bad flow_wall_treatment "flow.turbulence.wall_treatment = 'log_law': must be one of resolved, wall_function" flow "$plate" --set flow.turbulence.wall_treatment=log_law
square="$src/data/cases/flow_square_cylinder_re21400.yaml"
expect_bad flow_square_cells_side "flow.mesh.square: cells_side must be even" flow "$square" --set flow.mesh.square.cells_side=15
expect_bad flow_square_ring "flow.mesh.square: upstream_m, downstream_m and half_height_m must reach beyond" flow "$square" --set flow.mesh.square.upstream_m=0.006
expect_bad flow_skin_friction_station "skin_friction_x_m: x = 5 m lies outside" flow "$plate" --set "flow.output.skin_friction_x_m=[5]"

# The panhead: bad geometry, motion and tunnel inflow (a coarse mesh: these fail before running).
panhead="$src/data/cases/flow_panhead_open_360.yaml"
coarse=(--set flow.mesh.panhead.near_size_m=0.05 --set flow.mesh.panhead.far_size_m=0.4)
expect_bad panhead_strips_overlap "panhead.strip_spacing_m = 0.05" flow "$panhead" --set panhead.strip_spacing_m=0.05
expect_bad panhead_unknown_body "flow.motion.plunge_body = 'wing'" flow "$panhead" --set flow.motion.plunge_body=wing
expect_bad panhead_plunge_no_amplitude "needs amplitude_m > 0" flow "$panhead" --set flow.motion.plunge_body=bracket
expect_bad panhead_plunge_inverts "displacing body 'bracket' by 0.3 m inverts the cell" flow "$panhead" "${coarse[@]}" \
  --set flow.motion.plunge_body=bracket --set flow.motion.amplitude_m=0.3 --set flow.motion.frequency_hz=10
expect_bad panhead_rings_touch "flow.mesh.panhead.ring_thickness_m = 0.05" flow "$panhead" --set flow.mesh.panhead.ring_thickness_m=0.05
tunnel_fed="$src/data/cases/flow_panhead_tunnel_360.yaml"
expect_bad panhead_tunnel_case_missing "no_such_case.yaml" flow "$tunnel_fed" --set flow.inflow.tunnel_case=no_such_case.yaml
expect_bad panhead_tunnel_case_open_air "has run.inflow = open_air, not tunnel" flow "$tunnel_fed" \
  --set "flow.inflow.tunnel_case=$src/data/cases/open_air_360_no_wind.yaml"
expect_bad panhead_tunnel_past_end "runs past the end of the passage" flow "$tunnel_fed" --set flow.inflow.time_offset_s=7.99

# The coupled full-order run (aero_model: cfd), --resume and verify.
coupled="$src/data/cases/coupled_open_360.yaml"
expect_bad coupled_tolerance "coupling.tolerance" run "$coupled" --set coupling.tolerance=2
expect_bad coupled_acceleration "coupling.acceleration" run "$coupled" --set coupling.acceleration=newton
expect_bad coupled_flow_case_missing "coupling.flow_case: " run "$coupled" --set coupling.flow_case=no_such_flow.yaml
expect_bad coupled_window_below_flow_step "shorter than the flow step" run "$coupled" --set coupling.window_s=2e-5
expect_bad coupled_explicit_flow "bdf2_dual_time" run "$coupled" --set "coupling.flow_overrides=[flow.time.scheme=rk3]"
mkdir -p "$work/no_checkpoint"
expect_bad resume_without_checkpoint "no checkpoint.h5 there" run --resume "$work/no_checkpoint"
expect_bad resume_with_case "--resume takes the case and overrides from the checkpoint" run "$coupled" --resume "$work/no_checkpoint"
expect_bad verify_unknown_check "no check named 'no_such_check'" verify no_such_check --out "$work/verify"

# The paper report: a directory that is no run, a run at a speed the paper did not run, an
# open-air run that is none of Table 1's rows.
mkdir -p "$work/not_a_run" "$work/run_300"
expect_bad report_not_a_run "not_a_run/summary.json: no such file" report "$work/not_a_run"
expect_bad report_missing_dir "Directory does not exist" report "$work/no_such_dir"
echo '{"status": "success", "speed_kmh": 300, "carbody": "none", "signals": {}}' >"$work/run_300/summary.json"
expect_bad report_wrong_speed "speed 300 km/h is not one of the paper's" report "$work/run_300"
mkdir -p "$work/run_open_quasi_steady"
echo '{"status": "success", "speed_kmh": 360, "inflow": "open_air", "aero_model": "quasi_steady", "carbody": "none", "signals": {}}' >"$work/run_open_quasi_steady/summary.json"
expect_bad report_open_air_row "aero model 'quasi_steady' is none of Table 1's rows" report "$work/run_open_quasi_steady"

# Training runs and surrogates: a model that is not windowed, a band without lines, snapshot
# files and run directories that are not what the commands need, a CSV with an unknown column.
expect_bad excite_not_windowed "panto excite needs a windowed model" excite "$src/data/cases/open_air_360_quasi_steady.yaml" --out "$work/ex"
expect_bad excite_empty_band "excitation.period_s = 0.01: no line (a multiple of 100 Hz)" excite "$src/data/campaign/excite_open.yaml" --set excitation.period_s=0.01 --out "$work/ex"
expect_bad excite_csv_without_file "excitation.csv_file: required" excite "$src/data/campaign/excite_open.yaml" --set excitation.kind=csv --out "$work/ex"
echo "not hdf5" >"$work/not.h5"
expect_bad rom_fit_not_hdf5 "not.h5" rom fit "$work/not.h5" --out "$work/model.h5"
expect_bad rom_fit_bad_lags "--lags = -1: must be >= 0" rom fit "$work/not.h5" --out "$work/model.h5" --lags -1
expect_bad rom_info_not_a_model "not.h5" rom info "$work/not.h5"
# rom check --from-m: at the run's own statistics start it gives the run's own rows; past the
# run's end it is refused.
"$panto" run "$src/data/cases/open_air_360_quasi_steady.yaml" --set run.aero_model=rom --set run.distance_m=60 --set run.stats_skip_m=10 \
  --set output.figures=false --out "$work/qs60" -q >/dev/null 2>&1
"$panto" rom check "$src/data/surrogates/default.h5" "$work/qs60" --out "$work/check_own" >/dev/null 2>&1
"$panto" rom check "$src/data/surrogates/default.h5" "$work/qs60" --out "$work/check_from" --from-m 10 >/dev/null 2>&1
if [ -s "$work/check_own/rom_check.md" ] &&
   diff <(grep '^| [a-z]' "$work/check_own/rom_check.md") <(grep '^| [a-z]' "$work/check_from/rom_check.md") >/dev/null &&
   grep -q "from x = 10 m" "$work/check_from/rom_check.md"; then
  echo "ok   rom_check_from_m: --from-m at the run's statistics start gives the run's own rows"; passes=$((passes + 1))
else
  echo "FAIL rom_check_from_m: the rows differ or the stretch is not stated"; failures=$((failures + 1))
fi
expect_bad rom_check_from_m_past_the_end "--from-m 900 leaves fewer than two samples" rom check "$src/data/surrogates/default.h5" "$work/qs60" --out "$work/check_900" --from-m 900
if [ -e "$work/check_900" ]; then
  echo "FAIL rom_check_from_m_past_the_end: the output directory was created"; failures=$((failures + 1))
else
  echo "ok   rom_check_from_m_past_the_end: no output directory"; passes=$((passes + 1))
fi
expect_bad rom_check_not_a_run "not_a_run/summary.json: no such file" rom check "$src/data/surrogates/default.h5" "$work/not_a_run" --out "$work/check"
expect_bad rom_file_missing "aero.rom_file = $work/none.h5: $work/none.h5 does not exist" run --set run.aero_model=rom --set aero.rom_file="$work/none.h5"
printf 'time_s,u_rel_mps,rho_kgm3,w_strip_support_mps,w_bracket_mps,lift_strip_support_n,lift_bracket_n,yaw_rad\n0,100,1.2,0,0,1,1,0\n' >"$work/forces.csv"
printf 'time_s,u_rel_mps,rho_kgm3,w_strip_support_mps,w_bracket_mps,lift_strip_support_n,lift_bracket_n\n0,100,1.2,0,0,1,1\n1e-4,100,1.2,0,0,1,1\n2e-4,100,1.2,0,0,1,1\n' >"$work/good.csv"
"$panto" snapshots import "$work/good.csv" --out "$work/good.h5" >/dev/null
expect_bad rom_fit_bad_slow_band "--slow-band" rom fit "$work/good.h5" --out "$work/model.h5" --slow-band wide
expect_bad rom_fit_skip_per_file "--skip gives 3 values for 2 snapshot files" rom fit "$work/good.h5" "$work/good.h5" --out "$work/model.h5" --skip 0 0.1 0.2
expect_bad rom_check_no_seeds "--seeds" rom check "$src/data/surrogates/default.h5" "$work/qs60" --out "$work/check_seeds" --seeds 0
expect_bad rom_seed_negative "aero.rom_seed" run --set run.aero_model=rom --set aero.rom_seed=-1
expect_bad spanwise_mean_time_zero "coupling.spanwise_mean_time_s" run "$src/data/cases/coupled_open_360.yaml" --set coupling.spanwise_mean_time_s=0
expect_bad spanwise_length_negative "coupling.spanwise_correlation_length_m" run "$src/data/cases/coupled_open_360.yaml" --set coupling.spanwise_correlation_length_m=-0.1
expect_bad rom_pod_without_fields "good.h5: 0 stored fields; a POD needs at least 2" rom pod "$work/good.h5" --out "$work/pod"
expect_bad import_unknown_column "column 'yaw_rad' is not a snapshot input or output" snapshots import "$work/forces.csv" --out "$work/s.h5"

# Sweeps: a bad sweep file is refused before any point runs, naming the axis; no sweep directory.
printf 'sweep:\n  case: %s/data/cases/paper_tunnel_360.yaml\naxes:\n  - key: tunnel.area_m2\n    values: [60, -5]\n' "$src" >"$work/sweep_range.yaml"
expect_bad sweep_value_out_of_range "axis tunnel.area_m2 = -5: --set: tunnel.area_m2 = -5: must be > 0" sweep "$work/sweep_range.yaml" --out "$work/sw"
printf 'sweep:\n  case: %s/data/cases/paper_tunnel_360.yaml\naxes:\n  - key: tunnel.area_m2\n    from: 40\n    to: 80\n    count: 0\n' "$src" >"$work/sweep_count.yaml"
expect_bad sweep_count_zero "axes[0] (tunnel.area_m2).count = 0: must be >= 1" sweep "$work/sweep_count.yaml" --out "$work/sw"
printf 'sweep:\n  case: %s/data/cases/paper_tunnel_360.yaml\naxes:\n  - key: tunel.area_m2\n    values: [60]\n' "$src" >"$work/sweep_key.yaml"
expect_bad sweep_unknown_key "axes[0] (tunel.area_m2): no such case key; did you mean tunnel.area_m2?" sweep "$work/sweep_key.yaml" --out "$work/sw"
printf 'sweep:\n  case: %s/data/cases/paper_tunnel_360.yaml\naxes:\n  - key: tunnel.area_m2\n    values: []\n' "$src" >"$work/sweep_empty.yaml"
expect_bad sweep_empty_axis "axes[0] (tunnel.area_m2).values: empty axis" sweep "$work/sweep_empty.yaml" --out "$work/sw"
printf 'sweep:\n  case: no_such_case.yaml\naxes:\n  - key: tunnel.area_m2\n    values: [60]\n' >"$work/sweep_case.yaml"
expect_bad sweep_missing_case "sweep.case = no_such_case.yaml" sweep "$work/sweep_case.yaml" --out "$work/sw"
expect_bad sweep_no_file "panto sweep: give a sweep file (or --resume DIR)" sweep
expect_bad sweep_bad_threads "--threads = -1: must be >= 0" sweep "$src/data/sweeps/speed_open_air.yaml" --out "$work/sw" --threads -1
expect_bad sweep_resume_not_a_sweep "no sweep_state.json (not a sweep directory)" sweep --resume "$work"
[ ! -e "$work/sw" ] || { echo "FAIL sweep: a refused sweep left $work/sw"; failures=$((failures + 1)); }

# Calibrations: a bad calibration file is refused before any passage, naming the entry; no
# calibration directory.
cal_head="cases:\n  - case: $src/data/cases/open_air_360_no_wind.yaml\n"
cal_measured="    measured: {contact_force_mean: {value: 80, sigma: 1}}\n"
cal_param="parameters:\n  pantograph.static_uplift_n: {start: 70, min: 50, max: 100}\n"
printf "${cal_head}${cal_measured}parameters:\n  pantograph.stiffnes: {start: 1, min: 0, max: 2}\n" >"$work/cal_key.yaml"
expect_bad calibrate_unknown_key "parameters.pantograph.stiffnes: no such case key" calibrate "$work/cal_key.yaml" --out "$work/cal"
printf "${cal_head}${cal_measured}parameters:\n  pantograph.static_uplift_n: {start: 70, min: 100, max: 50}\n" >"$work/cal_bounds.yaml"
expect_bad calibrate_bounds_reversed "min = 100 is not below max = 50" calibrate "$work/cal_bounds.yaml" --out "$work/cal"
printf "${cal_head}${cal_measured}parameters:\n  pantograph.static_uplift_n: {start: 20, min: 50, max: 100}\n" >"$work/cal_start.yaml"
expect_bad calibrate_start_outside "start = 20: outside [50, 100]" calibrate "$work/cal_start.yaml" --out "$work/cal"
printf "${cal_head}${cal_param}" >"$work/cal_nomeasure.yaml"
expect_bad calibrate_no_measurements "cases[0]: no measured statistics" calibrate "$work/cal_nomeasure.yaml" --out "$work/cal"
printf 'position_m,force_n\n0,70\n1,71\n' >"$work/cal_series_col.csv"
printf "${cal_head}    measured_series: {file: cal_series_col.csv, sigma: {contact_force_mean: 1}}\n${cal_param}" >"$work/cal_series_col.yaml"
expect_bad calibrate_series_missing_column "missing column 'contact_force_n'" calibrate "$work/cal_series_col.yaml" --out "$work/cal"
printf 'position_m,contact_force_n\n0,70\n1,NaN\n2,71\n' >"$work/cal_series_nan.csv"
printf "${cal_head}    measured_series: {file: cal_series_nan.csv, sigma: {contact_force_mean: 1}}\n${cal_param}" >"$work/cal_series_nan.yaml"
expect_bad calibrate_series_nan "cal_series_nan.csv:3: column 'contact_force_n' = 'NaN': not a finite number" calibrate "$work/cal_series_nan.yaml" --out "$work/cal"
expect_bad calibrate_no_file "no_such_calibration.yaml: no such calibration file" calibrate "$work/no_such_calibration.yaml" --out "$work/cal"
[ ! -e "$work/cal" ] || { echo "FAIL calibrate: a refused calibration left $work/cal"; failures=$((failures + 1)); }

# Values that are not values, and values whose size would exhaust memory: refused before
# anything is allocated, naming the key.
expect_bad speed_infinite "run.speed_mps = .inf: must be a finite number" run --set run.speed_mps=.inf
expect_bad speed_nan "run.distance_m = .nan: must be a finite number" run --set run.distance_m=.nan
expect_bad output_dt_tiny "run.output_dt_s = 1e-12 over 8 s" run --set run.output_dt_s=1e-12
expect_bad distance_huge "would store" run --set run.distance_m=1e308
expect_bad speed_tiny "would store" run --set run.speed_mps=1e-300
expect_bad name_leaves_out "run.name = ../x: a name, not a path" run --set run.name=../x
cat >"$work/duplicate.yaml" <<'YAML'
run:
  speed_mps: 100
  distance_m: 200
  speed_mps: 80
YAML
expect_bad duplicate_key "duplicate.yaml:4: 'speed_mps' is given twice (first at line 2)" validate "$work/duplicate.yaml"
printf 'run: {distance_m: 200}\ncatenary: {include: paper_eq2}\ncatenary: {stiffness_max_n_per_m: 8000}\n' >"$work/duplicate_section.yaml"
expect_bad duplicate_section "duplicate_section.yaml:3: 'catenary' is given twice (first at line 2)" validate "$work/duplicate_section.yaml"
expect_bad tunnel_cells "tunnel.cell_m = 1e-07 would make 4800000000 cells" validate "$src/data/cases/paper_tunnel_360.yaml" --set tunnel.cell_m=1e-7
expect_bad tunnel_cells_overflow "tunnel.cell_m = 1e-09 would make 4.8e+11 cells" validate "$src/data/cases/paper_tunnel_360.yaml" --set tunnel.cell_m=1e-9
expect_bad roof_samples "carbody.sample_dt_s = 1e-12 over 1000 m" track "$src/data/cases/open_air_360_vibration.yaml" --set carbody.sample_dt_s=1e-12
expect_bad track_grid "carbody.track.grid_dx_m = 1e-09 over twice 1000 m" validate "$src/data/cases/open_air_360_vibration.yaml" --set carbody.track.grid_dx_m=1e-9
expect_bad abs_tol_huge "run.abs_tol = 1e+300: must be in (0, 0.001]" run --set run.abs_tol=1e300
expect_bad validate_device "not a regular file: /dev/zero" validate /dev/zero
expect_bad filter_above_nyquist "output.contact_force_filter_hz = 1000: must be below the outputs' Nyquist frequency" run --set output.contact_force_filter_hz=1000
printf 'pantograph: {include: /dev/zero}\n' >"$work/include_device.yaml"
expect_bad include_device "/dev/zero: not a regular file" validate "$work/include_device.yaml"

# `validate` reads what `run` reads: the roof motion, the prescribed loads.
expect_bad validate_roof_missing "no_roof.csv: no such file" validate "$src/data/cases/open_air_360_no_wind.yaml" --set carbody.model=file --set carbody.file="$work/no_roof.csv"
printf 'time_s,displacement_m\n0,0\n1,0\n' >"$work/roof_short.csv"
expect_bad validate_roof_short "roof_short.csv: column time_s covers [0, 1] but the run needs [0, 8]" validate "$src/data/cases/open_air_360_no_wind.yaml" --set carbody.model=file --set carbody.file="$work/roof_short.csv"
expect_bad validate_prescribed_no_file "aero.prescribed_file: required when run.aero_model = prescribed" validate "$src/data/cases/open_air_360_no_wind.yaml" --set run.aero_model=prescribed
printf 'time_s,lift_strip_support_n\n0,0\n10,0\n' >"$work/loads_nocol.csv"
expect_bad validate_prescribed_column "missing column 'lift_bracket_n'" validate "$src/data/cases/open_air_360_no_wind.yaml" --set run.aero_model=prescribed --set aero.prescribed_file="$work/loads_nocol.csv"

# A numerical failure: exit 1, one line on stderr naming it, no verdict printed, and
# summary.json's EN 50367 not a pass; into the directory of an earlier good run, whose files
# must not stay beside the failed summary.
"$panto" run "$src/data/cases/open_air_360_no_wind.yaml" --set run.distance_m=50 --out "$work/failed" -q >/dev/null 2>&1
"$panto" run "$src/data/cases/open_air_360_no_wind.yaml" --set run.distance_m=50 \
  --set run.rel_tol=1e-17 --set run.abs_tol=1e-30 --out "$work/failed" >"$work/stdout" 2>"$work/stderr"
rc=$?
problems=""
[ "$rc" -eq 1 ] || problems+=" exit=$rc (want 1)"
[ "$(wc -l <"$work/stderr")" -eq 1 ] && grep -q "run failed" "$work/stderr" || problems+=" stderr: $(cat "$work/stderr")"
grep -q "pass" "$work/stdout" && problems+=" a verdict printed: $(grep pass "$work/stdout")"
grep -q '"status": "failed"' "$work/failed/summary.json" || problems+=" summary.json: status not failed"
grep -q '"pass": true' "$work/failed/summary.json" && problems+=" summary.json: a failed run with en50367.pass true"
for f in psd.csv phase.csv contact_force.png psd.png; do
  [ -e "$work/failed/$f" ] && problems+=" the earlier run's $f left beside the failed summary"
done
if [ -n "$problems" ]; then echo "FAIL numerical_failure:$problems"; failures=$((failures + 1)); else echo "ok   numerical_failure: $(cat "$work/stderr")"; passes=$((passes + 1)); fi

# A run killed into the directory of an earlier good run: the earlier run stays whole (its
# summary, series and figures as they were), the killed one's files only in .partial/.
"$panto" run "$src/data/cases/open_air_360_no_wind.yaml" --set run.distance_m=50 --out "$work/kept" -q >/dev/null 2>&1
before=$(cd "$work/kept" && cat summary.json timeseries.csv contact_force.png | cksum)
"$panto" run "$src/data/cases/open_air_360_no_wind.yaml" --set run.distance_m=20000 --out "$work/kept" -q >/dev/null 2>&1 &
killed_pid=$!
for _ in $(seq 100); do [ -d "$work/kept/.partial" ] && break; sleep 0.05; done
sleep 0.5
kill -9 "$killed_pid" 2>/dev/null; wait "$killed_pid" 2>/dev/null
after=$(cd "$work/kept" && cat summary.json timeseries.csv contact_force.png | cksum)
if [ "$before" = "$after" ] && [ -d "$work/kept/.partial" ] && grep -q '"distance_m": 50' "$work/kept/summary.json"; then
  echo "ok   killed_run_keeps_earlier: the earlier run whole, the killed one in .partial/"; passes=$((passes + 1))
else
  echo "FAIL killed_run_keeps_earlier: the earlier run changed (or the second run finished before the kill)"; failures=$((failures + 1))
fi

# Built-in cases by name: listed by `panto cases`, run by name from any folder; an unknown
# name refused.
expect_bad case_name_unknown "no such case file, nor a built-in case of that name (panto cases lists them)" run no_such_case
if "$panto" cases | grep -q "^open_air_360_no_wind " &&
   (cd "$work" && "$panto" run open_air_360_no_wind --set run.distance_m=50 --set output.figures=false \
      --out "$work/by_name" -q >/dev/null 2>&1) && grep -q '"status": "success"' "$work/by_name/summary.json"; then
  echo "ok   case_by_name: listed and run by name"; passes=$((passes + 1))
else
  echo "FAIL case_by_name: panto cases / panto run NAME"; failures=$((failures + 1))
fi

# The effective parameters: the case's own choices and the overrides, marked; --verbose: all.
out=$("$panto" validate "$src/data/cases/paper_tunnel_360.yaml" --set run.speed_mps=110)
if echo "$out" | grep -q "run.inflow .*= tunnel$" && echo "$out" | grep -q "run.speed_mps .*= 110 m/s   (--set)" &&
   ! echo "$out" | grep -q "catenary.exponent" &&
   "$panto" validate "$src/data/cases/paper_tunnel_360.yaml" --verbose | grep -q "catenary.exponent"; then
  echo "ok   effective_parameters: the case's choices, the overrides marked, --verbose all"; passes=$((passes + 1))
else
  echo "FAIL effective_parameters: $out"; failures=$((failures + 1))
fi

# Bare panto: the commands, exit 0.
"$panto" >"$work/stdout" 2>"$work/stderr"
rc=$?
if [ "$rc" -eq 0 ] && grep -q "calibrate" "$work/stdout" && [ ! -s "$work/stderr" ]; then
  echo "ok   bare_panto: the commands listed"; passes=$((passes + 1))
else
  echo "FAIL bare_panto: exit $rc, stderr $(cat "$work/stderr")"; failures=$((failures + 1))
fi

echo "$passes passed, $failures failed"
[ "$failures" -eq 0 ]
