# SPDX-License-Identifier: Apache-2.0
"""``python -m agronav.bag extract BAG --topic TOPIC -o cloud.pcd [--index N | --accumulate
[--frame map]]`` and
``python -m agronav.bag path path.csv -o BAGDIR [--frame map] [--topic /plan] [--storage S]``.

Exits 0 on success and 2 on bad input or usage, with one line on stderr naming the bag, topic or
file and the problem (as ``agronav_plan``).
"""

from __future__ import annotations

import argparse
import sys

from .. import write_cloud_pcd
from . import accumulate_cloud, extract_cloud, read_path_csv, write_path_bag


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m agronav.bag", description="ROS 2 bags for agronav, without ROS"
    )
    sub = parser.add_subparsers(dest="command", required=True)
    ex = sub.add_parser(
        "extract", help="write a sensor_msgs/PointCloud2 message of a bag as a PCD file"
    )
    ex.add_argument("bag", help="rosbag2 directory (sqlite3 or mcap), its .db3/.mcap, or a .bag")
    ex.add_argument("--topic", required=True, help="the PointCloud2 map topic")
    ex.add_argument("-o", "--output", required=True, help="PCD file to write (binary)")
    ex.add_argument(
        "--index", type=int, default=-1,
        help="which message, in recording order (default -1: the last, the final map)",
    )
    ex.add_argument(
        "--accumulate", action="store_true",
        help="merge every message of the topic, each moved into --frame by the bag's tf",
    )
    ex.add_argument("--frame", default="map", help="with --accumulate: the target frame (map)")
    pa = sub.add_parser("path", help="write agronav's path CSV as a nav_msgs/Path bag")
    pa.add_argument("csv", help="path CSV (x,y,yaw,s), as agronav_plan plan -o writes it")
    pa.add_argument("-o", "--output", required=True, help="rosbag2 directory to create")
    pa.add_argument("--frame", default="map", help="frame_id of the path (default: map)")
    pa.add_argument("--topic", default="/plan", help="topic of the message (default: /plan)")
    pa.add_argument("--storage", choices=["sqlite3", "mcap"], default="sqlite3")
    args = parser.parse_args(argv)
    try:
        if args.command == "extract":
            if args.accumulate:
                cloud = accumulate_cloud(args.bag, args.topic, frame=args.frame)
            else:
                cloud = extract_cloud(args.bag, args.topic, index=args.index)
            write_cloud_pcd(args.output, cloud)
            print(f"{len(cloud)} points from '{args.topic}' -> {args.output}")
        else:
            path = read_path_csv(args.csv)
            write_path_bag(args.output, path, frame=args.frame, topic=args.topic,
                           storage=args.storage)
            print(f"{len(path)} poses -> {args.output} ({args.topic}, frame '{args.frame}')")
    except (ValueError, RuntimeError, OSError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
