#include "bench/convergence_bench.hpp"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>

#include <nlohmann/json.hpp>

#include "bench/convergence_scenes.hpp"
#include "cl/compute_context.hpp"
#include "common/error.hpp"
#include "image/temp_file.hpp"
#include "passes/progressive.hpp"
#include "raster/gbuffer.hpp"

namespace clshade {

namespace {

constexpr uint32_t max_samples = 1u << 20;  // modes stop by time, not by count

struct Truth {
    std::vector<double> mean;  // per pixel and channel
    double noise_mse = 0;      // its own mean squared error, estimated from its variance
};

PathTraceSettings settings_for(const ConvergenceBenchOptions& o, SamplerKind sampler, uint32_t seed) {
    PathTraceSettings s;
    s.model = LightingModel::BlinnPhong;
    s.bounces = o.bounces;
    s.seed = seed;
    s.sampler = sampler;
    s.filter = PixelFilter{};  // box, 1 px: every mode converges to the same pixel integral
    return s;
}

// Mean squared error of the tracer's image against the truth, less the truth's own.
double rmse_against(PathTracer& tracer, const Truth& truth) {
    const PixelStatistics& s = tracer.statistics();
    double sum = 0;
    for (size_t i = 0; i < s.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const double d = s.mean(i, c) - truth.mean[size_t(s.pixel[i]) * 3 + size_t(c)];
            sum += d * d;
        }
    const double mse = sum / double(3 * s.size()) - truth.noise_mse;
    return std::sqrt(std::max(mse, 0.0));
}

// The truth: the mean of two Sobol' renders with seeds of their own (independent
// randomisations, each truth_spp / 2 samples). Their difference estimates the truth's own
// error without bias: E|A - B|^2 = 2 MSE(half), and the mean's MSE is half a half's.
Truth render_truth(ComputeContext& compute, const Scene& scene, const TraceScene& trace, const DeviceGBuffer& dg,
                   const ConvergenceBenchOptions& o, std::ostream& log) {
    log << "bench: the truth, two renders of " << o.truth_spp / 2 << " Sobol' samples per pixel\n";
    std::vector<std::vector<double>> halves;
    for (uint32_t seed : {1000u, 2000u}) {
        PathTracer tracer(compute, scene, trace, scene.camera, dg, settings_for(o, SamplerKind::Sobol, seed));
        for (uint32_t done = 0; done < o.truth_spp / 2; done += 64) {
            tracer.add_samples(std::min(64u, o.truth_spp / 2 - done));
            tracer.finish();
        }
        const PixelStatistics& s = tracer.statistics();
        std::vector<double> mean(size_t(s.width) * s.height * 3, 0.0);
        for (size_t i = 0; i < s.size(); ++i)
            for (int c = 0; c < 3; ++c) mean[size_t(s.pixel[i]) * 3 + size_t(c)] = s.mean(i, c);
        halves.push_back(std::move(mean));
    }
    Truth truth;
    truth.mean.resize(halves[0].size());
    double difference = 0;
    for (size_t k = 0; k < truth.mean.size(); ++k) {
        truth.mean[k] = 0.5 * (halves[0][k] + halves[1][k]);
        difference += (halves[0][k] - halves[1][k]) * (halves[0][k] - halves[1][k]);
    }
    truth.noise_mse = difference / double(truth.mean.size()) / 4;
    return truth;
}

// The first time the curve falls to `target`, interpolated in log-log between passes.
double seconds_to(const std::vector<ConvergenceSample>& curve, double target) {
    for (size_t k = 0; k < curve.size(); ++k) {
        if (curve[k].rmse > target) continue;
        if (k == 0) return curve[0].seconds;
        const auto& a = curve[k - 1];
        const auto& b = curve[k];
        const double f = std::log(a.rmse / target) / std::log(a.rmse / std::max(b.rmse, 1e-30));
        return std::exp(std::log(a.seconds) + f * (std::log(b.seconds) - std::log(a.seconds)));
    }
    return -1;
}

// Not reached in time: the time at which an unbiased estimator's RMSE, falling as
// 1/sqrt(time) from the last point, would reach it (reported as extrapolated).
double extrapolated_seconds_to(const std::vector<ConvergenceSample>& curve, double target) {
    if (curve.empty() || !(curve.back().rmse > 0)) return -1;
    const double ratio = curve.back().rmse / target;
    return curve.back().seconds * ratio * ratio;
}

// RMSE ~ spp^k: k by least squares over the points from 16 samples on that stand clear of the
// truth's own error (below twice it, the subtraction dominates the measured error).
double rmse_spp_slope(const std::vector<ConvergenceSample>& curve, double truth_noise) {
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const auto& c : curve) {
        if (c.samples < 16 || !(c.rmse > 2 * truth_noise)) continue;
        const double x = std::log(double(c.samples)), y = std::log(c.rmse);
        n += 1, sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    const double spread = n * sxx - sx * sx;
    if (n < 3 || !(spread > 0)) return std::numeric_limits<double>::quiet_NaN();
    return (n * sxy - sx * sy) / spread;
}

}  // namespace

ConvergenceBenchResult run_convergence_benchmark(const ConvergenceBenchOptions& o, std::ostream& log) {
    ComputeContext compute(choose_device(o.device));
    ConvergenceBenchResult result;
    result.device = compute.info().name;
    result.options = o;
    for (const std::string& name : o.scenes) {
        const Scene scene = convergence_scene(name);
        log << "bench: " << name << ", " << scene.triangles.size() << " triangles, " << o.width << "x" << o.height
            << ", " << o.bounces << " bounces\n";
        GBuffer g = rasterize(scene, scene.camera, o.width, o.height);
        TraceScene trace = prepare_trace_scene(scene);
        DeviceGBuffer dg = upload_gbuffer(compute, g);
        const Truth truth = render_truth(compute, scene, trace, dg, o, log);
        result.truth_noise.push_back(std::sqrt(truth.noise_mse));
        for (SamplerKind sampler : {SamplerKind::Independent, SamplerKind::Sobol})
            for (bool adaptive : {false, true}) {
                ConvergenceMode mode{name, to_string(sampler), adaptive, {}, {}, {}};
                log << "bench: " << name << ", " << mode.sampler << (adaptive ? ", adaptive" : ", uniform") << '\n';
                PathTracer tracer(compute, scene, trace, scene.camera, dg, settings_for(o, sampler, 1));
                tracer.build();
                ProgressiveOptions p;
                p.samples = max_samples;
                p.time_limit = o.seconds_per_mode;
                p.show_progress = false;
                if (adaptive) p.adaptive.noise_threshold = o.noise_threshold;
                const double smallest_target = *std::min_element(o.targets.begin(), o.targets.end());
                std::atomic<bool> reached{false};
                p.after_pass = [&](PathTracer& t, double seconds) {
                    const double rmse = rmse_against(t, truth);
                    mode.curve.push_back({seconds, rmse, t.samples_done(), t.live_count()});
                    if (rmse < 0.8 * smallest_target) reached = true;  // past every target: enough
                };
                render_progressive(tracer, p, reached);
                for (double target : o.targets) {
                    const double seconds = seconds_to(mode.curve, target);
                    mode.extrapolated.push_back(seconds < 0);
                    mode.seconds_to_target.push_back(seconds < 0 ? extrapolated_seconds_to(mode.curve, target) : seconds);
                }
                mode.rmse_spp_slope = adaptive ? std::numeric_limits<double>::quiet_NaN()
                                               : rmse_spp_slope(mode.curve, result.truth_noise.back());
                result.modes.push_back(std::move(mode));
            }
    }
    return result;
}

void print_convergence_table(std::ostream& out, const ConvergenceBenchResult& r) {
    char line[256];
    out << "Time to reach an RMSE against the truth (" << r.options.width << "x" << r.options.height << ", "
        << r.options.bounces << " bounces, box filter, adaptive noise threshold " << r.options.noise_threshold
        << ") on " << r.device << "\n";
    std::snprintf(line, sizeof line, "%-8s %-12s %-9s", "scene", "sampler", "sampling");
    out << line;
    for (double t : r.options.targets) {
        std::snprintf(line, sizeof line, " %11s %7s", ("RMSE " + std::to_string(t).substr(0, 5)).c_str(), "speedup");
        out << line;
    }
    out << "   final RMSE, spp   RMSE ~ spp^k\n";
    for (const auto& m : r.modes) {
        const ConvergenceMode* base = nullptr;  // independent, uniform, same scene
        for (const auto& b : r.modes)
            if (b.scene == m.scene && b.sampler == "independent" && !b.adaptive) base = &b;
        std::snprintf(line, sizeof line, "%-8s %-12s %-9s", m.scene.c_str(), m.sampler.c_str(),
                      m.adaptive ? "adaptive" : "uniform");
        out << line;
        for (size_t k = 0; k < m.seconds_to_target.size(); ++k) {
            const double s = m.seconds_to_target[k], b = base ? base->seconds_to_target[k] : -1;
            const char* mark = m.extrapolated[k] ? "~" : " ";
            if (s < 0) std::snprintf(line, sizeof line, " %11s %7s", "not reached", "");
            else if (b < 0) std::snprintf(line, sizeof line, " %s%9.2fs %7s", mark, s, "");
            else std::snprintf(line, sizeof line, " %s%9.2fs %6.2fx", mark, s, b / s);
            out << line;
        }
        if (!m.curve.empty()) {
            std::snprintf(line, sizeof line, "   %.5f, %-6u", m.curve.back().rmse, m.curve.back().samples);
            out << line;
        }
        if (std::isnan(m.rmse_spp_slope)) std::snprintf(line, sizeof line, "   %s\n", m.adaptive ? "-" : "too few points");
        else std::snprintf(line, sizeof line, "   k = %.2f\n", m.rmse_spp_slope);
        out << line;
    }
    out << "~: not reached in " << r.options.seconds_per_mode
        << " s; extrapolated from the last point as RMSE ~ 1/sqrt(time)\n";
    for (size_t k = 0; k < r.truth_noise.size(); ++k)
        out << "truth of " << r.options.scenes[k] << ": its own RMSE ~" << r.truth_noise[k] << " (subtracted)\n";
}

void write_convergence_json(const std::filesystem::path& path, const ConvergenceBenchResult& r,
                            const std::string& command) {
    using nlohmann::json;
    json j = {{"benchmark", "convergence"}, {"command", command}, {"device", r.device},
              {"width", r.options.width}, {"height", r.options.height}, {"bounces", r.options.bounces},
              {"truth_spp", r.options.truth_spp}, {"noise_threshold", r.options.noise_threshold},
              {"targets", r.options.targets}, {"truth_noise", r.truth_noise}};
    j["modes"] = json::array();
    for (const auto& m : r.modes) {
        json curve = json::array();
        for (const auto& c : m.curve)
            curve.push_back({{"seconds", c.seconds}, {"rmse", c.rmse}, {"spp", c.samples}, {"live", c.live}});
        j["modes"].push_back({{"scene", m.scene}, {"sampler", m.sampler}, {"adaptive", m.adaptive},
                              {"seconds_to_target", m.seconds_to_target},
                              {"extrapolated", m.extrapolated},
                              {"rmse_spp_slope", std::isnan(m.rmse_spp_slope) ? json(nullptr) : json(m.rmse_spp_slope)},
                              {"curve", curve}});
    }
    write_file_atomically(path, j.dump(2) + '\n');  // never a half-written file
}

}  // namespace clshade
