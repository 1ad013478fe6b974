#!/usr/bin/python3
"""Bench reports: the markdown of tests/bench/run_bench.sh and the table rows of
tests/integration/bench_dds.sh (docs/PERFORMANCE.md), which call this.

    bench_report.py engine JSON OUT.md COMMAND CPU NPROC DATE KERNEL LOAD_BEFORE LOAD_AFTER REVISION
        the Google Benchmark JSON of swarm_bench as a markdown table with the machine
    bench_report.py dds-row RUN_DIR SIM_DIR GRID N EXIT_CODE
        one row of the DDS table: a run_mission.sh run against the same swarm-sim run
"""
import json
import sys


def fmt_time(value, unit):
    if value >= 100:
        text = f"{value:.0f}"
    elif value >= 10:
        text = f"{value:.1f}"
    else:
        text = f"{value:.2f}"
    return f"{text} {unit}"


def fmt_counter(key, value):
    if key == "items_per_second":
        return f"cells/s={value / 1e6:.0f}M"
    if float(value).is_integer():
        return f"{key}={int(value)}"
    return f"{key}={value:.3g}"


def engine_report(json_path, out_path, command, cpu, nproc, date, kernel, load_before, load_after, revision):
    with open(json_path) as f:
        data = json.load(f)

    # Targets of the issue: one agent step on 50x50 with T = 3, and a whole Scenario 1 mission.
    TARGETS = {
        "BM_AgentStep/cells:50/T:3": (100.0, "us"),
        "BM_Scenario1Mission/iterations:3": (1000.0, "ms"),
    }
    TO_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
    SKIP = {"name", "run_name", "run_type", "family_index", "per_family_instance_index", "repetitions",
            "repetition_index", "threads", "iterations", "real_time", "cpu_time", "time_unit",
            "aggregate_name", "aggregate_unit", "error_occurred", "error_message"}

    rows = {}
    order = []
    for b in data.get("benchmarks", []):
        name = b.get("run_name", b["name"])
        if name not in rows:
            rows[name] = {"runs": []}
            order.append(name)
        if b.get("run_type") == "aggregate":
            rows[name][b.get("aggregate_name")] = b
        else:
            rows[name]["runs"].append(b)


    lines = []
    lines.append("| Benchmark | Time (median) | Time (min) | CV | CPU (median) | Iterations | Counters | Target | Ratio |")
    lines.append("|---|---:|---:|---:|---:|---:|---|---:|---:|")
    for name in order:
        r = rows[name]
        runs = r["runs"]
        main = r.get("median") or (runs[0] if runs else None)
        if main is None:
            continue
        unit = main.get("time_unit", "ns")
        real, cpu_t = main["real_time"], main["cpu_time"]
        best = min((x["real_time"] for x in runs), default=real)
        iterations = runs[0]["iterations"] if runs else main.get("iterations", "")
        cv = r.get("cv")
        cv_text = f"{100 * cv['real_time']:.0f}%" if cv else "-"
        counters = ", ".join(fmt_counter(k, v) for k, v in main.items()
                             if k not in SKIP and isinstance(v, (int, float)) and not isinstance(v, bool))
        target, ratio = "", ""
        if name in TARGETS:
            t_value, t_unit = TARGETS[name]
            target = f"< {t_value:g} {t_unit}"
            ratio = f"{real * TO_NS[unit] / (t_value * TO_NS[t_unit]):.2f}"
        display = name.replace("/manual_time", "")
        lines.append(f"| `{display}` | {fmt_time(real, unit)} | {fmt_time(best, unit)} | {cv_text} | "
                     f"{fmt_time(cpu_t, unit)} | {iterations} | {counters} | {target} | {ratio} |")

    ctx = data.get("context", {})
    caches = ", ".join(f"L{c['level']} {c['type'][0].lower()} {c['size'] // 1024} KiB"
                       for c in ctx.get("caches", []))
    reps = next((b.get("repetitions") for b in data.get("benchmarks", []) if "repetitions" in b), 1)

    md = []
    md.append(f"- Machine: {cpu or 'unknown CPU'}, nproc = {nproc}, {ctx.get('mhz_per_cpu', '?')} MHz"
              + (f", caches: {caches}" if caches else ""))
    md.append(f"- Kernel: {kernel}; load average (1/5/15 min) before {load_before}, after {load_after}")
    md.append(f"- Date: {date}; source revision {revision} (-dirty: uncommitted changes in the tree)")
    version = ctx.get("library_version") or ""
    md.append(f"- Google Benchmark {version + ' ' if version else ''}(library build type: "
              f"{ctx.get('library_build_type', '?')}); {reps} repetitions; Time = wall time per iteration "
              "(manual_time benchmarks time only the measured call), CV = standard deviation / mean of "
              "the wall time over the repetitions, CPU = process CPU time per iteration (includes the "
              "untimed setup of manual_time benchmarks)")
    md.append(f"- Command: `{command}`")
    md.append("- Ratio = median wall time / target (< 1 meets the target)")
    md.append("")
    md.extend(lines)
    with open(out_path, "w") as f:
        f.write("\n".join(md) + "\n")
    print(f"run_bench.sh: wrote {out_path} and {json_path}", file=sys.stderr)


def dds_row(run, sim, grid, n, rc):
    s = json.load(open(f"{run}/summary.json"))
    p = s.get("process", {})
    w = json.load(open(f"{sim}/summary.json")).get("process", {}).get("wall_time_s", 0)
    sim_sps = s["steps"] / w if w else 0
    hwm = f"{json.load(open(f'{run}/agent-1.stats.json'))['peak_rss_kb'] / 1024:.1f}"
    phases = ", ".join(f"{p[f'phase_ms_per_step.{k}']:.3f}" for k in
                       ("readings", "wait_shares", "relay", "inboxes", "wait_commands", "finish"))
    same = all(open(f"{run}/{f}").read() == open(f"{sim}/{f}").read()
               for f in ("trajectories.csv", "metrics.csv", "events.csv"))
    print(f"| {grid}x{grid} | {n} | {p.get('steps_per_s', 0):.0f} | {sim_sps:.0f} | "
          f"{p.get('steps_per_s', 0) / sim_sps if sim_sps else 0:.2f} | "
          f"{p.get('payload_bytes_to_agents_per_step', 0) / 1024:.0f} | "
          f"{p.get('payload_bytes_from_agents_per_step', 0) / 1024:.0f} | {hwm} | {phases} | "
          f"{'yes' if same else 'NO'} (exit {rc}) |")


def main(argv):
    usage = __doc__.split("\n\n", 1)[1]
    if len(argv) == 12 and argv[1] == "engine":
        engine_report(*argv[2:12])
        return 0
    if len(argv) == 7 and argv[1] == "dds-row":
        dds_row(*argv[2:7])
        return 0
    sys.stderr.write("bench_report: error: bad arguments\n" + usage)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
