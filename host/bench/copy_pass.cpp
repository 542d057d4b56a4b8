#include "bench/copy_pass.hpp"

namespace clshade {

void enqueue_copy_gbuffer(ComputeContext& compute, const DeviceGBuffer& g, const cl::Buffer& image) {
    cl::Program program = compute.program("kernels/copy_gbuffer.cl");
    with_cl_errors([&] {
        cl::Kernel k(program, "copy_gbuffer");
        k.setArg(0, cl_uint(g.count));
        set_buffer_args(k, 1, {&g.pixel, &g.px, &g.py, &g.pz, &g.nx, &g.ny, &g.nz, &g.gx, &g.gy, &g.gz, &g.material,
                               &image});
        compute.launch_1d(k, g.count);
    });
}

}  // namespace clshade
