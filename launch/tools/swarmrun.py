#!/usr/bin/python3
"""swarmrun: read a swarmsearch run folder from Python (docs/RECORDING.md, "Reading a run
from Python").

    import sys; sys.path.insert(0, "launch/tools")
    from swarmrun import load_run
    run = load_run("runs/scenario1-seed1-20261216-120000")
    run.csv["metrics"]              # pandas DataFrame of metrics.csv (every *.csv of the folder)
    run.config, run.summary         # config.yaml and summary.json as dicts
    p = run.maps["probability"]     # numpy float32 (frames, UAVs, cells_y, cells_x)
    run.map_steps, run.map_uavs     # the step of each frame, the UAV id of each slot
    p[f, u, n - 1, m - 1]           # UAV run.map_uavs[u]'s p of cell (m, n) at step run.map_steps[f]
    run.map("uncertainty", uav=2, step=40)   # one map, (cells_y, cells_x)
    run.uavs, run.targets, run.recorded_links  # DataFrames of the /uavs channel, one row per step and item

Maps come from recording.mcap (mcapread.py); without a recording run.recording is None and
run.maps is empty, the CSVs still load. run.maps reads a layer when it is first asked for
(only the chunks holding that layer are decompressed): a large run's four layers need
frames x UAVs x cells x 4 bytes each. A map missing for a UAV at a recorded step (the
UAV was not active) is NaN.
"""
import glob
import json
import os
import re
import sys
from collections.abc import Mapping

import numpy as np
import pandas as pd

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mcapread import McapReader, McapError  # noqa: E402

LAYERS = ("probability", "uncertainty", "pheromone", "revisit")  # the map channels, docs/RECORDING.md
RECORDING = "recording.mcap"
_MAP_TOPIC = re.compile(r"^/uav([1-9][0-9]*)/(" + "|".join(LAYERS) + r")$")


def grid_class(schema):
    """The foxglove.Grid message class of a recording's schema record (encoding "protobuf",
    data a serialized google.protobuf.FileDescriptorSet), built with Debian's
    python3-protobuf from the descriptors the file carries. A schema of another encoding or
    without foxglove.Grid is a ValueError."""
    from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
    if schema.encoding != "protobuf":
        raise ValueError(f"schema {schema.name}: encoding '{schema.encoding}', not protobuf")
    files = descriptor_pb2.FileDescriptorSet.FromString(bytes(schema.data))
    pool = descriptor_pool.DescriptorPool()
    for f in files.file:
        pool.Add(f)
    try:
        desc = pool.FindMessageTypeByName("foxglove.Grid")
    except KeyError as e:
        raise ValueError(f"schema {schema.name}: no foxglove.Grid in its descriptor set") from e
    if hasattr(message_factory, "GetMessageClass"):
        return message_factory.GetMessageClass(desc)
    return message_factory.MessageFactory(pool).GetPrototype(desc)  # python3-protobuf 3.x


def decode_grid(data, grid, cells_x=None):
    """The values of one serialized foxglove.Grid (`grid`: its message class, grid_class())
    with one float32 field "value" at offset 0, cell_stride 4, row_stride 4 * column_count,
    as a float32 array (rows, column_count): element [n-1, m-1] is cell (m, n), storage index
    (m-1) + (n-1) * cells_x. A grid of another layout is a ValueError."""
    g = grid.FromString(bytes(data))
    cols = int(g.column_count)
    fields = [(f.name, f.offset, f.type) for f in g.fields]
    if cols == 0 or (cells_x is not None and cols != cells_x) or g.cell_stride != 4 \
            or g.row_stride != 4 * cols or len(fields) != 1 or fields[0][1] != 0 or fields[0][2] != 7:
        raise ValueError(f"grid layout not the recording's (column_count {cols}, cell_stride "
                         f"{g.cell_stride}, row_stride {g.row_stride}, fields {fields})")
    if len(g.data) % (4 * cols):
        raise ValueError(f"grid data of {len(g.data)} bytes is not whole rows of {cols} float32")
    return np.frombuffer(g.data, dtype="<f4").astype(np.float32).reshape(-1, cols)


class Maps(Mapping):
    """{layer: float32 array (frames, UAVs, cells_y, cells_x)}, each layer read on first use."""

    def __init__(self, reader, cells_x, cells_y):
        self._reader, self._cx, self._cy = reader, cells_x, cells_y
        self._cache = {}
        self.topics = {}  # (uav, layer) -> topic
        steps = set()
        counts = reader.statistics.channel_message_counts if reader and reader.statistics else {}
        for ch in (reader.channels.values() if reader else ()):
            m = _MAP_TOPIC.match(ch.topic)
            if m and counts.get(ch.id, 1) > 0:
                self.topics[(int(m.group(1)), m.group(2))] = ch.topic
        self.uavs = sorted({u for u, _ in self.topics})
        self.layers = [lay for lay in LAYERS if any(k[1] == lay for k in self.topics)]
        self._steps = steps

    @property
    def steps(self):
        """The recorded steps (the sequence numbers of the map messages), ascending."""
        if not self.topics:
            return np.zeros(0, dtype=np.int64)
        if not self._steps:
            # the steps of the first layer: every layer is recorded at the same steps
            for _, msg in self._reader.messages(topics=[t for (u, lay), t in self.topics.items()
                                                        if lay == self.layers[0]]):
                self._steps.add(msg.sequence)
        return np.array(sorted(self._steps), dtype=np.int64)

    def __getitem__(self, layer):
        if layer not in self.layers:
            raise KeyError(f"no layer '{layer}' recorded (recorded: {', '.join(self.layers) or 'none'})")
        if layer not in self._cache:
            steps = self.steps
            frame = {int(s): i for i, s in enumerate(steps)}
            slot = {u: i for i, u in enumerate(self.uavs)}
            out = np.full((len(steps), len(self.uavs), self._cy, self._cx), np.nan, dtype=np.float32)
            by_topic = {t: u for (u, lay), t in self.topics.items() if lay == layer}
            classes = {}  # schema id -> its foxglove.Grid class
            for ch, msg in self._reader.messages(topics=list(by_topic)):
                if ch.schema_id not in classes:
                    classes[ch.schema_id] = grid_class(self._reader.schemas[ch.schema_id])
                grid = decode_grid(msg.data, classes[ch.schema_id], self._cx)
                if grid.shape != (self._cy, self._cx):
                    raise ValueError(f"{ch.topic} step {msg.sequence}: grid {grid.shape[1]} x {grid.shape[0]}, "
                                     f"the run's is {self._cx} x {self._cy}")
                f = frame.get(msg.sequence)
                if f is None:
                    raise ValueError(f"{ch.topic}: step {msg.sequence} is not one of the {self.layers[0]} steps")
                out[f, slot[by_topic[ch.topic]]] = grid
            self._cache[layer] = out
        return self._cache[layer]

    def __iter__(self):
        return iter(self.layers)

    def __len__(self):
        return len(self.layers)


class Run:
    """A run folder: see the module doc."""

    def __init__(self, folder):
        import yaml  # Debian python3-yaml
        self.folder = folder
        self.csv = {os.path.splitext(os.path.basename(p))[0]: pd.read_csv(p)
                    for p in sorted(glob.glob(os.path.join(folder, "*.csv")))}
        self.config = self._load(os.path.join(folder, "config.yaml"), yaml.safe_load)
        self.summary = self._load(os.path.join(folder, "summary.json"), json.load)
        path = os.path.join(folder, RECORDING)
        self.recording = McapReader(path) if os.path.exists(path) else None
        meta = self.recording.metadata() if self.recording else {}
        self.recording_metadata = meta.get("swarmsearch", {})
        grid = (self.config or {}).get("grid", {})
        cx = int(self.recording_metadata.get("cells_x", grid.get("cells_x", 0)))
        cy = int(self.recording_metadata.get("cells_y", grid.get("cells_y", 0)))
        self.maps = Maps(self.recording, cx, cy)
        self._scene = None

    @staticmethod
    def _load(path, parse):
        if not os.path.exists(path):
            return None
        with open(path, encoding="utf-8") as f:
            return parse(f)

    @property
    def map_steps(self):
        """The step of each frame of run.maps."""
        return self.maps.steps

    @property
    def map_uavs(self):
        """The UAV id of each slot (axis 1) of run.maps."""
        return list(self.maps.uavs)

    def map(self, layer, uav, step):
        """UAV uav's map of the layer at a recorded step, (cells_y, cells_x); KeyError when
        that step or UAV was not recorded."""
        steps = self.map_steps
        f = int(np.searchsorted(steps, step))
        if f >= len(steps) or steps[f] != step:
            raise KeyError(f"step {step} not recorded")
        if uav not in self.maps.uavs:
            raise KeyError(f"UAV {uav} not recorded")
        return self.maps[layer][f, self.maps.uavs.index(uav)]

    def _read_scene(self):
        if self._scene is None:
            uavs, targets, links = [], [], []
            if self.recording and "/uavs" in self.recording.topics():
                for _, msg in self.recording.messages(topics=["/uavs"]):
                    d = json.loads(msg.data)
                    k, t = d["step"], d["t"]
                    for u in d.get("uavs", []):
                        uavs.append({"step": k, "t": t, **{c: u.get(c) for c in
                                                          ("id", "m", "n", "x", "y", "heading", "active", "fov_radius_m")}})
                    for g in d.get("targets", []):
                        targets.append({"step": k, "t": t, **g})
                    kept = {tuple(sorted(p)) for p in d.get("maintained_links", [])}
                    for a, b in d.get("links", []):
                        links.append({"step": k, "a": min(a, b), "b": max(a, b),
                                      "maintained": (min(a, b), max(a, b)) in kept})
            self._scene = (pd.DataFrame(uavs, columns=["step", "t", "id", "m", "n", "x", "y", "heading", "active",
                                                "fov_radius_m"]),
                           pd.DataFrame(targets, columns=["step", "t", "id", "m", "n", "detected", "confirmed"]),
                           pd.DataFrame(links, columns=["step", "a", "b", "maintained"]))
        return self._scene

    @property
    def uavs(self):
        """The /uavs channel's UAVs: one row per recorded step and UAV (step, t, id, m, n,
        x, y in metres, heading 0..7 = east counter-clockwise in 45 degree steps, active,
        fov_radius_m)."""
        return self._read_scene()[0]

    @property
    def targets(self):
        """The /uavs channel's targets: one row per recorded step and target (step, t, id,
        m, n, detected, confirmed)."""
        return self._read_scene()[1]

    @property
    def recorded_links(self):
        """The /uavs channel's links in range: one row per recorded step and link (step,
        a < b, maintained)."""
        return self._read_scene()[2]


def load_run(folder):
    """The run folder as a Run (CSVs as DataFrames, maps as numpy arrays); raises
    FileNotFoundError if it is no folder, McapError if its recording is damaged."""
    if not os.path.isdir(folder):
        raise FileNotFoundError(f"{folder}: no such run folder")
    return Run(folder)


__all__ = ["load_run", "Run", "Maps", "decode_grid", "grid_class", "LAYERS", "McapError"]
