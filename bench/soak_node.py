"""Soak of the recovery node on the simulator: memory (RSS) growth and latency drift over many
kidnaps and recoveries and a stretch of streaming at the camera's rate, and its CPU use when idle
(localized, only its periodic camera check running). Prints a markdown table.

Brings up broun_hall.launch (simulator, localizer, recovery node) on its own master. Default: a
few minutes (--recoveries 60 --stream 60); --full is issue 10's run: 1000 recoveries and an hour
of streaming. Goals: RSS growth under 10 MB, latency without drift, idle CPU close to nothing.
"""
import argparse
import math
import os
import socket
import statistics
import subprocess
import sys
import time
import xmlrpc.client

# kidnap poses facing a trigger: the places A, B, E and F of broun_hall
POSES = [(5.0, 1.5, math.pi), (25.0, 1.5, 0.0), (15.0, 14.0, math.pi / 2),
         (24.0, 12.0, math.pi / 2)]
NODE = "/kidnap_recovery"
TICK = os.sysconf("SC_CLK_TCK")


def free_port():
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


def rss_mb(pid):
    with open(f"/proc/{pid}/status") as f:
        kb = next(int(line.split()[1]) for line in f if line.startswith("VmRSS:"))
    return kb / 1024.0


def cpu_s(pid):
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / TICK  # utime + stime


def stream(pid, seconds, samples=10):
    """Idle for `seconds`: (CPU % of one core over it, RSS at each tenth of it, CPU % in each
    tenth)."""
    c0, t0, rss, cpu = cpu_s(pid), time.monotonic(), [], []
    for _ in range(samples):
        c, t = cpu_s(pid), time.monotonic()
        time.sleep(seconds / samples)
        rss.append(rss_mb(pid))
        cpu.append(100.0 * (cpu_s(pid) - c) / (time.monotonic() - t))
    return 100.0 * (cpu_s(pid) - c0) / (time.monotonic() - t0), rss, cpu


class Soak:
    def __init__(self):
        import rosgraph
        import rospy
        from geometry_msgs.msg import PoseStamped
        from std_srvs.srv import Trigger

        rospy.init_node("soak", disable_signals=True)
        self.rospy, self.PoseStamped = rospy, PoseStamped
        self.kidnap_pub = rospy.Publisher("simulator/kidnap_to", PoseStamped, queue_size=1,
                                          latch=True)
        rospy.wait_for_service(NODE + "/recover", timeout=120)
        self.recover = rospy.ServiceProxy(NODE + "/recover", Trigger)
        api = rosgraph.Master("/soak").lookupNode(NODE)
        self.pid = xmlrpc.client.ServerProxy(api).getPid("/soak")[2]

    def kidnap(self, pose):
        from kidnap_recovery.ros.conversions import pose_from_xy_yaw

        msg = self.PoseStamped()
        msg.header.frame_id = "map"
        msg.pose = pose_from_xy_yaw(*pose)
        self.kidnap_pub.publish(msg)
        time.sleep(0.3)  # a frame or two of the new view

    def recoveries(self, n):
        """n kidnaps + ~recover: (wall latency of each, RSS every tenth, failures)."""
        latencies, rss, failures = [], [], 0
        for i in range(n):
            self.kidnap(POSES[i % len(POSES)])
            t0 = time.monotonic()
            ok = self.recover().success
            latencies.append(time.monotonic() - t0)
            failures += not ok
            if i % 10 == 9:
                rss.append(rss_mb(self.pid))
        return latencies, rss, failures


def fmt(v, unit=""):
    return f"{v:.2f}{unit}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--recoveries", type=int, default=60)
    ap.add_argument("--stream", type=float, default=60.0,
                    help="s of streaming at the camera's rate, localized and idle")
    ap.add_argument("--full", action="store_true", help="1000 recoveries, an hour of streaming")
    args = ap.parse_args()
    if args.full:
        args.recoveries, args.stream = 1000, 3600.0

    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI=f"http://localhost:{port}")
    os.environ.update(env)
    launch = subprocess.Popen(["roslaunch", "-p", str(port), "kidnap_recovery", "broun_hall.launch",
                               "rviz:=false", "seed:=1"], env=env, stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL)
    try:
        soak = Soak()
        _, rss_warm, _ = soak.recoveries(10)  # caches, FLANN indexes, buffers filled
        rss0 = rss_mb(soak.pid)
        t0 = time.monotonic()
        lat, rss_rec, failures = soak.recoveries(args.recoveries)
        rec_time = time.monotonic() - t0
        time.sleep(6.0)  # past quiet_after_recovery: idle, localized, frames coming at 10 Hz
        rss1 = rss_mb(soak.pid)
        idle_cpu, rss_stream, cpu_stream = stream(soak.pid, args.stream)  # camera checks etc.
        rss2 = rss_stream[-1]
    finally:
        launch.terminate()
        launch.wait(timeout=60)

    tenth = max(1, len(lat) // 10)
    first, last = statistics.mean(lat[:tenth]), statistics.mean(lat[-tenth:])
    q = statistics.quantiles(lat, n=20) if len(lat) >= 2 else [lat[0]] * 19
    rows = [
        ("recoveries (kidnap + ~recover)", f"{args.recoveries} in {rec_time:.0f} s, "
                                           f"{failures} failed", "0 failed"),
        ("RSS after 10 warm-up recoveries", fmt(rss0, " MB"), ""),
        (f"RSS growth over {args.recoveries} recoveries", fmt(rss1 - rss0, " MB"), "< 10 MB"),
        (f"RSS growth over {args.stream:.0f} s of streaming", fmt(rss2 - rss1, " MB"),
         "< 10 MB"),
        ("~recover latency median / p95", f"{fmt(statistics.median(lat), ' s')} / "
                                         f"{fmt(q[18], ' s')}", ""),
        (f"latency drift (mean of last {tenth} - first {tenth})", fmt(last - first, " s"),
         "~0"),
        ("CPU idle while streaming (% of one core)", fmt(idle_cpu, " %"), "close to 0"),
    ]
    print("| what | measured | goal |\n|---|---:|---:|")
    for name, value, goal in rows:
        print(f"| {name} | {value} | {goal} |")
    print(f"\nRSS every 10 recoveries (MB): {' '.join(f'{r:.1f}' for r in rss_warm + rss_rec)}")
    print(f"RSS every {args.stream / 10:.0f} s of streaming (MB): "
          f"{' '.join(f'{r:.1f}' for r in rss_stream)}")
    print(f"CPU in each {args.stream / 10:.0f} s of streaming (% of one core): "
          f"{' '.join(f'{c:.2f}' for c in cpu_stream)}")
    return 0 if failures == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
