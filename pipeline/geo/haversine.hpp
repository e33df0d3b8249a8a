// Great-circle geometry on a spherical Earth: the Haversine step distance of the paper
// (Dasgupta et al. 2021, equation 1), initial bearing and destination point (Sinnott 1984;
// formulas as in Veness, "Calculate distance, bearing and more between latitude/longitude points").
#pragma once

#include "geo/lat_lon.hpp"

namespace gnssguard {

/// IUGG mean Earth radius R1 = (2a + b) / 3 of WGS-84, m (Moritz 2000, Geodetic Reference System 1980).
constexpr double kMeanEarthRadiusM = 6371008.8;

/// Great-circle distance between two points, m: d = 2 r asin(sqrt(hav(dlat) + cos lat1 cos lat2 hav(dlon))).
/// Accurate for short steps (no cancellation, unlike the spherical law of cosines).
double haversine_distance_m(double lat1_deg, double lon1_deg, double lat2_deg, double lon2_deg,
                            double earth_radius_m = kMeanEarthRadiusM);

/// Initial bearing (forward azimuth) of the great circle from point 1 to point 2, degrees clockwise
/// from true north in [0, 360). 0 when the points coincide.
double initial_bearing_deg(double lat1_deg, double lon1_deg, double lat2_deg, double lon2_deg);

/// The point reached from (lat, lon) after `distance_m` along the great circle that starts on
/// `bearing_deg` (clockwise from north). Longitude is wrapped to [-180, 180).
LatLonDeg destination_point(double lat_deg, double lon_deg, double bearing_deg, double distance_m,
                            double earth_radius_m = kMeanEarthRadiusM);

}  // namespace gnssguard
