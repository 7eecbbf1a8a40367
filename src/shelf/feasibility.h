// What makes a shelf valid, as functions of U(S) (thesis 3.2.2 "Feasibility constraints"): no
// plank inside an item, an avoid zone or another plank; every item's plank at least as large as
// the item; every connection still touching (the topology); lengths within stock; stability.
// Linear conditions are inequalities g(U) >= 0 so that Algorithm 9 can freeze the one about to
// be violated into an equality.
#pragma once
#include <string>
#include <vector>

#include "shelf/plank.h"
#include "shelf/stability.h"

namespace fab::shelf {

struct FeasibilityParams {
    double min_horizontal = 50;  // mm, shortest horizontal plank
    double min_vertical = 20;    // mm, shortest vertical plank
    double tolerance = 1e-6;     // mm, slack on inequalities and equalities
    StabilityParams stability;
};

struct Inequality {
    LinearExpr g;  // g(U) >= 0
    std::string what;
    bool contact = false;  // part of a connection (its failure disconnects the shelf)
};

std::vector<Inequality> feasibility_inequalities(const Shelf& s, const FeasibilityParams& p = {});

// A pair that must not overlap: plank `plank` and item / zone / plank `other`.
enum class ObstacleKind { Item, Zone, Plank };
struct ObstaclePair {
    int plank = 0;
    ObstacleKind kind = ObstacleKind::Item;
    int other = 0;
};
std::vector<ObstaclePair> obstacle_pairs(const Shelf& s);  // every pair to keep apart
// The six separations of a pair (the pair is apart when one of them is >= 0).
std::vector<LinearExpr> separations(const Shelf& s, const ObstaclePair& pr);
std::vector<ObstaclePair> collisions(const Shelf& s);

// Items resting on a plank whose top is at the item's bottom and covers its footprint.
int supported_items(const Shelf& s, double tol = 1e-3);
// All equality constraints and contact inequalities hold.
bool connected(const Shelf& s, const FeasibilityParams& p = {});

struct Assessment {
    bool feasible = false;  // no collision, every item supported, connected, inequalities, stable
    int collisions = 0;
    int supported = 0;
    bool connected = false;
    bool ends_held =
        false;  // every end of every horizontal plank rests on a vertical or a butt joint
    bool stable = false;
    double margin = 0;
    std::string first_problem;
};
Assessment assess(const Shelf& s, const FeasibilityParams& p = {});

}  // namespace fab::shelf
