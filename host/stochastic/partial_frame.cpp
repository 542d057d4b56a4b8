#include "stochastic/partial_frame.hpp"

#include <algorithm>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <map>

#include "cl/shared_layout.hpp"
#include "common/error.hpp"

namespace clshade {
namespace {

constexpr const char* kRangesKey = "clshade:partial:samples";
constexpr const char* kSettingPrefix = "clshade:partial:setting:";
const char* const kSumNames[4] = {"R", "G", "B", "A"};     // radiance and coverage
const char* const kSquareNames[4] = {"R", "G", "B", "Y"};  // squared radiance and luminance

bool parse_u32(const std::string& text, uint32_t& out) {
    const char* end = text.data() + text.size();
    const auto [at, error] = std::from_chars(text.data(), end, out);
    return error == std::errc() && at == end && !text.empty();
}


// The float pair (hi, lo) with hi + lo = v to ~48 bits; v must fit a float.
std::pair<float, float> split(double v) {
    const float hi = float(std::clamp(v, -double(FLT_MAX), double(FLT_MAX)));
    return {hi, float(v - double(hi))};
}

}  // namespace

SampleRange parse_sample_range(const std::string& text) {
    const size_t colon = text.find(':');
    SampleRange r;
    if (colon == std::string::npos || !parse_u32(text.substr(0, colon), r.first) ||
        !parse_u32(text.substr(colon + 1), r.end))
        throw InputError("sample range '" + text + "' is not A:B (samples A to B - 1)");
    if (!(r.first < r.end) || r.end - r.first > CLS_MAX_SAMPLES)
        throw InputError("sample range '" + text + "' must have A < B and at most " + std::to_string(CLS_MAX_SAMPLES) +
                         " samples");
    return r;
}

std::vector<SampleRange> parse_sample_ranges(const std::string& text) {
    std::vector<SampleRange> ranges;
    for (size_t start = 0; !text.empty() && start <= text.size();) {
        const size_t comma = std::min(text.find(',', start), text.size());
        ranges.push_back(parse_sample_range(text.substr(start, comma - start)));
        start = comma + 1;
    }
    return ranges;
}

std::string to_string(const std::vector<SampleRange>& ranges) {
    std::string text;
    for (const SampleRange& r : ranges) {
        if (!text.empty()) text += ',';  // appended piece by piece: GCC 12 warns falsely (-Wrestrict) otherwise
        text += std::to_string(r.first);
        text += ':';
        text += std::to_string(r.end);
    }
    return text;
}

Image PartialFrame::mean(const float background[4]) const {
    Image image(width, height);
    for (size_t p = 0; p < samples.size(); ++p)
        for (int c = 0; c < 4; ++c)
            image.rgba[p * 4 + size_t(c)] =
                samples[p] ? float(std::min(sum[p][size_t(c)] / samples[p], double(FLT_MAX))) : background[c];
    return image;
}

PartialFrame partial_frame_of(const PixelStatistics& s, SampleRange range,
                              std::vector<std::pair<std::string, std::string>> settings) {
    PartialFrame frame;
    frame.width = s.width;
    frame.height = s.height;
    if (range.end > range.first) frame.ranges = {range};  // a rank with no samples to draw has none
    frame.settings = std::move(settings);
    std::sort(frame.settings.begin(), frame.settings.end());  // as read_partial_frame has them
    const size_t pixels = size_t(s.width) * s.height;
    frame.sum.assign(pixels, {0, 0, 0, 0});
    frame.squares.assign(pixels, {0, 0, 0, 0});
    frame.samples.assign(pixels, 0);
    for (size_t slot = 0; slot < s.size(); ++slot) {
        const size_t p = s.pixel[slot];
        frame.samples[p] = s.samples[slot];
        for (size_t c = 0; c < 4; ++c) {
            // The device's Kahan pair: the sum is sum - compensation, in units of sum_scale.
            frame.sum[p][c] = (double(s.sum[slot][c]) - double(s.sum_compensation[slot][c])) / s.sum_scale;
            frame.squares[p][c] = (double(s.squares[slot][c]) - double(s.squares_compensation[slot][c])) / s.sum_scale;
        }
    }
    return frame;
}

PartialFrame merge_partial_frames(const std::vector<PartialFrame>& parts, const std::vector<std::string>& names) {
    if (parts.empty()) throw InputError("nothing to merge");
    PartialFrame merged = parts[0];
    for (size_t k = 1; k < parts.size(); ++k) {
        const PartialFrame& part = parts[k];
        if (part.width != merged.width || part.height != merged.height)
            throw InputError(names[k] + " is " + std::to_string(part.width) + "x" + std::to_string(part.height) +
                             " but " + names[0] + " is " + std::to_string(merged.width) + "x" +
                             std::to_string(merged.height));
        if (part.settings != merged.settings) {
            std::string what = "the same settings";
            for (const auto& setting : merged.settings) {
                const auto other = std::find_if(part.settings.begin(), part.settings.end(),
                                                [&](const auto& s) { return s.first == setting.first; });
                if (other == part.settings.end() || other->second != setting.second) {
                    what = setting.first + " " +
                           (other == part.settings.end() ? std::string("(missing)") : other->second) +
                           " instead of " + setting.second;
                    break;
                }
            }
            throw InputError(names[k] + " is not a part of the same frame as " + names[0] + ": " + what);
        }
        for (const SampleRange& r : part.ranges)
            for (const SampleRange& q : merged.ranges)
                if (r.first < q.end && q.first < r.end)
                    throw InputError(names[k] + ": samples " + to_string({r}) + " overlap samples " + to_string({q}) +
                                     " of an earlier part");
        merged.ranges.insert(merged.ranges.end(), part.ranges.begin(), part.ranges.end());
        for (size_t p = 0; p < merged.samples.size(); ++p) {
            merged.samples[p] += part.samples[p];
            for (size_t c = 0; c < 4; ++c) {
                merged.sum[p][c] += part.sum[p][c];
                merged.squares[p][c] += part.squares[p][c];
            }
        }
    }
    std::sort(merged.ranges.begin(), merged.ranges.end(),
              [](const SampleRange& a, const SampleRange& b) { return a.first < b.first; });
    return merged;
}

WriteOptions partial_write_options(const PartialFrame& frame) {
    WriteOptions options;
    const size_t pixels = frame.samples.size();
    auto add_pairs = [&](const std::string& prefix, const char* const channel_names[4],
                         const std::vector<std::array<double, 4>>& sums) {
        for (size_t c = 0; c < 4; ++c) {
            NamedChannel hi{prefix + channel_names[c] + ".hi", std::vector<float>(pixels)};
            NamedChannel lo{prefix + channel_names[c] + ".lo", std::vector<float>(pixels)};
            for (size_t p = 0; p < pixels; ++p) {
                const double mean = frame.samples[p] ? sums[p][c] / frame.samples[p] : 0.0;
                std::tie(hi.values[p], lo.values[p]) = split(mean);
            }
            options.extra_channels.push_back(std::move(hi));
            options.extra_channels.push_back(std::move(lo));
        }
    };
    add_pairs("partial.sum.", kSumNames, frame.sum);
    add_pairs("partial.squares.", kSquareNames, frame.squares);
    NamedChannel count{"partial.samples", std::vector<float>(pixels)};
    for (size_t p = 0; p < pixels; ++p) count.values[p] = float(frame.samples[p]);  // exact: <= 2^24
    options.extra_channels.push_back(std::move(count));
    options.metadata.emplace_back(kRangesKey, to_string(frame.ranges));
    for (const auto& [name, value] : frame.settings) options.metadata.emplace_back(kSettingPrefix + name, value);
    return options;
}

PartialFrame read_partial_frame(const std::filesystem::path& path) {
    const std::string file = path.string();
    const ExrContents exr = read_exr_contents(path);
    PartialFrame frame;
    frame.width = exr.width;
    frame.height = exr.height;
    bool has_ranges = false;
    for (const auto& [name, value] : exr.metadata) {
        if (name == kRangesKey) {
            try {
                frame.ranges = parse_sample_ranges(value);
            } catch (const InputError& e) {
                throw InputError(file + ": " + e.what());
            }
            has_ranges = true;
        } else if (name.rfind(kSettingPrefix, 0) == 0) {
            frame.settings.emplace_back(name.substr(std::string(kSettingPrefix).size()), value);
        }
    }
    if (!has_ranges) throw InputError(file + " is not a partial frame (render it with --sample-range)");
    // The writer's order, whatever order the file's attributes come back in.
    std::sort(frame.settings.begin(), frame.settings.end());
    std::map<std::string, const std::vector<float>*> channels;
    for (const auto& [name, values] : exr.channels) channels[name] = &values;
    auto channel = [&](const std::string& name) -> const std::vector<float>& {
        const auto found = channels.find(name);
        if (found == channels.end()) throw InputError(file + ": partial frame without its channel " + name);
        return *found->second;
    };
    const size_t pixels = size_t(frame.width) * frame.height;
    const std::vector<float>& count = channel("partial.samples");
    frame.samples.resize(pixels);
    uint64_t expected = 0;
    for (const SampleRange& r : frame.ranges) expected += r.end - r.first;
    for (size_t p = 0; p < pixels; ++p) {
        const float n = count[p];
        if (!(n >= 0) || n > float(expected) || n != std::floor(n))
            throw InputError(file + ": pixel " + std::to_string(p) + " has an impossible sample count");
        frame.samples[p] = uint32_t(n);
    }
    auto read_pairs = [&](const std::string& prefix, const char* const channel_names[4],
                          std::vector<std::array<double, 4>>& sums) {
        sums.assign(pixels, {0, 0, 0, 0});
        for (size_t c = 0; c < 4; ++c) {
            const std::vector<float>& hi = channel(prefix + channel_names[c] + ".hi");
            const std::vector<float>& lo = channel(prefix + channel_names[c] + ".lo");
            for (size_t p = 0; p < pixels; ++p) {
                const double mean = double(hi[p]) + double(lo[p]);
                if (!std::isfinite(mean)) throw InputError(file + ": pixel " + std::to_string(p) + " is not finite");
                sums[p][c] = mean * frame.samples[p];
            }
        }
    };
    read_pairs("partial.sum.", kSumNames, frame.sum);
    read_pairs("partial.squares.", kSquareNames, frame.squares);
    return frame;
}

}  // namespace clshade
