// Road files and centerline integration for the synthetic drives.
#include "synth/road.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/manifest.hpp"

namespace gnssguard::synth {
namespace {

constexpr double kGradeBlendLengthM = 50.0;
constexpr double kMaxIntegrationStepM = 0.25;
constexpr double kMaxCurvature1pm = 0.2;  // radius 5 m: tighter than any drivable turn

RoadPieceKind parse_kind(ManifestSection& section) {
  const std::string kind = section.string("kind", "", {"straight", "arc", "clothoid"});
  if (kind.empty())
    throw ConfigError(section.file(), section.key_name("kind"), "missing (straight, arc or clothoid)");
  if (kind == "arc") return RoadPieceKind::kArc;
  if (kind == "clothoid") return RoadPieceKind::kClothoid;
  return RoadPieceKind::kStraight;
}

double required_number(ManifestSection& section, const char* key, double min, double max) {
  if (!section.has(key)) throw ConfigError(section.file(), section.key_name(key), "missing");
  return section.number(key, 0.0, min, max);
}

// Reads one [[piece]]; a clothoid starts at the curvature where the previous piece ended.
RoadPiece parse_piece(ManifestSection& section, double previous_curvature_1pm, double default_speed_mps) {
  RoadPiece piece;
  piece.kind = parse_kind(section);
  piece.length_m = required_number(section, "length_m", 0.1, 1e5);
  if (piece.kind == RoadPieceKind::kArc) {
    piece.curvature_start_1pm =
        required_number(section, "curvature_1pm", -kMaxCurvature1pm, kMaxCurvature1pm);
    piece.curvature_end_1pm = piece.curvature_start_1pm;
  } else if (piece.kind == RoadPieceKind::kClothoid) {
    piece.curvature_start_1pm = previous_curvature_1pm;
    piece.curvature_end_1pm =
        required_number(section, "curvature_end_1pm", -kMaxCurvature1pm, kMaxCurvature1pm);
  }
  piece.speed_limit_mps = section.number("speed_limit_mps", default_speed_mps, 1.0, 60.0);
  piece.grade_percent = section.number("grade_percent", 0.0, -15.0, 15.0);
  piece.stop_at_end = section.boolean("stop_at_end", false);
  section.finish();
  return piece;
}

std::vector<RoadPiece> parse_pieces(std::vector<ManifestSection> sections, double start_curvature_1pm,
                                    double default_speed_mps, const std::string& file,
                                    const std::string& key) {
  if (sections.empty()) throw ConfigError(file, key, "expected at least one [[piece]]");
  std::vector<RoadPiece> pieces;
  double curvature = start_curvature_1pm;
  for (auto& section : sections) {
    pieces.push_back(parse_piece(section, curvature, default_speed_mps));
    curvature = pieces.back().curvature_end_1pm;
  }
  return pieces;
}

double wrap_angle(double angle_rad) { return std::remainder(angle_rad, 2.0 * std::numbers::pi); }

}  // namespace

double RoadPiece::curvature_at(double station_in_piece_m) const {
  if (kind != RoadPieceKind::kClothoid) return curvature_start_1pm;
  const double fraction = std::clamp(station_in_piece_m / length_m, 0.0, 1.0);
  return curvature_start_1pm + fraction * (curvature_end_1pm - curvature_start_1pm);
}

double Road::length_m() const {
  double total = 0.0;
  for (const auto& piece : pieces) total += piece.length_m;
  return total;
}

const RoadBranch& Road::branch(const std::string& branch_name) const {
  for (const auto& candidate : branches) {
    if (candidate.name == branch_name) return candidate;
  }
  throw ConfigError(name, "branch", fmt::format("no branch named \"{}\"", branch_name));
}

RoadLocation locate_station(const Road& road, double station_m) {
  const double pass_length_m = road.length_m();
  const double passes = std::floor(station_m / pass_length_m);
  double start_m = passes * pass_length_m;
  for (std::size_t i = 0; i < road.pieces.size(); ++i) {
    if (station_m < start_m + road.pieces[i].length_m || i + 1 == road.pieces.size()) {
      return {i, station_m - start_m, start_m};
    }
    start_m += road.pieces[i].length_m;
  }
  return {};
}

CenterlineCursor::CenterlineCursor(const std::vector<RoadPiece>& pieces, PlanePose start,
                                   double previous_grade_percent)
    : pieces_(&pieces), pose_(start), previous_grade_percent_(previous_grade_percent) {}

double CenterlineCursor::curvature_1pm() const { return piece().curvature_at(in_piece_m_); }

double CenterlineCursor::grade_percent() const {
  const double blend = std::min(1.0, in_piece_m_ / kGradeBlendLengthM);
  return previous_grade_percent_ + blend * (piece().grade_percent - previous_grade_percent_);
}

void CenterlineCursor::advance(double distance_m) {
  while (distance_m > 0.0) {
    const double left_in_piece_m = piece().length_m - in_piece_m_;
    const double step_m = std::min(distance_m, left_in_piece_m);
    advance_within_piece(step_m);
    distance_m -= step_m;
    if (in_piece_m_ >= piece().length_m) {
      previous_grade_percent_ = grade_percent();
      index_ = (index_ + 1) % pieces_->size();
      in_piece_m_ = 0.0;
    }
  }
}

// Midpoint-curvature chord steps: exact on arcs and straights, second order on clothoids.
void CenterlineCursor::advance_within_piece(double distance_m) {
  const int steps = std::max(1, static_cast<int>(std::ceil(distance_m / kMaxIntegrationStepM)));
  const double step_m = distance_m / steps;
  for (int i = 0; i < steps; ++i) {
    const double curvature = piece().curvature_at(in_piece_m_ + 0.5 * step_m);
    const double turn_rad = curvature * step_m;
    const double chord_m = std::abs(turn_rad) < 1e-9 ? step_m : 2.0 * std::sin(0.5 * turn_rad) / curvature;
    const double chord_yaw = pose_.yaw_rad + 0.5 * turn_rad;
    const double grade = grade_percent() / 100.0;
    pose_.east_m += chord_m * std::cos(chord_yaw);
    pose_.north_m += chord_m * std::sin(chord_yaw);
    pose_.up_m += step_m * grade / std::sqrt(1.0 + grade * grade);
    pose_.yaw_rad = wrap_angle(pose_.yaw_rad + turn_rad);
    in_piece_m_ += step_m;
    station_m_ += step_m;
  }
}

PlanePose road_start_pose(const Road& road) {
  PlanePose pose;
  pose.yaw_rad = wrap_angle(std::numbers::pi / 2.0 - road.start_bearing_deg * std::numbers::pi / 180.0);
  return pose;
}

CenterlineCursor main_road_cursor(const Road& road) {
  return CenterlineCursor(road.pieces, road_start_pose(road), road.pieces.back().grade_percent);
}

std::vector<PlanePose> sample_branch(const Road& road, const RoadBranch& branch, double spacing_m) {
  CenterlineCursor main = main_road_cursor(road);
  double fork_station_m = 0.0;
  for (std::size_t i = 0; i < branch.from_piece; ++i) fork_station_m += road.pieces[i].length_m;
  main.advance(fork_station_m);
  PlanePose fork = main.pose();
  fork.east_m -= branch.offset_m * std::sin(fork.yaw_rad);
  fork.north_m += branch.offset_m * std::cos(fork.yaw_rad);
  CenterlineCursor ramp(branch.pieces, fork, main.grade_percent());
  double branch_length_m = 0.0;
  for (const auto& piece : branch.pieces) branch_length_m += piece.length_m;
  std::vector<PlanePose> poses{ramp.pose()};
  while (ramp.station_m() < branch_length_m - 1e-9) {
    ramp.advance(std::min(spacing_m, branch_length_m - ramp.station_m()));
    poses.push_back(ramp.pose());
  }
  return poses;
}

Road load_road(const std::filesystem::path& path) {
  const Manifest manifest = Manifest::load(path);
  const std::string file = path.string();
  ManifestSection root(&manifest.root(), "road", file);
  Road road;
  road.name = root.string("name", path.stem().string());
  road.origin_lat_deg = required_number(root, "origin_lat_deg", -89.0, 89.0);
  road.origin_lon_deg = required_number(root, "origin_lon_deg", -180.0, 180.0);
  road.origin_alt_m = root.number("origin_alt_m", 0.0, -500.0, 9000.0);
  road.start_bearing_deg = root.number("start_bearing_deg", 0.0, 0.0, 360.0);
  const double default_speed_mps = root.number("speed_limit_mps", 13.4, 1.0, 60.0);
  road.pieces = parse_pieces(root.tables("piece"), 0.0, default_speed_mps, file, "piece");
  for (auto& section : root.tables("branch")) {
    RoadBranch branch;
    branch.name = section.string("name", "");
    if (branch.name.empty()) throw ConfigError(file, section.key_name("name"), "missing");
    const auto from_piece =
        section.integer("from_piece", 0, 0, static_cast<long long>(road.pieces.size()) - 1);
    branch.from_piece = static_cast<std::size_t>(from_piece);
    branch.offset_m = section.number("offset_m", 0.0, -20.0, 20.0);
    const double fork_curvature = road.pieces[branch.from_piece].curvature_start_1pm;
    branch.pieces = parse_pieces(section.tables("piece"), fork_curvature, default_speed_mps, file,
                                 section.path() + ".piece");
    section.finish();
    road.branches.push_back(std::move(branch));
  }
  root.finish();
  return road;
}

std::filesystem::path resolve_road_path(const std::string& road, const std::filesystem::path& roads_dir) {
  if (road.find('/') != std::string::npos || road.ends_with(".toml")) return road;
  return roads_dir / (road + ".toml");
}

std::filesystem::path default_roads_dir() {
  return std::filesystem::path(GNSSGUARD_SOURCE_DIR) / "data" / "roads";
}

}  // namespace gnssguard::synth
