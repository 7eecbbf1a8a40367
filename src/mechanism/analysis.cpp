#include "mechanism/analysis.h"

#include <algorithm>
#include <map>

#include "mechanism/sweep.h"

namespace fab::mechanism {

const char* edge_kind_name(EdgeKind k) {
    switch (k) {
        case EdgeKind::H:
            return "H";
        case EdgeKind::O:
            return "O";
        case EdgeKind::C:
            return "C";
    }
    return "?";
}

int Analysis::node_of_part(int part) const {
    if (part == kBackground) return chassis;
    for (int k = 0; k < nodes(); ++k)
        if (part_of_node[k] == part) return k;
    return -1;
}

namespace {

double segment_distance(Vec2 p, Vec2 a, Vec2 b) {
    Vec2 ab = b - a;
    double t = std::clamp(dot(p - a, ab) / std::max(dot(ab, ab), 1e-30), 0.0, 1.0);
    return distance(p, a + ab * t);
}

}  // namespace

Vec2 innermost_point(const Paths& shape) {
    Bounds2 b = bounds(shape);
    Vec2 best = b.center();
    double best_d = -1;
    const int n = 24;
    for (int iy = 0; iy <= n; ++iy)
        for (int ix = 0; ix <= n; ++ix) {
            Vec2 p{b.min.x + (b.max.x - b.min.x) * ix / n, b.min.y + (b.max.y - b.min.y) * iy / n};
            if (!point_in_paths(p, shape)) continue;
            double d = 1e300;
            for (const Path& ring : shape)
                for (size_t k = 0; k < ring.size(); ++k)
                    d = std::min(d, segment_distance(p, ring[k], ring[(k + 1) % ring.size()]));
            if (d > best_d) best_d = d, best = p;
        }
    return best;
}

void anchor_static_parts(Scene& scene) {
    for (size_t i = 0; i < scene.parts.size(); ++i) {
        const Part& p = scene.parts[i];
        if (!p.is_static || p.hidden) continue;
        bool anchored = false;
        for (const Joint& j : scene.joints)
            anchored |=
                j.kind == JointKind::Fixed && ((j.a == static_cast<int>(i) && j.b == kBackground) ||
                                               (j.b == static_cast<int>(i) && j.a == kBackground));
        if (anchored) continue;
        Joint j;
        j.kind = JointKind::Fixed;
        j.a = static_cast<int>(i);
        j.b = kBackground;
        j.anchor = apply(p.pose, innermost_point(p.shape));
        scene.joints.push_back(j);
    }
}

namespace {

// The visible parts, then the chassis when a visible joint holds one of them to the background.
void add_nodes(const Scene& scene, Analysis& an) {
    for (size_t i = 0; i < scene.parts.size(); ++i)
        if (!scene.parts[i].hidden) {
            an.part_of_node.push_back(static_cast<int>(i));
            an.names.push_back(scene.parts[i].name);
        }
    bool background = false;
    for (const Joint& j : scene.joints) {
        bool visible = !scene.parts[j.a].hidden && (j.b == kBackground || !scene.parts[j.b].hidden);
        background |= visible && (j.a == kBackground || j.b == kBackground);
    }
    if (background) {
        an.chassis = an.nodes();
        an.part_of_node.push_back(-1);
        an.names.push_back("chassis");
    }
}

using EdgeMap = std::map<std::pair<int, int>, Edge>;

// The nodes of visible parts: all but the chassis, which add_nodes puts last.
int part_nodes(const Analysis& an) {
    return an.chassis >= 0 ? an.chassis : an.nodes();
}

// H: joints between visible parts (or a visible part and the background).
void add_joint_edges(const Scene& scene, const Analysis& an, EdgeMap& edges) {
    for (size_t k = 0; k < scene.joints.size(); ++k) {
        const Joint& j = scene.joints[k];
        int a = an.node_of_part(j.a), b = an.node_of_part(j.b);
        if (a < 0 || b < 0 || a == b) continue;
        Edge& e = edges[{std::min(a, b), std::max(a, b)}];
        e.a = std::min(a, b);
        e.b = std::max(a, b);
        e.kind = EdgeKind::H;
        e.joints.push_back(static_cast<int>(k));
    }
}

// The poses of each part in another part's frame over the simulation, densified for sweeps and
// computed once per pair.
class RelativePoses {
  public:
    RelativePoses(const Scene& scene, const Simulation& sim, const Analysis& an, double max_step)
        : scene_(scene), sim_(sim), an_(an), max_step_(max_step) {}
    const Paths& shape(int node) const { return scene_.parts[an_.part_of_node[node]].shape; }
    // the poses of j in i's frame
    const std::vector<Pose>& of(int i, int j) {
        auto it = poses_.find({i, j});
        if (it != poses_.end()) return it->second;
        auto track = relative_track(sim_, an_.part_of_node[i], an_.part_of_node[j]);
        return poses_
            .emplace(std::make_pair(i, j), densify(track, shape_radius(shape(j)), max_step_))
            .first->second;
    }

  private:
    const Scene& scene_;
    const Simulation& sim_;
    const Analysis& an_;
    double max_step_;
    std::map<std::pair<int, int>, std::vector<Pose>> poses_;
};

// C: parts without a joint that the simulation let collide and touch; O: parts without a joint
// that do not collide but whose sweeps overlap.
void add_contact_and_overlap_edges(const Simulation& sim, const Analysis& an,
                                   const AnalysisParams& params, RelativePoses& poses,
                                   EdgeMap& edges) {
    const int m = part_nodes(an);
    for (int i = 0; i < m; ++i)
        for (int j = i + 1; j < m; ++j) {
            if (edges.count({i, j})) continue;
            int pi = an.part_of_node[i], pj = an.part_of_node[j];
            if (sim.colliding.count({std::min(pi, pj), std::max(pi, pj)})) {
                if (sim.contacts.count({std::min(pi, pj), std::max(pi, pj)}))
                    edges[{i, j}] = Edge{i, j, EdgeKind::C, {}};
                continue;
            }
            if (sweep_overlaps(poses.shape(i), poses.shape(j), poses.of(i, j), params.overlap_area))
                edges[{i, j}] = Edge{i, j, EdgeKind::O, {}};
        }
}

// Erasing: Pj erases Pi if Pi \ sweep(Pj) = ∅ and (Pi, Pj) ∉ H.
void find_erasing(Analysis& an, const AnalysisParams& params, RelativePoses& poses) {
    for (const Edge& e : an.edges) {
        if (e.kind != EdgeKind::O) continue;
        for (auto [i, j] : {std::pair{e.a, e.b}, std::pair{e.b, e.a}}) {
            double left = area(subtract_sweep(poses.shape(i), poses.shape(j), poses.of(i, j)));
            if (left <= params.erase_fraction * area(poses.shape(i))) an.erasing.push_back({j, i});
        }
    }
}

// Whether node j is jointed to a or b at the place of `joint` (it then shares that axle).
bool shares_axle(const Scene& scene, const Analysis& an, const Joint& joint, int j, int a, int b,
                 double axle_diameter) {
    for (const Joint& o : scene.joints) {
        int oa = an.node_of_part(o.a), ob = an.node_of_part(o.b);
        bool touches = (oa == j && (ob == a || ob == b)) || (ob == j && (oa == a || oa == b));
        if (touches && distance(o.anchor, joint.anchor) < axle_diameter) return true;
    }
    return false;
}

// Detachment: Pj's sweep crosses the axle disk of the joint between Pa and Pb.
void find_detaching(const Scene& scene, Analysis& an, const AnalysisParams& params,
                    RelativePoses& poses) {
    const int m = part_nodes(an);
    for (size_t k = 0; k < scene.joints.size(); ++k) {
        const Joint& joint = scene.joints[k];
        int a = an.node_of_part(joint.a), b = an.node_of_part(joint.b);
        if (a < 0 || b < 0 || a == b) continue;
        int frame_node = a == an.chassis ? b : a;  // the joint is fixed in this part's frame
        const Part& fp = scene.parts[an.part_of_node[frame_node]];
        Paths disk{circle(apply_inverse(fp.pose, joint.anchor), 0.5 * params.axle_diameter, 32)};
        for (int j = 0; j < m; ++j) {
            if (j == a || j == b || shares_axle(scene, an, joint, j, a, b, params.axle_diameter))
                continue;
            if (sweep_overlaps(disk, poses.shape(j), poses.of(frame_node, j), params.overlap_area))
                an.detaching.push_back({j, a, b, static_cast<int>(k)});
        }
    }
}

}  // namespace

Analysis analyse(const Scene& scene, const Simulation& sim, const AnalysisParams& params) {
    Analysis an;
    add_nodes(scene, an);
    EdgeMap edges;
    add_joint_edges(scene, an, edges);
    RelativePoses poses(scene, sim, an, params.max_step);
    add_contact_and_overlap_edges(sim, an, params, poses, edges);
    for (auto& [key, e] : edges) an.edges.push_back(e);
    find_erasing(an, params, poses);
    find_detaching(scene, an, params, poses);
    return an;
}

}  // namespace fab::mechanism
