#!/usr/bin/env python3
"""Holds the loop's fast path to the reference (`--full-frames`) over the bundled scenarios and
the scenario suite, from images, under both policies, through `vantage simulate --batch`: per
scenario and policy the mean E of each, their difference, the decisions (assignments, releases,
camera-count changes) of either run that the other did not make within one scheduling period,
and the frames rendered and wall time of each; then the worst case and the totals.

    scripts/fast_path_check.py [--vantage build/bin/vantage] [--out out/fast_path]
                               [--threads 2] [--only NAME,...]

Exits 1 when some run's mean E differs by more than 0.01 or some decision is unmatched.
"""

import argparse
import csv
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
SCENARIOS = ROOT / "data" / "scenarios"


def scenario_files(only):
    files = sorted(p for p in SCENARIOS.glob("*.yaml"))
    files += sorted(p for p in (SCENARIOS / "suite").glob("*.yaml") if p.name != "suite.yaml")
    if only:
        files = [p for p in files if p.stem in only]
    return files


def scheduling_period(scenario):
    """parameters.period of a scenario file (s); 1 where it is silent, as the reader defaults."""
    inside = False
    for line in open(scenario):
        if re.match(r"^parameters:", line):
            inside = True
        elif inside and re.match(r"^\S", line):
            break
        elif inside:
            m = re.match(r"^\s+period:\s*([0-9.eE+-]+)", line)
            if m:
                return float(m.group(1))
    return 1.0


def decisions(events_csv):
    """(time, what) of each assignment, release and camera-count change, the detail dropped."""
    out = []
    with open(events_csv) as f:
        for row in csv.DictReader(f):
            if row["event"] in ("assign", "release"):
                out.append((float(row["time_s"]), f"{row['event']},{row['robot']},{row['targets']}"))
            elif row["event"] == "camera_count":
                out.append((float(row["time_s"]), f"camera_count,{row['detail']}"))
    return out


def unmatched(a, b, window):
    used = [False] * len(b)
    missing = []
    for t, what in a:
        for k, (u, other) in enumerate(b):
            if not used[k] and other == what and abs(u - t) <= window + 1e-6:
                used[k] = True
                break
        else:
            missing.append(f"{t:.2f} {what}")
    return missing


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vantage", default=str(ROOT / "build" / "bin" / "vantage"))
    parser.add_argument("--out", default=str(ROOT / "out" / "fast_path"))
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--only", default="")
    args = parser.parse_args()
    files = scenario_files(set(filter(None, args.only.split(","))))
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    lines = ["runs:"]
    for f in files:
        for policy in ("paper", "balanced"):
            for full in ("true", "false"):
                lines.append(f"  - {{scenario: {f}, policy: {policy}, full_frames: {full}}}")
    (out / "runs.yaml").write_text("\n".join(lines) + "\n")
    subprocess.run([args.vantage, "simulate", "--batch", str(out / "runs.yaml"), "--out",
                    str(out / "runs"), "--no-video", "--no-plots", "--threads", str(args.threads)],
                   check=True, stdout=sys.stderr)
    with open(out / "runs" / "batch_summary.csv") as f:
        rows = {int(r["run"]): r for r in csv.DictReader(f)}

    print("| scenario | policy | mean E reference | mean E fast | difference | unmatched decisions "
          "| frames reference | frames fast | wall s reference | wall s fast |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    worst_e, worst_unmatched, failed = 0.0, 0, False
    totals = [0, 0, 0.0, 0.0]
    for k in range(0, len(rows), 2):
        ref, fast = rows[k], rows[k + 1]
        period = scheduling_period(ref["scenario"])
        a = decisions(out / "runs" / f"run_{k}" / "events.csv")
        b = decisions(out / "runs" / f"run_{k + 1}" / "events.csv")
        missing = unmatched(a, b, period) + unmatched(b, a, period)
        e_ref, e_fast = float(ref["mean_evaluation"]), float(fast["mean_evaluation"])
        worst_e = max(worst_e, abs(e_fast - e_ref))
        worst_unmatched = max(worst_unmatched, len(missing))
        failed = failed or abs(e_fast - e_ref) > 0.01 or bool(missing)
        totals[0] += int(ref["frames_rendered"])
        totals[1] += int(fast["frames_rendered"])
        totals[2] += float(ref["wall_time_s"])
        totals[3] += float(fast["wall_time_s"])
        print(f"| {pathlib.Path(ref['scenario']).stem} | {ref['policy']} | {e_ref:.3f} | "
              f"{e_fast:.3f} | {e_fast - e_ref:+.3f} | {len(missing)}"
              f"{' (' + '; '.join(missing[:3]) + ')' if missing else ''} | "
              f"{ref['frames_rendered']} | {fast['frames_rendered']} | "
              f"{float(ref['wall_time_s']):.2f} | {float(fast['wall_time_s']):.2f} |")
    print()
    print(f"worst |mean E difference| {worst_e:.4f}; most unmatched decisions in a run "
          f"{worst_unmatched}; frames {totals[1]} against {totals[0]} "
          f"({totals[1] / max(totals[0], 1):.2f}x); wall time {totals[3]:.1f} s against "
          f"{totals[2]:.1f} s ({totals[2] / max(totals[3], 1e-9):.2f}x faster)")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
