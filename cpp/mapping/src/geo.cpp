// SPDX-License-Identifier: Apache-2.0
// The WGS84 origin of a map and the equirectangular projection about it.
#include "agronav/mapping/geo.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "agronav/core/geometry.hpp"
#include "agronav/core/util.hpp"

namespace agronav {
namespace {

constexpr double kEarthRadiusM = 6378137.0;  // WGS84 semi-major axis
constexpr double kDeg = kPi / 180.0;

bool lon_ok(double v) { return v >= -180.0 && v <= 180.0; }
bool lat_ok(double v) { return v >= -90.0 && v <= 90.0; }

}  // namespace

void validate_geo_origin(const GeoOrigin& o, const std::string& what) {
  const std::string given = "(longitude " + detail::format_double(o.lon_deg) + ", latitude " +
                            detail::format_double(o.lat_deg) + ")";
  if (!std::isfinite(o.lon_deg) || !std::isfinite(o.lat_deg)) {
    throw std::invalid_argument(what + ": the origin " + given + " is not finite");
  }
  if (lon_ok(o.lon_deg) && lat_ok(o.lat_deg)) return;
  std::string msg = what + ": the origin " + given + " is not a WGS84 position: ";
  if (!lon_ok(o.lon_deg)) msg += "the longitude must lie in [-180, 180]";
  if (!lon_ok(o.lon_deg) && !lat_ok(o.lat_deg)) msg += " and ";
  if (!lat_ok(o.lat_deg)) msg += "the latitude must lie in [-90, 90]";
  if (lon_ok(o.lat_deg) && lat_ok(o.lon_deg)) {
    msg += "; swapped it would be one: give LON,LAT (longitude first, as GeoJSON), i.e. " +
           detail::format_double(o.lat_deg) + "," + detail::format_double(o.lon_deg);
  }
  throw std::invalid_argument(msg);
}

Eigen::Vector2d lonlat_to_local(double lon_deg, double lat_deg, const GeoOrigin& origin) {
  return {kEarthRadiusM * (lon_deg - origin.lon_deg) * kDeg * std::cos(origin.lat_deg * kDeg),
          kEarthRadiusM * (lat_deg - origin.lat_deg) * kDeg};
}

Eigen::Vector2d local_to_lonlat(const Eigen::Vector2d& p_m, const GeoOrigin& origin) {
  const double c = std::cos(origin.lat_deg * kDeg);
  return {origin.lon_deg + p_m.x() / (kEarthRadiusM * kDeg * c),
          origin.lat_deg + p_m.y() / (kEarthRadiusM * kDeg)};
}

std::string geo_proj_string(const GeoOrigin& o) {
  const std::string lat = detail::format_double(o.lat_deg);
  return "+proj=eqc +lat_ts=" + lat + " +lat_0=" + lat +
         " +lon_0=" + detail::format_double(o.lon_deg) +
         " +x_0=0 +y_0=0 +R=6378137 +units=m +no_defs";
}

}  // namespace agronav
