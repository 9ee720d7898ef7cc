#include "uavrelay/autopilot/geodetic.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace uavrelay::autopilot {
namespace {
constexpr double kRad = std::numbers::pi / 180.0;
}

LocalProjection::LocalProjection(Geodetic reference)
    : ref_(reference),
      lat0_rad_(reference.lat_deg * kRad),
      lon0_rad_(reference.lon_deg * kRad),
      sin_lat0_(std::sin(lat0_rad_)),
      cos_lat0_(std::cos(lat0_rad_)) {}

Eigen::Vector2d LocalProjection::north_east_m(double lat_deg, double lon_deg) const {
  const double lat = lat_deg * kRad;
  const double dlon = lon_deg * kRad - lon0_rad_;
  const double sin_lat = std::sin(lat);
  const double cos_lat = std::cos(lat);
  const double cos_dlon = std::cos(dlon);
  // (5-3): cos c, the angular distance from the reference; (25-2): k' = c / sin c.
  const double cos_c = std::clamp(sin_lat0_ * sin_lat + cos_lat0_ * cos_lat * cos_dlon, -1.0, 1.0);
  const double c = std::acos(cos_c);
  const double k = c > 0.0 ? c / std::sin(c) : 1.0;
  // (22-5) north, (22-4) east.
  return {kEarthRadius_m * k * (cos_lat0_ * sin_lat - sin_lat0_ * cos_lat * cos_dlon),
          kEarthRadius_m * k * cos_lat * std::sin(dlon)};
}

Eigen::Vector2d LocalProjection::lat_lon_deg(double north_m, double east_m) const {
  const double rho = std::hypot(north_m, east_m);
  if (rho == 0.0) return {ref_.lat_deg, ref_.lon_deg};
  const double c = rho / kEarthRadius_m;  // (25-15)
  const double sin_c = std::sin(c);
  const double cos_c = std::cos(c);
  const double lat = std::asin(std::clamp(cos_c * sin_lat0_ + north_m * sin_c * cos_lat0_ / rho, -1.0, 1.0));  // (20-14)
  const double lon = lon0_rad_ + std::atan2(east_m * sin_c, rho * cos_lat0_ * cos_c - north_m * sin_lat0_ * sin_c);  // (20-15)
  return {lat / kRad, lon / kRad};
}

double great_circle_m(double lat1_deg, double lon1_deg, double lat2_deg, double lon2_deg) {
  const double p1 = lat1_deg * kRad;
  const double p2 = lat2_deg * kRad;
  const double s_dlat = std::sin((p2 - p1) / 2.0);
  const double s_dlon = std::sin((lon2_deg - lon1_deg) * kRad / 2.0);
  const double h = s_dlat * s_dlat + std::cos(p1) * std::cos(p2) * s_dlon * s_dlon;
  return 2.0 * kEarthRadius_m * std::asin(std::min(1.0, std::sqrt(h)));
}

}  // namespace uavrelay::autopilot
