#!/usr/bin/python3
"""Close the run folder of a world process that died (launch/run_mission.sh calls this).

    finish_crashed.py RUN_DIR EXIT_STATUS

EXIT_STATUS is the world's as the shell reports it (128 + N: killed by signal N). The
world checkpoints its folder at least every 0.1 s of wall clock (RunRecorder::checkpoint:
the CSVs flushed, then summary.json with status "running" and `steps` = the steps on
disk). If summary.json still says "running", this keeps the rows of steps 0..steps-1 in
every CSV (rows past the checkpoint and a torn last line are dropped), ends events.csv
with a mission_end row "crashed: <reason>", and sets summary.json status "crashed",
reason, and "crash" {exit_status, signal, signal_name}. A recording.mcap without its footer (its
writer died) is finished (finish_recording): its whole chunks kept, cut to steps
0..K-1, K <= steps (its writer runs behind the CSVs by up to a queue of frames and the
open chunk), summary and footer appended; "crash" then has "recording_steps": K. A
folder whose summary is final is left alone (exit 0 either way); exit 1 if there is no readable summary.json.
"""
import json
import os
import signal
import struct
import sys
import zlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mcapread  # noqa: E402  (the project's MCAP reader, next to this file)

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


# ----------------------------------------------------------------- recording.mcap

def _rec(op, content):
    return struct.pack("<BQ", op, len(content)) + content


def _s(text):
    b = text.encode()
    return struct.pack("<I", len(b)) + b


def finish_recording(path, steps):
    """Closes a recording.mcap whose writer died (no footer): keeps the whole chunks (a
    chunk whose CRC fails ends what is kept), drops the messages of steps >= K, where K =
    min(`steps`, the last step seen) (the last step seen may be cut by a chunk boundary),
    and appends message indexes, DataEnd, summary, summary offsets, footer and magic (the
    layout of docs/RECORDING.md). Returns K, the steps the recording now holds (0..K-1),
    or None if the file was already closed."""
    import zstandard
    with open(path, "rb") as f:
        buf = f.read()
    if len(buf) >= 16 and buf[-8:] == mcapread.MAGIC:
        return None
    if buf[:8] != mcapread.MAGIC:
        raise mcapread.McapError(f"{path}: not an MCAP file")
    end = mcapread.last_whole_record_end(buf)
    schemas, channels, metadata = [], [], []  # raw records; metadata: (offset, length, name)
    chunks = []  # (offset, [(channel, sequence, log_time, raw message record)])
    pos = 8
    while pos < end:
        op, n = struct.unpack_from("<BQ", buf, pos)
        body = buf[pos + 9:pos + 9 + n]
        if op == mcapread.SCHEMA:
            schemas.append(buf[pos:pos + 9 + n])
        elif op == mcapread.CHANNEL:
            channels.append(buf[pos:pos + 9 + n])
        elif op == mcapread.METADATA:
            (ln,) = struct.unpack_from("<I", body, 0)
            metadata.append((pos, 9 + n, body[4:4 + ln].decode()))
        elif op == mcapread.CHUNK:
            _, _, size, crc, clen = struct.unpack_from("<QQQII", body, 0)
            comp = body[32:32 + clen].decode()
            (rlen,) = struct.unpack_from("<Q", body, 32 + clen)
            raw = body[40 + clen:40 + clen + rlen]
            try:
                data = zstandard.ZstdDecompressor().decompress(raw, max_output_size=size) if comp == "zstd" else raw
            except zstandard.ZstdError:
                data = None
            if data is None or len(data) != size or (crc and zlib.crc32(data) != crc):
                print(f"finish_crashed.py: {path}: chunk at offset {pos} is damaged: kept the chunks before it",
                      file=sys.stderr)
                end = pos
                break
            msgs, at = [], 0
            while at + 9 <= len(data):
                op2, n2 = struct.unpack_from("<BQ", data, at)
                if op2 == mcapread.MESSAGE:
                    ch, seq, t = struct.unpack_from("<HIQ", data, at + 9)
                    msgs.append((ch, seq, t, data[at:at + 9 + n2]))
                at += 9 + n2
            chunks.append((pos, msgs))
        pos += 9 + n
    seen = [m[1] for _, msgs in chunks for m in msgs]
    k = min(steps, max(seen)) if seen else 0
    def indexes_after(off):
        """{channel: offset} of the whole MessageIndex records after the chunk at `off`,
        and the offset past them."""
        (n,) = struct.unpack_from("<Q", buf, off + 1)
        p, offs = off + 9 + n, {}
        while p + 9 <= end and buf[p] == mcapread.MESSAGE_INDEX:
            (mn,) = struct.unpack_from("<Q", buf, p + 1)
            (ch,) = struct.unpack_from("<H", buf, p + 9)
            offs[ch] = p
            p += 9 + mn
        return offs, p

    # Cut before the first chunk holding a step >= K or missing some of its message
    # indexes (torn); its messages of steps < K go into a new chunk.
    cut, tail_msgs, keep = end, [], []
    for off, ms in chunks:
        offs, _ = indexes_after(off)
        if any(m[1] >= k for m in ms) or len(offs) != len({m[0] for m in ms}):
            cut, tail_msgs = off, [m for m in ms if m[1] < k]
            break
        keep.append((off, ms))
    out = bytearray(buf[:cut])
    index = []  # per chunk: (start, end, offset, length, {channel: index offset}, index length, csize, usize, msgs)

    def write_chunk(msgs):
        data, entries = bytearray(), {}
        for ch, seq, t, raw in msgs:
            entries.setdefault(ch, []).append((t, len(data)))
            data += raw
        comp = zstandard.ZstdCompressor(level=1).compress(bytes(data))
        t0, t1 = min(m[2] for m in msgs), max(m[2] for m in msgs)
        body = struct.pack("<QQQI", t0, t1, len(data), zlib.crc32(data)) + _s("zstd") + struct.pack("<Q", len(comp)) + comp
        off = len(out)
        out.extend(_rec(mcapread.CHUNK, body))
        length = len(out) - off
        mi_start, offs = len(out), {}
        for ch in sorted(entries):
            offs[ch] = len(out)
            e = entries[ch]
            out.extend(_rec(mcapread.MESSAGE_INDEX, struct.pack("<HI", ch, 16 * len(e)) +
                            b"".join(struct.pack("<QQ", t, o) for t, o in e)))
        return (t0, t1, off, length, offs, len(out) - mi_start, len(comp), len(data), msgs)

    for off, ms in keep:  # their own message indexes follow them in the file
        (n,) = struct.unpack_from("<Q", buf, off + 1)
        body = buf[off + 9:off + 9 + n]
        t0, t1, usize = struct.unpack_from("<QQQ", body, 0)
        (clen,) = struct.unpack_from("<I", body, 28)
        (csize,) = struct.unpack_from("<Q", body, 32 + clen)
        offs, p = indexes_after(off)
        index.append((t0, t1, off, 9 + n, offs, p - (off + 9 + n), csize, usize, ms))
    if tail_msgs:
        index.append(write_chunk(tail_msgs))
    out.extend(_rec(mcapread.DATA_END, struct.pack("<I", zlib.crc32(out))))
    summary_start = len(out)
    groups = []

    def group(op, records):
        if records:
            start = len(out)
            for r in records:
                out.extend(r)
            groups.append((op, start, len(out) - start))

    group(mcapread.SCHEMA, schemas)
    group(mcapread.CHANNEL, channels)
    msgs = [m for c in index for m in c[8]]
    counts = {}
    for m in msgs:
        counts[m[0]] = counts.get(m[0], 0) + 1
    cm = b"".join(struct.pack("<HQ", ch, counts[ch]) for ch in sorted(counts))
    t0 = min((m[2] for m in msgs), default=0)
    t1 = max((m[2] for m in msgs), default=0)
    group(mcapread.STATISTICS, [_rec(mcapread.STATISTICS, struct.pack(
        "<QHIIIIQQI", len(msgs), len(schemas), len(channels), 0, len(metadata), len(index), t0, t1, len(cm)) + cm)])
    group(mcapread.METADATA_INDEX, [_rec(mcapread.METADATA_INDEX, struct.pack("<QQ", o, ln) + _s(name))
                                    for o, ln, name in metadata])
    group(mcapread.CHUNK_INDEX, [_rec(mcapread.CHUNK_INDEX, struct.pack("<QQQQ", c[0], c[1], c[2], c[3]) +
                                      struct.pack("<I", 10 * len(c[4])) +
                                      b"".join(struct.pack("<HQ", ch, o) for ch, o in sorted(c[4].items())) +
                                      struct.pack("<Q", c[5]) + _s("zstd") + struct.pack("<QQ", c[6], c[7]))
                                 for c in index])
    summary_offset_start = len(out)
    for op, start, length in groups:
        out.extend(_rec(mcapread.SUMMARY_OFFSET, struct.pack("<BQQ", op, start, length)))
    out.extend(struct.pack("<BQQQ", mcapread.FOOTER, 20, summary_start, summary_offset_start))
    out.extend(struct.pack("<I", zlib.crc32(out[summary_start:])))
    out.extend(mcapread.MAGIC)
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(out)
    os.replace(tmp, path)
    return k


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
    rec = os.path.join(run_dir, "recording.mcap")
    if os.path.exists(rec):
        try:
            recorded = finish_recording(rec, steps)
            if recorded is not None:
                crash["recording_steps"] = recorded
        except (OSError, mcapread.McapError) as e:
            print(f"finish_crashed.py: recording.mcap left as it was: {e}", file=sys.stderr)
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
