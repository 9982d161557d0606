// SPDX-License-Identifier: Apache-2.0
// Geo-referencing: where the map frame lies on the Earth, and the projection between WGS84
// longitude/latitude and the map frame's east/north metres.
#pragma once

#include <Eigen/Core>
#include <string>

namespace agronav {

/// A WGS84 origin: the longitude and latitude of the map frame's (0, 0), x east and y north.
struct GeoOrigin {
  double lon_deg = 0.0;  ///< longitude, in [-180, 180] [deg]
  double lat_deg = 0.0;  ///< latitude, in [-90, 90] [deg]

  bool operator==(const GeoOrigin& o) const {
    return lon_deg == o.lon_deg && lat_deg == o.lat_deg;
  }
};

/// Throws std::invalid_argument, the message starting with `what` (e.g. "--geo-origin"), when the
/// origin is not finite or out of range (longitude in [-180, 180], latitude in [-90, 90]), with a
/// hint when the two look swapped (the latitude is out of range and the longitude would fit as
/// one).
void validate_geo_origin(const GeoOrigin& origin, const std::string& what);

/// Local east/north metres of a WGS84 point: the equirectangular projection about `origin` on a
/// sphere of the WGS84 semi-major axis R = 6378137 m, x = R·Δλ·cos φ0, y = R·Δφ (PROJ's
/// geo_proj_string). Its distances differ from the ground's (the WGS84 ellipsoid) by the sphere's
/// error: at 52° N east-west by −0.21 %, north-south by +0.05 %; on the equator north-south by
/// +0.67 %, the most anywhere (measured with pyproj.Geod). The JoJo survey's ENU endpoints use the
/// same projection.
Eigen::Vector2d lonlat_to_local(double lon_deg, double lat_deg, const GeoOrigin& origin);

/// The inverse of lonlat_to_local: longitude and latitude [deg] of a map-frame point [m].
Eigen::Vector2d local_to_lonlat(const Eigen::Vector2d& p_m, const GeoOrigin& origin);

/// The PROJ definition of the map frame about `origin` (for pyproj, GDAL, QGIS):
/// "+proj=eqc +lat_ts=φ0 +lat_0=φ0 +lon_0=λ0 +x_0=0 +y_0=0 +R=6378137 +units=m +no_defs".
std::string geo_proj_string(const GeoOrigin& origin);

}  // namespace agronav
