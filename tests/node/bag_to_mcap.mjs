// Writes the scans and pressure of a ROS1 bag as an MCAP file of ROS 2
// messages, with Foxglove's libraries only (@foxglove/rosbag reads the bag,
// @foxglove/rosmsg2-serialization writes CDR, @mcap/core the file): an
// implementation independent of munes, for its tests.
//   node bag_to_mcap.mjs IN.bag OUT.mcap none|zstd|lz4
import { open } from "node:fs/promises";
import { Bag } from "@foxglove/rosbag";
import rosbagNode from "@foxglove/rosbag/node.js";
const { FileReader } = rosbagNode;
import { parse } from "@foxglove/rosmsg";
import { MessageWriter } from "@foxglove/rosmsg2-serialization";
import { McapWriter } from "@mcap/core";
import * as zstd from "@foxglove/wasm-zstd";
import lz4js from "lz4js";

const [input, output, compression] = process.argv.slice(2);

const HEADER = "std_msgs/Header header\n";
const DEPS = `
================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
`;
const TYPES = {
  "sensor_msgs/PointCloud2": {
    name: "sensor_msgs/msg/PointCloud2",
    text: HEADER + `uint32 height
uint32 width
PointField[] fields
bool is_bigendian
uint32 point_step
uint32 row_step
uint8[] data
bool is_dense
================================================================================
MSG: sensor_msgs/PointField
string name
uint32 offset
uint8 datatype
uint32 count` + DEPS,
  },
  "sensor_msgs/FluidPressure": {
    name: "sensor_msgs/msg/FluidPressure",
    text: HEADER + "float64 fluid_pressure\nfloat64 variance" + DEPS,
  },
};

const ros2Header = (h) => ({ stamp: { sec: h.stamp.sec, nanosec: h.stamp.nsec }, frame_id: h.frame_id });

async function main() {
  await zstd.isLoaded;
  const bag = new Bag(new FileReader(input));
  await bag.open();
  const file = await open(output, "w");
  let position = 0n;
  const writable = {
    position: () => position,
    write: async (buffer) => {
      await file.write(buffer);
      position += BigInt(buffer.byteLength);
    },
  };
  const compressChunk =
    compression === "zstd"
      ? (data) => ({ compression: "zstd", compressedData: zstd.compress(data, 3) })
      : compression === "lz4"
        ? (data) => ({ compression: "lz4", compressedData: new Uint8Array(lz4js.compress(data)) })
        : undefined;
  const writer = new McapWriter({ writable, chunkSize: 1 << 20, compressChunk });
  await writer.start({ profile: "ros2", library: "foxglove @mcap/core (munes tests)" });
  const channels = new Map();
  for (const [id, c] of bag.connections) {
    const type = TYPES[c.type];
    if (!type) continue;
    const schemaId = await writer.registerSchema({
      name: type.name,
      encoding: "ros2msg",
      data: new TextEncoder().encode(type.text),
    });
    const channelId = await writer.registerChannel({
      topic: c.topic,
      schemaId,
      messageEncoding: "cdr",
      metadata: new Map(),
    });
    channels.set(id, { channelId, writer: new MessageWriter(parse(type.text, { ros2: true })) });
  }
  const sequence = new Map();
  for await (const m of bag.messageIterator()) {
    const ch = channels.get(m.connectionId);
    if (!ch) continue;
    const value = { ...m.message, header: ros2Header(m.message.header) };
    const time = BigInt(m.timestamp.sec) * 1000000000n + BigInt(m.timestamp.nsec);
    const seq = sequence.get(ch.channelId) ?? 0;
    sequence.set(ch.channelId, seq + 1);
    await writer.addMessage({
      channelId: ch.channelId,
      sequence: seq,
      logTime: time,
      publishTime: time,
      data: ch.writer.writeMessage(value),
    });
  }
  await writer.end();
  await file.close();
}

main().catch((e) => {
  console.error(`bag_to_mcap: ${e.stack ?? e}`);
  process.exit(1);
});
