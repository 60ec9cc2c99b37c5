#!/usr/bin/env python3
"""Writes tests/regression/bitwise/CASE.json from a run's summary.json: every statistic of every
signal, the EN 50367 check and the integrator's event counts, exactly as summary.json holds them
(doubles round-trip through JSON's 17 significant digits).

Usage: make_bitwise.py CASE RUN_DIR   (RUN_DIR from `panto run data/cases/CASE.yaml --out RUN_DIR`)

These answers pin a refactoring that must change nothing: `ctest -L bitwise` compares them
exactly, the default suite to 1e-12 relative (another CPU's libm may round a last bit
differently). A changed file is its own commit, saying why the numbers moved (STYLE.md habit 9).
"""
import json
import sys

case, run_dir = sys.argv[1], sys.argv[2]
s = json.load(open(f"{run_dir}/summary.json"))
values = {}
for name, stats in s["signals"].items():
    for key, v in stats.items():
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            values[f"signals.{name}.{key}"] = v
for key in ["fm_limit", "sigma_limit", "mean", "std"]:
    values[f"en50367.{key}"] = s["en50367"][key]
for key in ["contact_losses", "contact_regains", "damping_switches", "kink_restarts"]:
    values[f"coupling.{key}"] = s["coupling"][key]
with open(f"tests/regression/bitwise/{case}.json", "w") as out:
    json.dump({"case": case, "values": values}, out, indent=1, sort_keys=True)
    out.write("\n")
