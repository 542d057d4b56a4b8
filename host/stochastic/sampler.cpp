#include "stochastic/sampler.hpp"

#include "common/error.hpp"

namespace clshade {

SamplerKind parse_sampler(const std::string& name) {
    if (name == "independent") return SamplerKind::Independent;
    if (name == "sobol") return SamplerKind::Sobol;
    throw InputError("unknown sampler '" + name + "' (use sobol or independent)");
}

std::string to_string(SamplerKind kind) { return kind == SamplerKind::Sobol ? "sobol" : "independent"; }

}  // namespace clshade
