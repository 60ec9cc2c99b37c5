#!/usr/bin/env python3
"""The flow states of a fixed-panhead run (`panto flow` on a panhead case): which state each
stretch of the record is in, how long the states last, and each body's mean loads per state and
overall with their standard errors (issue 28; docs/verification.md, "The panhead with SA").

The section's flow is known to switch between states (the rear strip locked onto the front
strip's shedding with a strongly fluctuating bracket, or a slower mode; the bracket in a high-
or a low-lift state). The record after `statistics_start_s` is cut into windows (default 25 ms,
some seven periods of the strips' ~300 Hz shedding); each window gets three features: the
bracket's mean lift, the bracket's lift std and the rear strip's dominant lift frequency. The
windows are split in two by k-means on the features scaled to unit spread, and the split is
called two states only when the two centres lie more than SEPARATION (default 3) times the
windows' rms distance from their own centre apart; otherwise the record is one state.

Per state and overall: the share of the time, the episodes (runs of consecutive windows in one
state; the first and the last are cut by the record's ends, so their lengths are lower bounds
and are marked), and each body's mean lift and drag with the standard error of the mean from
the windows' means (batch means, one batch a window).

`--mask-jumps F` (a diagnostic, off by default) replaces the loads of every step whose unsteady
residual ended more than F times above where it started (steps.csv's residual_drop), and of the
ten steps after it, by a straight line between the loads either side: it shows how much such
steps, where an inner iteration went wrong, weigh in the statistics. It does not make them the
run's statistics.

Usage: panhead_states.py RUN_DIR [--window S] [--separation R] [--mask-jumps F] [--json OUT.json]
Exit 2 with one line on stderr for a run directory that is not a finished panhead flow run.
"""
import argparse
import cmath
import csv
import json
import math
import os
import sys

BODIES = [("strip_support", "lift_strip_support_n", "drag_strip_support_n"),
          ("bracket", "lift_bracket_n", "drag_bracket_n"),
          ("panhead", "lift_panhead_n", "drag_panhead_n")]


def fail(message):
    print(f"panhead_states.py: {message}", file=sys.stderr)
    sys.exit(2)


def mean(xs):
    return sum(xs) / len(xs)


def std(xs):
    m = mean(xs)
    return math.sqrt(sum((x - m) ** 2 for x in xs) / len(xs))


def standard_error(batch_means):
    n = len(batch_means)
    if n < 2:
        return float("nan")
    m = mean(batch_means)
    return math.sqrt(sum((x - m) ** 2 for x in batch_means) / (n - 1) / n)


def dominant_frequency(t, x, pad=4):
    """The peak of the window's periodogram (mean removed, Hann window, evaluated on a grid
    `pad` times finer than the window's bins), refined by a parabola through the logarithms of
    the peak and its neighbours (exact for the Hann window's near-Gaussian main lobe)."""
    n = len(x)
    m = mean(x)
    dt = (t[-1] - t[0]) / (n - 1)
    w = [(x[k] - m) * (0.5 - 0.5 * math.cos(2 * math.pi * k / (n - 1))) for k in range(n)]
    power = []
    for j in range(pad * n // 2 + 1):
        step = cmath.exp(-2j * math.pi * j / (pad * n))
        z, e = 0, 1
        for v in w:
            z += v * e
            e *= step
        power.append(abs(z) ** 2 + 1e-300)
    j = max(range(1, len(power)), key=lambda i: power[i])
    shift = 0.0
    if 1 <= j < len(power) - 1:
        a, b, c = (math.log(power[i]) for i in (j - 1, j, j + 1))
        if a - 2 * b + c != 0:
            shift = 0.5 * (a - c) / (a - 2 * b + c)
    return (j + shift) / (pad * n * dt)


def kmeans2(points):
    """Two clusters of the points (lists of equal length) by Lloyd's iterations, started from
    the points with the lowest and the highest first feature; returns labels 0/1 and centres."""
    lo = min(range(len(points)), key=lambda i: points[i][0])
    hi = max(range(len(points)), key=lambda i: points[i][0])
    centres = [points[lo][:], points[hi][:]]
    labels = None
    for _ in range(100):
        new = [0 if sum((p[d] - centres[0][d]) ** 2 for d in range(len(p))) <=
               sum((p[d] - centres[1][d]) ** 2 for d in range(len(p))) else 1 for p in points]
        if new == labels:
            break
        labels = new
        for c in (0, 1):
            members = [p for p, l in zip(points, labels) if l == c]
            if members:
                centres[c] = [mean([p[d] for p in members]) for d in range(len(points[0]))]
    return labels, centres


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--window", type=float, default=0.025, help="window length (s)")
    ap.add_argument("--separation", type=float, default=3.0,
                    help="centre distance over within-state rms distance that makes two states")
    ap.add_argument("--mask-jumps", type=float, default=0.0,
                    help="replace the loads after steps whose residual grew more than this "
                         "factor (0: off)")
    ap.add_argument("--json", help="write the result as JSON here as well")
    a = ap.parse_args()
    if not a.window > 0:
        fail(f"--window {a.window}: must be positive")
    if not a.separation > 0:
        fail(f"--separation {a.separation}: must be positive")
    if a.mask_jumps < 0:
        fail(f"--mask-jumps {a.mask_jumps}: must be positive, or 0 for off")
    try:
        analyse(a)
    except (ValueError, KeyError, IndexError) as e:
        fail(f"{a.run_dir}: unreadable run files ({type(e).__name__}: {e})")


def analyse(a):
    summary_path = os.path.join(a.run_dir, "summary.json")
    forces_path = os.path.join(a.run_dir, "forces.csv")
    for p in (summary_path, forces_path):
        if not os.path.isfile(p):
            fail(f"{p}: missing (a finished `panto flow` run directory is needed)")
    summary = json.load(open(summary_path))
    if summary.get("status") != "success":
        fail(f"{summary_path}: status is '{summary.get('status')}', not success")
    start = summary["statistics_start_s"]
    with open(forces_path) as f:
        rows = list(csv.DictReader(f))
    needed = ["time_s", "strip_rear_fy_pressure_n_per_m", "strip_rear_fy_viscous_n_per_m"]
    needed += [c for _, lift, drag in BODIES for c in (lift, drag)]
    missing = [c for c in needed if rows and c not in rows[0]]
    if not rows or missing:
        fail(f"{forces_path}: not a panhead run's forces (missing columns: {', '.join(missing)})")
    masked = 0
    if a.mask_jumps > 0:
        steps_path = os.path.join(a.run_dir, "steps.csv")
        if not os.path.isfile(steps_path):
            fail(f"{steps_path}: missing (--mask-jumps reads the steps' residual drops)")
        with open(steps_path) as f:
            jumps = [float(r["time_s"]) for r in csv.DictReader(f)
                     if float(r["residual_drop"]) > a.mask_jumps]
        times = [float(r["time_s"]) for r in rows]
        step = times[1] - times[0]
        bad = [any(j - 0.5 * step <= x <= j + 10.5 * step for j in jumps) for x in times]
        masked = sum(bad)
        for c in needed[1:]:
            xs = [float(r[c]) for r in rows]
            k = 0
            while k < len(xs):
                if not bad[k]:
                    k += 1
                    continue
                e = k
                while e < len(xs) and bad[e]:
                    e += 1
                left = xs[k - 1] if k > 0 else (xs[e] if e < len(xs) else 0.0)
                right = xs[e] if e < len(xs) else left
                for i in range(k, e):
                    xs[i] = left + (right - left) * (i - k + 1) / (e - k + 1)
                k = e
            for r, x in zip(rows, xs):
                r[c] = x
    rows = [r for r in rows if float(r["time_s"]) >= start]
    t = [float(r["time_s"]) for r in rows]
    series = {c: [float(r[c]) for r in rows] for c in needed[1:]}
    rear = [p + v for p, v in zip(series["strip_rear_fy_pressure_n_per_m"],
                                  series["strip_rear_fy_viscous_n_per_m"])]
    dt = (t[-1] - t[0]) / (len(t) - 1) if len(t) > 1 else 0
    per = int(round(a.window / dt)) if dt > 0 else 0
    count = len(t) // per if per > 0 else 0
    if per < 16 or count < 2:
        fail(f"--window {a.window}: the record after {start} s ({len(t)} samples) holds fewer "
             f"than two windows of at least 16 samples")

    windows = []
    for k in range(count):
        s = slice(k * per, (k + 1) * per)
        w = {"t0": t[k * per], "t1": t[(k + 1) * per - 1]}
        for body, lift, drag in BODIES:
            w[f"{body}_lift"] = mean(series[lift][s])
            w[f"{body}_drag"] = mean(series[drag][s])
            w[f"{body}_lift_sq"] = mean([x * x for x in series[lift][s]])
        w["bracket_lift_std"] = std(series["lift_bracket_n"][s])
        w["rear_strip_hz"] = dominant_frequency(t[s], rear[s])
        windows.append(w)

    features = ["bracket_lift", "bracket_lift_std", "rear_strip_hz"]
    spreads = [std([w[f] for w in windows]) or 1.0 for f in features]
    points = [[w[f] / s for f, s in zip(features, spreads)] for w in windows]
    labels, centres = kmeans2(points)
    within = [sum((p[d] - centres[l][d]) ** 2 for d in range(len(p)))
              for p, l in zip(points, labels)]
    rms_within = math.sqrt(mean(within))
    distance = math.sqrt(sum((centres[0][d] - centres[1][d]) ** 2 for d in range(len(features))))
    ratio = distance / rms_within if rms_within > 0 else float("inf")
    two = ratio > a.separation and 0 < sum(labels) < len(labels)
    if not two:
        labels = [0] * len(labels)
    # Name the states by the bracket's mean lift: A the higher.
    if two and mean([w["bracket_lift"] for w, l in zip(windows, labels) if l == 0]) < \
            mean([w["bracket_lift"] for w, l in zip(windows, labels) if l == 1]):
        labels = [1 - l for l in labels]
    names = ["A", "B"]

    episodes = []
    for k, l in enumerate(labels):
        if episodes and episodes[-1]["state"] == names[l]:
            episodes[-1]["windows"] += 1
        else:
            episodes.append({"state": names[l], "start_s": windows[k]["t0"], "windows": 1})
    for i, e in enumerate(episodes):
        e["duration_s"] = e["windows"] * per * dt
        e["cut_by_record_end"] = i == 0 or i == len(episodes) - 1

    def stats(members):
        out = {"windows": len(members), "time_share": len(members) / len(windows),
               "bracket_lift_std_n": mean([w["bracket_lift_std"] for w in members]),
               "rear_strip_hz": mean([w["rear_strip_hz"] for w in members])}
        for body, _, _ in BODIES:
            for q in ("lift", "drag"):
                xs = [w[f"{body}_{q}"] for w in members]
                out[f"{body}_{q}_n"] = {"mean": mean(xs), "std_error": standard_error(xs)}
            # Every window holds as many samples: the record's moments are the windows' means.
            m = out[f"{body}_lift_n"]["mean"]
            sq = mean([w[f"{body}_lift_sq"] for w in members])
            out[f"{body}_lift_n"]["std"] = math.sqrt(max(sq - m * m, 0.0))
        return out

    result = {"run": a.run_dir, "window_s": per * dt, "windows": len(windows),
              "masked_samples": masked,
              "statistics_start_s": start, "separation": ratio, "states": {},
              "overall": stats(windows), "episodes": episodes}
    for i in range(2 if two else 1):
        result["states"][names[i]] = stats([w for w, l in zip(windows, labels) if l == i])

    print(f"{a.run_dir}: {len(windows)} windows of {per * dt * 1e3:.1f} ms from {start} s; "
          f"centre separation {ratio:.2f} (two states above {a.separation}): "
          f"{'two states' if two else 'one state'}"
          + (f"; {masked} samples after residual jumps above {a.mask_jumps} replaced"
             if a.mask_jumps > 0 else ""))
    print("| state | share of time | episodes | bracket lift std (N) | rear strip peak (Hz) | "
          "strip+support lift | bracket lift | panhead lift | strip+support drag | bracket drag | "
          "panhead drag |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, s in list(result["states"].items()) + [("overall", result["overall"])]:
        n_ep = sum(1 for e in episodes if e["state"] == name) if name != "overall" else len(episodes)
        cells = [f"{s[f'{b}_n']['mean']:.1f} ± {s[f'{b}_n']['std_error']:.1f}"
                 for b in ("strip_support_lift", "bracket_lift", "panhead_lift",
                           "strip_support_drag", "bracket_drag", "panhead_drag")]
        print(f"| {name} | {s['time_share'] * 100:.0f} % | {n_ep} | {s['bracket_lift_std_n']:.1f} | "
              f"{s['rear_strip_hz']:.0f} | " + " | ".join(cells) + " |")
    print("lift std over the samples (N): " + "; ".join(
        f"{name}: " + ", ".join(f"{b} {st[f'{b}_lift_n']['std']:.1f}" for b, _, _ in BODIES)
        for name, st in list(result["states"].items()) + [("overall", result["overall"])]))
    print("episodes (state, start, duration; * cut by the record's ends): " +
          ", ".join(f"{e['state']} {e['start_s']:.3f} s {e['duration_s'] * 1e3:.0f} ms"
                    f"{'*' if e['cut_by_record_end'] else ''}" for e in episodes))
    if a.json:
        tmp = a.json + ".tmp"
        with open(tmp, "w") as f:
            json.dump(result, f, indent=2)
        os.replace(tmp, a.json)


if __name__ == "__main__":
    main()
