#include "bench/ray_bench.hpp"

#include <algorithm>
#include <atomic>
#include <iomanip>
#include <memory>
#include <thread>

#include "bench/bench_timing.hpp"
#include "bench/ray_bench_embree.hpp"
#include "bench/ray_bench_scenes.hpp"
#include "bvh/bvh.hpp"
#include "bvh/bvh_validate.hpp"
#include "bvh/ray_tracer.hpp"
#include "bvh/wide_bvh.hpp"
#include "cl/compute_context.hpp"
#include "cl/device.hpp"
#include "reference/ray_reference.hpp"

namespace clshade {

namespace {

// Median wall time of `repeats` runs of `body` (which waits for its own work), in ms.
template <class Body>
double median_ms(unsigned repeats, Body&& body) {
    return time_repeats(repeats, body).median_ms;
}

// Runs body(begin, end) over [0, count) on `threads` threads, each taking the next chunk of
// kChunkRays until none is left. Rays in pixel order cost very different amounts from one part
// of the image to another (sky, floor, spheres), so halves fixed in advance leave one thread
// idle while the other finishes: that made two-threaded Embree look slower than it is.
template <class Body>
void parallel_chunks(size_t count, unsigned threads, Body&& body) {
    if (threads <= 1) {
        body(size_t(0), count);
        return;
    }
    constexpr size_t kChunkRays = 1024;  // a few hundred microseconds of work: claiming is free
    std::atomic<size_t> next{0};
    const auto worker = [&] {
        for (size_t b; (b = next.fetch_add(kChunkRays)) < count;) body(b, std::min(count, b + kChunkRays));
    };
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (auto& th : pool) th.join();
}

size_t count_hits(const std::vector<RayHit>& h) {
    return size_t(std::count_if(h.begin(), h.end(), [](const RayHit& x) { return x.hit(); }));
}
size_t count_hits(const std::vector<uint8_t>& h) {
    return size_t(std::count(h.begin(), h.end(), uint8_t(1)));
}

struct Bench {
    const RayBenchOptions& options;
    std::ostream& log;
    ComputeContext& compute;
    RayBenchResult& result;
    unsigned cores = std::max(1u, std::thread::hardware_concurrency());

    void add(const std::string& scene, const std::string& rays, const std::string& query, const std::string& tracer,
             size_t count, unsigned threads, double ms, size_t hits) {
        RayBenchCase c{scene, rays, query, tracer, count, threads, ms, hits};
        log << "  " << scene << " / " << rays << " / " << query << " / " << tracer << ": " << std::fixed
            << std::setprecision(2) << c.mrays_per_s() << " Mrays/s\n";
        result.cases.push_back(c);
    }

    // A kernel variant: a traversal and the build flags it was compiled with.
    struct KernelVariant {
        std::string label;
        std::unique_ptr<RayTracer> tracer;
    };

    void time_kernel(const std::string& name, const std::string& kind, const std::string& label, RayTracer& tracer,
                     const DeviceRays& d, size_t count, std::vector<RayHit>* hits_out) {
        tracer.launch_closest(d);  // warm-up: the first launch compiles the work-group
        compute.queue().finish();
        double ms = median_ms(options.repeats, [&] {
            tracer.launch_closest(d);
            compute.queue().finish();
        });
        std::vector<RayHit> kernel_hits = tracer.read_closest(d);
        add(name, kind, "closest", label, count, 0, ms, count_hits(kernel_hits));
        tracer.launch_any(d);
        compute.queue().finish();
        ms = median_ms(options.repeats, [&] {
            tracer.launch_any(d);
            compute.queue().finish();
        });
        add(name, kind, "any", label, count, 0, ms, count_hits(tracer.read_any(d)));
        if (hits_out) *hits_out = std::move(kernel_hits);
    }

    // Every tracer over the same rays; returns the first kernel's closest hits (for bounces).
    std::vector<RayHit> run(const std::string& name, const Scene& scene, const Bvh& bvh,
                            std::vector<KernelVariant>& kernels, const EmbreeTracer* embree,
                            const std::vector<Ray>& rays, const std::string& kind) {
        std::vector<RayHit> kernel_hits;
        for (KernelVariant& k : kernels) {
            const DeviceRays d = k.tracer->upload(rays);
            time_kernel(name, kind, k.label, *k.tracer, d, rays.size(), kernel_hits.empty() ? &kernel_hits : nullptr);
        }
        double ms = 0;
        if (embree) {
            std::vector<RayHit> hits(rays.size());
            std::vector<uint8_t> occluded(rays.size());
            for (unsigned threads : {1u, cores}) {
                const std::string label = ", " + std::to_string(threads) + (threads == 1 ? " thread" : " threads");
                ms = median_ms(options.repeats, [&] {
                    parallel_chunks(rays.size(), threads, [&](size_t b, size_t e) { embree->closest(rays, b, e, hits); });
                });
                add(name, kind, "closest", "embree rtcIntersect1" + label, rays.size(), threads, ms, count_hits(hits));
                ms = median_ms(options.repeats, [&] {
                    parallel_chunks(rays.size(), threads, [&](size_t b, size_t e) { embree->any(rays, b, e, occluded); });
                });
                add(name, kind, "any", "embree rtcOccluded1" + label, rays.size(), threads, ms, count_hits(occluded));
                if (cores == 1) break;
            }
        }
        if (options.reference) {
            std::vector<RayHit> hits(rays.size());
            ms = median_ms(1, [&] {
                parallel_chunks(rays.size(), cores, [&](size_t b, size_t e) {
                    for (size_t i = b; i < e; ++i) {
                        const ReferenceHit h = reference_closest_hit(scene, bvh, rays[i]);
                        hits[i] = h.hit ? RayHit{float(h.t), h.triangle, float(h.b1), float(h.b2)} : RayHit{};
                    }
                });
            });
            add(name, kind, "closest", "double reference, " + std::to_string(cores) + " threads", rays.size(), cores,
                ms, count_hits(hits));
        }
        return kernel_hits;
    }

    void scene(const std::string& name, const Scene& scene, const Bvh& bvh) {
        log << name << ": " << scene.triangles.size() << " triangles\n";
        const std::string device = "kernel (" + result.device + ")";
        std::vector<KernelVariant> kernels;
        kernels.push_back({device + " wide8", std::make_unique<RayTracer>(compute, bvh, BuildConfig{}, BvhLayout::Wide)});
        kernels.push_back(
            {device + " wide8 packets", std::make_unique<RayTracer>(compute, bvh, BuildConfig{},
                                                                    BvhLayout::Wide, RayGrouping::Packets)});
        kernels.push_back({device + " binary", std::make_unique<RayTracer>(compute, bvh, BuildConfig{}, BvhLayout::Binary)});
        if (options.build_option_variants) {
            BuildConfig daz, mad, nsz;
            daz.denormals_are_zero = true;
            mad.mad_enable = true;
            nsz.no_signed_zeros = true;
            for (const auto& [flag, config] : {std::pair{"-cl-denorms-are-zero", daz}, std::pair{"-cl-mad-enable", mad},
                                               std::pair{"-cl-no-signed-zeros", nsz}})
                kernels.push_back({device + " wide8 " + flag,
                                   std::make_unique<RayTracer>(compute, bvh, config, BvhLayout::Wide)});
        }
        std::string why_not;
        const std::unique_ptr<EmbreeTracer> embree = EmbreeTracer::open(scene, why_not);
        result.embree = embree ? embree->version() + " (libembree3.so.3, loaded at run time)" : why_not;
        const std::vector<Ray> primary = camera_rays(scene, options.width, options.height);
        const std::vector<RayHit> hits = run(name, scene, bvh, kernels, embree.get(), primary, "camera");
        const std::vector<Ray> bounce = diffuse_bounce_rays(scene, primary, hits, 1);
        run(name, scene, bvh, kernels, embree.get(), bounce, "diffuse bounce");
    }
};

}  // namespace

RayBenchResult run_ray_benchmark(const RayBenchOptions& options, std::ostream& log) {
    RayBenchResult result;
    ComputeContext compute(choose_device(options.device));
    result.device = compute.info().name;
    Bench bench{options, log, compute, result};

    const Scene cornell = cornell_box_scene();
    bench.scene("cornell", cornell, build_bvh(cornell));

    log << "building the large scene\n";
    const Scene spheres = sphere_grid_scene(options.spheres_per_side);
    result.large_triangles = spheres.triangles.size();
    BvhOptions serial;
    serial.parallel = false;
    Bvh bvh;
    result.build_ms_parallel = median_ms(3, [&] { bvh = build_bvh(spheres); });
    result.build_ms_serial = median_ms(3, [&] { bvh = build_bvh(spheres, serial); });
    const BvhStats stats = bvh_stats(bvh);
    result.large_nodes = stats.nodes;
    result.large_depth = stats.depth;
    result.large_sah_cost = stats.sah_cost;
    WideBvh wide;
    result.collapse_ms = median_ms(3, [&] { wide = collapse_bvh(bvh); });
    result.large_wide_nodes = wide.nodes.size();
    for (const ClsWideNode& n : wide.nodes)
        for (int k = 0; k < CLS_WIDE_ARITY; ++k) result.large_wide_children += n.first[k] != CLS_WIDE_EMPTY;
    result.large_wide_depth = wide.depth;
    log << "  build_bvh: " << result.build_ms_parallel << " ms (2 threads at the top), " << result.build_ms_serial
        << " ms (1 thread)\n";
    bench.scene("spheres", spheres, bvh);
    return result;
}

void print_ray_table(std::ostream& out, const RayBenchResult& r) {
    out << "device: " << r.device << "\nembree: " << r.embree << "\nlarge scene: " << r.large_triangles
        << " triangles, BVH " << r.large_nodes << " nodes, depth " << r.large_depth << ", SAH cost "
        << std::setprecision(4) << r.large_sah_cost << "; build " << std::fixed << std::setprecision(0)
        << r.build_ms_parallel << " ms (parallel top levels), " << r.build_ms_serial
        << " ms (serial); 8-wide: " << r.large_wide_nodes << " nodes (" << std::setprecision(2)
        << double(r.large_wide_children) / double(std::max<size_t>(1, r.large_wide_nodes))
        << " children each), depth " << r.large_wide_depth << ", collapse " << std::setprecision(1)
        << r.collapse_ms << " ms\n\n";
    out << "| scene | rays | query | tracer | rays | hits | ms | Mrays/s |\n|---|---|---|---|---:|---:|---:|---:|\n";
    for (const RayBenchCase& c : r.cases)
        out << "| " << c.scene << " | " << c.rays << " | " << c.query << " | " << c.tracer << " | " << c.ray_count
            << " | " << c.hits << " | " << std::setprecision(1) << c.median_ms << " | " << std::setprecision(2)
            << c.mrays_per_s() << " |\n";
}

}  // namespace clshade
