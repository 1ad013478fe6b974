#!/usr/bin/python3
"""Tests of the Python side of issue 11 (launch/tools): mcapread.py, swarmrun.load_run,
swarm plot --video and --format. Run by ctest, one test class per ctest test:
    test_pytools.py McapReaderTest

The MCAP files come from an independent writer: the official library @mcap/core (and
@foxglove/wasm-zstd, a dependency of @mcap/support) in node, through mcap_node.js, and,
when this build records (swarm-sim knows recording.enabled), from a real run; each is also
read back with @mcap/core's McapIndexedReader to cross-check. Environment: SWARM_SIM
(swarm-sim), SWARM_NPM_DIR (the folder npm installed @mcap/core into: build/npm),
SWARM_TEST_DIR (scratch).
"""
import base64
import csv
import glob
import json
import math
import os
import re
import shutil
import subprocess
import sys
import unittest
import xml.etree.ElementTree as ET

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
TOOLS = os.path.join(ROOT, "launch", "tools")
sys.path.insert(0, TOOLS)
from mcapread import McapReader, McapError  # noqa: E402
import swarmrun  # noqa: E402

PY = "/usr/bin/python3"
SIM = os.environ.get("SWARM_SIM", os.path.join(ROOT, "build", "world", "swarm-sim"))
NPM = os.environ.get("SWARM_NPM_DIR", os.path.join(ROOT, "build", "npm"))
SCRATCH = os.environ.get("SWARM_TEST_DIR", "/tmp/swarm-pytools-test")
NODE = shutil.which("node") or "/usr/bin/node"
LAYERS = ("probability", "uncertainty", "pheromone", "revisit")


def need_npm():
    if not os.path.exists(os.path.join(NPM, "node_modules", "@mcap", "core", "package.json")):
        raise AssertionError(f"@mcap/core is not installed in {NPM}: the test command installs it "
                             f"(docs/RECORDING.md; by hand: npm install --prefix {NPM} @mcap/core @mcap/support)")


def node(*args, timeout=120):
    need_npm()
    p = subprocess.run([NODE, os.path.join(HERE, "mcap_node.js"), NPM, *args], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True, timeout=timeout)
    if p.returncode != 0:
        raise AssertionError(f"mcap_node.js {args[0]} exited {p.returncode}:\n{p.stderr}")
    return p.stdout


def fixture(path, **opts):
    o = {"cells_x": 6, "cells_y": 4, "cell_size": 5.0, "dt": 0.5, "uavs": 2, "steps": 7, "every": 1,
         "compression": "zstd", "chunk_size": 3000}
    o.update(opts)
    node("write", path, json.dumps(o))
    return o


def expected_map(o, layer, uav, step):
    """mcap_node.js's map values, (cells_y, cells_x), in float32 as written."""
    i = np.arange(o["cells_x"] * o["cells_y"], dtype=np.float64)
    v = (LAYERS.index(layer) * 16 + uav) * 256 + step % 256 + i / 1024
    return v.astype(np.float32).reshape(o["cells_y"], o["cells_x"])


def fresh(name):
    d = os.path.join(SCRATCH, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    return d


def flipped(src, dst, offset):
    b = bytearray(open(src, "rb").read())
    b[offset] ^= 0x5A
    open(dst, "wb").write(bytes(b))
    return dst


def tiny_run(folder, steps=30, extra=()):
    """A 12 x 12, 2-UAV run of scenario 3 with swarm-sim (well under a second)."""
    p = subprocess.run([SIM, os.path.join(ROOT, "launch", "scenarios", "scenario3.yaml"), "-o", folder, "-q",
                        "--force", "--set", "grid.cells_x=12", "--set", "grid.cells_y=12", "--set", "team.size=2",
                        "--set", f"time.max_steps={steps}", *extra],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=120)
    if p.returncode not in (0, 3):  # 3: step limit (exit_codes.hpp)
        raise AssertionError(f"swarm-sim exited {p.returncode}: {p.stderr}")
    return folder


def build_records():
    """Whether this build's swarm-sim writes recording.mcap (it knows recording.enabled)."""
    p = subprocess.run([SIM, os.path.join(ROOT, "launch", "scenarios", "scenario3.yaml"), "--check",
                        "--set", "recording.enabled=true"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    return p.returncode == 0


class McapReaderTest(unittest.TestCase):
    """mcapread.py against files written by @mcap/core."""

    @classmethod
    def setUpClass(cls):
        cls.dir = fresh("reader")
        cls.zstd = os.path.join(cls.dir, "zstd.mcap")
        cls.plain = os.path.join(cls.dir, "plain.mcap")
        cls.o = fixture(cls.zstd)
        fixture(cls.plain, compression="")

    def test_channels_schemas_counts_metadata(self):
        for path in (self.zstd, self.plain):
            r = McapReader(path)
            self.assertEqual(r.header.profile, "")
            self.assertEqual(r.header.library, "swarmsearch fixture (@mcap/core)")
            topics = r.topics()
            want = {f"/uav{u}/{lay}" for u in (1, 2) for lay in LAYERS} | {"/scene", "/uavs", "/metrics", "/links"}
            self.assertEqual(set(topics), want)
            self.assertEqual(r.schemas[topics["/uav2/pheromone"].schema_id].name, "foxglove.Grid")
            self.assertEqual(r.schemas[topics["/scene"].schema_id].name, "foxglove.SceneUpdate")
            self.assertEqual(r.schemas[topics["/uavs"].schema_id].encoding, "jsonschema")
            self.assertEqual(r.schemas[topics["/uav1/probability"].schema_id].encoding, "protobuf")
            self.assertEqual(topics["/uav1/probability"].message_encoding, "protobuf")
            self.assertEqual(topics["/metrics"].message_encoding, "json")
            self.assertEqual(r.statistics.message_count, 7 * 12)
            self.assertEqual(set(r.statistics.channel_message_counts.values()), {7})
            self.assertEqual(r.metadata()["swarmsearch"]["cells_x"], "6")
            self.assertEqual(r.verify(), 84)
            self.assertEqual(r.chunk_indexes[0].compression, "zstd" if path == self.zstd else "")

    def test_decoded_maps_equal_what_was_written(self):
        r = McapReader(self.zstd)
        got = list(r.messages(topics=["/uav2/uncertainty"]))
        self.assertEqual([m.sequence for _, m in got], list(range(7)))
        self.assertEqual([m.log_time for _, m in got], [round(k * 0.5 * 1e9) for k in range(7)])
        grid = swarmrun.grid_class(r.schemas[got[0][0].schema_id])
        for ch, m in got:
            self.assertEqual(ch.topic, "/uav2/uncertainty")
            np.testing.assert_array_equal(swarmrun.decode_grid(m.data, grid, 6), expected_map(self.o, "uncertainty", 2, m.sequence))
        # a grid of another layout, and a schema that is not protobuf, are refused
        g = grid.FromString(bytes(got[0][1].data))
        g.cell_stride = 8
        with self.assertRaises(ValueError):
            swarmrun.decode_grid(g.SerializeToString(), grid)
        with self.assertRaises(ValueError):
            swarmrun.decode_grid(got[0][1].data, grid, 7)  # not the run's cells_x
        with self.assertRaises(ValueError):
            swarmrun.grid_class(r.schemas[r.topics()["/uavs"].schema_id])

    def test_same_messages_as_the_official_reader(self):
        topics = ["/uav1/probability", "/uavs", "/metrics"]
        doc = json.loads(node("dump", self.zstd, *topics))
        r = McapReader(self.zstd)
        self.assertEqual(sorted((c["topic"], c["schema"], c["messages"]) for c in doc["channels"]),
                         sorted((c.topic, r.schemas[c.schema_id].name, r.statistics.channel_message_counts[c.id])
                                for c in r.channels.values()))
        self.assertEqual(doc["metadata"], r.metadata())
        for t in topics:
            ours = [[m.sequence, m.log_time, base64.b64encode(m.data).decode()] for _, m in r.messages(topics=[t])]
            self.assertEqual(ours, [row[:3] for row in doc["messages"][t]], t)
        # the grids load_run-style decoding gives are the floats protobufjs decodes
        grid = swarmrun.grid_class(r.schemas[r.topics()["/uav1/probability"].schema_id])
        for (_, m), row in zip(r.messages(topics=["/uav1/probability"]), doc["messages"]["/uav1/probability"]):
            np.testing.assert_array_equal(swarmrun.decode_grid(m.data, grid).ravel(), np.array(row[3], dtype=np.float32))
        # all topics at once: in log_time order
        times = [m.log_time for _, m in r.messages()]
        self.assertEqual(times, sorted(times))
        self.assertEqual(len(times), 84)

    def test_chunk_indexes(self):
        r = McapReader(self.zstd)
        self.assertGreater(len(r.chunk_indexes), 2, "chunk_size 3000 gives several chunks")
        self.assertEqual(len(r.chunk_indexes), r.statistics.chunk_count)
        seen = 0
        for ci in r.chunk_indexes:
            idx = r.message_index(ci)
            self.assertEqual(set(idx), set(ci.message_index_offsets))
            for cid, entries in idx.items():
                for t, _ in entries:
                    self.assertTrue(ci.message_start_time <= t <= ci.message_end_time)
                seen += len(entries)
        self.assertEqual(seen, 84)
        # a topic filter reads the chunks through the message indexes: only the chunks that
        # hold the channel are decompressed
        opened = []
        orig = r._chunk_records
        r._chunk_records = lambda ch: (opened.append(ch.offset), orig(ch))[1]
        one = list(r.messages(topics=["/links"]))
        holding = [ci.chunk_start_offset for ci in r.chunk_indexes
                   if r.topics()["/links"].id in ci.message_index_offsets]
        self.assertEqual(opened, holding)
        self.assertEqual(len(one), 7)
        # a chunk index that points at the wrong place: error, not garbage
        r.chunk_indexes[0].chunk_start_offset += 1
        with self.assertRaisesRegex(McapError, "no chunk"):
            list(r.messages(topics=["/uav1/probability"]))

    def test_crc_errors_detected(self):
        r = McapReader(self.plain)
        ci = r.chunk_indexes[1]
        # the last byte of the chunk's records (uncompressed: message bytes): the chunk CRC
        bad = flipped(self.plain, os.path.join(self.dir, "bad_chunk.mcap"), ci.chunk_start_offset + ci.chunk_length - 3)
        with self.assertRaisesRegex(McapError, "CRC mismatch in the chunk"):
            list(McapReader(bad).messages())
        with self.assertRaisesRegex(McapError, "CRC mismatch in the chunk"):
            McapReader(bad).verify()
        # zstd: a flipped byte of the compressed data is either a zstd error or a CRC mismatch
        rz = McapReader(self.zstd)
        cz = rz.chunk_indexes[1]
        badz = flipped(self.zstd, os.path.join(self.dir, "bad_zstd.mcap"), cz.chunk_start_offset + cz.chunk_length - 20)
        with self.assertRaisesRegex(McapError, "zstd|CRC mismatch"):
            McapReader(badz).verify()
        # a byte of the summary section: the footer's summary CRC, found on open
        bad = flipped(self.plain, os.path.join(self.dir, "bad_summary.mcap"), r.summary_start + 12)
        with self.assertRaisesRegex(McapError, "summary CRC mismatch"):
            McapReader(bad)
        # a byte of the data section outside chunks (the Header's library string): DataEnd's CRC
        bad = flipped(self.plain, os.path.join(self.dir, "bad_data.mcap"), 8 + 9 + 4 + 4 + 3)
        with self.assertRaisesRegex(McapError, "data section CRC mismatch"):
            McapReader(bad).verify()
        # the recomputed CRC is the one @mcap/core wrote: the good file passes
        self.assertEqual(McapReader(self.plain).verify(), 84)

    def test_truncated_and_foreign_files(self):
        data = open(self.zstd, "rb").read()
        full = McapReader(self.zstd)
        for cut in (20, 3):
            p = os.path.join(self.dir, f"cut{cut}.mcap")
            open(p, "wb").write(data[:cut])
            with self.assertRaisesRegex(McapError, "truncated|not an MCAP"):
                McapReader(p)
        # cut anywhere else (a writer that died): recovered up to the last whole chunk
        for cut in (len(data) - 1, len(data) - 8, len(data) // 2, full.chunk_indexes[0].chunk_start_offset + 5):
            p = os.path.join(self.dir, f"cut{cut}.mcap")
            open(p, "wb").write(data[:cut])
            r = McapReader(p)
            self.assertTrue(r.recovered, cut)
            whole = [ci for ci in full.chunk_indexes if ci.chunk_start_offset + ci.chunk_length <= cut]
            want = sorted((t, cid) for ci in whole for cid, e in full.message_index(ci).items() for t, _ in e)
            got = sorted((m.log_time, m.channel_id) for _, m in r.messages())
            self.assertEqual(got, want, cut)
            self.assertEqual(r.verify(), len(want), cut)
        # a damaged chunk in a recovered file is still refused
        ci = full.chunk_indexes[0]
        p = os.path.join(self.dir, "cut_flipped.mcap")
        torn = bytearray(data[:ci.chunk_start_offset + ci.chunk_length + 3])
        torn[ci.chunk_start_offset + ci.chunk_length - 2] ^= 1
        open(p, "wb").write(torn)
        with self.assertRaisesRegex(McapError, "zstd|CRC mismatch"):
            list(McapReader(p).messages())
        p = os.path.join(self.dir, "foreign.mcap")
        open(p, "wb").write(b"PK\x03\x04" + data[4:])
        with self.assertRaisesRegex(McapError, "not an MCAP file"):
            McapReader(p)
        # the closing magic kept, the data section cut: a record runs past the summary
        p = os.path.join(self.dir, "gap.mcap")
        r = McapReader(self.zstd)
        ci = r.chunk_indexes[0]
        open(p, "wb").write(data[:ci.chunk_start_offset + 100] + data[r.summary_start:])
        with self.assertRaises(McapError):
            McapReader(p).verify()
        with self.assertRaises(ValueError):
            list(r.messages(topics=["/no/such/topic"]))

    def test_finish_crashed_closes_a_cut_recording(self):
        # the launcher's crash finisher: a recording cut anywhere becomes a closed file
        # (summary, footer) holding exactly the steps 0..K-1, K <= the CSVs' steps
        import finish_crashed
        data = open(self.zstd, "rb").read()
        full = McapReader(self.zstd)
        per_step = full.verify() // 7
        for cut in (len(data) // 2, len(data) - 30, full.chunk_indexes[1].chunk_start_offset + 3):
            d = fresh(f"finish{cut}")
            rec = os.path.join(d, "recording.mcap")
            open(rec, "wb").write(data[:cut])
            json.dump({"status": "running", "steps": 5}, open(os.path.join(d, "summary.json"), "w"))
            self.assertEqual(finish_crashed.main(["finish_crashed.py", d, "137"]), 0)
            k = json.load(open(os.path.join(d, "summary.json")))["crash"]["recording_steps"]
            # the last step seen may be cut by a chunk boundary: it is dropped
            self.assertTrue(0 <= k <= 5 and (k > 0 or cut < len(data) // 2), (cut, k))
            r = McapReader(rec)
            self.assertFalse(r.recovered, cut)
            self.assertEqual(r.verify(), per_step * k, cut)
            self.assertEqual(sorted({m.sequence for _, m in r.messages()}), list(range(k)), cut)
            self.assertEqual(r.statistics.message_count, per_step * k)
            self.assertEqual(r.metadata()["swarmsearch"]["team_size"], "2")

    def test_unindexed_and_unchunked_files(self):
        for name, writer in (("nochunks", {"useChunks": False}),
                             ("noindex", {"useChunkIndex": False, "useMessageIndex": False, "useStatistics": False,
                                          "useSummaryOffsets": False, "useMetadataIndex": False})):
            p = os.path.join(self.dir, f"{name}.mcap")
            o = fixture(p, writer=writer)
            r = McapReader(p)
            self.assertEqual(r.chunk_indexes, [], name)
            got = list(r.messages(topics=["/uav1/revisit"]))
            self.assertEqual([m.sequence for _, m in got], list(range(7)), name)
            grid = swarmrun.grid_class(r.schemas[got[3][0].schema_id])
            np.testing.assert_array_equal(swarmrun.decode_grid(got[3][1].data, grid), expected_map(o, "revisit", 1, 3))
            self.assertEqual(r.metadata()["swarmsearch"]["team_size"], "2", name)
            self.assertEqual(r.verify(), 84, name)

    def test_command_line(self):
        p = subprocess.run([PY, os.path.join(TOOLS, "mcapread.py"), self.zstd], stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True, timeout=60)
        self.assertEqual(p.returncode, 0, p.stderr)
        doc = json.loads(p.stdout)
        self.assertEqual(doc["messages"], 84)
        self.assertEqual({c["topic"]: c["messages"] for c in doc["channels"]}["/uav2/revisit"], 7)
        cut = os.path.join(self.dir, "cli_cut.mcap")
        open(cut, "wb").write(open(self.zstd, "rb").read()[:-5])
        p = subprocess.run([PY, os.path.join(TOOLS, "mcapread.py"), cut], stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True, timeout=60)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertTrue(json.loads(p.stdout)["recovered"])
        p = subprocess.run([PY, os.path.join(TOOLS, "mcapread.py"), os.path.join(TOOLS, "mcapread.py")],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=60)
        self.assertEqual(p.returncode, 1)
        self.assertIn("not an MCAP", p.stderr)


class LoadRunTest(unittest.TestCase):
    """load_run on a run folder: its CSVs, and the maps of its recording."""

    def test_csvs_and_a_fixture_recording(self):
        d = tiny_run(os.path.join(fresh("loadrun"), "run"))
        if os.path.exists(os.path.join(d, "recording.mcap")):
            os.remove(os.path.join(d, "recording.mcap"))
        run = swarmrun.load_run(d)
        self.assertIsNone(run.recording)
        self.assertEqual(len(run.maps), 0)
        self.assertEqual(len(run.map_steps), 0)
        for name in ("metrics", "trajectories", "links", "events"):
            with open(os.path.join(d, f"{name}.csv"), newline="") as f:
                rows = list(csv.DictReader(f))
            df = run.csv[name]
            self.assertEqual(list(df.columns), list(rows[0].keys()) if rows else list(df.columns), name)
            self.assertEqual(len(df), len(rows), name)
        self.assertAlmostEqual(float(run.csv["metrics"]["avg_uncertainty"].iloc[-1]),
                               float(rows_of(d, "metrics")[-1]["avg_uncertainty"]))
        self.assertEqual(run.summary["steps"], 30)
        self.assertEqual(run.config["grid"]["cells_x"], 12)
        # a recording written by @mcap/core with the contract's layout, every 3rd step
        o = fixture(os.path.join(d, "recording.mcap"), cells_x=12, cells_y=12, cell_size=20.0, dt=0.1,
                    steps=30, every=3, chunk_size=20000)
        run = swarmrun.load_run(d)
        self.assertEqual(list(run.map_steps), list(range(0, 30, 3)))
        self.assertEqual(run.map_uavs, [1, 2])
        self.assertEqual(list(run.maps), list(LAYERS))
        for layer in LAYERS:
            a = run.maps[layer]
            self.assertEqual(a.shape, (10, 2, 12, 12))
            self.assertEqual(a.dtype, np.float32)
            for f, k in enumerate(run.map_steps):
                for u in (1, 2):
                    np.testing.assert_array_equal(a[f, u - 1], expected_map(o, layer, u, int(k)))
        # cell (m, n) is [n-1, m-1]: storage index (m-1) + (n-1)*cells_x
        self.assertEqual(run.map("pheromone", 2, 6)[4, 7], expected_map(o, "pheromone", 2, 6).flat[7 + 4 * 12])
        self.assertEqual(float(run.map("pheromone", 2, 6)[4, 7] % 1), (7 + 4 * 12) / 1024)
        with self.assertRaises(KeyError):
            run.map("pheromone", 2, 7)
        with self.assertRaises(KeyError):
            run.maps["fused"]
        self.assertEqual(len(run.uavs), 10 * 2)
        self.assertEqual(list(run.uavs.columns), ["step", "t", "id", "m", "n", "x", "y", "heading", "active",
                                                 "fov_radius_m"])
        self.assertEqual(run.uavs.query("id == 2").heading.unique().tolist(), [2])
        self.assertEqual(run.recorded_links["maintained"].tolist(), [k % 2 == 0 for k in range(0, 30, 3)])
        self.assertEqual(run.recording_metadata["every_steps"], "3")
        with self.assertRaises(FileNotFoundError):
            swarmrun.load_run(os.path.join(d, "nothing"))
        # the example of docs/RECORDING.md runs as printed on this folder
        doc = open(os.path.join(ROOT, "docs", "RECORDING.md"), encoding="utf-8").read()
        doc = doc[doc.index("## Reading a run from Python"):]
        example = re.search(r"```python\n(.*?)```", doc, re.S).group(1)
        self.assertIn('RUN = "runs/scenario1-seed1"', example)
        p = subprocess.run([PY, "-c", example.replace('"runs/scenario1-seed1"', repr(d))], cwd=ROOT,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=120)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("UAV 1's most likely cell at step 27: (12, 12)", p.stdout)

    def test_real_recording(self):
        """A run of this build: its recorded maps are the ones its metrics were computed from."""
        if not build_records():
            self.skipTest("this build's swarm-sim does not record (no recording.enabled key)")
        d = tiny_run(os.path.join(fresh("loadrun_real"), "run"), steps=25)
        run = swarmrun.load_run(d)
        self.assertIsNotNone(run.recording, "a run records by default (recording.enabled=true)")
        n_steps = len(run.csv["metrics"])
        self.assertEqual(run.map_uavs, [1, 2])
        self.assertEqual(len(run.map_steps), n_steps)
        self.assertEqual(run.recording.verify(), run.recording.statistics.message_count)
        # the maps equal what @mcap/core reads and protobufjs decodes (from the file's schema)
        topics = ["/uav1/uncertainty", "/uav2/probability"]
        doc = json.loads(node("dump", os.path.join(d, "recording.mcap"), *topics))
        for t, (u, layer) in zip(topics, ((1, "uncertainty"), (2, "probability"))):
            self.assertEqual(len(doc["messages"][t]), n_steps, t)
            for seq, _, _, values in doc["messages"][t]:
                official = np.array(values, dtype=np.float32).reshape(-1, 12)
                np.testing.assert_array_equal(run.map(layer, u, seq), official)
        # and they are the maps the run used: the global average uncertainty (33) of
        # metrics.csv is the mean of the recorded eta over the UAVs and cells
        eta = run.maps["uncertainty"].astype(np.float64)
        metric = run.csv["metrics"].set_index("step")["avg_uncertainty"]
        for f, k in enumerate(run.map_steps):
            self.assertAlmostEqual(float(eta[f].mean()), float(metric[int(k)]), places=6, msg=f"step {k}")
        # positions of /uavs are those of trajectories.csv
        traj = run.csv["trajectories"]
        merged = run.uavs.merge(traj, left_on=["step", "id"], right_on=["step", "agent"])
        self.assertEqual(len(merged), len(traj))
        self.assertTrue(((merged.m_x == merged.m_y) & (merged.n_x == merged.n_y)).all())
        # the project's writer's CRCs hold, and a damaged recording is refused
        rec = os.path.join(d, "recording.mcap")
        ci = run.recording.chunk_indexes[0]
        bad = flipped(rec, os.path.join(os.path.dirname(d), "flipped.mcap"), ci.chunk_start_offset + ci.chunk_length // 2)
        with self.assertRaisesRegex(McapError, "zstd|CRC mismatch"):
            McapReader(bad).verify()
        half = os.path.join(os.path.dirname(d), "half.mcap")
        open(half, "wb").write(open(rec, "rb").read()[:os.path.getsize(rec) // 2])
        r = McapReader(half)  # a world that died: recovered, its whole chunks read
        self.assertTrue(r.recovered)
        whole = [c for c in run.recording.chunk_indexes if c.chunk_start_offset + c.chunk_length <= os.path.getsize(half)]
        self.assertEqual(r.verify(), sum(len(e) for c in whole for e in run.recording.message_index(c).values()))


def rows_of(d, name):
    with open(os.path.join(d, f"{name}.csv"), newline="") as f:
        return list(csv.DictReader(f))


def ffprobe(path):
    p = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                        "stream=codec_name,width,height,nb_read_frames", "-of", "json", path],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=120)
    if p.returncode != 0:
        raise AssertionError(f"ffprobe {path}: {p.stderr}")
    return json.loads(p.stdout)["streams"][0]


def plot(*args):
    return subprocess.run([PY, os.path.join(TOOLS, "plot.py"), *args], stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, text=True, timeout=240)


class VideoTest(unittest.TestCase):
    """swarm plot RUN --video: an mp4 with one frame per (every-th) recorded step."""

    def test_video_frames(self):
        d = tiny_run(os.path.join(fresh("video"), "run"), steps=20)
        if not os.path.exists(os.path.join(d, "recording.mcap")):
            fixture(os.path.join(d, "recording.mcap"), cells_x=12, cells_y=12, cell_size=20.0, dt=0.1,
                    steps=20, every=1, chunk_size=20000)
        run = swarmrun.load_run(d)
        n = len(run.map_steps)
        self.assertGreater(n, 10)
        out = os.path.join(os.path.dirname(d), "uav2.mp4")
        p = plot(d, "--video", out, "--uav", "2", "--layer", "uncertainty", "--dpi", "60")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(p.stdout.strip(), out)
        s = ffprobe(out)
        self.assertEqual(s["codec_name"], "h264")
        self.assertEqual(int(s["nb_read_frames"]), n)
        self.assertEqual((s["width"] % 2, s["height"] % 2), (0, 0))
        out3 = os.path.join(os.path.dirname(d), "every3.mp4")
        p = plot(d, "--video", out3, "--every", "3", "--layer", "pheromone", "--dpi", "60")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(int(ffprobe(out3)["nb_read_frames"]), math.ceil(n / 3))
        # what cannot be drawn is refused with the reason
        p = plot(d, "--video", out3, "--uav", "7")
        self.assertEqual(p.returncode, 1)
        self.assertIn("UAV 7 not recorded", p.stderr)
        os.remove(os.path.join(d, "recording.mcap"))
        p = plot(d, "--video", out3)
        self.assertEqual(p.returncode, 1)
        self.assertIn("recording.mcap", p.stderr)


class FormatTest(unittest.TestCase):
    """--format svg|pdf: every figure of a run folder and of an experiment folder (plot.main
    in this process: one matplotlib start for all of them)."""

    def check_svg(self, path):
        root = ET.parse(path).getroot()
        self.assertEqual(root.tag, "{http://www.w3.org/2000/svg}svg", path)
        self.assertGreater(len(root.findall(".//{http://www.w3.org/2000/svg}path")), 10, path)

    def check_pdf(self, path):
        data = open(path, "rb").read()
        self.assertTrue(data.startswith(b"%PDF-1."), path)
        self.assertTrue(data.rstrip().endswith(b"%%EOF"), path)
        self.assertEqual(re.findall(rb"/Type /Pages /Kids \[[^\]]*\] /Count (\d+)", data), [b"1"], path)
        self.assertEqual(len(re.findall(rb"/Type /Page\b", data)), 1, path)

    @staticmethod
    def plot_main(*args):
        import contextlib
        import io
        import plot
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                rc = plot.main(list(args))
            except SystemExit as e:  # argparse
                rc = e.code
        return rc, out.getvalue().split(), err.getvalue()

    def test_formats(self):
        d = fresh("format")
        run = tiny_run(os.path.join(d, "run"), steps=30)
        exp = os.path.join(d, "s51")
        shutil.copytree(os.path.join(ROOT, "docs", "results", "s51_revisit"), exp,
                        ignore=shutil.ignore_patterns("plots"))
        made = {}
        for fmt in ("svg", "pdf"):
            for folder, extra in ((run, ["--times", "1,2"]), (exp, [])):
                out = os.path.join(folder, f"plots_{fmt}")
                rc, files, err = self.plot_main(folder, "--format", fmt, "--out", out, "--dpi", "50", *extra)
                self.assertEqual(rc, 0, err)
                self.assertTrue(files)
                self.assertEqual(sorted(files), sorted(glob.glob(os.path.join(out, "*"))))
                for f in files:
                    self.assertTrue(f.endswith("." + fmt), f)
                    (self.check_svg if fmt == "svg" else self.check_pdf)(f)
                made[(fmt, folder)] = sorted(os.path.basename(f).rsplit(".", 1)[0] for f in files)
        # the same figures in every format, the names of the PNGs
        self.assertEqual(made[("svg", run)], ["links_quality", "snapshots", "timeseries"])  # links_quality: radio.csv
        self.assertEqual(made[("svg", exp)], made[("pdf", exp)])
        self.assertEqual(made[("svg", exp)], sorted(os.path.splitext(f)[0] for f in os.listdir(
            os.path.join(ROOT, "docs", "results", "s51_revisit", "plots")) if f.endswith(".png")))
        # same input, same bytes (no dates, fixed SVG ids)
        for fmt in ("svg", "pdf"):
            again = os.path.join(run, f"again_{fmt}")
            self.assertEqual(self.plot_main(run, "--format", fmt, "--out", again, "--times", "1,2", "--dpi", "50")[0], 0)
            for name in ("snapshots", "timeseries"):
                self.assertEqual(open(os.path.join(again, f"{name}.{fmt}"), "rb").read(),
                                 open(os.path.join(run, f"plots_{fmt}", f"{name}.{fmt}"), "rb").read(), name)
        rc, _, err = self.plot_main(run, "--format", "jpg")
        self.assertEqual(rc, 2)
        self.assertIn("invalid choice: 'jpg'", err)


if __name__ == "__main__":
    unittest.main(verbosity=2)
