#!/usr/bin/env python3
"""Discovery and start-up benchmark (docs/PERFORMANCE.md "Discovery and start-up").

For each N and each discovery setting (alternated per N, so that a setting's figures
share the machine's load with the others'): one `run_mission.sh` mission of Scenario 1,
random placement, lock-step, no early end, no recording, on GRIDxGRID. Reported per run:
exit status, steps, steps/s, launch to all agents READY (wall clock from starting
run_mission.sh to the world's "READY after" line), mission publication to all READY
(summary.json process.handshake_s),
CPU seconds of the world, of agent 1 and of all agents together from their start to the
moment the world logged "READY after" (sampled from /proc every 50 ms), the world's
open file descriptors and /dev/shm bytes at that moment, VmHWM of the world and of
agent 1 (the mean and max over all agents' stats files).

    bench_discovery.py OUT.md [--cases 16,64,128] [--modes simple,server,peers]
                       [--steps 200] [--grid 50] [--domain 190] [--delta16-from 64]
                       [--repeat-n 0 --repeat 0 --repeat-mode peers]

--delta16-from N: comm.encoding.kind=delta16 from N agents on (float32 inboxes make the
mission itself slow at N >= 64 on 2 cores; start-up does not depend on it).
--repeat R: then R consecutive missions of --repeat-n agents with --repeat-mode,
each checked for a complete run folder (status step_limit, all steps, every file).
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
RUN_MISSION = os.path.join(ROOT, "launch", "run_mission.sh")
SCENARIO = os.path.join(ROOT, "launch", "scenarios", "scenario1.yaml")
HZ = os.sysconf("SC_CLK_TCK")


def cpu_s(pid):
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / HZ
    except (OSError, IndexError, ValueError):
        return None


def children(domain):
    """pid -> 'world' or agent id, of the swarm processes on this domain."""
    out = {}
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                args = f.read().split(b"\0")
        except OSError:
            continue
        args = [a.decode(errors="replace") for a in args]
        if not args or "--domain" not in args or args[args.index("--domain") + 1] != str(domain):
            continue
        exe = os.path.basename(args[0])
        if exe == "swarm-world" and "--print-plan" not in args:
            out[int(pid)] = "world"
        elif exe == "swarm-agent" and "--id" in args:
            out[int(pid)] = int(args[args.index("--id") + 1])
    return out


def shm_bytes():
    total = 0
    for e in os.scandir("/dev/shm"):
        try:
            total += e.stat().st_blocks * 512
        except OSError:
            pass
    return total


def run(n, mode, args, work, label):
    out = os.path.join(work, f"{label}-n{n}-{mode}")
    cmd = [RUN_MISSION, SCENARIO, "--domain", str(args.domain), "--out", out, "--quiet", "--discovery", mode,
           "--no-recording", "--set", "team.placement=random", "--set", f"team.size={n}",
           "--set", f"time.max_steps={args.steps}", "--set", "mission.stop_uncertainty=1e-9",
           "--set", f"grid.cells_x={args.grid}", "--set", f"grid.cells_y={args.grid}"]
    if n >= args.delta16_from:
        cmd += ["--set", "comm.encoding.kind=delta16"]
    shm0 = shm_bytes()
    t0 = time.monotonic()
    os.makedirs(work, exist_ok=True)
    err_path = out + ".stderr"  # a file, not a pipe: a failing mission writes more than a pipe holds
    err_file = open(err_path, "w")
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=err_file, text=True)
    cpu = {}
    ready = None
    fds = shm = None
    log = os.path.join(out, "world.log")
    while p.poll() is None:
        procs = children(args.domain)
        for pid, who in procs.items():
            c = cpu_s(pid)
            if c is not None:
                cpu[who] = c
        if ready is None and os.path.exists(log):
            with open(log, errors="replace") as f:
                if "READY after" in f.read():
                    ready = time.monotonic() - t0
                    wpid = [pid for pid, who in procs.items() if who == "world"]
                    fds = len(os.listdir(f"/proc/{wpid[0]}/fd")) if wpid else None
                    shm = shm_bytes() - shm0
                    cpu_ready = dict(cpu)
        if ready is not None and time.monotonic() - t0 > ready + 0.5:
            break  # start-up figures taken; wait for the end below
        time.sleep(0.05)
    rc = p.wait()
    err_file.close()
    err = open(err_path, errors="replace").read()
    if ready is None:
        cpu_ready = cpu
    row = {"n": n, "mode": mode, "label": label, "rc": rc, "wall_s": time.monotonic() - t0, "fds": fds, "ready": ready,
           "shm_mb": None if shm is None else shm / 2**20,
           "world_cpu": cpu_ready.get("world"), "agent1_cpu": cpu_ready.get(1),
           "agents_cpu": sum(v for k, v in cpu_ready.items() if k != "world")}
    try:
        s = json.load(open(os.path.join(out, "summary.json")))
        row.update(status=s["status"], steps=s["steps"], sps=s["process"].get("steps_per_s"),
                   handshake=s["process"].get("handshake_s"), world_hwm=s["process"].get("peak_rss_kb"))
    except (OSError, ValueError, KeyError):
        row.update(status="no summary", steps=0)
    hwm = []
    for i in range(1, n + 1):
        try:
            hwm.append(json.load(open(os.path.join(out, f"agent-{i}.stats.json")))["peak_rss_kb"] / 1024)
        except (OSError, ValueError, KeyError):
            pass
    row["agent1_hwm"] = hwm[0] if hwm else None
    row["agents_hwm_mean"] = sum(hwm) / len(hwm) if hwm else None
    row["agents_hwm_max"] = max(hwm) if hwm else None
    files = ["summary.json", "metrics.csv", "trajectories.csv", "events.csv", "config.yaml", "links.csv", "radio.csv"]
    row["complete"] = (row["status"] == "step_limit" and row["steps"] == args.steps and
                       all(os.path.exists(os.path.join(out, f)) for f in files))
    if rc not in (0, 3):
        row["stderr"] = err.strip().splitlines()[-3:]
        print(f"  kept {out}", file=sys.stderr)
    else:
        shutil.rmtree(out, ignore_errors=True)
    return row


def fmt(v, f):
    return "-" if v is None else format(v, f)


def line(r):
    return (f"| {r['n']} | {r['mode']} | {r['status']} (exit {r['rc']}) | {r['steps']} | {fmt(r['ready'], '.1f')} "
            f"| {fmt(r.get('handshake'), '.2f')} "
            f"| {fmt(r.get('sps'), '.2f')} | {fmt(r['world_cpu'], '.2f')} | {fmt(r['agent1_cpu'], '.2f')} "
            f"| {fmt(r['agents_cpu'], '.1f')} | {fmt(r['fds'], 'd')} | {fmt(r['shm_mb'], '.0f')} "
            f"| {fmt(None if r.get('world_hwm') is None else r['world_hwm'] / 1024, '.1f')} "
            f"| {fmt(r['agent1_hwm'], '.1f')} | {fmt(r['agents_hwm_mean'], '.1f')} / {fmt(r['agents_hwm_max'], '.1f')} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--cases", default="16,64,128")
    ap.add_argument("--modes", default="simple,server,peers")
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--grid", type=int, default=50)
    ap.add_argument("--domain", type=int, default=190)
    ap.add_argument("--delta16-from", type=int, default=64)
    ap.add_argument("--repeat", type=int, default=0)
    ap.add_argument("--repeat-n", type=int, default=64)
    ap.add_argument("--repeat-mode", default="peers")
    args = ap.parse_args()
    work = tempfile.mkdtemp(prefix="bench_discovery.")
    load0 = open("/proc/loadavg").read().split()[:3]
    start = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
    rows, lines = [], []
    for n in [int(x) for x in args.cases.split(",") if x]:
        for mode in args.modes.split(","):
            r = run(n, mode, args, work, "case")
            rows.append(r)
            lines.append(line(r) + f" load {open('/proc/loadavg').read().split()[0]}")
            print(lines[-1], flush=True)
    reps = []
    for i in range(args.repeat):
        r = run(args.repeat_n, args.repeat_mode, args, work, f"repeat{i + 1}")
        reps.append(r)
        lines.append(line(r) + f" load {open('/proc/loadavg').read().split()[0]} (repeat {i + 1})")
        print(lines[-1], flush=True)
    load1 = open("/proc/loadavg").read().split()[:3]
    rev = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    with open(args.out, "w") as f:
        f.write(f"Run {start} on {os.uname().nodename} (nproc {os.cpu_count()}), revision {rev}; load average "
                f"(1, 5, 15 min) before {' '.join(load0)}, after {' '.join(load1)}. Command: "
                f"`tests/integration/bench_discovery.py {' '.join(sys.argv[2:])}`; {args.grid}x{args.grid}, "
                f"{args.steps} steps, lock-step, no recording, delta16 from N = {args.delta16_from}.\n\n")
        f.write("| N | discovery | status | steps | launch to all READY s | mission to all READY s | steps/s | world CPU s to READY | agent 1 CPU s "
                "| all agents CPU s | world fds | /dev/shm MB | world VmHWM MB | agent 1 VmHWM MB "
                "| agents VmHWM mean / max MB |\n")
        f.write("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        f.write("\n".join(lines) + "\n")
        if reps:
            ok = sum(r["complete"] for r in reps)
            f.write(f"\nN = {args.repeat_n} ({args.repeat_mode}) repeated: {ok} of {len(reps)} complete run folders; "
                    f"exit statuses {[r['rc'] for r in reps]}.\n")
    for r in rows + reps:
        if "stderr" in r:
            print(f"N={r['n']} {r['mode']} exit {r['rc']}: {r['stderr']}", file=sys.stderr)
    print(f"written {args.out}")


if __name__ == "__main__":
    main()
