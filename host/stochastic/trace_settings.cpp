#include "stochastic/trace_settings.hpp"

namespace clshade {

TraceScene prepare_trace_scene(const Scene& scene) {
    TraceScene trace{build_bvh(scene), {}, build_emitters(scene)};
    trace.wide = collapse_bvh(trace.bvh);
    return trace;
}

}  // namespace clshade
