#pragma once
/// @file support.hpp
/// Support inference: which receptacle an object rests on or in, from axis-aligned boxes alone.
///
/// Used where a source gives no (or several) receptacles: rearranged AI2-THOR objects, ScanNet
/// instances, and the choice of one primary parent among several AI2-THOR parentReceptacles.
/// The receptacle relation feeds clause 2 of the paper's edge rule (Eq. 1).
///
/// **Selection rule** (choose_support, shared by every importer so they agree):
///  1. Each candidate fits *in* (the object's box centre lies inside the candidate's box) or *on*
///     (otherwise; the caller has checked that it supports the object from below) — box_relation().
///  2. best-in = the *in* candidate with the smallest box volume (the most specific container:
///     SinkBasin before Sink, Drawer before Dresser); ties by smaller centre distance, then by order.
///  3. best-on = the *on* candidate whose top is closest to the object's bottom; ties by smaller
///     footprint area, then smaller centre distance, then by order.
///  4. If both exist, best-on wins only when its box centre lies inside best-in's box (a shelf
///     inside a shelving unit or cabinet: the object is on the shelf); otherwise best-in wins.
///
/// **Scan noise** (SupportOptions::scan_noise, used for ScanNet scans and Spark-DSG graphs): boxes
/// from real perception overlap their supporters — a tissue box's box can reach 28 cm below the
/// nightstand top it stands on, so its centre falls inside the nightstand's box and its bottom far
/// from the top. With h = O's box height and "high" meaning O's centre is at least S's top −
/// `centre_margin` × h (default 0.25: at least a quarter of O rises above the top), the fit of an
/// object O to a stationary item S is then:
///  - O's centre inside S's box (1 mm slack): *on* if O is high (it rises out of S: it stands on
///    it), else *in* (a bottle deep in a sink basin stays in it however far it sticks out);
///  - otherwise *on* by the clean rule below, or when O is high, its bottom is at most
///    `on_tolerance` above S's top, and its footprint overlaps S's by at least
///    `min_footprint_overlap` of its own area (for a zero-area footprint: its centre lies over S).
/// Without scan noise (the default) the rule is the clean one, so synthetic scenes (AI2-THOR,
/// ProcTHOR, rearrangement) keep their receptacles.

#include <cstddef>
#include <span>

#include "csg/geometry.hpp"
#include "csg/scene.hpp"

namespace csg {

/// Options of infer_support().
struct SupportOptions {
  double on_tolerance = 0.05;          ///< max |object bottom - supporter top| for "on", metres
  double footprint_margin = 0.02;      ///< slack of the footprint containment test for "on", metres
  bool movable_only = true;            ///< infer only for movable objects (else for every object without a parent)
  bool scan_noise = false;             ///< boxes from real perception: the tolerant rule of this file's header
  double min_footprint_overlap = 0.5;  ///< scan noise: share of the object's footprint that must lie over the supporter
  double centre_margin = 0.25;  ///< scan noise: how far (× the object's box height) its centre may lie below the top
};

/// "in" if `object`'s centre lies inside `parent` (1 mm slack), else "on".
Relation box_relation(const Box& object, const Box& parent);

/// The outcome of choose_support(): index into the candidate list (-1 if none) and the relation.
struct SupportChoice {
  std::ptrdiff_t index = -1;
  Relation relation = Relation::none;
};

/// Applies the selection rule of this file's header to candidate supporter boxes whose fit
/// (`fits[k]`: Relation::on or Relation::in; Relation::none = not a candidate) is already known.
/// @pre boxes.size() == fits.size()
SupportChoice choose_support(const Box& object, std::span<const Box> boxes, std::span<const Relation> fits);

/// Infers parent / relation from boxes. Supporters are the scene's stationary objects. A
/// stationary item S fits
///  - "in" when the object's box centre lies inside S's box (1 mm slack), else
///  - "on" when |object bottom - S top| <= on_tolerance and the object's footprint lies inside
///    S's footprint grown by footprint_margin on every side;
/// with opts.scan_noise, by the tolerant rule of this file's header.
/// Among fitting items the rule of this file's header picks one. Overwrites parent / relation of
/// every object it considers (clearing them when nothing fits); objects it does not consider keep
/// theirs. A supporter whose own parent chain leads back to the object is skipped, so no cycle
/// is ever created. O(N·S) for N considered objects and S stationary items.
void infer_support(Scene& scene, const SupportOptions& opts = {});

}  // namespace csg
