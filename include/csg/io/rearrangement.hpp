#pragma once
/// @file io/rearrangement.hpp
/// AI2-THOR room-rearrangement episodes (allenai/ai2thor-rearrangement, `{train,val,test}.json.gz`:
/// a dict scene → list of episodes with starting / target poses of every pickupable object) and
/// their application to the base iTHOR room, which yields new valid placements of small objects.
///
/// apply_rearrangement() moves each listed object (matched by its AI2-THOR *name*) to the pose:
/// its box is translated with the position; the pivot→box-centre offset is turned by the yaw
/// change, and the extents swap when that change is 90° or 270° (changes within 1° of a multiple
/// of 90° are snapped; other angles take the AABB of the turned footprint). Tilts (rotation x / z)
/// are ignored. openable_data sets is_open (openness > 0). The receptacles of all movable objects
/// are then re-inferred with csg::infer_support (default options); a structural item (a Floor kept
/// with keep_structural) is never chosen.

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "csg/io/json.hpp"
#include "csg/limits.hpp"
#include "csg/scene.hpp"

namespace csg::io {

/// A pose of one object, in the library frame.
struct ObjectPose {
  std::string name;  ///< AI2-THOR object name ("Bowl_21eb5c01")
  Vec3 position = Vec3::Zero();
  double yaw = 0.0;  ///< radians, counter-clockwise from +x
};

/// One rearrangement episode.
struct RearrangementEpisode {
  std::string scene;  ///< "FloorPlan21"
  int index = 0;      ///< position within that scene's list
  std::vector<ObjectPose> start, target;
  std::vector<std::pair<std::string, bool>> open_start, open_target;  ///< name → is open, from openable_data
  std::optional<RobotPose> agent;
  std::string file;  ///< file the episode was read from (for error messages)
};

/// All episodes of a rearrangement file (optionally only those of `scene`), in file order.
/// Error(io/parse/invalid/limit) naming the file and field (`FloorPlan21[3].starting_poses[2].position.x`).
std::vector<RearrangementEpisode> load_rearrangement(
    const std::string& path, const Limits& limits = {}, std::string_view scene = {});
/// The same from the file's document, already parsed (`path` names it in errors): a loader that
/// parsed the file to detect its format does not parse it again.
std::vector<RearrangementEpisode> rearrangement_from_json(
    const json& root, const std::string& path, const Limits& limits = {}, std::string_view scene = {});

enum class PoseSet { start, target };

/// A copy of the base iTHOR scene with the episode's poses applied to the movable objects (matched by
/// the AI2-THOR object name), their boxes moved with them and their receptacles re-inferred with
/// infer_support. Scene id "<base>/ep<index>/<start|target>", source "rearrangement".
/// Error(invalid) naming the episode if a listed object is missing from the base.
Scene apply_rearrangement(const Scene& base, const RearrangementEpisode& ep, PoseSet which);

/// Names of the objects whose pose in `which` differs from `base` by more than `tol_m` in position
/// or `tol_rad` in yaw (the objects apply_rearrangement actually moves).
std::vector<std::string> changed_objects(
    const Scene& base, const RearrangementEpisode& ep, PoseSet which, double tol_m = 1e-3, double tol_rad = 1e-3);

}  // namespace csg::io
