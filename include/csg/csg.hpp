#pragma once
/// @file csg.hpp
/// Umbrella header of libcsg's core: the scene model, the edge rule (paper Eq. 1), the graph,
/// and the csg-scene format. Optional parts (importers, text, model, navigation, LLM client)
/// have their own headers under csg/.

#include "csg/edge_rule.hpp"
#include "csg/error.hpp"
#include "csg/geometry.hpp"
#include "csg/graph.hpp"
#include "csg/io/scene_json.hpp"
#include "csg/limits.hpp"
#include "csg/scene.hpp"
#include "csg/version.hpp"
