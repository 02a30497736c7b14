#!/usr/bin/env python3
"""Runs the scenario suite (data/scenarios/suite) under both policies, from images and with the
oracle, through `vantage simulate --batch`, and prints a Markdown table per mode with, per
scenario and policy: mean E, the fraction of present time at or above the threshold, the longest
gap of any target (E < 0.1 while present), handoffs, the longest handoff gap (E < 0.1 during a
handoff made while the old camera saw the target) and the broken handoffs (such gaps longer than one
period), camera-count reversals, energy and its Gini coefficient, and contacts; then the suite means, the balanced/paper ratios and the worst case.

    scripts/suite_benchmark.py [--vantage build/bin/vantage] [--out out/suite]
                               [--modes images,oracle] [--threads 2] [--only NAME,...]
                               [--seeds N]

Single runs from images are chaotic (one decision taken differently changes the rest of the run);
--seeds N runs every scenario with seeds 1..N instead of its own and reports the mean over them.
"""

import argparse
import csv
import os
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
SUITE = ROOT / "data" / "scenarios" / "suite"


def scenarios(only):
    files = sorted(p for p in SUITE.glob("*.yaml") if p.name != "suite.yaml")
    if only:
        files = [p for p in files if p.stem in only]
    return files


def run_batch(vantage, files, modes, out, threads, preposition, seeds):
    out.mkdir(parents=True, exist_ok=True)
    batch = out / "runs.yaml"
    lines = ["runs:"]
    for f in files:
        for mode in modes:
            for policy in ("paper", "balanced"):
                oracle = "true" if mode == "oracle" else "false"
                seed = f", seeds: [{', '.join(str(k) for k in range(1, seeds + 1))}]" if seeds else ""
                lines.append(f"  - {{scenario: {f}, policy: {policy}, oracle: {oracle}, "
                             f"preposition: {preposition}{seed}}}")
    batch.write_text("\n".join(lines) + "\n")
    subprocess.run([str(vantage), "simulate", "--batch", str(batch), "--out", str(out / "runs"),
                    "--no-video", "--no-plots", "--threads", str(threads)], check=True,
                   stdout=sys.stderr)  # its summary line is not part of the table
    with open(out / "runs" / "batch_summary.csv") as f:
        return list(csv.DictReader(f))


def mean_row(runs):
    """The runs of one scenario and policy (several seeds) as one row of their means."""
    row = dict(runs[0])
    for k, v in runs[0].items():
        try:
            row[k] = str(sum(float(r[k]) for r in runs) / len(runs))
        except ValueError:
            pass
    return row


def table(rows, files, mode):
    groups = {}
    for r in rows:
        if (r["oracle"] == "1") != (mode == "oracle"):
            continue
        groups.setdefault((pathlib.Path(r["scenario"]).stem, r["policy"]), []).append(r)
    by = {key: mean_row(runs) for key, runs in groups.items()}
    cols = ["mean E", "above", "gap s", "handoffs", "handoff gap s", "broken handoffs",
            "reversals", "energy J", "Gini", "contacts", "1st obs s"]
    keys = ["mean_evaluation", "fraction_above", "longest_gap_s", "handoffs",
            "longest_handoff_gap_s", "broken_handoffs", "camera_count_reversals",
            "total_energy_j", "energy_gini", "contacts", "first_observation_delay_s"]
    out = [f"### {'from images' if mode == 'images' else 'oracle'}", "",
           "| scenario | " + " | ".join(f"{c} paper | {c} balanced" for c in cols) +
           " | E ratio |",
           "|---" * (2 + 2 * len(cols)) + "|"]
    ratios, energy_p, energy_b, e_p, e_b, d_p, d_b = [], 0.0, 0.0, [], [], [], []
    reversals, duration, contacts = {"paper": 0, "balanced": 0}, 0.0, {"paper": 0, "balanced": 0}
    broken = {"paper": 0, "balanced": 0}
    worst_reversals = {"paper": (0.0, ""), "balanced": (0.0, "")}
    for f in files:
        p, b = by.get((f.stem, "paper")), by.get((f.stem, "balanced"))
        if not p or not b:
            continue
        cells = []
        for k in keys:
            for r in (p, b):
                v = float(r[k])
                cells.append(f"{v:.3f}" if k in ("mean_evaluation", "fraction_above",
                                                  "energy_gini") else f"{v:.1f}"
                             if k in ("longest_gap_s", "first_observation_delay_s",
                                      "longest_handoff_gap_s", "broken_handoffs")
                             else f"{v:.0f}")
        ep, eb = float(p["mean_evaluation"]), float(b["mean_evaluation"])
        ratio = eb / ep if ep > 0 else float("inf")
        ratios.append((ratio, f.stem))
        e_p.append(ep)
        e_b.append(eb)
        d_p.append(float(p["first_observation_delay_s"]))
        d_b.append(float(b["first_observation_delay_s"]))
        energy_p += float(p["total_energy_j"])
        energy_b += float(b["total_energy_j"])
        duration += float(p["duration_s"])
        for pol, r in (("paper", p), ("balanced", b)):
            reversals[pol] += float(r["camera_count_reversals"])
            contacts[pol] += float(r["contacts"])
            broken[pol] += float(r["broken_handoffs"])
            per_10s = 10 * float(r["camera_count_reversals"]) / float(r["duration_s"])
            worst_reversals[pol] = max(worst_reversals[pol], (per_10s, f.stem))
        out.append(f"| {f.stem} | " + " | ".join(cells) + f" | {ratio:.2f} |")
    if not ratios:
        return "\n".join(out)
    mean_p, mean_b = sum(e_p) / len(e_p), sum(e_b) / len(e_b)
    worst = min(ratios)
    out += ["",
            f"Suite mean E: paper {mean_p:.3f}, balanced {mean_b:.3f} "
            f"(ratio {mean_b / mean_p:.2f}); worst scenario ratio {worst[0]:.2f} ({worst[1]}); "
            f"scenarios at >= 0.98x: {sum(r >= 0.98 for r, _ in ratios)} of {len(ratios)}.",
            f"Total energy: paper {energy_p:.0f} J, balanced {energy_b:.0f} J "
            f"(ratio {energy_b / energy_p:.2f}).",
            f"Camera-count reversals per 10 s: paper {10 * reversals['paper'] / duration:.2f}, "
            f"balanced {10 * reversals['balanced'] / duration:.2f}. Contacts: paper "
            f"{contacts['paper']:g}, balanced {contacts['balanced']:g}.",
            f"Worst scenario's reversals per 10 s: paper {worst_reversals['paper'][0]:.2f} "
            f"({worst_reversals['paper'][1]}), balanced {worst_reversals['balanced'][0]:.2f} "
            f"({worst_reversals['balanced'][1]}). Broken handoffs (a gap longer than one period "
            f"while the old camera could see the target): paper {broken['paper']:g}, balanced "
            f"{broken['balanced']:g}.",
            f"Mean delay from a target's entry to its first observation: paper "
            f"{sum(d_p) / len(d_p):.2f} s, balanced {sum(d_b) / len(d_b):.2f} s "
            f"(worst {max(d_p):.1f} s and {max(d_b):.1f} s).", ""]
    return "\n".join(out)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vantage", default=str(ROOT / "build" / "bin" / "vantage"))
    parser.add_argument("--out", default=str(ROOT / "out" / "suite"))
    parser.add_argument("--modes", default="images,oracle")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--only", default="")
    parser.add_argument("--seeds", type=int, default=0,
                        help="run every scenario with seeds 1..N and report the means")
    parser.add_argument("--preposition", action="store_true",
                        help="balanced with prepositioning (released robots drive to standby "
                             "points)")
    args = parser.parse_args()
    modes = [m for m in args.modes.split(",") if m]
    for m in modes:
        if m not in ("images", "oracle"):
            sys.exit(f"suite_benchmark: --modes has '{m}', expected images or oracle")
    files = scenarios(set(filter(None, args.only.split(","))))
    if not files:
        sys.exit("suite_benchmark: no scenario matches --only")
    rows = run_batch(args.vantage, files, modes, pathlib.Path(args.out), args.threads,
                     "true" if args.preposition else "false", args.seeds)
    for m in modes:
        print(table(rows, files, m))


if __name__ == "__main__":
    main()
