// The independent reader check of a recording (docs/RECORDING.md): reads recording.mcap
// with the official @mcap/core (npm, installed into build/npm by `swarm test`), both
// through its indexed reader (summary, chunk indexes) and its stream reader (every
// record, every CRC), and checks it against what the run says it recorded. The map
// channels are protobuf foxglove.Grid: decoded with protobufjs (npm) from the
// FileDescriptorSet the file carries as their schema, and that schema's layout is checked
// against Foxglove's own definition of Grid (@foxglove/schemas).
//
// usage: node check_mcap.mjs RECORDING.mcap [--expect EXPECT.json] [--dump MAPS.bin --step K]
//   EXPECT.json: {"team_size":N,"steps":[k...] (the recorded steps),"layers":[...],
//                 "cells_x":X,"cells_y":Y}
//   MAPS.bin: float32 LE, per UAV 1..N, per layer in `layers` order, X*Y values each:
//             the maps of step K from the engine (swarm-sim --dump-maps).
// Prints one JSON object (channels, schemas, counts, checks); exit 0 when every check
// holds, 1 with "error" naming the first that does not.
import { createRequire } from "node:module";
import { readFileSync } from "node:fs";
import { open } from "node:fs/promises";
import path from "node:path";
import { fileURLToPath } from "node:url";

const npmDir = process.env.SWARM_NPM_DIR;
if (!npmDir) throw new Error("SWARM_NPM_DIR (the build/npm folder) is not set");
const require = createRequire(path.join(path.resolve(npmDir), "package.json"));
const { McapIndexedReader, McapStreamReader } = await import(require.resolve("@mcap/core"));
const { loadDecompressHandlers } = await import(require.resolve("@mcap/support"));
const protobuf = require("protobufjs");
const descriptor = require("protobufjs/ext/descriptor");
const foxglove = require("@foxglove/schemas/internal");

// Foxglove's definition of a message type next to the one the file's descriptor set gives:
// the same fields (name, number, type, repeated) in Grid and every message type it uses.
const { foxgloveRoot } = require(path.join(path.dirname(fileURLToPath(import.meta.url)), "foxglove_grid.cjs"));

function layoutDiff(ours, theirs, name, seen = new Set()) {
  if (seen.has(name)) return null;
  seen.add(name);
  const a = ours.lookupType(name), b = theirs.lookupType(name);
  const f = (t) => t.fieldsArray.map((x) => `${x.name}=${x.id}:${x.resolvedType ? x.resolvedType.fullName : x.type}${x.repeated ? "[]" : ""}`).join(" ");
  if (f(a) !== f(b)) return `${name}: file {${f(a)}}, Foxglove {${f(b)}}`;
  for (const x of a.fieldsArray)
    if (x.resolvedType instanceof protobuf.Type) {
      const d = layoutDiff(ours, theirs, x.resolvedType.fullName.slice(1), seen);
      if (d) return d;
    }
  return null;
}

const args = process.argv.slice(2);
const file = args[0];
const opt = (name) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : undefined;
};
const out = { file, checks: [] };
const fail = (what) => {
  out.error = what;
  console.log(JSON.stringify(out, null, 1));
  process.exit(1);
};
const check = (ok, what) => {
  if (!ok) fail(what);
  out.checks.push(what);
};

try {
  const decompressHandlers = await loadDecompressHandlers();
  // 1. The stream reader: every record in file order, chunk CRCs validated.
  const bytes = readFileSync(file);
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength));
  let streamed = 0, sawFooter = false, dataEndCrc;
  for (let rec; (rec = stream.nextRecord()); ) {
    if (rec.type === "Message") ++streamed;
    if (rec.type === "DataEnd") dataEndCrc = rec.dataSectionCrc;
    if (rec.type === "Footer") sawFooter = true;
  }
  check(stream.done(), "stream reader reached the end of the file");
  check(sawFooter, "stream reader saw the footer");
  // The data section CRC (the stream reader does not check it): magic .. before DataEnd.
  const { crc32 } = await import(require.resolve("@foxglove/crc"));
  check(dataEndCrc !== undefined && dataEndCrc !== 0, "data end carries a data section CRC");

  // 2. The indexed reader: summary, statistics, chunk indexes.
  const handle = await open(file, "r");
  const readable = {
    size: async () => BigInt((await handle.stat()).size),
    read: async (offset, size) => {
      const buf = new Uint8Array(Number(size));
      await handle.read(buf, 0, Number(size), Number(offset));
      return buf;
    },
  };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  // The data end record sits right before the summary: recompute its CRC.
  const dataEndAt = Number(reader.footer.summaryStart) - (1 + 8 + 4);
  check(crc32(new Uint8Array(bytes.buffer, bytes.byteOffset, dataEndAt)) === dataEndCrc, "data section CRC matches");
  out.profile = reader.header.profile;
  out.library = reader.header.library;
  out.schemas = [...reader.schemasById.values()].map((s) => ({ id: s.id, name: s.name, encoding: s.encoding }));
  const gridSchema = [...reader.schemasById.values()].find((s) => s.name === "foxglove.Grid");
  let Grid;
  if (gridSchema) {
    check(gridSchema.encoding === "protobuf", "foxglove.Grid schema encoding is protobuf");
    const ours = protobuf.Root.fromDescriptor(descriptor.FileDescriptorSet.decode(gridSchema.data), { keepCase: true });
    ours.resolveAll();
    Grid = ours.lookupType("foxglove.Grid");
    const diff = layoutDiff(ours, foxgloveRoot(protobuf, foxglove), "foxglove.Grid");
    check(diff === null, diff ?? "foxglove.Grid and every type it uses have Foxglove's fields (name, number, type)");
  }
  out.channels = [...reader.channelsById.values()].map((c) => ({
    id: c.id, topic: c.topic, schema: reader.schemasById.get(c.schemaId)?.name, encoding: c.messageEncoding,
  }));
  out.chunks = reader.chunkIndexes.length;
  out.chunk_spans = reader.chunkIndexes.map((c) => [Number(c.chunkStartOffset), Number(c.chunkLength)]);
  out.compression = [...new Set(reader.chunkIndexes.map((c) => c.compression))];
  const counts = {};
  const byTopicStep = new Map();
  let total = 0;
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    const topic = reader.channelsById.get(m.channelId).topic;
    counts[topic] = (counts[topic] ?? 0) + 1;
    ++total;
    byTopicStep.set(`${topic}@${m.sequence}`, m);
  }
  out.messages = total;
  out.counts = counts;
  check(total === streamed, "indexed and stream readers see the same number of messages");
  check(reader.statistics && Number(reader.statistics.messageCount) === total, "statistics count every message");
  const meta = [];
  for await (const m of reader.readMetadata({ name: "swarmsearch" })) meta.push(Object.fromEntries(m.metadata));
  check(meta.length === 1, "one swarmsearch metadata record");
  out.metadata = meta[0];
  await handle.close();

  const expectFile = opt("--expect");
  if (expectFile) {
    const e = JSON.parse(readFileSync(expectFile, "utf8"));
    check(out.profile === "" && out.library.startsWith("swarmsearch "), "header profile '' and library 'swarmsearch <version>'");
    check(out.compression.length === 1 && out.compression[0] === "zstd", "chunks are zstd");
    const schemaOf = Object.fromEntries(out.channels.map((c) => [c.topic, c.schema]));
    const want = { "/scene": "foxglove.SceneUpdate", "/uavs": "swarmsearch.Uavs", "/metrics": "swarmsearch.Metrics", "/links": "swarmsearch.LinkStats" };
    for (let i = 1; i <= e.team_size; ++i) for (const l of e.layers) want[`/uav${i}/${l}`] = "foxglove.Grid";
    check(Object.keys(schemaOf).length === Object.keys(want).length, `exactly ${Object.keys(want).length} channels`);
    for (const [t, s] of Object.entries(want)) check(schemaOf[t] === s, `channel ${t} has schema ${s}`);
    check(out.schemas.every((s) => s.encoding === (s.name === "foxglove.Grid" ? "protobuf" : "jsonschema")), "foxglove.Grid protobuf, the other schemas jsonschema");
    check(out.channels.every((c) => c.encoding === (c.schema === "foxglove.Grid" ? "protobuf" : "json")), "map channels protobuf, the others json");
    const steps = e.steps.length;
    for (const t of ["/scene", "/uavs", "/metrics", "/links"]) check(counts[t] === steps, `${t}: one message per recorded step (${steps})`);
    for (const l of e.layers) {
      let n = 0;
      for (let i = 1; i <= e.team_size; ++i) n += counts[`/uav${i}/${l}`] ?? 0;
      check(n === steps * e.team_size, `${l}: recorded steps x UAVs = ${steps * e.team_size} messages`);
    }
    check(meta[0].cells_x === String(e.cells_x) && meta[0].cells_y === String(e.cells_y) && meta[0].team_size === String(e.team_size), "metadata grid and team");
    const dump = opt("--dump");
    if (dump) {
      const k = Number(opt("--step"));
      const raw = readFileSync(dump);
      const cells = e.cells_x * e.cells_y;
      check(raw.length === 4 * cells * e.team_size * e.layers.length, "the dump holds every layer of every UAV");
      const dumped = new Float32Array(raw.buffer.slice(raw.byteOffset, raw.byteOffset + raw.length));
      let block = 0;
      for (let i = 1; i <= e.team_size; ++i)
        for (const l of e.layers) {
          const m = byTopicStep.get(`/uav${i}/${l}@${k}`);
          check(m !== undefined, `/uav${i}/${l} has step ${k}`);
          const g = Grid.toObject(Grid.decode(m.data), { defaults: true });
          check(g.column_count === e.cells_x && g.row_stride === 4 * e.cells_x && g.cell_stride === 4 && g.fields.length === 1 &&
                g.fields[0].type === 7 && g.fields[0].offset === 0 && g.frame_id === "map", `/uav${i}/${l} grid layout`);
          const ns = BigInt(m.logTime);
          check(BigInt(g.timestamp.seconds.toString()) * 1000000000n + BigInt(g.timestamp.nanos) === ns, `/uav${i}/${l} grid timestamp = log time`);
          const b = Buffer.from(g.data);
          const v = new Float32Array(b.buffer.slice(b.byteOffset, b.byteOffset + b.length));
          check(v.length === cells, `/uav${i}/${l} has ${cells} cells`);
          for (let c = 0; c < cells; ++c)
            if (v[c] !== dumped[block * cells + c]) fail(`/uav${i}/${l} step ${k} cell index ${c}: recorded ${v[c]}, engine ${dumped[block * cells + c]}`);
          out.checks.push(`/uav${i}/${l} step ${k} equals the engine's map`);
          ++block;
        }
    }
  }
} catch (err) {
  fail(`reader error: ${err?.message ?? err}`);
}
console.log(JSON.stringify(out, null, 1));
