# SPDX-License-Identifier: Apache-2.0
# core: plain types, geometry, grids and the file formats every later stage reads and writes.
agronav_add_stage(core
  SOURCES src/version.cpp src/csv.cpp src/fields.cpp src/limits.cpp src/geometry.cpp src/grid.cpp src/grid_search.cpp src/cloud_io.cpp src/image_read.cpp src/map_io.cpp
  DEPS PCL OpenCV PNG::PNG yaml-cpp)
target_compile_definitions(agronav_core_objects PRIVATE AGRONAV_VERSION="${PROJECT_VERSION}")
