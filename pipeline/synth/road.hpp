// Synthetic road geometry: straights, circular arcs and clothoid transitions with speed limits,
// grades and stop lines, read from data/roads/*.toml, plus branches such as a freeway exit ramp.
// Clothoids (curvature linear in arc length) are the standard transition curve of highway design
// (AASHTO, A Policy on Geometric Design of Highways and Streets, 2018, section 3.3.8).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace gnssguard::synth {

enum class RoadPieceKind { kStraight, kArc, kClothoid };

/// One piece of road. Curvature is signed: positive turns left (counter-clockwise seen from above).
struct RoadPiece {
  RoadPieceKind kind = RoadPieceKind::kStraight;
  double length_m = 0.0;
  double curvature_start_1pm = 0.0;  ///< for a clothoid, the previous piece's end curvature
  double curvature_end_1pm = 0.0;
  double speed_limit_mps = 0.0;
  double grade_percent = 0.0;  ///< positive climbing; blended in over the first 50 m of the piece
  bool stop_at_end = false;    ///< a junction with a stop line at the end of this piece

  double curvature_at(double station_in_piece_m) const;
};

/// A road that leaves the main road at the start of main piece `from_piece`, offset sideways.
struct RoadBranch {
  std::string name;
  std::size_t from_piece = 0;
  double offset_m = 0.0;  ///< lateral offset of the branch start from the main centerline, left positive
  std::vector<RoadPiece> pieces;
};

/// A road with a geodetic origin. The car drives the main piece list; after its end the list repeats
/// from the end pose (a drive of any length stays on realistic geometry).
struct Road {
  std::string name;
  double origin_lat_deg = 0.0;
  double origin_lon_deg = 0.0;
  double origin_alt_m = 0.0;
  double start_bearing_deg = 0.0;  ///< clockwise from north
  std::vector<RoadPiece> pieces;
  std::vector<RoadBranch> branches;

  double length_m() const;  ///< one pass over the main pieces
  const RoadBranch& branch(const std::string& name) const;
};

/// Where a station falls: piece index, station inside it, and the pass over the repeating list.
struct RoadLocation {
  std::size_t piece_index = 0;
  double station_in_piece_m = 0.0;
  double piece_start_m = 0.0;  ///< absolute station of this piece's start
};
RoadLocation locate_station(const Road& road, double station_m);

/// A pose on the local tangent plane at the road origin: east/north/up metres, yaw counter-clockwise
/// from east.
struct PlanePose {
  double east_m = 0.0;
  double north_m = 0.0;
  double up_m = 0.0;
  double yaw_rad = 0.0;
};

/// Walks along a list of pieces (repeating) integrating the centerline pose; state is O(1).
class CenterlineCursor {
 public:
  CenterlineCursor(const std::vector<RoadPiece>& pieces, PlanePose start, double previous_grade_percent);

  void advance(double distance_m);
  const PlanePose& pose() const { return pose_; }
  double station_m() const { return station_m_; }
  double curvature_1pm() const;
  double grade_percent() const;
  const RoadPiece& piece() const { return (*pieces_)[index_]; }
  std::size_t piece_index() const { return index_; }
  double station_in_piece_m() const { return in_piece_m_; }

 private:
  void advance_within_piece(double distance_m);
  const std::vector<RoadPiece>* pieces_;
  PlanePose pose_;
  double station_m_ = 0.0;
  std::size_t index_ = 0;
  double in_piece_m_ = 0.0;
  double previous_grade_percent_;
};

/// The start pose of the main road.
PlanePose road_start_pose(const Road& road);
/// Cursor at the start of the main road.
CenterlineCursor main_road_cursor(const Road& road);
/// Centerline poses of a branch every `spacing_m`, from the fork to the branch end (both included).
std::vector<PlanePose> sample_branch(const Road& road, const RoadBranch& branch, double spacing_m);

/// Parses a road file; unknown keys and bad values are ConfigError naming the file and key.
Road load_road(const std::filesystem::path& path);
/// `road` is a file path (contains '/' or ends in .toml) or a name under `roads_dir` ("freeway").
std::filesystem::path resolve_road_path(const std::string& road, const std::filesystem::path& roads_dir);
/// data/roads of the source tree this library was built from.
std::filesystem::path default_roads_dir();

}  // namespace gnssguard::synth
