#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "cli/commands.hpp"
#include "image/image.hpp"

namespace clshade {

namespace {

struct CompareOptions {
    std::string a, b, heatmap;
};

void run_compare(const CompareOptions& options) {
    // The heatmap's file is created first: an unwritable path fails before the comparison.
    std::optional<OutputFiles> heatmap;
    if (!options.heatmap.empty()) heatmap.emplace(std::vector<std::filesystem::path>{options.heatmap});
    Image a = read_image(options.a);
    Image b = read_image(options.b);
    ImageComparison result = compare_images(a, b);
    std::printf("%-8s %14s %14s %14s %10s\n", "channel", "max abs", "RMSE", "rel. RMSE", "PSNR dB");
    const char* names[4] = {"R", "G", "B", "A"};
    for (int c = 0; c < 4; ++c) {
        const ChannelError& e = result.channel[c];
        std::printf("%-8s %14.6g %14.6g %14.6g %10.2f\n", names[c], e.max_abs, e.rmse, e.rel_rmse, e.psnr);
    }
    std::printf("worst pixel (%u, %u)\n", result.worst_x, result.worst_y);
    if (!options.heatmap.empty()) {
        heatmap->write(error_heatmap(a, b));
        std::printf("wrote %s\n", options.heatmap.c_str());
    }
}

}  // namespace

Command add_compare_command(CLI::App& app) {
    auto options = std::make_shared<CompareOptions>();
    CLI::App* compare = app.add_subcommand("compare", "Error metrics of image A against reference image B");
    compare->add_option("A", options->a, "Image to judge")->required()->check(CLI::ExistingFile);
    compare->add_option("B", options->b, "Reference image")->required()->check(CLI::ExistingFile);
    compare->add_option("--heatmap", options->heatmap, "Write a false-colour map of |A - B| (.png or .exr)");
    return {compare, [options] { run_compare(*options); }};
}

}  // namespace clshade
