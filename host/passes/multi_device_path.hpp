// Several OpenCL devices path-tracing one frame in one process (clshade render --device all,
// or a list; docs/SCALING.md). The frame's samples are cut into chunks of about a quarter of
// a second's work, shorter towards the end; each device, on a thread of its own, takes the next chunk
// whenever it finishes one, so faster devices take more (balance by measured throughput, without a
// calibration run). Each device sums its chunks as one process does; the devices' sums are merged in double
// in device order, as clshade merge does, so the frame is the one-device frame within merge's bound (8 eps of
// each value when the devices draw the same samples to the bit).
#pragma once

#include <atomic>
#include <cstdint>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "cl/opencl.hpp"
#include "raster/gbuffer.hpp"
#include "scene/scene.hpp"
#include "stochastic/partial_frame.hpp"
#include "stochastic/trace_settings.hpp"

namespace clshade {

struct DeviceShare {
    std::string device;               // the device's name
    std::vector<SampleRange> chunks;  // the chunks it rendered, in order
    uint32_t samples = 0;             // their total
    double seconds = 0;               // from its first chunk to the end of its last
};

struct MultiDeviceFrame {
    PartialFrame frame;               // the merge of every device's part
    std::vector<DeviceShare> shares;  // one per device, in the order given
    bool stopped = false;             // a stop request ended it before every chunk was done
    bool out_of_time = false;         // the time limit did
};

struct MultiDeviceOptions {
    SampleRange range{0, 64};  // the samples to render
    // The largest chunk (a power of two; halved towards the end, while two rounds of chunks
    // would overrun the samples left); 0: a power of two near range / (8 devices). A device
    // asks for chunks of about kTargetPassSeconds, as progressive passes are sized.
    uint32_t chunk = 0;
    // Name/value pairs that make the parts one frame (PartialFrame::settings).
    std::vector<std::pair<std::string, std::string>> settings;
    std::ostream* progress = nullptr;  // a line per second while rendering, if given
    // Seconds of sampling, from the first device ready; 0: none. The frame's first chunk is
    // always rendered; after it, no device starts a chunk that its last chunk's pace says would
    // end past the limit, and chunks shrink (by halves) to end within it.
    double time_limit = 0;
};

// Renders options.range on `devices` (at least one; the same device twice is allowed) and
// merges the parts. A device that fails stops the others; its error is rethrown after every
// thread has ended. `stop` (Ctrl-C) ends the work after the chunks in flight; what was done is
// merged (the ranges say which samples).
MultiDeviceFrame render_on_devices(const std::vector<cl::Device>& devices, const Scene& scene,
                                   const TraceScene& trace, const GBuffer& gbuffer,
                                   const PathTraceSettings& settings, const MultiDeviceOptions& options,
                                   const std::atomic<bool>& stop);

}  // namespace clshade
