#!/usr/bin/env python3
"""Close the run folder of a world process that died (launch/run_mission.sh calls this).

    finish_crashed.py RUN_DIR EXIT_STATUS

EXIT_STATUS is the world's as the shell reports it (128 + N: killed by signal N). The
world checkpoints its folder at least every 0.1 s of wall clock (RunRecorder::checkpoint:
the CSVs flushed, then summary.json with status "running" and `steps` = the steps on
disk). If summary.json still says "running", this keeps the rows of steps 0..steps-1 in
every CSV (rows past the checkpoint and a torn last line are dropped), ends events.csv
with a mission_end row "crashed: <reason>", and sets summary.json status "crashed",
reason, and "crash" {exit_status, signal, signal_name}. A folder whose summary is final
is left alone (exit 0 either way); exit 1 if there is no readable summary.json.
"""
import json
import os
import signal
import sys

CSVS = ("metrics.csv", "trajectories.csv", "events.csv", "links.csv", "radio.csv")


def keep_steps(path, steps):
    """Truncates a CSV (first column: step) to its header and the rows of steps < `steps`.
    Returns the last kept row's fields."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.find(b"\n") + 1  # the header
    if end == 0:
        return None
    last = None
    while True:
        nl = data.find(b"\n", end)
        if nl < 0:
            break  # a torn line
        fields = data[end:nl].decode("utf-8", "replace").split(",")
        if not fields[0].isdigit() or int(fields[0]) >= steps:
            break
        last, end = fields, nl + 1
    if end != len(data):
        with open(path, "r+b") as f:
            f.truncate(end)
    return last


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    run_dir, status = argv[1], int(argv[2])
    path = os.path.join(run_dir, "summary.json")
    try:
        with open(path) as f:
            summary = json.load(f)
    except (OSError, ValueError) as e:
        print(f"finish_crashed.py: no readable summary.json in {run_dir}: {e}", file=sys.stderr)
        return 1
    if summary.get("status") != "running":
        return 0
    steps = int(summary.get("steps", 0))
    last = {}
    for name in CSVS:
        p = os.path.join(run_dir, name)
        if os.path.exists(p):
            last[name] = keep_steps(p, steps)
    crash = {"exit_status": status}
    if status > 128:
        sig = status - 128
        crash["signal"] = sig
        try:
            crash["signal_name"] = signal.Signals(sig).name
        except ValueError:
            crash["signal_name"] = f"signal {sig}"
        reason = f"swarm-world killed by {crash['signal_name']}"
    else:
        reason = f"swarm-world exited with status {status} without finishing the run folder"
    reason += f" after {steps} recorded steps"
    # The mission_end row, as RunRecorder::finish writes one for a mission without its own
    # (the world's own one is there if it died between its last step and finishing).
    events = last.get("events.csv")
    if not (events and events[2] == "mission_end"):
        step = steps - 1 if steps > 0 else 0
        t = last["metrics.csv"][1] if last.get("metrics.csv") else "0"
        with open(os.path.join(run_dir, "events.csv"), "a") as f:
            f.write(f"{step},{t},mission_end,0,0,0,0,0,crashed: {reason.replace(',', ';')}\n")
    summary["status"] = "crashed"
    summary["reason"] = reason
    summary["crash"] = crash
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(summary, f, indent=2, ensure_ascii=False)
        f.write("\n")
    os.replace(tmp, path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
