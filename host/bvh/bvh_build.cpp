// Binned SAH builder (Wald 2007, "On fast Construction of SAH-based Bounding Volume
// Hierarchies"), written depth-first straight into the kernel's node layout. docs/BVH.md.
#include "bvh/bvh.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <future>
#include <string>

#include "bvh/bvh_box.hpp"
#include "common/error.hpp"

namespace clshade {

namespace {

struct Prim {
    BvhBox box;
    glm::vec3 centroid;
};

constexpr uint32_t kMaxBins = 64;
// Subtrees at least this large are built on a second thread near the root: below it a
// thread costs more than it saves.
constexpr uint32_t kParallelMinTriangles = 65536;
constexpr uint32_t kParallelLevels = 2;

// ceil(log2(n)) for n >= 1: the fewest halvings that take n triangles down to one.
uint32_t ceil_log2(uint32_t n) {
    return n <= 1 ? 0u : static_cast<uint32_t>(std::bit_width(n - 1u));
}

int widest_axis(const BvhBox& b) {
    const glm::vec3 e = b.hi - b.lo;
    return e.x >= e.y && e.x >= e.z ? 0 : (e.y >= e.z ? 1 : 2);
}

struct Split {
    int axis = -1;        // -1: no split found
    uint32_t bin = 0;     // left side: bins [0, bin)
    double cost = 0;      // SAH cost relative to the node's area (leaf: intersection_cost x n)
};

class Builder {
public:
    Builder(const BvhOptions& options, const std::vector<Prim>& prims, std::vector<uint32_t>& order)
        : options_(options), prims_(prims), order_(order) {}

    // Appends the subtree over order_[begin, end) to `out`, depth-first, with inner nodes'
    // `first` relative to out's start.
    void build(uint32_t begin, uint32_t end, uint32_t depth, std::vector<ClsBvhNode>& out) const {
        BvhBox bounds, centroids;
        for (uint32_t i = begin; i < end; ++i) {
            bounds.grow(prims_[order_[i]].box);
            centroids.grow(prims_[order_[i]].centroid);
        }
        const auto self = static_cast<uint32_t>(out.size());
        out.push_back(ClsBvhNode{bounds.lo.x, bounds.lo.y, bounds.lo.z, bounds.hi.x, bounds.hi.y, bounds.hi.z,
                                 begin, end - begin});
        const uint32_t n = end - begin;
        if (n <= options_.leaf_size) return;

        uint32_t mid = 0;
        // The depth guarantee: a node at depth d with n triangles keeps d + ceil(log2 n) <=
        // kBvhMaxDepth (true at the root, as n < 2^32). Any split keeps it while it is strict;
        // once it is tight only halving keeps it, so the median split takes over.
        const bool must_halve = depth + ceil_log2(n) >= kBvhMaxDepth;
        if (must_halve || options_.split == BvhSplit::Median) {
            mid = median_split(begin, end, centroids);
        } else {
            const Split split = best_sah_split(begin, end, bounds, centroids);
            const double leaf_cost = options_.intersection_cost * double(n);
            if (split.axis < 0) {
                // Every centroid is the same point: no plane separates them. A leaf if allowed,
                // else halve by index (both halves keep the same bounds; depth stays bounded).
                if (n <= options_.max_leaf_size) return;
                mid = begin + n / 2;
            } else if (leaf_cost <= split.cost && n <= options_.max_leaf_size) {
                return;
            } else {
                mid = partition(begin, end, centroids, split);
            }
        }
        out[self].count = 0;
        if (options_.parallel && n >= kParallelMinTriangles && depth < kParallelLevels) {
            std::vector<ClsBvhNode> left, right;
            auto task = std::async(std::launch::async, [&] { build(begin, mid, depth + 1, left); });
            build(mid, end, depth + 1, right);
            task.get();
            append(out, left);
            out[self].first = static_cast<uint32_t>(out.size());
            append(out, right);
        } else {
            build(begin, mid, depth + 1, out);
            out[self].first = static_cast<uint32_t>(out.size());
            build(mid, end, depth + 1, out);
        }
    }

private:
    static void append(std::vector<ClsBvhNode>& out, const std::vector<ClsBvhNode>& part) {
        const auto base = static_cast<uint32_t>(out.size());
        for (ClsBvhNode node : part) {
            if (node.count == 0) node.first += base;  // inner: child index; leaves index triangles
            out.push_back(node);
        }
    }

    uint32_t bin_of(glm::vec3 c, const BvhBox& centroids, int axis, double scale) const {
        // In double: an extent of a few denormals would make bins/extent overflow in float.
        const double x = (double(c[axis]) - double(centroids.lo[axis])) * scale;
        return std::min(options_.bins - 1, static_cast<uint32_t>(x));
    }

    Split best_sah_split(uint32_t begin, uint32_t end, const BvhBox& bounds, const BvhBox& centroids) const {
        Split best;
        const uint32_t bins = options_.bins;
        const double parent_area = bounds.half_area();
        for (int axis = 0; axis < 3; ++axis) {
            const double extent = double(centroids.hi[axis]) - double(centroids.lo[axis]);
            if (!(extent > 0.0)) continue;
            const double scale = double(bins) / extent;
            std::array<BvhBox, kMaxBins> box{};
            std::array<uint32_t, kMaxBins> count{};
            for (uint32_t i = begin; i < end; ++i) {
                const Prim& p = prims_[order_[i]];
                const uint32_t b = bin_of(p.centroid, centroids, axis, scale);
                box[b].grow(p.box);
                ++count[b];
            }
            // right_cost[b]: area x count of bins [b, bins).
            std::array<double, kMaxBins> right_cost{};
            std::array<uint32_t, kMaxBins> right_count{};
            BvhBox r;
            uint32_t rn = 0;
            for (uint32_t b = bins - 1; b >= 1; --b) {
                r.grow(box[b]);
                rn += count[b];
                right_cost[b] = r.half_area() * double(rn);
                right_count[b] = rn;
            }
            BvhBox l;
            uint32_t ln = 0;
            for (uint32_t b = 1; b < bins; ++b) {
                l.grow(box[b - 1]);
                ln += count[b - 1];
                if (ln == 0 || right_count[b] == 0) continue;
                // A zero-area parent (all triangles on one point or segment) divides by 1
                // instead: every candidate then costs the same and the first one wins.
                const double area = parent_area > 0.0 ? parent_area : 1.0;
                const double cost = options_.traversal_cost +
                                    options_.intersection_cost * (l.half_area() * double(ln) + right_cost[b]) / area;
                if (best.axis < 0 || cost < best.cost) best = {axis, b, cost};
            }
        }
        return best;
    }

    uint32_t partition(uint32_t begin, uint32_t end, const BvhBox& centroids, const Split& split) const {
        const double scale = double(options_.bins) / (double(centroids.hi[split.axis]) - double(centroids.lo[split.axis]));
        auto it = std::partition(order_.begin() + begin, order_.begin() + end, [&](uint32_t t) {
            return bin_of(prims_[t].centroid, centroids, split.axis, scale) < split.bin;
        });
        return static_cast<uint32_t>(it - order_.begin());
    }

    // Halves the range at the median centroid along the widest centroid axis, ties broken
    // by triangle index so that the result does not depend on the sort's implementation.
    uint32_t median_split(uint32_t begin, uint32_t end, const BvhBox& centroids) const {
        const uint32_t mid = begin + (end - begin) / 2;
        const int axis = widest_axis(centroids);
        if (centroids.hi[axis] > centroids.lo[axis]) {
            std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                             [&](uint32_t a, uint32_t b) {
                                 const float ca = prims_[a].centroid[axis], cb = prims_[b].centroid[axis];
                                 return ca < cb || (ca == cb && a < b);
                             });
        }
        return mid;
    }

    const BvhOptions& options_;
    const std::vector<Prim>& prims_;
    std::vector<uint32_t>& order_;
};

void check_options(const BvhOptions& o) {
    if (o.bins < 2 || o.bins > kMaxBins)
        throw InputError("BVH: bins must be in [2, " + std::to_string(kMaxBins) + "], got " + std::to_string(o.bins));
    if (o.leaf_size < 1 || o.max_leaf_size < o.leaf_size)
        throw InputError("BVH: need 1 <= leaf_size <= max_leaf_size");
    if (!(o.traversal_cost >= 0.0f) || !(o.intersection_cost > 0.0f) || !std::isfinite(o.traversal_cost) ||
        !std::isfinite(o.intersection_cost))
        throw InputError("BVH: SAH costs must be finite, intersection_cost > 0");
}

std::vector<Prim> primitives(const Scene& scene) {
    std::vector<Prim> prims(scene.triangles.size());
    for (size_t t = 0; t < scene.triangles.size(); ++t) {
        const glm::uvec3 tri = scene.triangles[t];
        Prim& p = prims[t];
        for (int k = 0; k < 3; ++k) {
            if (tri[k] >= scene.positions.size())
                throw InputError("BVH: triangle " + std::to_string(t) + " uses vertex " + std::to_string(tri[k]) +
                                 " of " + std::to_string(scene.positions.size()));
            const glm::vec3 v = scene.positions[tri[k]];
            if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
                throw InputError("BVH: vertex " + std::to_string(tri[k]) + " of triangle " + std::to_string(t) +
                                 " is not finite");
            p.box.grow(v);
        }
        // The box centre, not the vertex mean: it is exact-ish and lies inside the box.
        p.centroid = 0.5f * p.box.lo + 0.5f * p.box.hi;
    }
    return prims;
}

}  // namespace

Bvh build_bvh(const Scene& scene, const BvhOptions& options) {
    check_options(options);
    if (scene.triangles.size() >= std::numeric_limits<uint32_t>::max())
        throw InputError("BVH: more than 2^32 - 1 triangles");
    Bvh bvh;
    if (scene.triangles.empty()) {
        const float inf = std::numeric_limits<float>::infinity();
        bvh.nodes.push_back(ClsBvhNode{inf, inf, inf, -inf, -inf, -inf, 0, 0});
        return bvh;
    }
    const std::vector<Prim> prims = primitives(scene);
    std::vector<uint32_t> order(prims.size());
    for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
    // About 2n/leaf_size nodes: reserving avoids regrowing a 60 MB vector at 1M triangles.
    bvh.nodes.reserve(2 * prims.size() / std::max(1u, options.leaf_size) + 1);
    Builder(options, prims, order).build(0, static_cast<uint32_t>(order.size()), 0, bvh.nodes);

    bvh.triangles.resize(order.size());
    for (size_t i = 0; i < order.size(); ++i) {
        const glm::uvec3 tri = scene.triangles[order[i]];
        const glm::vec3 a = scene.positions[tri.x], b = scene.positions[tri.y], c = scene.positions[tri.z];
        bvh.triangles[i] = ClsTriangle{a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z, order[i]};
    }
    return bvh;
}

}  // namespace clshade
