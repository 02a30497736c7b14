#!/usr/bin/env python3
"""Step time of the team as processes over DDS against the single process.

    scripts/team_bench.py --vantage BIN [--robots 8 32 64] [--duration S] [--repeat K]
                          [--images] [--clock lockstep|wall]

For each robot count N it writes a scenario (a square room, N holonomic robots on a grid along
its walls, four walkers crossing it; seeded, no randomness in the file) and runs it K times,
interleaved, as `vantage team --oracle` and `vantage simulate --oracle --threads 1`, checks that
both make the same events, and prints a Markdown table of the wall time per simulated step (the
leader's loop, from summary.json's wall_time_s, and the whole command) and their ratio. With
--images the runs render and detect (every robot process its own camera). A second table gives,
per topic, the message rates (per second of the leader's wall time), the delivery time's p50, p99
and maximum, and the late and missing counts, from the team's summary.json (the last
repetition). With --clock wall the team runs free on the wall clock and its events are not
compared. Exit 0, or 1 when a run fails or the two disagree.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time


def scenario(robots):
    side = max(12.0, 2.0 * math.ceil(robots / 4) + 4.0)  # m, robots 2 m apart along the walls
    h = side / 2.0
    lines = [
        "region:",
        f"  boundary: [[{-h}, {-h}], [{h}, {-h}], [{h}, {h}], [{-h}, {h}]]",
        "camera: {width: 640, height: 480, fx: 600, fy: 600, frame_rate: 30}",
        "parameters: {d_opt: 2.0, sigma: 0.4, threshold: 0.5, period: 0.25, rate: 30, seed: 1}",
        "targets:",
    ]
    walkers = [((-h + 2, -1.0), (0.5, 0.1)), ((h - 2, 1.0), (-0.4, 0.0)),
               ((-1.0, -h + 2), (0.0, 0.45)), ((1.5, h - 2), (0.1, -0.5))]
    for k, (start, velocity) in enumerate(walkers):
        lines += [
            f"  - id: {k + 1}",
            "    body: {shape: box, length: 0.3, width: 0.5, height: 1.7}",
            f"    tags: {{family: tag36h11, size: 0.2, height: 0.5, front: {2 * k}, left: {2 * k + 1}}}",
            f"    trajectory: {{type: constant_velocity, start: [{start[0]}, {start[1]}], "
            f"velocity: [{velocity[0]}, {velocity[1]}]}}",
        ]
    lines.append("robots:")
    per_wall = math.ceil(robots / 4)
    placed = 0
    for wall in range(4):
        for j in range(per_wall):
            if placed == robots:
                break
            t = -h + 2.0 + j * (side - 4.0) / max(1, per_wall - 1) if per_wall > 1 else 0.0
            x, y, theta = [(t, -h + 1, math.pi / 2), (h - 1, t, math.pi), (-t, h - 1, -math.pi / 2),
                           (-h + 1, -t, 0.0)][wall]
            placed += 1
            lines.append(f"  - {{id: {placed}, start: [{x:.3f}, {y:.3f}, {theta:.6f}], "
                         "kinematics: holonomic, max_speed: 0.6, mount_height: 0.5}")
    return "\n".join(lines) + "\n"


def run(command, out):
    start = time.monotonic()
    done = subprocess.run(command, capture_output=True, text=True)
    wall = time.monotonic() - start
    if done.returncode != 0:
        sys.exit(f"team_bench: {' '.join(command)} exited {done.returncode}: {done.stderr.strip()}")
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(out, "events.csv")) as f:
        events = f.read()
    return wall, summary["wall_time_s"], events, summary


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vantage", required=True)
    parser.add_argument("--robots", type=int, nargs="+", default=[8, 32, 64])
    parser.add_argument("--duration", type=float, default=5.0)
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--images", action="store_true")
    parser.add_argument("--clock", choices=["lockstep", "wall"], default="lockstep")
    args = parser.parse_args()
    mode = [] if args.images else ["--oracle"]
    rows, topics = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for n in args.robots:
            path = os.path.join(tmp, f"room_{n}.yaml")
            with open(path, "w") as f:
                f.write(scenario(n))
            common = [path, "--duration", str(args.duration), "--no-plots"] + mode
            team, simulate = [], []
            for r in range(args.repeat):
                t_out, s_out = os.path.join(tmp, f"t{n}_{r}"), os.path.join(tmp, f"s{n}_{r}")
                t = run([args.vantage, "team", *common, "--out", t_out, "--timeout", "300",
                         "--clock", args.clock], t_out)
                s = run([args.vantage, "simulate", *common, "--no-video", "--threads", "1",
                         "--no-localization-cost", "--out", s_out], s_out)
                if args.clock == "lockstep" and t[2] != s[2]:
                    sys.exit(f"team_bench: {n} robots: the team's events differ from simulate's")
                team.append(t)
                simulate.append(s)
            steps = round(args.duration * 30)
            med = lambda xs: sorted(xs)[len(xs) // 2]
            tl, tw = med([t[1] for t in team]), med([t[0] for t in team])
            sl, sw = med([s[1] for s in simulate]), med([s[0] for s in simulate])
            for name, t in sorted(team[-1][3]["team"]["topics"].items()):
                topics.append((n, name, t))
            rows.append((n, 1e3 * tl / steps, 1e3 * sl / steps, tl / sl, tw, sw, tw / sw))
    print(f"| robots | team ms/step (loop) | simulate ms/step | ratio | team s (command) | "
          f"simulate s | ratio |")
    print("|---|---|---|---|---|---|---|")
    for n, tl, sl, r1, tw, sw, r2 in rows:
        print(f"| {n} | {tl:.2f} | {sl:.2f} | {r1:.2f}x | {tw:.1f} | {sw:.1f} | {r2:.2f}x |")
    print()
    print("| robots | topic | written /s | received /s | p50 ms | p99 ms | max ms | late | missing |")
    print("|---|---|---|---|---|---|---|---|---|")
    for n, name, t in topics:
        ms = t["latency_ms"]
        print(f"| {n} | `{name}` | {t['written_per_s']:.0f} | {t['received_per_s']:.0f} | "
              f"{ms['p50']:.2f} | {ms['p99']:.2f} | {ms['max']:.1f} | {t['late']} | "
              f"{t['missing']} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
