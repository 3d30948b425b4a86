#!/usr/bin/env python3
"""bench/hubo_seeds.py — pipelines/hubo.yaml's closed-loop ingress over many seeds.

    bench/hubo_seeds.py [--seeds 1-11] [--tuned 1] [PLEXUS_RUN_ARGS...]

For each seed N, `build/bin/plexus run pipelines/hubo.yaml --set hubo.seed=N` with the scene
varied by N (seed 1 is the default scene, the one the pipeline's parameters were chosen on;
the others move the vehicle by up to 0.3 m and 10 deg, draw its floor height in [0.15, 0.40] m
and move each box by up to 0.15 m and 30 deg), and prints one row per seed: the mission's
outcome, the truth at the end (in the target zone: |dx|, |dy| <= 0.05 m and |dtheta| <= 2.5
deg of the true P_entry), contacts, directives, the time, the tick without the source.
Seed 002's target (the issue's): the target zone in >= 9 of 10 seeds.
"""
import json
import random
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from seed_runs import parse_args

ROOT = Path(__file__).resolve().parent.parent
BOXES = [(1.6, -0.1, 20.0, 0.4, 0.4, 0.5), (2.3, 0.9, 0.0, 0.5, 0.3, 0.8),
         (2.4, -1.1, 45.0, 0.3, 0.3, 0.3)]


def scene_of(seed):
    """The --set arguments of seed's scene (seed 1: the defaults)."""
    sets = ["--set", f"hubo.seed={seed}"]
    if seed == 1:
        return sets, "default"
    rng = random.Random(seed)
    vx, vy, vyaw = 4.0 + rng.uniform(-0.2, 0.3), rng.uniform(-0.3, 0.3), -90 + rng.uniform(-10, 10)
    floor = rng.uniform(0.15, 0.40)
    boxes = []
    for (x, y, yaw, l, w, h) in BOXES:
        boxes += [round(x + rng.uniform(-0.15, 0.15), 3), round(y + rng.uniform(-0.15, 0.15), 3),
                  round(yaw + rng.uniform(-30, 30), 1), l, w, h]
    sets += ["--set", f"hubo.vehicle=[{vx:.3f}, {vy:.3f}, {vyaw:.1f}]",
             "--set", f"hubo.floor_height={floor:.3f}",
             "--set", "hubo.obstacles=[" + ", ".join(str(b) for b in boxes) + "]"]
    return sets, f"vehicle ({vx:.2f}, {vy:.2f}, {vyaw:.0f} deg), floor {floor:.2f} m"


def run(seed, extra, work):
    stats = work / f"stats_{seed}.json"
    sets, scene = scene_of(seed)
    cmd = [str(ROOT / "build/bin/plexus"), "run", str(ROOT / "pipelines/hubo.yaml"), "--quiet",
           "--out", str(work / f"out_{seed}"), "--stats", str(stats)] + sets + extra
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        return {"seed": seed, "scene": scene, "error": done.stderr.strip().splitlines()[-1:]}
    j = json.loads(stats.read_text())
    st = j["stages"]
    hubo, mission = st["hubo"]["results"], st["mission"]["results"]
    return {
        "seed": seed, "scene": scene,
        "outcome": mission.get("outcome", "?"),
        "in_zone": hubo["in_zone"]["last"] == 1.0,
        "dx": hubo["dx"]["last"], "dy": hubo["dy"]["last"], "dtheta": hubo["dtheta_deg"]["last"],
        "contacts": int(hubo.get("contacts", 0)),
        "directives": int(hubo.get("directives", 0)),
        "time": j["frames"] / 30.0,
        "tick_ms": j["processing_ms"]["median"],
    }


def main():
    seeds, tuned, args = parse_args(sys.argv[1:], range(1, 12))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for s in seeds:
            r = run(s, args, Path(tmp))
            rows.append(r)
            if "error" in r:
                print(f"seed {s:3d}: error {r['error']} ({r['scene']})", flush=True)
                continue
            print(f"seed {s:3d}: {r['outcome']:<40} zone {'yes' if r['in_zone'] else 'NO ':3} "
                  f"dx {r['dx']:+.3f} dy {r['dy']:+.3f} dth {r['dtheta']:+.2f} deg  "
                  f"contacts {r['contacts']}  directives {r['directives']:3d}  "
                  f"{r['time']:5.1f} s  tick {r['tick_ms']:.1f} ms  ({r['scene']})", flush=True)
    held = [r for r in rows if r["seed"] not in tuned]
    ok = [r for r in held if r.get("in_zone") and r.get("contacts") == 0]
    print(f"\nheld-out seeds: {len(ok)} of {len(held)} in the target zone without contact "
          f"(tuned on {','.join(map(str, tuned))}, shown above with the others)")
    ticks = [r["tick_ms"] for r in held if "tick_ms" in r]
    if ticks:
        print(f"median tick without the source: {statistics.median(ticks):.1f} ms; "
              f"median time to the end {statistics.median(r['time'] for r in held if 'time' in r):.1f} s")
    return 0 if len(ok) >= 0.9 * len(held) else 1


if __name__ == "__main__":
    sys.exit(main())
