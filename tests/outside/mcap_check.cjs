// Reads an MCAP file with the MCAP project's TypeScript reader (@mcap/core) twice, indexed
// and streamed, both validating every CRC, and decodes every message with Foxglove's OMG IDL
// decoder against the file's own schemas. Prints one JSON object; exits 1 when any reader
// rejects the file or a message does not decode.
// Usage: node mcap_check.cjs FILE
"use strict";
const fs = require("node:fs");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { loadDecompressHandlers } = require("@mcap/support");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");

function plain(value) {
  // BigInt and typed arrays into JSON: numbers as strings, arrays by length and first bytes.
  if (typeof value === "bigint") return value.toString();
  if (ArrayBuffer.isView(value)) return { length: value.length, head: Array.from(value.slice(0, 4)) };
  if (Array.isArray(value)) return value.map(plain);
  if (value && typeof value === "object") {
    const out = {};
    for (const [k, v] of Object.entries(value)) out[k] = plain(v);
    return out;
  }
  return value;
}

async function main() {
  const file = process.argv[2];
  if (!file) throw new Error("usage: node mcap_check.cjs FILE");
  const bytes = fs.readFileSync(file);
  const decompressHandlers = await loadDecompressHandlers();
  const result = { file, errors: [], channels: {}, statistics: null, stream_messages: 0 };

  // Indexed: footer, summary (its CRC), chunk indexes, chunks (their CRCs).
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  const stats = reader.statistics;
  result.statistics = {
    message_count: Number(stats.messageCount),
    channel_count: stats.channelCount,
    schema_count: stats.schemaCount,
    chunk_count: stats.chunkCount,
    metadata_count: stats.metadataCount,
  };
  result.chunk_indexes = reader.chunkIndexes.length;
  const decoders = new Map();
  for (const [id, channel] of reader.channelsById) {
    const schema = reader.schemasById.get(channel.schemaId);
    const entry = {
      id,
      topic: channel.topic,
      message_encoding: channel.messageEncoding,
      schema: schema ? schema.name : null,
      schema_encoding: schema ? schema.encoding : null,
      counted: Number(stats.channelMessageCounts.get(id) ?? 0n),
      read: 0,
      decoded: 0,
      first: null,
    };
    result.channels[channel.topic] = entry;
    if (schema && schema.encoding === "omgidl") {
      const definitions = parseIDL(new TextDecoder().decode(schema.data));
      decoders.set(id, new MessageReader(schema.name, definitions));
    } else {
      result.errors.push(`channel ${channel.topic}: schema encoding is not omgidl`);
    }
  }
  for await (const message of reader.readMessages({ validateCrcs: true })) {
    const channel = reader.channelsById.get(message.channelId);
    const entry = result.channels[channel.topic];
    entry.read += 1;
    const decoder = decoders.get(message.channelId);
    if (!decoder) continue;
    try {
      const decoded = decoder.readMessage(message.data);
      entry.decoded += 1;
      if (entry.first === null) entry.first = plain(decoded);
    } catch (e) {
      if (result.errors.length < 20) result.errors.push(`${channel.topic} #${message.sequence}: ${e.message}`);
    }
  }

  // Streamed: every record from the start, with the chunk CRCs checked.
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(bytes);
  let record;
  while ((record = stream.nextRecord()) !== undefined) {
    if (record.type === "Message") result.stream_messages += 1;
  }
  if (!stream.done()) result.errors.push("the stream reader did not reach the end of the file");

  for (const entry of Object.values(result.channels)) {
    if (entry.read !== entry.counted) {
      result.errors.push(`${entry.topic}: statistics count ${entry.counted}, the indexed reader read ${entry.read}`);
    }
  }
  if (result.stream_messages !== result.statistics.message_count) {
    result.errors.push(`the stream reader read ${result.stream_messages} messages, the statistics say ${result.statistics.message_count}`);
  }
  console.log(JSON.stringify(result));
  process.exit(result.errors.length === 0 ? 0 : 1);
}

main().catch((e) => {
  console.log(JSON.stringify({ errors: [`rejected: ${e.message}`] }));
  process.exit(1);
});
