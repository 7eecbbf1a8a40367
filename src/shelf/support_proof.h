// The exact model behind a claim that no shelf exists (issue 26): a necessary condition every
// shelf of the snapping model (snapping.h, bridges included) meets, checked end by end on the
// planks under the items. When one end fails it, no order of operations can hold that end, so the
// claim is proven, and the proof names the end, the items and zones that close it in and their
// constraint class.
//
// The condition. Every vertical holding an end of a horizontal plank stands on a lower horizontal
// plank or on the floor; that plank is an item's plank or a bridge, whose ends are held the same
// way. So below every end there is a chain of members going only down (verticals, T wide and at
// least min_vertical tall) or sideways (horizontals, T thick) through space clear of items, avoid
// zones and the room's walls, ending on the floor or on the top of another item's plank. All
// members of the chain lie in one band across the wall: bridges are laid in the band of the plank
// they serve and a vertical stands on a parallel plank only when the two are aligned. Sliding a
// T x min(T, min_vertical) box along such a chain never meets an obstacle of the band, so it
// suffices to show that no box, started under the reach of the end, can go down and sideways to
// the floor or onto another item's plank. The search runs as a sweep from the top down over the
// free intervals of the band; obstacles count only when they cross every position the plank's
// band can take (what its items and the room allow), planks not yet laid never count, and the
// plank may grow to anything clear at its level within the stock length: all relaxations, so a
// failed end is a proof. An end may also be held by a merge or butt joint with another item's
// plank at its level in reach; that counts as held.
//
// A second, stronger condition is checked bottom up (grounding): a horizontal of the chain is
// itself held only if two verticals, one under each end and at most max_overhang in from it,
// stand on the floor or on horizontals held the same way; so from the floor up, on a 1 mm grid
// in z, the positions where a grounded vertical can end are computed level by level (bridges at
// any level, planks never in each other's way, whole-mm rounding taken in the shelf's favour),
// and an end with no grounded vertical within its reach cannot be held. The top-down chain runs
// first because its sentence names what closes the end in.
//
// Both conditions also see the planks under the other items as in the way (issue 26): every shelf
// has one under each group of items, at their bottom, covering them along the length axis and
// across the width at least the core every position of it covers. Where that core meets the
// band's, nothing of the band can cross it but a horizontal at its very level (the plank itself,
// or one merged with it), and the chains may still stand on its top. So a plank cannot grow
// through a plank at an overlapping level, nor a vertical or bridge pass through one.
//
// Then the planks grow (issue 26): each end of a plank that no merge can hold rests, in every
// shelf, on a vertical at one of its grounded positions within reach, so the plank reaches at
// least over the one nearest its items; where they all lie past the items, the plank's mandatory
// extent (what the others see as in the way) grows to it, and the grounding and the two-vertical
// conditions are checked again, up to kGrowthPasses times (the top-down chain, weaker, is not
// rerun then).
//
// It applies when all planks under the items run the same way (the generator's walls); with
// planks both ways a chain may turn into another band and the condition is not checked.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "shelf/plank.h"
#include "shelf/snapping.h"

namespace fab::shelf {

struct SupportProof {
    bool applies = false;  // every plank under the items runs along one axis
    bool proven = false;   // some end cannot be held by any shelf of the model
    int plank = -1, side = 0;
    std::string items;                  // the items on that plank, quoted
    std::vector<std::string> blockers;  // the items, zones (and "the room's walls") closing it in
    std::string constraint;             // "items", "avoid zones", "room walls" (joined by " and ")
    std::string reason;                 // one sentence
};

// Checks every end of the planks of `initial` (initial_shelf: one plank under each item or group,
// nothing else) and returns the first end that fails, or proven = false.
SupportProof prove_unsupportable(const Shelf& initial, const SnapParams& p = {});

// The other side of the grounding table: a shelf built from it (every end of `initial`'s planks
// on a grounded vertical, bridges where a vertical needs one, or a plank grown under it, the
// table seeing every plank as far as it can grow), all planks laid in one band across
// the wall; false when the table's relaxations do not hold for this wall (members in each
// other's way, an end with no grounded vertical left, or `stop` says so before a table; it gets
// the table's size, its height in mm times its obstacles). The shelf still has to pass assess():
// a shelf built that `accept` rejects (one that cannot be made to stand) sends the builder on to
// its next options (support_build.cpp).
bool build_from_grounding(const Shelf& initial, const SnapParams& p, Shelf& out,
                          const std::function<bool(long)>& stop = {},
                          const std::function<bool(const Shelf&)>& accept = {});

// The most grounding tables build_from_grounding computes, over at most kGroundingOrders orders
// of the planks.
constexpr int kMaxGroundingTables = 1000;
// Passes of prove_unsupportable with the planks grown to the grounded verticals under their ends.
constexpr int kGrowthPasses = 4;
constexpr int kGroundingOrders = 8;

}  // namespace fab::shelf
