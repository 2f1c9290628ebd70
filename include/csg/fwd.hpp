#pragma once
/// @file fwd.hpp
/// Forward declarations of libcsg's main types, for headers that only pass them around.

namespace csg {
class Error;
struct Limits;
struct Box;
struct Room;
struct Object;
struct RobotPose;
class Scene;
struct GraphNode;
struct GraphEdge;
class SceneGraph;
struct EdgeRuleOptions;
struct TargetLinks;
}  // namespace csg
