#!/usr/bin/env node
// The independent side of the MCAP tests of launch/tools/mcapread.py and swarmrun.py:
// the official MCAP library (@mcap/core, zstd from @mcap/support's @foxglove/wasm-zstd),
// installed into build/npm (docs/RECORDING.md). Two commands:
//
//   mcap_node.js NPM_DIR write OUT.mcap JSON_OPTIONS
//       writes a fixture with the layout of recording.mcap (the contract of issue 11):
//       /uav<i>/{probability,uncertainty,pheromone,revisit} as protobuf foxglove.Grid
//       (schema: a FileDescriptorSet that protobufjs builds from Foxglove's own definitions,
//       @foxglove/schemas; all foxglove types in one file, not the project's layout), /uavs,
//       /metrics, /links, /scene (JSON), the "swarmsearch" metadata record. Options (JSON):
//       cells_x, cells_y, cell_size, dt, uavs, steps, every, compression ("zstd" | ""),
//       chunk_size (bytes), writer (extra McapWriter options, e.g. {"useChunks": false}). Map value of layer L (0..3 in the order above), UAV u, step k,
//       storage index i: (L*16 + u)*256 + k%256 + i/1024 (exact in float32 for i < 1024;
//       test_pytools.py computes the same).
//   mcap_node.js NPM_DIR dump FILE.mcap [TOPIC...]
//       reads FILE with McapIndexedReader and prints JSON: header, metadata, channels with
//       their schema and message count, and the messages of the given topics
//       ([sequence, log_time, base64 data, and for a protobuf foxglove.Grid its float32
//       values decoded by protobufjs from the file's own schema]) in the order the library
//       yields them.
"use strict";
const path = require("path");
const fs = require("fs");
const npmRequire = require("module").createRequire(path.join(path.resolve(process.argv[2]), "node_modules", "x.js"));
const { McapWriter, McapIndexedReader } = npmRequire("@mcap/core");
const protobuf = npmRequire("protobufjs");
const descriptor = npmRequire("protobufjs/ext/descriptor");
const LAYERS = ["probability", "uncertainty", "pheromone", "revisit"];

class MemoryWritable {
  constructor() { this.parts = []; this.size = 0n; }
  position() { return this.size; }
  async write(buf) { this.parts.push(Buffer.from(buf)); this.size += BigInt(buf.byteLength); }
  bytes() { return Buffer.concat(this.parts); }
}

function mapValue(layer, uav, step, index) {
  return (layer * 16 + uav) * 256 + (step % 256) + index / 1024;
}

// foxglove.Grid and the FileDescriptorSet of its schema, from @foxglove/schemas.
function foxgloveGrid() {
  const { foxgloveRoot } = require(path.join(__dirname, "..", "record", "foxglove_grid.cjs"));
  const root = foxgloveRoot(protobuf, npmRequire("@foxglove/schemas/internal"));
  const set = root.toDescriptor("proto3");  // one file per package
  for (const f of set.file) {
    if (f.package === "google.protobuf") f.name = "google/protobuf/timestamp.proto";
    else { f.name = "foxglove/Grid.proto"; f.dependency = ["google/protobuf/timestamp.proto"]; }
  }
  set.file.sort((a, b) => (a.package === "google.protobuf" ? -1 : 1) - (b.package === "google.protobuf" ? -1 : 1));
  return { Grid: root.lookupType("foxglove.Grid"), schema: descriptor.FileDescriptorSet.encode(set).finish() };
}

function grid(o, layer, uav, k, t) {
  const n = o.cells_x * o.cells_y;
  const f = new Float32Array(n);
  for (let i = 0; i < n; i++) f[i] = mapValue(layer, uav, k, i);
  const bytes = Buffer.from(f.buffer);  // little-endian on every platform node runs on here
  return {
    timestamp: { sec: Math.floor(t), nsec: Math.round((t - Math.floor(t)) * 1e9) },
    frame_id: "map",
    pose: { position: { x: -o.cells_x * o.cell_size / 2, y: -o.cells_y * o.cell_size / 2, z: 0 },
            orientation: { x: 0, y: 0, z: 0, w: 1 } },
    column_count: o.cells_x,
    cell_size: { x: o.cell_size, y: o.cell_size },
    row_stride: 4 * o.cells_x,
    cell_stride: 4,
    fields: [{ name: "value", offset: 0, type: 7 }],
    data: bytes,
  };
}

function uavsMessage(o, k, t) {
  const uavs = [];
  for (let u = 1; u <= o.uavs; u++) {
    const m = 1 + ((k + u) % o.cells_x), n = 1 + (u % o.cells_y);
    uavs.push({ id: u, m, n, heading: u % 8, fov_radius_m: o.cell_size,
                x: -o.cells_x * o.cell_size / 2 + (m - 0.5) * o.cell_size,
                y: -o.cells_y * o.cell_size / 2 + (n - 0.5) * o.cell_size,
                active: true, planned: [[m, n, 0]] });
  }
  const links = [];
  for (let a = 1; a < o.uavs; a++) links.push([a, a + 1]);
  return { step: k, t, uavs, targets: [{ id: 1, m: 1, n: 1, detected: k > 0, confirmed: false }],
           links, maintained_links: k % 2 === 0 ? links : [] };
}

async function write(out, o) {
  const zstd = npmRequire("@foxglove/wasm-zstd");
  await zstd.isLoaded;
  const w = new MemoryWritable();
  const writer = new McapWriter({
    ...(o.writer || {}),  // McapWriter options as given: useChunks, useChunkIndex, useStatistics, ...
    writable: w, chunkSize: o.chunk_size || 64 * 1024,
    compressChunk: o.compression === "zstd"
      ? (data) => ({ compression: "zstd", compressedData: zstd.compress(data, 3) })
      : undefined,
  });
  await writer.start({ profile: "", library: "swarmsearch fixture (@mcap/core)" });
  const enc = (x) => new TextEncoder().encode(typeof x === "string" ? x : JSON.stringify(x));
  const schema = async (name) => writer.registerSchema({ name, encoding: "jsonschema", data: enc({ type: "object", title: name }) });
  const { Grid, schema: gridDescriptors } = foxgloveGrid();
  const gridSchema = await writer.registerSchema({ name: "foxglove.Grid", encoding: "protobuf", data: gridDescriptors });
  const channels = {};
  for (let u = 1; u <= o.uavs; u++)
    for (const l of LAYERS)
      channels[`/uav${u}/${l}`] = await writer.registerChannel(
        { schemaId: gridSchema, topic: `/uav${u}/${l}`, messageEncoding: "protobuf", metadata: new Map() });
  for (const [topic, name] of [["/scene", "foxglove.SceneUpdate"], ["/uavs", "swarmsearch.Uavs"],
                               ["/metrics", "swarmsearch.Metrics"], ["/links", "swarmsearch.LinkStats"]])
    channels[topic] = await writer.registerChannel(
      { schemaId: await schema(name), topic, messageEncoding: "json", metadata: new Map() });
  await writer.addMetadata({ name: "swarmsearch", metadata: new Map(Object.entries({
    mission_hash: "fixture", cells_x: String(o.cells_x), cells_y: String(o.cells_y),
    cell_size_m: String(o.cell_size), dt_s: String(o.dt), team_size: String(o.uavs),
    every_steps: String(o.every), version: "fixture" })) });
  for (let k = 0; k < o.steps; k += o.every) {
    const t = k * o.dt;
    const ns = BigInt(Math.round(t * 1e9));
    const add = (topic, obj) => writer.addMessage(
      { channelId: channels[topic], sequence: k, logTime: ns, publishTime: ns, data: obj instanceof Uint8Array ? obj : enc(obj) });
    for (let u = 1; u <= o.uavs; u++)
      for (let l = 0; l < LAYERS.length; l++)
        await add(`/uav${u}/${LAYERS[l]}`, Grid.encode(Grid.fromObject(grid(o, l, u, k, t))).finish());
    await add("/scene", { deletions: [], entities: [] });
    await add("/uavs", uavsMessage(o, k, t));
    await add("/metrics", { step: k, t_s: t, avg_uncertainty: 1 / (k + 1) });
    await add("/links", { step: k, links: [] });
  }
  await writer.end();
  fs.writeFileSync(out, w.bytes());
}

async function dump(file, topics) {
  const fd = fs.openSync(file, "r");
  const size = BigInt(fs.fstatSync(fd).size);
  const readable = {
    size: async () => size,
    read: async (offset, length) => {
      const b = Buffer.alloc(Number(length));
      fs.readSync(fd, b, 0, Number(length), Number(offset));
      return b;
    },
  };
  const { loadDecompressHandlers } = npmRequire("@mcap/support");
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers: await loadDecompressHandlers() });
  const counts = reader.statistics ? reader.statistics.channelMessageCounts : new Map();
  const out = { header: reader.header, metadata: {}, channels: [], messages: {} };
  for await (const m of reader.readMetadata()) out.metadata[m.name] = Object.fromEntries(m.metadata);
  for (const [id, ch] of reader.channelsById) {
    const s = reader.schemasById.get(ch.schemaId);
    out.channels.push({ id, topic: ch.topic, schema: s ? s.name : "", schema_encoding: s ? s.encoding : "",
                        message_encoding: ch.messageEncoding, messages: Number(counts.get(id) || 0n) });
  }
  for (const t of topics) out.messages[t] = [];
  if (topics.length) {
    const idToTopic = new Map([...reader.channelsById].map(([id, ch]) => [id, ch.topic]));
    const grids = new Map();  // schema id -> foxglove.Grid type of the file's descriptor set
    for await (const m of reader.readMessages({ topics })) {
      const ch = reader.channelsById.get(m.channelId), s = reader.schemasById.get(ch.schemaId);
      const row = [m.sequence, Number(m.logTime), Buffer.from(m.data).toString("base64")];
      if (s && s.name === "foxglove.Grid" && s.encoding === "protobuf" && ch.messageEncoding === "protobuf") {
        if (!grids.has(s.id))
          grids.set(s.id, protobuf.Root.fromDescriptor(descriptor.FileDescriptorSet.decode(s.data), { keepCase: true }).lookupType("foxglove.Grid"));
        const g = grids.get(s.id).decode(m.data);
        const f = new Float32Array(g.data.buffer.slice(g.data.byteOffset, g.data.byteOffset + g.data.byteLength));
        row.push(Array.from(f));
      }
      out.messages[idToTopic.get(m.channelId)].push(row);
    }
  }
  process.stdout.write(JSON.stringify(out));
}

(async () => {
  const cmd = process.argv[3];
  if (cmd === "write") await write(process.argv[4], JSON.parse(process.argv[5]));
  else if (cmd === "dump") await dump(process.argv[4], process.argv.slice(5));
  else { process.stderr.write("usage: mcap_node.js NPM_DIR write OUT.mcap JSON | dump FILE [TOPIC...]\n"); process.exit(2); }
})().catch((e) => { process.stderr.write(`mcap_node.js: ${e && e.stack || e}\n`); process.exit(1); });
