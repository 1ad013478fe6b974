#!/usr/bin/python3
"""What an observer saw of `swarm replay --dds` against the run folder it replayed
(tests/view/replay_dds_test.sh).

    replay_dds_check.py RUN_FOLDER OBSERVED.mcap

OBSERVED.mcap is `swarm-view --record` of the replay. It must hold every recorded step,
and every message of the original recording byte for byte (the scene, /uavs, /metrics,
every map of every UAV) except /links, which is empty (the ground truth carries no link
statistics). The observed /uavs and /metrics must also equal trajectories.csv (agent,
cell, position, heading) and metrics.csv (every column, as text) of every step.
Exit 0 when all holds, 1 with what differs.
"""
import csv
import json
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "launch", "tools"))
from mcapread import McapReader  # noqa: E402


def by_topic(reader):
    out = {}
    for channel, msg in reader.messages():
        out.setdefault(channel.topic, []).append((msg.sequence, msg.log_time, bytes(msg.data)))
    return out


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    run, observed = argv[1], argv[2]
    errors = []
    orig_r, seen_r = McapReader(os.path.join(run, "recording.mcap")), McapReader(observed)
    seen_r.verify()
    if orig_r.metadata()["swarmsearch"]["mission_hash"] != seen_r.metadata()["swarmsearch"]["mission_hash"]:
        errors.append("the observed recording is of another mission")
    orig, seen = by_topic(orig_r), by_topic(seen_r)
    steps = sorted(s for s, _, _ in orig["/uavs"])
    if sorted(s for s, _, _ in seen.get("/uavs", [])) != steps:
        errors.append(f"observed steps {len(seen.get('/uavs', []))}, recorded {len(steps)}")
    for topic, msgs in sorted(orig.items()):
        if topic == "/links":
            continue
        if seen.get(topic) != msgs:
            n = sum(1 for a, b in zip(msgs, seen.get(topic, [])) if a != b)
            errors.append(f"{topic}: {len(seen.get(topic, []))} messages observed, {len(msgs)} recorded, {n} differ")
    for s, _, data in seen.get("/links", []):
        if json.loads(data) != {"step": s, "links": []}:
            errors.append(f"/links of step {s}: {data[:80]!r}")
            break
    maps = [t for t in orig if t.startswith("/uav") and t.count("/") == 2]
    if not maps:
        errors.append("the recording holds no map: nothing to compare")

    # The ground truth against the CSVs of the run (the observed messages, not the file's).
    uavs = {s: json.loads(d) for s, _, d in seen.get("/uavs", [])}
    with open(os.path.join(run, "trajectories.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    want = {}
    for r in rows:
        want.setdefault(int(r["step"]), []).append(
            (int(r["agent"]), int(r["m"]), int(r["n"]), int(r["heading_deg"]) // 45, float(r["x_m"]), float(r["y_m"])))
    for s in steps:
        got = [(u["id"], u["m"], u["n"], u["heading"], u["x"], u["y"]) for u in uavs.get(s, {}).get("uavs", []) if u["active"]]
        if got != want.get(s):
            errors.append(f"step {s}: observed UAVs {got} != trajectories.csv {want.get(s)}")
            break
    metrics = {s: json.loads(d, parse_float=str, parse_int=str) for s, _, d in seen.get("/metrics", [])}
    with open(os.path.join(run, "metrics.csv"), newline="") as f:
        mrows = {int(r["step"]): r for r in csv.DictReader(f)}
    for s in steps:
        got, row = metrics.get(s), mrows.get(s)
        if got is None or row is None or set(got) != set(row):
            errors.append(f"step {s}: metrics columns differ")
            break
        bad = [k for k in row if (got[k] if got[k] is not None else "") != row[k]
               and not (got[k] is None and not math.isfinite(float(row[k] or "nan")))]
        if bad:
            errors.append(f"step {s}: metrics {', '.join(f'{k} {got[k]} != {row[k]}' for k in bad)}")
            break
    if len(mrows) != len(steps):
        errors.append(f"metrics.csv has {len(mrows)} steps, the recording {len(steps)}")
    for e in errors:
        print("replay_dds_check:", e, file=sys.stderr)
    if not errors:
        print(f"replay_dds_check: {len(steps)} steps, {len(maps)} map channels, /uavs /metrics /scene and every map "
              f"byte for byte; trajectories.csv and metrics.csv equal")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
