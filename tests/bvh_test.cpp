// The BVH builder: structure valid for random soups, tessellated spheres and degenerate
// sets; depth bounded whatever the input; deterministic; SAH better than a median split;
// the kernel's stack as deep as the builder's bound on every device.
#include "bvh/bvh.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "bvh/bvh_box.hpp"
#include "bvh/bvh_validate.hpp"
#include "bvh/ray_tracer.hpp"
#include "bvh/wide_bvh.hpp"
#include "bvh/wide_bvh_validate.hpp"
#include "common/error.hpp"
#include "support/devices.hpp"
#include "support/test_scenes.hpp"

namespace clshade {
namespace {

using test::add_triangle;

// Triangles of random size (1e-4 to 1 of the box) and orientation in [-10, 10]^3.
Scene random_soup(uint32_t count, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> pos(-10.0f, 10.0f), dir(-1.0f, 1.0f), lg(-4.0f, 0.0f);
    Scene s;
    for (uint32_t i = 0; i < count; ++i) {
        const glm::vec3 c(pos(rng), pos(rng), pos(rng));
        const float size = 20.0f * std::pow(10.0f, lg(rng));
        add_triangle(s, c, c + size * glm::vec3(dir(rng), dir(rng), dir(rng)),
                     c + size * glm::vec3(dir(rng), dir(rng), dir(rng)));
    }
    return s;
}

void expect_valid(const Bvh& bvh, const Scene& scene) {
    const auto problems = bvh_problems(bvh, scene);
    for (const auto& p : problems) ADD_FAILURE() << p;
    EXPECT_LE(bvh_stats(bvh).depth, kBvhMaxDepth);
}

bool same_bytes(const Bvh& a, const Bvh& b) {
    return a.nodes.size() == b.nodes.size() && a.triangles.size() == b.triangles.size() &&
           std::memcmp(a.nodes.data(), b.nodes.data(), a.nodes.size() * sizeof(ClsBvhNode)) == 0 &&
           std::memcmp(a.triangles.data(), b.triangles.data(), a.triangles.size() * sizeof(ClsTriangle)) == 0;
}

TEST(Bvh, RandomSoupsAreValid) {
    for (uint32_t count : {2u, 3u, 5u, 17u, 100u, 1000u, 20000u}) {
        SCOPED_TRACE(count);
        const Scene s = random_soup(count, count);
        const Bvh bvh = build_bvh(s);
        expect_valid(bvh, s);
        EXPECT_LE(bvh_stats(bvh).max_leaf_size, BvhOptions{}.max_leaf_size);
    }
}

TEST(Bvh, SpheresAndLightingSceneAreValid) {
    const Scene s = test::lighting_test_scene();
    expect_valid(build_bvh(s), s);
    Scene spheres;
    for (int i = 0; i < 4; ++i) test::append_uv_sphere(spheres, glm::vec3(3.0f * float(i), 0, 0), 1.0f, 64, 32, 0);
    expect_valid(build_bvh(spheres), spheres);
}

TEST(Bvh, EmptySceneGivesOneNodeThatEveryRayMisses) {
    const Scene s;
    const Bvh bvh = build_bvh(s);
    ASSERT_EQ(bvh.nodes.size(), 1u);
    EXPECT_TRUE(is_empty(bvh));
    EXPECT_EQ(bvh.nodes[0].count, 0u);
    EXPECT_EQ(bvh.nodes[0].first, 0u);
    EXPECT_GT(bvh.nodes[0].min_x, bvh.nodes[0].max_x);
    expect_valid(bvh, s);
}

TEST(Bvh, OneTriangleIsOneLeaf) {
    Scene s;
    add_triangle(s, {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    const Bvh bvh = build_bvh(s);
    ASSERT_EQ(bvh.nodes.size(), 1u);
    EXPECT_EQ(bvh.nodes[0].count, 1u);
    expect_valid(bvh, s);
}

TEST(Bvh, IdenticalCentroidsSplitByIndex) {
    // 1000 copies of one triangle (and of one point): no plane separates them, so nodes
    // over max_leaf_size are halved by index until they fit.
    for (bool point : {false, true}) {
        Scene s;
        for (int i = 0; i < 1000; ++i)
            point ? add_triangle(s, {1, 2, 3}, {1, 2, 3}, {1, 2, 3}) : add_triangle(s, {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
        const Bvh bvh = build_bvh(s);
        expect_valid(bvh, s);
        const BvhStats st = bvh_stats(bvh);
        EXPECT_LE(st.max_leaf_size, BvhOptions{}.max_leaf_size);
        EXPECT_LE(st.depth, 10u);  // halving 1000 to <= 16 takes 6 levels
    }
}

TEST(Bvh, ZeroAreaTrianglesAreKept) {
    Scene s = random_soup(500, 7);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> pos(-5.0f, 5.0f);
    for (int i = 0; i < 300; ++i) {
        const glm::vec3 a(pos(rng), pos(rng), pos(rng)), b(pos(rng), pos(rng), pos(rng));
        add_triangle(s, a, a, a);                   // a point
        add_triangle(s, a, b, 0.5f * (a + b));      // a segment
    }
    expect_valid(build_bvh(s), s);
}

TEST(Bvh, DepthStaysBoundedForAdversarialInput) {
    // Triangles at x = 2^i: each SAH split peels off the largest, which would make a chain
    // 3000 deep; the builder must switch to halving in time.
    Scene s;
    for (int i = 0; i < 3000; ++i) {
        const float x = std::ldexp(1.0f, i % 250 - 125) * (1.0f + float(i / 250) * 1e-3f);
        add_triangle(s, {x, 0, 0}, {x * 1.0001f, 1e-30f, 0}, {x, 0, 1e-30f});
    }
    const Bvh bvh = build_bvh(s);
    expect_valid(bvh, s);
    EXPECT_LE(bvh_stats(bvh).depth, kBvhMaxDepth);
    // Its wide collapse stays within the depth the wide kernel's stack is sized for.
    const WideBvh wide = collapse_bvh(bvh);
    for (const auto& p : wide_bvh_problems(wide, bvh)) ADD_FAILURE() << p;
    EXPECT_LE(wide.depth, kBvhMaxDepth);
}

// ---- the 8-wide collapse -------------------------------------------------------------------

// The SAH cost of a collapse's inner nodes: the half areas of its wide nodes' boxes (the root's,
// and every inner child's), in double. The leaves are the binary BVH's whatever the collapse.
double wide_node_area(const WideBvh& wide, const Bvh& bvh) {
    double area = box_of(bvh.nodes[0]).half_area();
    for (const ClsWideNode& n : wide.nodes)
        for (int k = 0; k < CLS_WIDE_ARITY; ++k) {
            if (n.first[k] == CLS_WIDE_EMPTY || n.count[k] > 0) continue;
            BvhBox b;
            b.grow(glm::vec3(n.lo_x[k], n.lo_y[k], n.lo_z[k]));
            b.grow(glm::vec3(n.hi_x[k], n.hi_y[k], n.hi_z[k]));
            area += b.half_area();
        }
    return area;
}

// The greedy rule the collapse used before (Wald et al. 2008; Embree's BVH8 from BVH2): while a
// node has fewer than 8 children, the inner child of largest area opens. Returns the wide
// nodes it makes under binary node `root`, and adds their areas to `area`.
size_t greedy_wide_nodes(const Bvh& bvh, uint32_t root, double* area = nullptr) {
    const auto leaf = [&](uint32_t n) { return bvh.nodes[n].count > 0; };
    if (area) *area += box_of(bvh.nodes[root]).half_area();
    if (leaf(root)) return 1;
    std::vector<uint32_t> children = {root + 1, bvh.nodes[root].first};
    while (children.size() < CLS_WIDE_ARITY) {
        size_t best = children.size();
        double best_area = -1;
        for (size_t k = 0; k < children.size(); ++k)
            if (!leaf(children[k]) && box_of(bvh.nodes[children[k]]).half_area() > best_area)
                best = k, best_area = box_of(bvh.nodes[children[k]]).half_area();
        if (best == children.size()) break;
        const uint32_t n = children[best];
        children[best] = n + 1;
        children.insert(children.begin() + std::ptrdiff_t(best) + 1, bvh.nodes[n].first);
    }
    size_t nodes = 1;
    for (uint32_t c : children)
        if (!leaf(c)) nodes += greedy_wide_nodes(bvh, c, area);
    return nodes;
}

// The collapse sums its costs in float, the test in double. A float sum of n positive terms is
// within n 2^-24 of the exact one, relatively; the sums here have fewer terms than the largest
// tree has binary nodes (about 14,000), so 14,000 x 2^-24 = 8.3e-4 < 1e-3 covers the rounding,
// and any cut that much cheaper than the collapse's would be a real miss.
constexpr double kFloatSumSlack = 1e-3;
// The spheres' collapse has at most this fraction of the greedy rule's nodes (measured: 0.6 on
// the 1M-triangle sphere grid of bench rays; a regression to the greedy rule gives 1).
constexpr double kDpNodesAtMost = 0.8;

void expect_valid_wide(const Bvh& bvh) {
    const WideBvh wide = collapse_bvh(bvh);
    for (const auto& p : wide_bvh_problems(wide, bvh)) ADD_FAILURE() << p;
}

TEST(WideBvh, CollapsesRandomSoupsAndSpheres) {
    for (uint32_t count : {2u, 3u, 5u, 17u, 100u, 1000u, 20000u}) {
        SCOPED_TRACE(count);
        expect_valid_wide(build_bvh(random_soup(count, count)));
    }
    Scene spheres;
    for (int i = 0; i < 4; ++i) test::append_uv_sphere(spheres, glm::vec3(3.0f * float(i), 0, 0), 1.0f, 64, 32, 0);
    const Bvh bvh = build_bvh(spheres);
    expect_valid_wide(bvh);
    // The tree is far shallower than the binary one, and its nodes are fuller than the greedy
    // rule's (most children of the greedy collapse's lowest nodes are leaves, few of them).
    const WideBvh wide = collapse_bvh(bvh);
    size_t slots = 0;
    for (const ClsWideNode& n : wide.nodes)
        for (int k = 0; k < CLS_WIDE_ARITY; ++k) slots += n.first[k] != CLS_WIDE_EMPTY;
    EXPECT_LT(double(wide.nodes.size()), kDpNodesAtMost * double(greedy_wide_nodes(bvh, 0)));
    std::printf("    %zu wide nodes, %.2f children each, depth %u (binary %u), %.2f block slots per triangle\n",
                wide.nodes.size(), double(slots) / double(wide.nodes.size()), wide.depth, bvh_stats(bvh).depth,
                double(wide.slot_triangle.size()) / double(bvh.triangles.size()));
    EXPECT_LT(wide.depth, bvh_stats(bvh).depth / 2);
}

// The collapse's cut is the cheapest of all: on BVHs small enough to try every set of inner
// nodes as the wide nodes (each must then hold at most 8 children), none has a smaller area.
TEST(WideBvh, CollapseIsTheCheapestCutOfSmallTrees) {
    for (uint32_t seed = 1; seed <= 12; ++seed) {
        SCOPED_TRACE(seed);
        const Bvh bvh = build_bvh(random_soup(18 + 3 * seed, seed));
        std::vector<uint32_t> inner;
        for (uint32_t n = 1; n < bvh.nodes.size(); ++n)
            if (bvh.nodes[n].count == 0) inner.push_back(n);
        ASSERT_LE(inner.size(), 20u) << "too many subsets to try";
        std::vector<char> is_wide(bvh.nodes.size());
        double best = std::numeric_limits<double>::infinity();
        for (uint32_t set = 0; set < (1u << inner.size()); ++set) {
            std::fill(is_wide.begin(), is_wide.end(), 0);
            is_wide[0] = 1;
            double area = box_of(bvh.nodes[0]).half_area();
            for (size_t i = 0; i < inner.size(); ++i)
                if (set >> i & 1u) is_wide[inner[i]] = 1, area += box_of(bvh.nodes[inner[i]]).half_area();
            // Every wide node's children: the first leaves or wide nodes below it.
            bool fits = true;
            for (uint32_t w = 0; w < bvh.nodes.size() && fits; ++w) {
                if (!is_wide[w]) continue;
                size_t children = 0;
                std::vector<uint32_t> open = {w + 1, bvh.nodes[w].first};
                while (!open.empty()) {
                    const uint32_t n = open.back();
                    open.pop_back();
                    if (bvh.nodes[n].count > 0 || is_wide[n]) {
                        ++children;
                    } else {
                        open.push_back(n + 1);
                        open.push_back(bvh.nodes[n].first);
                    }
                }
                fits = children <= CLS_WIDE_ARITY;
            }
            if (fits) best = std::min(best, area);
        }
        const WideBvh wide = collapse_bvh(bvh);
        for (const auto& p : wide_bvh_problems(wide, bvh)) ADD_FAILURE() << p;
        EXPECT_LE(wide_node_area(wide, bvh), best * (1 + kFloatSumSlack));
        EXPECT_GE(wide_node_area(wide, bvh), best * (1 - kFloatSumSlack));
    }
}

// On larger trees: never worse than the greedy rule (that it makes fewer nodes on the spheres is
// CollapsesRandomSoupsAndSpheres' check).
TEST(WideBvh, CollapseCostsNoMoreThanTheGreedyRule) {
    Scene spheres;
    for (int i = 0; i < 4; ++i)
        test::append_uv_sphere(spheres, glm::vec3(3.0f * float(i), 0, 0), 1.0f, 64, 32, 0);
    for (const Scene& s : {random_soup(3000, 5), random_soup(20000, 6), spheres}) {
        const Bvh bvh = build_bvh(s);
        double greedy = 0;
        const size_t greedy_nodes = greedy_wide_nodes(bvh, 0, &greedy);
        const WideBvh wide = collapse_bvh(bvh);
        std::printf("    %zu triangles: %zu wide nodes, area %.4g (greedy rule: %zu, %.4g)\n",
                    s.triangles.size(), wide.nodes.size(), wide_node_area(wide, bvh), greedy_nodes, greedy);
        EXPECT_LE(wide_node_area(wide, bvh), greedy * (1 + kFloatSumSlack));
    }
}

TEST(WideBvh, EmptySceneAndOneTriangle) {
    const Bvh none = build_bvh(Scene{});
    const WideBvh empty = collapse_bvh(none);
    ASSERT_EQ(empty.nodes.size(), 1u);
    for (int k = 0; k < CLS_WIDE_ARITY; ++k) EXPECT_EQ(empty.nodes[0].first[k], CLS_WIDE_EMPTY);
    expect_valid_wide(none);
    Scene s;
    add_triangle(s, {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    const Bvh one = build_bvh(s);
    const WideBvh wide = collapse_bvh(one);
    ASSERT_EQ(wide.nodes.size(), 1u);  // the root holds the single leaf
    EXPECT_EQ(wide.nodes[0].count[0], 1u);
    expect_valid_wide(one);
}

TEST(WideBvh, Deterministic) {
    const Bvh bvh = build_bvh(random_soup(5000, 9));
    const WideBvh a = collapse_bvh(bvh), b = collapse_bvh(bvh);
    ASSERT_EQ(a.nodes.size(), b.nodes.size());
    EXPECT_EQ(std::memcmp(a.nodes.data(), b.nodes.data(), a.nodes.size() * sizeof(ClsWideNode)), 0);
}

TEST(Bvh, DeterministicAndTheSameOnOneOrTwoThreads) {
    const Scene s = random_soup(100000, 11);  // above the parallel threshold
    BvhOptions serial;
    serial.parallel = false;
    const Bvh a = build_bvh(s), b = build_bvh(s), c = build_bvh(s, serial);
    EXPECT_TRUE(same_bytes(a, b));
    EXPECT_TRUE(same_bytes(a, c));
    expect_valid(a, s);
}

TEST(Bvh, SahCostsLessThanMedianSplit) {
    const Scene s = test::lighting_test_scene();
    BvhOptions median;
    median.split = BvhSplit::Median;
    const BvhStats sah = bvh_stats(build_bvh(s)), med = bvh_stats(build_bvh(s, median));
    EXPECT_LT(sah.sah_cost, med.sah_cost);
    std::cout << "SAH cost: binned SAH " << sah.sah_cost << ", median split " << med.sah_cost << '\n';
}

TEST(Bvh, RejectsBadInput) {
    Scene s;
    add_triangle(s, {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    Scene out_of_range = s;
    out_of_range.triangles[0].z = 7;
    EXPECT_THROW(build_bvh(out_of_range), InputError);
    Scene nan = s;
    nan.positions[1].y = std::numeric_limits<float>::quiet_NaN();
    EXPECT_THROW(build_bvh(nan), InputError);
    Scene inf = s;
    inf.positions[2].x = std::numeric_limits<float>::infinity();
    EXPECT_THROW(build_bvh(inf), InputError);
    BvhOptions bad;
    bad.bins = 1;
    EXPECT_THROW(build_bvh(s, bad), InputError);
    bad = {};
    bad.max_leaf_size = 2;  // below leaf_size
    EXPECT_THROW(build_bvh(s, bad), InputError);
}

class BvhOnDevice : public test::OnEachDevice {};

TEST_P(BvhOnDevice, KernelStackHoldsTheDeepestTree) {
    Scene s;
    add_triangle(s, {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    RayTracer tracer(compute(), build_bvh(s));
    EXPECT_EQ(tracer.device_stack_size(), kBvhMaxDepth);
}

INSTANTIATE_TEST_SUITE_P(AllDevices, BvhOnDevice, testing::ValuesIn(test::test_devices()), test::device_test_name);

}  // namespace
}  // namespace clshade
