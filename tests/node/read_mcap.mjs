// Reads an MCAP file with Foxglove's libraries only (@mcap/core, every CRC
// checked; @foxglove/rosmsg2-serialization decodes each CDR message by its
// ros2msg schema) and prints, as JSON, what a reader independent of munes
// finds: profile, library, per topic its schema, encoding and message count,
// and how many messages decoded.
//   node read_mcap.mjs FILE.mcap
import { open } from "node:fs/promises";
import { McapIndexedReader } from "@mcap/core";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";
import * as zstd from "@foxglove/wasm-zstd";
import lz4 from "@foxglove/wasm-lz4";

async function main() {
  await zstd.isLoaded;
  await lz4.isLoaded;
  const file = await open(process.argv[2], "r");
  const size = BigInt((await file.stat()).size);
  const readable = {
    size: async () => size,
    read: async (offset, length) => {
      const buffer = new Uint8Array(Number(length));
      await file.read(buffer, 0, Number(length), Number(offset));
      return buffer;
    },
  };
  const reader = await McapIndexedReader.Initialize({
    readable,
    decompressHandlers: {
      zstd: (data, size) => zstd.decompress(data, Number(size)),
      lz4: (data, size) => lz4(data, Number(size)),
    },
  });
  const topics = {};
  const decoders = new Map();
  let decoded = 0;
  for (const [id, channel] of reader.channelsById) {
    const schema = reader.schemasById.get(channel.schemaId);
    topics[channel.topic] = {
      schema: schema?.name ?? "",
      schema_encoding: schema?.encoding ?? "",
      message_encoding: channel.messageEncoding,
      messages: 0,
    };
    if (schema?.encoding === "ros2msg" && channel.messageEncoding === "cdr") {
      // A service's schema (request --- response) is not a message
      // definition: its messages are counted, not decoded.
      const text = new TextDecoder().decode(schema.data);
      if (!/^---$/m.test(text)) decoders.set(id, new MessageReader(parse(text, { ros2: true })));
    }
  }
  for await (const m of reader.readMessages()) {
    const channel = reader.channelsById.get(m.channelId);
    topics[channel.topic].messages += 1;
    const decoder = decoders.get(m.channelId);
    if (decoder) {
      decoder.readMessage(m.data);
      decoded += 1;
    }
  }
  console.log(
    JSON.stringify({
      profile: reader.header.profile,
      library: reader.header.library,
      chunks: reader.chunkIndexes.length,
      statistics_messages: Number(reader.statistics?.messageCount ?? -1n),
      decoded,
      topics,
    }),
  );
  await file.close();
}

main().catch((e) => {
  console.error(`read_mcap: ${e.stack ?? e}`);
  process.exit(1);
});
