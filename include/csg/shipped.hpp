#pragma once
/// @file shipped.hpp
/// Where the shipped files are inside a share folder (the installed share/csg, the source tree's
/// data/): one list for the library (LocalizerFiles::in_share), the tools and the Python package.
/// Their provenance: data/README.md.

namespace csg::shipped_files {

inline constexpr const char* kModel = "models/csg-tl.csgm";               ///< the default CSG-TL weights
inline constexpr const char* kModelNocs = "models/csg-tl-nocs.csgm";      ///< the no-commonsense ablation
inline constexpr const char* kCooccurrence = "models/cooccurrence.json";  ///< the statistical prior's counts
inline constexpr const char* kVectors = "vectors/glove-wink-100d-q8.csgv";
inline constexpr const char* kCategories = "knowledge/categories.json";
inline constexpr const char* kPairs = "knowledge/pairs.json";

}  // namespace csg::shipped_files
