#include "stochastic/trace_settings.hpp"

namespace clshade {

TraceScene prepare_trace_scene(const Scene& scene) { return {build_bvh(scene), build_emitters(scene)}; }

}  // namespace clshade
