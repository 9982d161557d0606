# SPDX-License-Identifier: Apache-2.0
"""core: grids, the obstacle model and the file formats (clouds, Nav2 maps, cost images)."""

from .io import (
    CloudInfo,
    CostMap,
    GridGeometry,
    MapMetadata,
    ObstacleModel,
    OccupancyGrid,
    inspect_cloud,
    read_cloud,
    read_cost_image,
    read_nav2_map,
    write_cloud_pcd,
    write_cost_image,
    write_nav2_map,
)

__all__ = [
    "CloudInfo",
    "CostMap",
    "GridGeometry",
    "MapMetadata",
    "ObstacleModel",
    "OccupancyGrid",
    "inspect_cloud",
    "read_cloud",
    "read_cost_image",
    "read_nav2_map",
    "write_cloud_pcd",
    "write_cost_image",
    "write_nav2_map",
]
