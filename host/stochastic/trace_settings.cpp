#include "stochastic/trace_settings.hpp"

#include "common/error.hpp"

namespace clshade {

std::string to_string(PathKernel kernel) {
    return kernel == PathKernel::Megakernel ? "megakernel" : "wavefront";
}

PathKernel parse_path_kernel(const std::string& name) {
    if (name == "megakernel") return PathKernel::Megakernel;
    if (name == "wavefront") return PathKernel::Wavefront;
    throw InputError("unknown path kernel '" + name + "' (choose megakernel or wavefront)");
}

TraceScene prepare_trace_scene(const Scene& scene) {
    TraceScene trace{build_bvh(scene), {}, build_emitters(scene)};
    trace.wide = collapse_bvh(trace.bvh);
    return trace;
}

}  // namespace clshade
