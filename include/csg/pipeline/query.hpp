#pragma once
/// @file pipeline/query.hpp
/// TargetQuery lives in its layer, csg/text/query.hpp; this header is kept for code that
/// included it here.

#include "csg/text/query.hpp"
