#!/usr/bin/env python3
"""bench/g1_seeds.py — pipelines/g1.yaml's closed loop over many seeds of g1_room.

    bench/g1_seeds.py [--seeds 1-20] [--tuned 1] [PLEXUS_RUN_ARGS...]

Runs `build/bin/plexus run pipelines/g1.yaml --set sim.seed=N` for each seed into a scratch
folder and prints one row per seed (waypoints reached, contacts, minimum clearance, time,
path length, planar / yaw RMSE of the EKF, of the odometry alone and of the visual pose alone,
the median tick without the source), then the summary over the held-out seeds: every seed but
the ones the pipeline's parameters were tuned on (--tuned, default 1), which are shown apart.
Seed 003's targets: every waypoint reached in >= 19 of 20 seeds with no contact (clearance >
0), EKF planar RMSE <= 0.10 m and yaw <= 2 deg, the tick <= 10 ms median without the source.
"""
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from seed_runs import parse_args

ROOT = Path(__file__).resolve().parent.parent


def run(seed, extra, work):
    stats = work / f"stats_{seed}.json"
    cmd = [str(ROOT / "build/bin/plexus"), "run", str(ROOT / "pipelines/g1.yaml"), "--quiet",
           "--out", str(work / f"out_{seed}"), "--stats", str(stats),
           "--set", f"sim.seed={seed}"] + extra
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        return {"seed": seed, "error": done.stderr.strip().splitlines()[-1:]}
    j = json.loads(stats.read_text())
    st = j["stages"]
    score, sim, goals = st["score"]["results"], st["sim"]["results"], st["goals"]["results"]
    return {
        "seed": seed,
        "reached": int(goals.get("reached", 0)),
        "all": goals.get("all_reached", 0) == 1,
        "contacts": int(sim.get("contacts", 0)),
        "clearance": sim.get("min_clearance", float("nan")),
        "time": score.get("all_reached_at_s", float("nan")),
        "length": score.get("path_length_m", float("nan")),
        "ekf": score.get("estimate_planar_rmse_m", float("nan")),
        "ekf_yaw": score.get("estimate_yaw_rmse_deg", float("nan")),
        "odom": score.get("odometry_planar_rmse_m", float("nan")),
        "odom_yaw": score.get("odometry_yaw_rmse_deg", float("nan")),
        "visual": score.get("visual_planar_rmse_m", float("nan")),
        "visual_yaw": score.get("visual_yaw_rmse_deg", float("nan")),
        "tick_ms": j["processing_ms"]["median"],
    }


def main(argv):
    seeds, tuned, extra = parse_args(argv, range(1, 21))
    head = ("seed reached all contacts clearance_m time_s length_m ekf_m ekf_deg odom_m "
            "odom_deg visual_m visual_deg tick_ms")
    print(head)
    rows = []
    with tempfile.TemporaryDirectory(prefix="plexus_g1_") as tmp:
        for s in seeds:
            r = run(s, extra, Path(tmp))
            rows.append(r)
            if "error" in r:
                print(f"{s} error: {r['error']}", flush=True)
                continue
            print(f"{s} {r['reached']} {int(r['all'])} {r['contacts']} {r['clearance']:.3f} "
                  f"{r['time']:.1f} {r['length']:.2f} {r['ekf']:.4f} {r['ekf_yaw']:.2f} "
                  f"{r['odom']:.3f} {r['odom_yaw']:.1f} {r['visual']:.4f} {r['visual_yaw']:.2f} "
                  f"{r['tick_ms']:.2f}", flush=True)
    for label, group in (("held out", [r for r in rows if r["seed"] not in tuned]),
                         ("tuned on", [r for r in rows if r["seed"] in tuned])):
        ok = [r for r in group if "error" not in r]
        if not ok:
            continue
        success = sum(1 for r in ok if r["all"] and r["contacts"] == 0 and r["clearance"] > 0)
        med = lambda k: statistics.median(r[k] for r in ok)
        print(f"{label} ({len(group)} seeds): every waypoint without contact in {success} of "
              f"{len(group)}; median EKF {med('ekf'):.4f} m / {med('ekf_yaw'):.2f} deg, "
              f"worst {max(r['ekf'] for r in ok):.4f} m / {max(r['ekf_yaw'] for r in ok):.2f} deg; "
              f"odometry alone {med('odom'):.3f} m / {med('odom_yaw'):.1f} deg; visual alone "
              f"{med('visual'):.4f} m / {med('visual_yaw'):.2f} deg; min clearance "
              f"{min(r['clearance'] for r in ok):.3f} m; tick {med('tick_ms'):.2f} ms median")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
