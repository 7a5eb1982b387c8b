#!/usr/bin/env python3
"""Writes the scans and pressure of a ROS1 bag as a rosbag2 SQLite bag folder,
as rosbag2's sqlite3 storage lays it out, with Python's sqlite3 and Debian's
rosbag only (CDR serialised here): a writer independent of munes, for its
tests.

  bag_to_rosbag2.py IN.bag OUT_DIR [--splits N] [--compression none|file|message]
                    [--metadata none|1|5|9] [--wal]

The split files use the tables of three eras of rosbag2: Foxy's (topics and
messages), Humble's (and schema, metadata) and Jazzy's (and
message_definitions, topics.type_description_hash), with topic ids that
differ between files. --wal leaves the last file's messages in its
write-ahead log, as a recorder killed before it checkpointed does.
"""
import argparse
import os
import shutil
import sqlite3
import struct

import rosbag

TYPES = {"sensor_msgs/PointCloud2": "sensor_msgs/msg/PointCloud2",
         "sensor_msgs/FluidPressure": "sensor_msgs/msg/FluidPressure"}


class Cdr:
    """Little-endian CDR: the encapsulation header, then fields aligned to
    their size counted from after it."""

    def __init__(self):
        self.b = bytearray(b"\x00\x01\x00\x00")

    def _align(self, n):
        while (len(self.b) - 4) % n:
            self.b.append(0)

    def put(self, fmt, value):
        size = struct.calcsize("<" + fmt)
        self._align(size)
        self.b += struct.pack("<" + fmt, value)

    def string(self, s):
        data = s.encode() + b"\x00"
        self.put("I", len(data))
        self.b += data

    def header(self, h):
        self.put("i", h.stamp.secs)
        self.put("I", h.stamp.nsecs)
        self.string(h.frame_id)


def cdr_of(msg, ros1_type):
    w = Cdr()
    w.header(msg.header)
    if ros1_type == "sensor_msgs/FluidPressure":
        w.put("d", msg.fluid_pressure)
        w.put("d", msg.variance)
        return bytes(w.b)
    w.put("I", msg.height)
    w.put("I", msg.width)
    w.put("I", len(msg.fields))
    for f in msg.fields:
        w.string(f.name)
        w.put("I", f.offset)
        w.put("B", f.datatype)
        w.put("I", f.count)
    w.put("B", 1 if msg.is_bigendian else 0)
    w.put("I", msg.point_step)
    w.put("I", msg.row_step)
    w.put("I", len(msg.data))
    w.b += msg.data
    w.put("B", 1 if msg.is_dense else 0)
    return bytes(w.b)


def create_tables(db, era):
    hash_column = ", type_description_hash TEXT NOT NULL" if era == 2 else ""
    db.execute("CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, "
               "serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL"
               + hash_column + ")")
    db.execute("CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, "
               "timestamp INTEGER NOT NULL, data BLOB NOT NULL)")
    db.execute("CREATE INDEX timestamp_idx ON messages (timestamp ASC)")
    if era >= 1:
        db.execute("CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL)")
        db.execute("INSERT INTO schema VALUES (?, ?)", (3 if era == 1 else 4, "humble" if era == 1 else "jazzy"))
        db.execute("CREATE TABLE metadata(id INTEGER PRIMARY KEY, metadata_version INTEGER NOT NULL, "
                   "metadata TEXT NOT NULL)")
    if era == 2:
        db.execute("CREATE TABLE message_definitions(id INTEGER PRIMARY KEY, topic_type TEXT NOT NULL, "
                   "encoding TEXT NOT NULL, encoded_message_definition TEXT NOT NULL, "
                   "type_description_hash TEXT NOT NULL)")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("bag")
    ap.add_argument("out")
    ap.add_argument("--splits", type=int, default=3)
    ap.add_argument("--compression", default="none", choices=["none", "file", "message"])
    ap.add_argument("--metadata", default="5", choices=["none", "1", "5", "9"])
    ap.add_argument("--wal", action="store_true")
    a = ap.parse_args()
    compressor = None
    if a.compression != "none":
        import zstandard
        compressor = zstandard.ZstdCompressor(level=3, write_content_size=True)

    bag = rosbag.Bag(a.bag)
    start, end = bag.get_start_time(), bag.get_end_time()
    os.makedirs(a.out, exist_ok=True)
    name = os.path.basename(os.path.normpath(a.out))
    files, dbs, topic_ids, counts = [], [], [], {}
    types = {t: TYPES[i.msg_type] for t, i in bag.get_type_and_topic_info().topics.items()
             if i.msg_type in TYPES}
    for k in range(a.splits):
        path = os.path.join(a.out, "%s_%d.db3" % (name, k))
        db = sqlite3.connect(path, isolation_level=None)
        if a.wal and k == a.splits - 1:
            db.execute("PRAGMA journal_mode=WAL")
            db.execute("PRAGMA wal_autocheckpoint=0")
        create_tables(db, k % 3)
        ids = {}
        # Topic ids differ from file to file, as they do across a split.
        for n, topic in enumerate(sorted(types, reverse=bool(k % 2))):
            row = (n + 1 + 10 * k, topic, types[topic], "cdr", "")
            if k % 3 == 2:
                row += ("RIHS01_0",)
            db.execute("INSERT INTO topics VALUES (%s)" % ",".join("?" * len(row)), row)
            ids[topic] = n + 1 + 10 * k
        files.append(path)
        dbs.append(db)
        topic_ids.append(ids)
    span = (end - start) / a.splits
    for db in dbs:
        db.execute("BEGIN")
    for topic, msg, t in bag.read_messages(topics=list(types)):
        k = min(a.splits - 1, int((t.to_sec() - start) / span)) if span > 0 else 0
        data = cdr_of(msg, msg._type)
        if a.compression == "message":
            data = compressor.compress(data)
        dbs[k].execute("INSERT INTO messages (topic_id, timestamp, data) VALUES (?, ?, ?)",
                       (topic_ids[k][topic], t.to_nsec(), data))
        counts[topic] = counts.get(topic, 0) + 1
    for db in dbs:
        db.execute("COMMIT")
    if a.wal:
        # A recorder killed: the last file and its log as they are on disk now.
        last = files[-1]
        shutil.copy(last, last + ".killed")
        shutil.copy(last + "-wal", last + ".killed-wal")
    for db in dbs:
        db.close()
    if a.wal:
        os.replace(files[-1] + ".killed", files[-1])
        os.replace(files[-1] + ".killed-wal", files[-1] + "-wal")
        if os.path.exists(files[-1] + "-shm"):
            os.remove(files[-1] + "-shm")
    if a.compression == "file":
        for i, path in enumerate(files):
            with open(path, "rb") as f, open(path + ".zstd", "wb") as out:
                out.write(compressor.compress(f.read()))
            os.remove(path)
            files[i] = path + ".zstd"
    write_metadata(a, files, types, counts, start, end)


def write_metadata(a, files, types, counts, start, end):
    if a.metadata == "none":
        return
    v = int(a.metadata)
    ns = lambda s: int(round(s * 1e9))
    y = ["rosbag2_bagfile_information:", "  version: %d" % v, "  storage_identifier: sqlite3"]
    if v == 1:
        y.append("  serialization_format: cdr")
    y += ["  relative_file_paths:"] + ["    - %s" % os.path.basename(f) for f in files]
    y += ["  duration:", "    nanoseconds: %d" % (ns(end) - ns(start)),
          "  starting_time:", "    nanoseconds_since_epoch: %d" % ns(start),
          "  message_count: %d" % sum(counts.values()), "  topics_with_message_count:"]
    for topic in sorted(types):
        y += ["    - topic_metadata:", "        name: %s" % topic, "        type: %s" % types[topic],
              "        serialization_format: cdr"]
        if v >= 9:
            y.append("        offered_qos_profiles: []")
            y.append("        type_description_hash: RIHS01_0")
        elif v >= 4:
            y.append("        offered_qos_profiles: \"\"")
        y.append("      message_count: %d" % counts.get(topic, 0))
    if v >= 3:
        mode = {"none": "", "file": "FILE", "message": "MESSAGE"}[a.compression]
        y += ["  compression_format: %s" % ("zstd" if mode else '""'),
              "  compression_mode: %s" % (mode if mode else '""')]
    if v >= 7:
        y.append("  ros_distro: jazzy")
    with open(os.path.join(a.out, "metadata.yaml"), "w") as f:
        f.write("\n".join(y) + "\n")


if __name__ == "__main__":
    main()
