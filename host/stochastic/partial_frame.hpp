// A part of a path-traced frame's samples, kept as per-pixel sums so that parts rendered
// anywhere (other processes, machines, a render farm's job array) combine into the frame
// (clshade render --sample-range, clshade merge; docs/SCALING.md). Random numbers are keyed
// by (seed, pixel, sample, dimension), so samples [A, B) are the same wherever they are
// drawn; only the summation order differs.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "image/image.hpp"
#include "stochastic/pixel_statistics.hpp"

namespace clshade {

struct SampleRange {
    uint32_t first = 0, end = 0;  // samples [first, end)
};

// "A:B" with A < B <= CLS_MAX_SAMPLES; InputError otherwise.
SampleRange parse_sample_range(const std::string& text);
std::string to_string(const std::vector<SampleRange>& ranges);  // "0:4,8:16"
// The inverse of to_string ("" is no range); InputError for a malformed range.
std::vector<SampleRange> parse_sample_ranges(const std::string& text);

struct PartialFrame {
    uint32_t width = 0, height = 0;
    std::vector<SampleRange> ranges;  // disjoint
    // Everything that must be equal for parts to belong to one frame (scene, size, seed,
    // model, bounces, sampler, filter, lights...), as name/value pairs.
    std::vector<std::pair<std::string, std::string>> settings;
    // Per pixel (y * width + x): sums of radiance RGB and coverage, of squared radiance RGB
    // and squared luminance, in double (each the device's Kahan pair, sum - compensation),
    // and the samples taken.
    std::vector<std::array<double, 4>> sum, squares;
    std::vector<uint32_t> samples;

    // The frame's estimate: mean radiance and coverage (background where nothing was sampled).
    Image mean(const float background[4]) const;
};

// The partial frame of what `statistics` holds (its compensations included).
PartialFrame partial_frame_of(const PixelStatistics& statistics, SampleRange range,
                              std::vector<std::pair<std::string, std::string>> settings);

// The sum of `parts`: InputError naming the files (`names`) when they differ in size or in
// any setting, or when their sample ranges overlap.
PartialFrame merge_partial_frames(const std::vector<PartialFrame>& parts, const std::vector<std::string>& names);

// EXR form: the mean as RGBA (viewable); per pixel the means of the sums as float pairs
// "partial.sum.R.hi" / ".lo" (hi + lo holds the double to ~48 bits; a mean, unlike a sum,
// always fits a float) and the samples, "partial.samples"; the settings and ranges as header
// attributes "clshade:partial:*".
WriteOptions partial_write_options(const PartialFrame& frame);
PartialFrame read_partial_frame(const std::filesystem::path& path);  // InputError if not one

}  // namespace clshade
