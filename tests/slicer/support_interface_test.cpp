// Support interface layers (support_material_interface_layers): dense layers right under the
// contact, sparse base support below them.
#include <gtest/gtest.h>

#include "slicer/flow.h"
#include "slicer/slice_pipeline.h"
#include "test_util.h"

namespace fab::slicer {
namespace {

using test::box_mesh;

struct RoleLength {
    double base = 0, interface = 0;
};

// Support extrusion length per layer for the slab over a pillar, layer 0.2 mm.
// With `plate`, the pillar stands on a 30 x 30 x 1 plate (wider than the support disks round
// the slab) and the support stands on the plate.
std::vector<RoleLength> support_lengths(int interface_layers, int& first_slab_layer,
                                        bool plate = false, int bottom_layers = -1) {
    Model m = test::model_of(box_mesh({8, 8, 0}, {12, 12, 5}));
    m.volumes.push_back({"slab", 1, 0, box_mesh({0, 0, 5}, {20, 20, 6})});
    if (plate) m.volumes.push_back({"plate", 1, 0, box_mesh({-5, -5, 0}, {25, 25, 1})});
    PrintSettings s;
    s.layer_height = 0.2;
    s.first_layer_height = {0.2, false};
    s.support_material = true;
    s.support_material_interface_layers = interface_layers;
    s.support_material_bottom_interface_layers = bottom_layers;
    SliceOptions o;
    o.write_gcode = false;
    SliceResult r = slice(m, s, o);
    std::vector<RoleLength> out(r.layers.size());
    first_slab_layer = -1;
    for (size_t k = 0; k < r.layers.size(); ++k) {
        if (first_slab_layer < 0 && r.layers[k].z > 5.0 + 1e-9) first_slab_layer = int(k);
        for (const ExtrusionPath& e : r.layers[k].paths) {
            double len = perimeter(e.polyline);
            if (!e.closed) len -= distance(e.polyline.back(), e.polyline.front());
            if (e.role == Role::SupportMaterial) out[k].base += len;
            if (e.role == Role::SupportMaterialInterface) out[k].interface += len;
        }
    }
    return out;
}

TEST(SupportInterface, ThreeDenseLayersUnderTheContactSparseBelow) {
    int top = -1;
    std::vector<RoleLength> with = support_lengths(3, top);
    ASSERT_GT(top, 5);
    // contact distance 0.2 = one empty layer under the slab; the three below are interface
    EXPECT_EQ(with[size_t(top - 1)].interface + with[size_t(top - 1)].base, 0.0);
    // the overhang (20 x 20 less the 4 x 4 pillar and its xy gap) filled solid: its area over
    // the line spacing of a 0.4 mm bead (spacing 0.357 mm)
    const double spacing = Flow{0.4, 0.2}.spacing();
    const double solid = (400 - 5.0 * 5.0) / spacing;
    for (int k = top - 4; k <= top - 2; ++k) {
        EXPECT_GT(with[size_t(k)].interface, 0.85 * solid) << "layer " << k;
        EXPECT_LT(with[size_t(k)].interface, 1.10 * solid) << "layer " << k;
    }
    // below: sparse support (lines 2.5 mm apart), no interface
    EXPECT_EQ(with[size_t(top - 5)].interface, 0.0);
    EXPECT_GT(with[size_t(top - 5)].base, 0.0);
    EXPECT_LT(with[size_t(top - 5)].base, 0.35 * solid);
    // without interface layers every support layer is sparse
    std::vector<RoleLength> without = support_lengths(0, top);
    for (const RoleLength& l : without) EXPECT_EQ(l.interface, 0.0);
    EXPECT_LT(without[size_t(top - 2)].base, 0.35 * solid);
}

TEST(SupportInterface, SupportStandingOnTheObjectStartsWithDenseLayers) {
    int top = -1;
    std::vector<RoleLength> on = support_lengths(3, top, true);
    // the plate ends at z = 1 (layer 4, layers of 0.2 from 0.2): layers 5-7 are bottom
    // interface, 8 is sparse
    const double solid = (400 - 5.0 * 5.0) / Flow{0.4, 0.2}.spacing();
    for (int k = 0; k <= 4; ++k) EXPECT_EQ(on[size_t(k)].interface + on[size_t(k)].base, 0.0);
    for (int k = 5; k <= 7; ++k) EXPECT_GT(on[size_t(k)].interface, 0.85 * solid) << k;
    EXPECT_EQ(on[8].interface, 0.0);
    EXPECT_GT(on[8].base, 0.0);
    // bottom interface layers 0: sparse right on the plate, the top interfaces stay
    std::vector<RoleLength> off = support_lengths(3, top, true, 0);
    EXPECT_EQ(off[5].interface, 0.0);
    EXPECT_GT(off[5].base, 0.0);
    EXPECT_GT(off[size_t(top - 2)].interface, 0.85 * solid);
}

}  // namespace
}  // namespace fab::slicer
