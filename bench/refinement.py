"""The localizer's refinement of the recovered pose where the robot stands (request_nomotion_update
until amcl_pose settles, src/kidnap_recovery/policy/convergence.py), with ROS navigation's amcl
and map_server and with the built-in ones: the demo (broun_hall.launch demo:=true: start lost,
two kidnaps) once per seed, each recovery's error against the simulator's truth as published on
/initialpose and after the refinement, and how long the refinement took. Prints markdown tables.
amcl where `rospack find amcl` finds it (on Debian: ../shared/tools/build_amcl_from_source.sh and
its ROS_PACKAGE_PATH); reported as skipped where not.

    python3 bench/refinement.py [--seeds 1 2 3] [--localizers amcl builtin]
"""
import argparse
import json
import math
import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np

PORT = 11391  # a master of its own, away from the default one and the rostests'


def run_demo(localizer, seed):
    """One demo under a master of its own; the refinements as JSON lines on stdout."""
    import rospy
    from nav_msgs.msg import Odometry
    from std_msgs.msg import String

    from kidnap_recovery.pose2d import wrap
    from kidnap_recovery.ros.conversions import xy_yaw_from_pose

    truth, rows, lock = [None], [], threading.Lock()

    def on_result(msg):
        d = json.loads(msg.data)
        if d.get("status") != "recovered" or "refinement" not in d or truth[0] is None:
            return
        tx, ty, tyaw = truth[0]  # the robot stands still from the frame to the verdict
        p, r = d["pose"], d["refinement"]

        def err(x, y, yaw):
            return math.hypot(x - tx, y - ty), math.degrees(abs(wrap(yaw - tyaw)))
        with lock:
            rows.append({"recovered": err(p["x"], p["y"], p["yaw"]),
                         "refined": err(r["x"], r["y"], r["yaw"]) if r["x"] is not None else None,
                         "time": r["time"], "updates": r["nomotion_updates"],
                         "status": r["status"], "agrees": r["agrees"]})

    env = dict(os.environ, ROS_MASTER_URI=f"http://localhost:{PORT}")
    launch = subprocess.Popen(
        ["roslaunch", "-p", str(PORT), "kidnap_recovery", "broun_hall.launch", "demo:=true",
         "rviz:=false", f"seed:={seed}", f"localizer:={localizer}",
         f"map_server:={'ros' if localizer == 'amcl' else 'builtin'}"],
        env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
        start_new_session=True)
    os.environ["ROS_MASTER_URI"] = env["ROS_MASTER_URI"]
    time.sleep(3.0)
    rospy.init_node("bench_refinement", disable_signals=True)
    rospy.Subscriber("simulator/ground_truth", Odometry,
                     lambda m: truth.__setitem__(0, xy_yaw_from_pose(m.pose.pose)), queue_size=1)
    rospy.Subscriber("kidnap_recovery/result", String, on_result, queue_size=10)
    try:
        out, _ = launch.communicate(timeout=300)  # kidnap_demo is required: its exit ends it
    except subprocess.TimeoutExpired:
        os.killpg(launch.pid, signal.SIGINT)
        out, _ = launch.communicate()
    if "all recoveries succeeded" not in out:
        print(f"refinement bench: {localizer} seed {seed}: the demo did not succeed",
              file=sys.stderr)
    with lock:
        for row in rows:
            print(json.dumps(row), flush=True)


def found(package):
    return subprocess.run(["rospack", "find", package], capture_output=True).returncode == 0


def stats(values, fmt):
    v = np.asarray(values, dtype=float)
    return f"{fmt.format(v.mean())} ({fmt.format(v.min())}–{fmt.format(v.max())})"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--localizers", nargs="+", default=["amcl", "builtin"],
                    choices=["amcl", "builtin"])
    ap.add_argument("--one", nargs=2, metavar=("LOCALIZER", "SEED"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.one:
        run_demo(args.one[0], int(args.one[1]))
        return
    results = {}
    for loc in args.localizers:
        if loc == "amcl" and not (found("amcl") and found("map_server")):
            print(f"SKIPPED localizer:=amcl: `rospack find amcl` / `map_server` finds nothing "
                  "(ros-noetic-amcl ros-noetic-map-server, or build them from source)")
            continue
        rows = []
        for seed in args.seeds:
            out = subprocess.run([sys.executable, __file__, "--one", loc, str(seed)],
                                 capture_output=True, text=True)
            sys.stderr.write(out.stderr[-2000:] if out.returncode else "")
            rows += [json.loads(line) for line in out.stdout.splitlines() if line.startswith("{")]
        results[loc] = rows
    print(f"\nseeds {' '.join(map(str, args.seeds))}; mean (min–max) over the recoveries\n")
    print("| localizer | recoveries | /initialpose error | after the refinement | "
          "refinement time | nomotion updates | settled | agrees |")
    print("|---|---|---|---|---|---|---|---|")
    for loc, rows in results.items():
        refined = [r for r in rows if r["refined"] is not None]
        if not refined:
            print(f"| {loc} | {len(rows)} | | no localizer pose | | | | |")
            continue
        print(f"| {loc} | {len(rows)} "
              f"| {stats([r['recovered'][0] for r in rows], '{:.3f}')} m, "
              f"{stats([r['recovered'][1] for r in rows], '{:.2f}')}° "
              f"| {stats([r['refined'][0] for r in refined], '{:.3f}')} m, "
              f"{stats([r['refined'][1] for r in refined], '{:.2f}')}° "
              f"| {stats([r['time'] for r in rows], '{:.1f}')} s "
              f"| {stats([r['updates'] for r in rows], '{:.0f}')} "
              f"| {sum(r['status'] == 'settled' for r in rows)}/{len(rows)} "
              f"| {sum(r['agrees'] for r in rows)}/{len(rows)} |")


if __name__ == "__main__":
    main()
