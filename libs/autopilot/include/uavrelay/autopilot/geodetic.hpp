#pragma once
// Latitude/longitude to a local tangent plane and back, the way PX4 relates its local
// NED frame to the globe (its MapProjection: an azimuthal equidistant projection on a
// sphere of radius 6 371 000 m about the frame's reference point). Formulas from
// J. P. Snyder, "Map Projections: A Working Manual", USGS Professional Paper 1395
// (1987), section 25 (azimuthal equidistant, sphere): forward eqs. (5-3), (22-4),
// (22-5), (25-2); inverse (20-14), (20-15), (25-15). Distances and bearings from the
// reference point are exact on the sphere; elsewhere the plane is distorted by about
// (d / R)^2 / 6 (4e-5 at 100 km).
#include <Eigen/Core>

namespace uavrelay::autopilot {

/// PX4's CONSTANTS_RADIUS_OF_EARTH.
inline constexpr double kEarthRadius_m = 6371000.0;

/// A WGS-84 position: degrees, metres above mean sea level.
struct Geodetic {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double alt_m = 0.0;
};

class LocalProjection {
 public:
  explicit LocalProjection(Geodetic reference);
  /// North and east of the reference (m) of a latitude/longitude (degrees).
  [[nodiscard]] Eigen::Vector2d north_east_m(double lat_deg, double lon_deg) const;
  /// The latitude/longitude (degrees) `north_m`, `east_m` from the reference.
  [[nodiscard]] Eigen::Vector2d lat_lon_deg(double north_m, double east_m) const;
  [[nodiscard]] const Geodetic& reference() const { return ref_; }

 private:
  Geodetic ref_;
  double lat0_rad_, lon0_rad_, sin_lat0_, cos_lat0_;
};

/// Great-circle distance on the same sphere (haversine), metres.
double great_circle_m(double lat1_deg, double lon1_deg, double lat2_deg, double lon2_deg);

}  // namespace uavrelay::autopilot
