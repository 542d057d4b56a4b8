
#include <nlohmann/json.hpp>

#include "bench/bench_report.hpp"
#include "bench/copy_pass.hpp"
#include "common/error.hpp"
#include "image/temp_file.hpp"

namespace clshade {

namespace {

using nlohmann::json;

json timing_json(const Timing& t, size_t covered) {
    json j = {{"median_ms", t.median_ms},
              {"samples_ms", t.samples_ms},
              {"mpixels_per_s", mpixels_per_s(covered, t.median_ms)}};
    if (!t.cpu_ms.empty()) j["samples_cpu_ms"] = t.cpu_ms;
    return j;
}

json case_json(const LightingCase& c, const LightingBenchResult& r) {
    json j = {{"model", to_string(c.model)},
              {"shading", to_string(c.shading)},
              {"lights", c.lights},
              {"power", to_string(c.power)},
              {"accuracy", c.accuracy == AccuracyMode::FastMath ? "fast-math" : "exact"},
              {"kernel", timing_json(c.kernel, r.covered)},
              {"copy", timing_json(c.copy, r.covered)},
              {"kernel_over_copy", c.kernel.median_ms / c.copy.median_ms}};
    if (c.lanes > 0) j["lanes"] = c.lanes;
    if (c.reference) {
        j["reference"] = timing_json(*c.reference, r.covered);
        j["reference_over_kernel"] = c.reference->median_ms / c.kernel.median_ms;
    }
    // Infinite errors (a non-finite pixel) become null: JSON has no infinity.
    if (c.error) j["error"] = {{"max_relative", c.error->max_relative}, {"rmse", c.error->rmse}};
    return j;
}

}  // namespace

void write_lighting_json(const std::filesystem::path& path, const LightingBenchResult& r, const std::string& command) {
    json j = {{"benchmark", "lighting"},
              {"command", command},
              {"device", r.device},
              {"compute_units", r.compute_units},
              {"scene", r.scene},
              {"triangles", r.triangles},
              {"width", r.width},
              {"height", r.height},
              {"covered_pixels", r.covered},
              {"repeats", r.repeats},
              {"reference_repeats", r.reference_repeats},
              {"relative_error_floor", relative_floor},
              {"copy_bytes_per_pixel", {{"read", copy_bytes_read}, {"written", copy_bytes_written}}},
              {"copy", timing_json(r.copy, r.covered)},
              {"copy_new_image", timing_json(r.copy_new_image, r.covered)}};
    const BusyCpus busy = busy_cpus(r);
    j["busy_cpus"] = {{"launches", busy.launches},
                      {"below_half_the_compute_units", busy.below_half},
                      {"median", busy.median},
                      {"lowest", busy.lowest}};
    j["cases"] = json::array();
    for (const auto& c : r.cases) j["cases"].push_back(case_json(c, r));
    j["power_forms"] = json::array();
    for (const auto& c : r.power_forms) j["power_forms"].push_back(case_json(c, r));
    j["skips"] = json::array();
    for (const auto& c : r.skips) {
        json k = case_json(c, r);
        k["specialized"] = c.specialized;
        j["skips"].push_back(k);
    }

    j["culling"] = json::array();
    for (const auto& c : r.culling) {
        json k = case_json(c, r);
        k["culled"] = c.culled;
        k["same_as_unculled"] = c.same_as_partner.value_or(false);
        j["culling"].push_back(k);
    }

    j["lanes"] = json::array();
    for (const auto& c : r.lanes) {
        json k = case_json(c, r);
        k["same_as_other_width"] = c.same_as_partner.value_or(false);
        j["lanes"].push_back(k);
    }

    j["gbuffer_layouts"] = json::array();
    for (const auto& c : r.layouts)
        j["gbuffer_layouts"].push_back({{"layout", c.name},
                                        {"bytes_read_per_pixel", c.bytes_read},
                                        {"copy_kernel_only", timing_json(c.copy, r.covered)},
                                        {"max_relative_error", c.error.max_relative},
                                        {"rmse", c.error.rmse}});

    write_file_atomically(path, j.dump(2) + '\n');  // never a half-written file
}

}  // namespace clshade
