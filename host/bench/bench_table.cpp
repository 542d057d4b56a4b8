#include <cmath>
#include <cstdio>
#include <string>

#include "bench/bench_report.hpp"
#include "bench/copy_pass.hpp"

namespace clshade {

namespace {

// printf-style formatting into a string (libstdc++ 12 has no std::format).
template <class... Args>
std::string format(const char* pattern, Args... args) {
    char buffer[256];
    std::snprintf(buffer, sizeof buffer, pattern, args...);
    return buffer;
}

std::string error_text(const std::optional<FrameError>& e) {
    if (!e) return format("%10s %10s", "-", "-");
    return format("%10.2e %10.2e", e->max_relative, e->rmse);
}

std::string power_name(const LightingCase& c) {
    return c.accuracy == AccuracyMode::FastMath ? to_string(c.power) + " +fast-math" : to_string(c.power);
}

// busy_cpus() as one line.
void print_busy_cpus(std::ostream& out, const LightingBenchResult& r) {
    const BusyCpus b = busy_cpus(r);
    if (b.launches == 0) return;
    out << format(
        "CPUs busy per timed copy or pass (processor time / wall time, %zu launches): median %.2f, "
        "lowest %.2f;\n  %zu kept fewer than half of the device's %u compute units busy\n\n",
        b.launches, b.median, b.lowest, b.below_half, r.compute_units);
}

// The models x light counts x shadings table.
void print_cases(std::ostream& out, const LightingBenchResult& r) {
    out << format("%-12s %-9s %6s %10s %10s %8s %8s %10s %10s %8s %10s %10s\n", "model", "shading", "lights",
                  "kernel ms", "Mpixel/s", "copy ms", "k/copy", "ref ms", "ref Mpx/s", "ref/k", "max rel", "RMSE");
    for (const auto& c : r.cases) {
        const double ref_ms = c.reference ? c.reference->median_ms : NAN;
        out << format("%-12s %-9s %6u %10.2f %10.1f %8.2f %8.2f %10.1f %10.2f %8.2f ", to_string(c.model).c_str(),
                      to_string(c.shading).c_str(), c.lights, c.kernel.median_ms,
                      mpixels_per_s(r.covered, c.kernel.median_ms), c.copy.median_ms,
                      c.kernel.median_ms / c.copy.median_ms, ref_ms, mpixels_per_s(r.covered, ref_ms),
                      ref_ms / c.kernel.median_ms)
            << error_text(c.error) << '\n';
    }
    out << "copy ms: the copy as the pass, run just before each kernel repeat; k/copy: kernel / that copy;\n"
        << "ref/k: reference / kernel time; max rel: largest relative error where the reference is\n"
        << ">= 1e-3 x the frame's largest value; RMSE over the colour channels of covered pixels\n\n";
}

}  // namespace

void print_lighting_table(std::ostream& out, const LightingBenchResult& r) {
    const size_t pixels = size_t(r.width) * r.height;
    out << "direct lighting on " << r.device << "\n"
        << "scene: " << r.scene << ", " << r.triangles << " triangles, " << r.width << "x" << r.height << ", "
        << r.covered << " covered pixels (" << format("%.1f", 100.0 * double(r.covered) / double(pixels)) << "%)\n"
        << "kernel and copy: median of " << r.repeats << "; reference: " << r.reference_repeats
        << (r.reference_repeats == 1 ? " run" : " runs") << ", double precision, all cores\n\n";

    const double moved = double(r.covered * (copy_bytes_read + copy_bytes_written));
    // The pass fills the image with the background first unless every pixel is covered.
    const bool filled = r.covered < pixels;
    out << format("copy baseline (%zu B in + %zu B out per covered pixel), median:\n", copy_bytes_read,
                  copy_bytes_written)
        << format("  %-30s%8.2f ms  %8.1f Mpixel/s  %6.1f GB/s (all %zu samples)\n",
                  filled ? "as the pass: kept image, fill" : "as the pass: kept image", r.copy.median_ms,
                  mpixels_per_s(r.covered, r.copy.median_ms),
                  (moved + (filled ? double(pixels * 16) : 0.0)) / (r.copy.median_ms * 1e6),
                  r.copy.samples_ms.size())
        << format("  %-30s%8.2f ms  %8.1f Mpixel/s  %6.1f GB/s\n\n",
                  filled ? "a new image each time, fill" : "a new image each time",
                  r.copy_new_image.median_ms, mpixels_per_s(r.covered, r.copy_new_image.median_ms),
                  (moved + (filled ? double(pixels * 16) : 0.0)) / (r.copy_new_image.median_ms * 1e6));
    print_busy_cpus(out, r);

    if (!r.cases.empty()) print_cases(out, r);
    if (!r.skips.empty()) {
        const double base = r.skips.front().kernel.median_ms;
        out << "skips (blinn-phong, fragment, matte scene under " << r.skips.front().lights
            << " point lights, no ambient):\n"
            << format("%-34s %10s %10s %10s %10s %10s\n", "build", "kernel ms", "Mpixel/s", "vs built", "max rel",
                      "RMSE");
        for (const auto& c : r.skips)
            out << format("%-34s %10.2f %10.1f %10.2f ",
                          c.specialized ? "for the scene's FeatureSet" : "every feature built in", c.kernel.median_ms,
                          mpixels_per_s(r.covered, c.kernel.median_ms), c.kernel.median_ms / base)
                << error_text(c.error) << '\n';
        out << '\n';
    }
    if (!r.culling.empty()) {
        out << "light culling (blinn-phong, fragment, a grid of ranged point and spot lamps):\n"
            << format("%-8s %-8s %10s %10s %8s %10s %10s %10s %s\n", "lamps", "culling", "kernel ms", "Mpixel/s",
                      "k/copy", "vs culled", "max rel", "RMSE", "same image");
        const double* culled_ms = nullptr;
        for (const auto& c : r.culling) {
            if (c.culled) culled_ms = &c.kernel.median_ms;
            out << format("%-8u %-8s %10.2f %10.1f %8.2f %10.2f ", c.lights, c.culled ? "on" : "off",
                          c.kernel.median_ms, mpixels_per_s(r.covered, c.kernel.median_ms),
                          c.kernel.median_ms / c.copy.median_ms,
                          culled_ms ? c.kernel.median_ms / *culled_ms : NAN)
                << error_text(c.error) << (c.same_as_partner.value_or(false) ? " bit for bit" : " DIFFERENT")
                << '\n';
        }
        out << '\n';
    }
    if (!r.lanes.empty()) {
        out << "lanes (blinn-phong, fragment; the fragment kernel's pixels per group of lanes, two groups a "
               "work-item, round robin):\n"
            << format("%-8s %-6s %10s %10s %8s %10s %s\n", "lights", "lanes", "kernel ms", "Mpixel/s",
                      "k/copy", "vs 8", "same image");
        const double* eight_ms = nullptr;
        for (const auto& c : r.lanes) {
            if (c.lanes == 8) eight_ms = &c.kernel.median_ms;
            out << format("%-8u %-6u %10.2f %10.1f %8.2f %10.2f %s\n", c.lights, c.lanes, c.kernel.median_ms,
                          mpixels_per_s(r.covered, c.kernel.median_ms), c.kernel.median_ms / c.copy.median_ms,
                          eight_ms ? c.kernel.median_ms / *eight_ms : NAN,
                          c.same_as_partner.value_or(false) ? "bit for bit" : "DIFFERENT");
        }
        out << "(256 lights: the culling table's ranged lamps, culled)\n\n";
    }
    if (!r.layouts.empty()) {
        const double float_ms = r.layouts.front().copy.median_ms;
        out << "G-buffer layouts (each layout's copy, kernel only, round robin; error: blinn-phong, fragment,\n"
               "4 lights, shading what the layout decodes to, against the reference on the exact G-buffer):\n"
            << format("%-22s %8s %10s %10s %10s %10s\n", "layout", "B read", "copy ms", "vs float", "max rel", "RMSE");
        for (const auto& c : r.layouts)
            out << format("%-22s %8zu %10.2f %10.2f ", c.name.c_str(), c.bytes_read, c.copy.median_ms,
                          c.copy.median_ms / float_ms)
                << error_text(c.error) << '\n';
        out << '\n';
    }
    if (r.power_forms.empty()) return;
    const double base_ms = r.power_forms.front().kernel.median_ms;
    out << "power forms (blinn-phong, " << r.power_forms.front().lights << " lights, fragment):\n"
        << format("%-22s %10s %10s %8s %10s %10s %10s\n", "form", "kernel ms", "Mpixel/s", "k/copy", "vs default",
                  "max rel", "RMSE");
    for (const auto& c : r.power_forms) {
        out << format("%-22s %10.2f %10.1f %8.2f %10.2f ", power_name(c).c_str(), c.kernel.median_ms,
                      mpixels_per_s(r.covered, c.kernel.median_ms), c.kernel.median_ms / c.copy.median_ms,
                      c.kernel.median_ms / base_ms)
            << error_text(c.error) << '\n';
    }
}

}  // namespace clshade
