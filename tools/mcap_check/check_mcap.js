#!/usr/bin/env node
// Reads an MCAP file written by `hexsim export` with the @mcap/core reader (a reader
// independent of hexsim's writer) and checks it against the run directory's logs:
//   - the indexed reader opens it (footer, summary, summary CRC) and the stream reader
//     reads the data section from start to end with chunk CRCs validated;
//   - the Data End CRC equals the CRC-32 of every byte before it;
//   - every chunk index points at its chunk (length, sizes, CRC of the records) and at
//     message indexes of its channels whose entries point at messages of that channel
//     and log time; every summary offset group holds records of its opcode only;
//   - the schemas are JSON Schemas, Foxglove's with their published fields;
//   - the channels are those the run's files call for, each message count equals its
//     file's complete rows (or lines), the periodic channels repeat over the span;
//   - log times never go back, and a CSV channel's log times are its rows' times on
//     sim time (fsw_clock.json applied) in ns; hexgs's mocap.csv (Ground Station clock)
//     at the hexfsw time of the camera fix with the same stamp;
//   - the statistics count what was read.
// With --layout FILE (a Foxglove layout, tools/foxglove_layout.json) it also checks that
// every topic, message path and frame the layout names is in the file.
// Usage: node check_mcap.js RUN_DIR FILE.mcap [--layout FILE]  (NODE_PATH: the
// node_modules of package.json here, installed by tools/setup). Prints the figures; exit 0 when every
// check holds, 1 otherwise (each failure listed), 2 for bad usage.
"use strict";

const fs = require("fs");
const path = require("path");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { crc32 } = require("@foxglove/crc");
const fzstd = require("fzstd");

const problems = [];
function check(condition, message) {
  if (!condition) problems.push(message);
  return condition;
}

// Channels by the run file they come from: topic -> schema name.
const kChannelsByFile = {
  "truth.csv": {
    "/tf/truth": "foxglove.FrameTransform", "/truth/state": "hexsim.TruthState",
    "/truth/imu": "hexsim.TruthImu", "/truth/motors": "hexsim.TruthMotors",
    "/truth/battery": "hexsim.TruthBattery",
  },
  "estimate.csv": {
    "/tf/estimate": "foxglove.FrameTransform", "/estimate/state": "hexsim.EstimateState",
    "/estimate/covariance": "hexsim.EstimateCovariance",
    "/estimate/innovation": "hexsim.EstimateInnovation",
  },
  "control.csv": {
    "/tf/reference": "foxglove.FrameTransform", "/control/reference": "hexsim.ControlReference",
    "/control/command": "hexsim.ControlCommand",
  },
  "camera.csv": { "/camera": "hexsim.Camera" },
  "mocap.csv": { "/tf/mocap": "foxglove.FrameTransform", "/mocap": "hexsim.Mocap" },
  "events.log": { "/log/fsw": "foxglove.Log" },
  "sim_events.log": { "/log/sim": "foxglove.Log" },
};
// Periodic channels: topic -> [schema, the file whose presence calls for it ("" always)].
const kPeriodic = {
  "/tf/room": ["foxglove.FrameTransform", ""],
  "/scene/room": ["foxglove.SceneUpdate", ""],
  "/scene/vehicle": ["foxglove.SceneUpdate", "truth.csv|estimate.csv|mocap.csv"],
  "/reference/path": ["foxglove.PosesInFrame", "control.csv"],
  "/trail": ["foxglove.PosesInFrame", "truth.csv"],
};
// Foxglove's published fields of each well-known schema (docs.foxglove.dev/docs/sdk/schemas).
const kFoxgloveFields = {
  "foxglove.FrameTransform": ["timestamp", "parent_frame_id", "child_frame_id", "translation", "rotation"],
  "foxglove.PosesInFrame": ["timestamp", "frame_id", "poses"],
  "foxglove.SceneUpdate": ["deletions", "entities"],
  "foxglove.Log": ["timestamp", "level", "message", "name", "file", "line"],
};

// A run file's complete data lines (a cut-short last line is not one), header excluded
// for CSV files.
function dataLines(file) {
  const text = fs.readFileSync(file, "latin1");
  const lines = text.split("\n");
  lines.pop();  // after the last newline: empty, or a cut-short line
  const body = file.endsWith(".csv") ? lines.slice(1) : lines;
  return body.filter((l) => l.length > 0);
}

function fswTimeAtSimZero(runDir) {
  const file = path.join(runDir, "fsw_clock.json");
  if (!fs.existsSync(file)) return 0;
  return JSON.parse(fs.readFileSync(file, "utf8")).fsw_time_at_sim_zero_s;
}

// Little-endian record access on the file's bytes.
function u64(bytes, at) { return new DataView(bytes.buffer, bytes.byteOffset + at, 8).getBigUint64(0, true); }
function u32(bytes, at) { return new DataView(bytes.buffer, bytes.byteOffset + at, 4).getUint32(0, true); }
function u16(bytes, at) { return new DataView(bytes.buffer, bytes.byteOffset + at, 2).getUint16(0, true); }

async function main() {
  const args = process.argv.slice(2);
  let layoutPath;
  if (args.length === 4 && args[2] === "--layout") layoutPath = args.splice(2, 2)[1];
  if (args.length !== 2) {
    process.stderr.write("usage: node check_mcap.js RUN_DIR FILE.mcap [--layout FILE]\n");
    process.exit(2);
  }
  const [runDir, mcapPath] = args;
  const bytes = new Uint8Array(fs.readFileSync(mcapPath));
  const decompressHandlers = { zstd: (buffer, size) => fzstd.decompress(buffer, new Uint8Array(Number(size))) };

  // The indexed reader: footer, summary (its CRC checked by the reader), indexes.
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
  };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });

  // The stream reader: every record of the file in order, chunk CRCs validated.
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(bytes);
  const streamCounts = {};
  let record;
  let lastStreamTime = -1n;
  while ((record = stream.nextRecord()) !== undefined) {
    streamCounts[record.type] = (streamCounts[record.type] ?? 0) + 1;
    if (record.type === "Message") {
      check(record.logTime >= lastStreamTime, `message log time goes back at ${record.logTime} ns`);
      lastStreamTime = record.logTime;
    }
  }
  check(stream.done(), "the stream reader did not reach the end of the file");

  // Data End: the CRC of every byte before it.
  const dataEnd = Number(reader.dataEndOffset);
  check(bytes[dataEnd] === 0x0f, `no Data End record at ${dataEnd}`);
  const dataCrc = u32(bytes, dataEnd + 9);
  check(dataCrc !== 0 && dataCrc === crc32(bytes.subarray(0, dataEnd)),
        `data section CRC ${dataCrc} is not the CRC-32 of bytes 0..${dataEnd}`);

  // Summary offsets: each group holds records of its opcode only.
  for (const [opcode, offset] of reader.summaryOffsetsByOpcode) {
    let at = Number(offset.groupStart);
    const end = at + Number(offset.groupLength);
    while (at < end) {
      check(bytes[at] === opcode, `summary offset group 0x${opcode.toString(16)} holds opcode 0x${bytes[at].toString(16)} at ${at}`);
      at += 9 + Number(u64(bytes, at + 1));
    }
    check(at === end, `summary offset group 0x${opcode.toString(16)} does not end on a record`);
  }
  for (const opcode of [0x03, 0x04, 0x08, 0x0b]) {
    check(reader.summaryOffsetsByOpcode.has(opcode), `no summary offset for opcode 0x${opcode.toString(16)}`);
  }

  // Chunk indexes: chunk records, their CRCs and their message indexes.
  let previousEnd = -1n;
  for (const index of reader.chunkIndexes) {
    const at = Number(index.chunkStartOffset);
    if (!check(bytes[at] === 0x06, `chunk index points at opcode 0x${bytes[at].toString(16)} (${at})`)) continue;
    check(BigInt(9) + u64(bytes, at + 1) === index.chunkLength, `chunk at ${at}: length differs from its index`);
    check(index.messageStartTime >= previousEnd, `chunk at ${at} starts before the previous one ends`);
    previousEnd = index.messageEndTime;
    const c = at + 9;
    const uncompressedSize = u64(bytes, c + 16);
    const crc = u32(bytes, c + 24);
    const compressionLength = u32(bytes, c + 28);
    const compression = Buffer.from(bytes.subarray(c + 32, c + 32 + compressionLength)).toString();
    const recordsLength = Number(u64(bytes, c + 32 + compressionLength));
    const stored = bytes.subarray(c + 40 + compressionLength, c + 40 + compressionLength + recordsLength);
    check(compression === "zstd", `chunk at ${at}: compression '${compression}', expected zstd`);
    check(BigInt(recordsLength) === index.compressedSize && uncompressedSize === index.uncompressedSize,
          `chunk at ${at}: sizes differ from its index`);
    const records = compression === "zstd" ? fzstd.decompress(stored, new Uint8Array(Number(uncompressedSize))) : stored;
    check(records.length === Number(uncompressedSize), `chunk at ${at}: ${records.length} bytes, expected ${uncompressedSize}`);
    check(crc !== 0 && crc32(records) === crc, `chunk at ${at}: CRC of its records differs`);
    let indexBytes = 0n;
    for (const [channelId, offset] of index.messageIndexOffsets) {
      const m = Number(offset);
      if (!check(bytes[m] === 0x07 && u16(bytes, m + 9) === channelId,
                 `chunk at ${at}: message index of channel ${channelId} not at ${m}`)) continue;
      indexBytes += 9n + u64(bytes, m + 1);
      const entries = u32(bytes, m + 11);
      let lastTime = -1n;
      for (let e = m + 15; e < m + 15 + entries; e += 16) {
        const logTime = u64(bytes, e);
        const o = Number(u64(bytes, e + 8));
        check(logTime >= lastTime, `message index of channel ${channelId} not in time order`);
        lastTime = logTime;
        check(records[o] === 0x05 && u16(records, o + 9) === channelId && u64(records, o + 15) === logTime,
              `chunk at ${at}: index entry of channel ${channelId} at ${o} is not its message`);
      }
    }
    check(indexBytes === index.messageIndexLength, `chunk at ${at}: message index length differs`);
  }

  // Schemas: JSON Schemas; Foxglove's carry their published fields.
  const schemaNames = new Map();
  for (const [id, schema] of reader.schemasById) {
    check(schema.encoding === "jsonschema", `schema ${schema.name}: encoding ${schema.encoding}`);
    let parsed = {};
    try {
      parsed = JSON.parse(Buffer.from(schema.data).toString("utf8"));
    } catch (e) {
      check(false, `schema ${schema.name}: not JSON (${e.message})`);
    }
    check(parsed.title === schema.name && parsed.type === "object", `schema ${schema.name}: title or type`);
    for (const field of kFoxgloveFields[schema.name] ?? []) {
      check(parsed.properties && field in parsed.properties, `schema ${schema.name}: no field ${field}`);
    }
    schemaNames.set(id, { name: schema.name, properties: Object.keys(parsed.properties ?? {}) });
  }

  // Channels: those the run's files call for, with their schemas.
  // A simulated run's mocap.csv (the Ground Station stage's input, beside truth.csv) is
  // not exported; hexgs's, in a real flight's directory, is.
  const present = (file) =>
    fs.existsSync(path.join(runDir, file)) &&
    !(file === "mocap.csv" && fs.existsSync(path.join(runDir, "truth.csv")));
  const expected = {};
  for (const [file, topics] of Object.entries(kChannelsByFile)) {
    if (!present(file)) continue;
    for (const [topic, schema] of Object.entries(topics)) expected[topic] = { schema, file };
  }
  for (const [topic, [schema, needs]] of Object.entries(kPeriodic)) {
    if (needs === "" || needs.split("|").some(present)) expected[topic] = { schema, periodic: true };
  }
  const channelByTopic = new Map();
  for (const channel of reader.channelsById.values()) {
    channelByTopic.set(channel.topic, channel);
    const want = expected[channel.topic];
    if (!check(want !== undefined, `unexpected channel ${channel.topic}`)) continue;
    check(channel.messageEncoding === "json", `${channel.topic}: message encoding ${channel.messageEncoding}`);
    check(schemaNames.get(channel.schemaId)?.name === want.schema,
          `${channel.topic}: schema ${schemaNames.get(channel.schemaId)?.name}, expected ${want.schema}`);
    if (want.file) check(channel.metadata.get("source") === want.file, `${channel.topic}: metadata source`);
  }
  for (const topic of Object.keys(expected)) check(channelByTopic.has(topic), `no channel ${topic}`);

  // Every message through the indexes: counts, order, payloads.
  const times = new Map();
  const frames = new Set();
  const mocapTimes = new Map();  // seq -> log time
  let lastTime = -1n;
  let messages = 0;
  for await (const message of reader.readMessages({ validateCrcs: true })) {
    ++messages;
    const channel = reader.channelsById.get(message.channelId);
    check(message.logTime >= lastTime, `${channel.topic}: log time goes back at ${message.logTime}`);
    lastTime = message.logTime;
    if (!times.has(channel.topic)) times.set(channel.topic, []);
    times.get(channel.topic).push(message.logTime);
    const payload = JSON.parse(Buffer.from(message.data).toString("utf8"));
    const schema = schemaNames.get(channel.schemaId);
    for (const key of Object.keys(payload)) {
      check(schema.properties.includes(key), `${channel.topic}: field ${key} not in its schema`);
    }
    if (channel.topic === "/mocap") mocapTimes.set(payload.seq, message.logTime);
    if (schema.name === "foxglove.FrameTransform") {
      frames.add(payload.parent_frame_id);
      frames.add(payload.child_frame_id);
    }
    if (payload.timestamp) {
      const t = BigInt(payload.timestamp.sec) * 1000000000n + BigInt(payload.timestamp.nsec);
      check(t === message.logTime, `${channel.topic}: timestamp ${t} differs from log time ${message.logTime}`);
    }
  }
  check(messages === (streamCounts.Message ?? 0), `indexed read gave ${messages} messages, stream read ${streamCounts.Message}`);

  // Counts against the logs, and CSV times on sim time.
  const fswOffset = fswTimeAtSimZero(runDir);
  const stats = reader.statistics;
  const rows = [];
  for (const [topic, want] of Object.entries(expected)) {
    const got = times.get(topic) ?? [];
    let count;
    if (want.periodic) {
      const period = Number(channelByTopic.get(topic)?.metadata.get("period_s"));
      const step = BigInt(Math.round(period * 1e9));
      count = Number((stats.messageEndTime - stats.messageStartTime) / step) + 1;
    } else if (want.file === "mocap.csv") {
      count = dataLines(path.join(runDir, want.file)).length;
    } else {
      const lines = dataLines(path.join(runDir, want.file));
      count = lines.length;
      const offset = want.file === "truth.csv" || want.file === "sim_events.log" ? 0 : fswOffset;
      const t = lines.map((l) => Math.max(0, Math.round((Number(l.split(want.file.endsWith(".csv") ? "," : " ")[0]) - offset) * 1e9)));
      t.sort((a, b) => a - b);
      for (let i = 0; i < Math.min(t.length, got.length); ++i) {
        if (!check(Math.abs(Number(got[i]) - t[i]) <= 1, `${topic}: message ${i} at ${got[i]} ns, its row at ${t[i]} ns`)) break;
      }
    }
    check(got.length === count, `${topic}: ${got.length} messages, expected ${count}${want.file ? " (" + want.file + ")" : ""}`);
    const statsCount = stats.channelMessageCounts.get(channelByTopic.get(topic)?.id);
    check(statsCount === BigInt(got.length), `${topic}: statistics count ${statsCount}, read ${got.length}`);
    rows.push(`  ${topic.padEnd(22)} ${String(got.length).padStart(8)}  ${want.file ?? "period " + channelByTopic.get(topic)?.metadata.get("period_s") + " s"}`);
  }
  // mocap.csv's poses at the hexfsw time of the camera fix they became.
  if (present("mocap.csv") && present("camera.csv")) {
    const camera = dataLines(path.join(runDir, "camera.csv")).map((l) => l.split(","));
    let compared = 0;
    for (const cells of camera) {
      if (cells[9] === "no_clock" || !mocapTimes.has(Number(cells[1]))) continue;
      const want = Math.max(0, Math.round((Number(cells[3]) - fswOffset) * 1e9));
      ++compared;
      if (!check(Math.abs(Number(mocapTimes.get(Number(cells[1]))) - want) <= 1000,
                 `/mocap: seq ${cells[1]} at ${mocapTimes.get(Number(cells[1]))} ns, its camera fix at ${want} ns`)) break;
    }
    check(compared > 0, "/mocap: no pose matched a camera fix with a clock");
  }
  check(stats.messageCount === BigInt(messages), `statistics message count ${stats.messageCount}, read ${messages}`);
  check(stats.chunkCount === reader.chunkIndexes.length, "statistics chunk count differs from the chunk indexes");
  check(stats.channelCount === reader.channelsById.size, "statistics channel count differs");

  // The layout's topics, message paths ("/topic.field") and frames.
  if (layoutPath) {
    const layout = JSON.parse(fs.readFileSync(layoutPath, "utf8"));
    let named = 0;
    for (const [panel, config] of Object.entries(layout.configById)) {
      const topics = Object.keys(config.topics ?? {});
      if (config.topicToRender) topics.push(config.topicToRender);
      for (const topic of topics) {
        ++named;
        check(channelByTopic.has(topic), `layout ${panel}: no channel ${topic}`);
      }
      for (const { value } of config.paths ?? []) {
        ++named;
        const dot = value.indexOf(".");
        const channel = channelByTopic.get(value.slice(0, dot));
        const fields = channel ? schemaNames.get(channel.schemaId).properties : [];
        check(fields.includes(value.slice(dot + 1)), `layout ${panel}: no message path ${value}`);
      }
      const frameNames = Object.keys(config.transforms ?? {}).map((k) => k.replace(/^frame:/, ""));
      if (config.followTf) frameNames.push(config.followTf);
      for (const frame of frameNames) {
        ++named;
        check(frames.has(frame), `layout ${panel}: no frame ${frame}`);
      }
    }
    process.stdout.write(`layout ${layoutPath}: ${named} topics, paths and frames, all in the file\n`);
  }

  process.stdout.write(`${mcapPath}: ${reader.channelsById.size} channels, ${messages} messages, ` +
                       `${reader.chunkIndexes.length} chunks, ${reader.schemasById.size} schemas, ` +
                       `${bytes.length} bytes\n${rows.join("\n")}\n`);
  if (problems.length > 0) {
    process.stdout.write(`FAILED (${problems.length} problems):\n  ${problems.slice(0, 50).join("\n  ")}\n`);
    process.exit(1);
  }
  process.stdout.write("mcap check: OK\n");
}

main().catch((e) => {
  process.stdout.write(`FAILED: ${e.stack ?? e}\n`);
  process.exit(1);
});
