// clshade merge PART... -o OUT: the frame from partial frames (render --sample-range),
// summed in double. Parts of different frames (scene, size, seed, settings) or with
// overlapping samples are refused. An .exr output is itself a partial frame again (so merges
// can be merged); a .png output is the image.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "common/error.hpp"
#include "image/image.hpp"
#include "stochastic/partial_frame.hpp"

namespace clshade {
namespace {

struct MergeOptions {
    std::vector<std::string> parts, outputs;
};

void run_merge(const MergeOptions& options) {
    OutputFiles outputs(std::vector<std::filesystem::path>(options.outputs.begin(), options.outputs.end()));
    std::vector<PartialFrame> parts;
    for (const auto& part : options.parts) parts.push_back(read_partial_frame(part));
    const PartialFrame frame = merge_partial_frames(parts, options.parts);
    const float background[4] = {0, 0, 0, 0};
    // The partial channels and metadata ride along in EXR outputs; PNG outputs ignore them.
    outputs.write(frame.mean(background), partial_write_options(frame));
    uint64_t total = 0;
    for (const SampleRange& r : frame.ranges) total += r.end - r.first;
    std::cout << "merged " << parts.size() << (parts.size() == 1 ? " part" : " parts") << ": samples "
              << to_string(frame.ranges) << " (" << total << " per pixel)\n";
    for (const auto& output : options.outputs) std::cout << "wrote " << output << '\n';
}

}  // namespace

Command add_merge_command(CLI::App& app) {
    auto options = std::make_shared<MergeOptions>();
    CLI::App* merge = app.add_subcommand(
        "merge", "Combine partial frames (render --sample-range A:B) of one frame into the frame");
    merge->add_option("parts", options->parts, "Partial frames (.exr), each with its own sample range")
        ->required()
        ->check(CLI::ExistingFile);
    merge->add_option("-o,--output", options->outputs, "Output image, .exr (a partial frame again) or .png (repeatable)")
        ->required();
    return {merge, [options] { run_merge(*options); }};
}

}  // namespace clshade
