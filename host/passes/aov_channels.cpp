#include "passes/aov_channels.hpp"

#include <span>

#include "common/error.hpp"

namespace clshade {

namespace {

NamedChannel scatter(const GBuffer& g, const std::string& name, std::span<const float> values) {
    NamedChannel channel{name, std::vector<float>(size_t(g.width) * g.height, 0.0f)};
    for (size_t i = 0; i < g.covered(); ++i) channel.values[g.pixel[i]] = values[i];
    return channel;
}

}  // namespace

std::vector<NamedChannel> aov_channels(const GBuffer& g, const std::vector<std::string>& names) {
    std::vector<NamedChannel> channels;
    for (const auto& name : names) {
        if (name == "normal") {
            channels.push_back(scatter(g, "N.X", g.nx));
            channels.push_back(scatter(g, "N.Y", g.ny));
            channels.push_back(scatter(g, "N.Z", g.nz));
        } else if (name == "depth") {
            channels.push_back(scatter(g, "Z", g.depth));
        } else if (name == "position") {
            channels.push_back(scatter(g, "P.X", g.px));
            channels.push_back(scatter(g, "P.Y", g.py));
            channels.push_back(scatter(g, "P.Z", g.pz));
        } else {
            throw InputError("unknown AOV '" + name + "' (known: normal, depth, position)");
        }
    }
    return channels;
}

}  // namespace clshade
