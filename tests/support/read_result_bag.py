"""Reads a munes result bag with Debian's rosbag (python3-rosbag) and prints
what the tests check as JSON: per topic its type, count and latching, and a
few fields of the messages."""
import json
import sys

import rosbag

bag = rosbag.Bag(sys.argv[1])
out = {"topics": {}}
for connection in bag._get_connections():
    out["topics"][connection.topic] = {
        "type": connection.datatype,
        "latched": connection.header.get("latching") == b"1",
        "count": 0,
    }
floors = set()
for topic, msg, t in bag.read_messages():
    info = out["topics"][topic]
    info["count"] += 1
    frame = getattr(getattr(msg, "header", None), "frame_id", None)
    if frame is not None:
        info.setdefault("frames", set()).add(frame)
    if topic == "/munes/map":
        info["width"] = msg.width
        info["fields"] = [f.name for f in msg.fields]
    elif topic == "/munes/path":
        info["poses"] = len(msg.poses)
    elif topic == "/munes/floor":
        floors.add(msg.data)
    elif topic == "/munes/transitions":
        info.setdefault("kinds", []).append(json.loads(msg.data)["kind"])
    elif topic == "/munes/objects":
        info["markers"] = [m.ns for m in msg.markers]
        info["frames"] = {m.header.frame_id for m in msg.markers}
out["floors"] = sorted(floors)
for info in out["topics"].values():
    if "frames" in info:
        info["frames"] = sorted(info["frames"])
print(json.dumps(out))
