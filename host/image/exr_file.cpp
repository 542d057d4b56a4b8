// EXR files through OpenEXR: float RGBA plus named channels (AOVs), ZIP-compressed (lossless),
// text metadata as string attributes of the header.
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>

#include <algorithm>
#include <exception>
#include <string>
#include <thread>
#include <vector>

#include "common/error.hpp"
#include "image/image_codecs.hpp"

namespace clshade {

namespace {

// ZIP compression of scan-line blocks runs on OpenEXR's thread pool: one thread per core
// (its default is none).
void use_every_core() {
    static const bool once = [] {
        Imf::setGlobalThreadCount(int(std::max(1u, std::thread::hardware_concurrency())));
        return true;
    }();
    (void)once;
}

// The file's data window and its size; InputError for an empty or absurd one.
struct Window {
    Imath::Box2i box;
    int64_t width, height;
};

Window checked_window(const Imf::InputFile& in, const std::filesystem::path& path) {
    const Imath::Box2i box = in.header().dataWindow();
    const int64_t width = int64_t(box.max.x) - box.min.x + 1, height = int64_t(box.max.y) - box.min.y + 1;
    if (width <= 0 || height <= 0 || uint64_t(width) * uint64_t(height) > kMaxImagePixels)
        throw InputError("cannot read image " + path.string() + ": unsupported size " + std::to_string(width) + "x" +
                         std::to_string(height));
    return {box, width, height};
}

// Opens `path` and runs `read(file, window)`; every failure is an InputError naming the file.
template <class Read>
auto read_exr(const std::filesystem::path& path, Read read) {
    use_every_core();
    try {
        Imf::InputFile in(path.c_str());
        return read(in, checked_window(in, path));
    } catch (const InputError&) {
        throw;
    } catch (const std::exception& e) {
        throw InputError("cannot read image " + path.string() + ": " + e.what());
    }
}

}  // namespace

void write_exr_file(const std::filesystem::path& destination, const std::filesystem::path& file,
                    const Image& image, const WriteOptions& options) {
    use_every_core();
    const int width = int(image.width), height = int(image.height);
    try {
        Imf::Header header(width, height);
        header.compression() = Imf::ZIP_COMPRESSION;
        Imf::FrameBuffer frame;
        const size_t row = sizeof(float) * 4 * image.width;
        const char* names[4] = {"R", "G", "B", "A"};
        for (int c = 0; c < 4; ++c) {
            header.channels().insert(names[c], Imf::Channel(Imf::FLOAT));
            frame.insert(names[c], Imf::Slice(Imf::FLOAT, const_cast<char*>(reinterpret_cast<const char*>(&image.rgba[size_t(c)])),
                                              sizeof(float) * 4, row));
        }
        for (const NamedChannel& channel : options.extra_channels) {
            header.channels().insert(channel.name, Imf::Channel(Imf::FLOAT));
            frame.insert(channel.name,
                         Imf::Slice(Imf::FLOAT, const_cast<char*>(reinterpret_cast<const char*>(channel.values.data())),
                                    sizeof(float), sizeof(float) * image.width));
        }
        for (const auto& [name, value] : options.metadata) header.insert(name, Imf::StringAttribute(value));
        Imf::OutputFile out(file.c_str(), header);
        out.setFrameBuffer(frame);
        out.writePixels(height);
    } catch (const std::exception& e) {
        throw RuntimeError("cannot write " + destination.string() + ": " + e.what());
    }
}

Image read_exr_file(const std::filesystem::path& path) {
    return read_exr(path, [&](Imf::InputFile& in, const Window& w) {
        const Imath::Box2i& window = w.box;
        const int64_t width = w.width, height = w.height;
        const Imf::ChannelList& channels = in.header().channels();
        // Colour from R, G, B; else grey from Y, else from the first channel (by name).
        std::vector<std::string> sources;
        if (channels.findChannel("R") && channels.findChannel("G") && channels.findChannel("B")) {
            sources = {"R", "G", "B"};
        } else {
            const std::string grey = channels.findChannel("Y") ? "Y" : channels.begin() != channels.end()
                                                                            ? channels.begin().name()
                                                                            : "";
            if (grey.empty()) throw InputError("cannot read image " + path.string() + ": no channels");
            sources = {grey};
        }
        Image image(static_cast<uint32_t>(width), static_cast<uint32_t>(height));
        // Slices addressed relative to the data window's corner, as OpenEXR expects.
        char* base = reinterpret_cast<char*>(image.rgba.data()) -
                     (int64_t(window.min.x) + int64_t(window.min.y) * width) * int64_t(sizeof(float) * 4);
        const size_t x_stride = sizeof(float) * 4, y_stride = x_stride * size_t(width);
        Imf::FrameBuffer frame;
        for (size_t c = 0; c < sources.size(); ++c)
            frame.insert(sources[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), x_stride, y_stride));
        // A missing alpha channel reads as 1 (the fill value).
        frame.insert("A", Imf::Slice(Imf::FLOAT, base + 3 * sizeof(float), x_stride, y_stride, 1, 1, 1.0));
        in.setFrameBuffer(frame);
        in.readPixels(window.min.y, window.max.y);
        if (sources.size() == 1)
            for (size_t p = 0; p < image.rgba.size(); p += 4) image.rgba[p + 1] = image.rgba[p + 2] = image.rgba[p];
        return image;
    });
}

ExrContents read_exr_contents(const std::filesystem::path& path) {
    return read_exr(path, [&](Imf::InputFile& in, const Window& w) {
        const Imath::Box2i& window = w.box;
        const int64_t width = w.width, height = w.height;
        ExrContents contents;
        contents.width = static_cast<uint32_t>(width);
        contents.height = static_cast<uint32_t>(height);
        const size_t pixels = size_t(width) * size_t(height);
        Imf::FrameBuffer frame;
        for (auto c = in.header().channels().begin(); c != in.header().channels().end(); ++c)
            contents.channels.emplace_back(c.name(), std::vector<float>(pixels));
        for (auto& [name, values] : contents.channels) {
            char* base = reinterpret_cast<char*>(values.data()) -
                         (int64_t(window.min.x) + int64_t(window.min.y) * width) * int64_t(sizeof(float));
            frame.insert(name, Imf::Slice(Imf::FLOAT, base, sizeof(float), sizeof(float) * size_t(width)));
        }
        in.setFrameBuffer(frame);
        in.readPixels(window.min.y, window.max.y);
        for (auto a = in.header().begin(); a != in.header().end(); ++a)
            if (const auto* text = dynamic_cast<const Imf::StringAttribute*>(&a.attribute()))
                contents.metadata.emplace_back(a.name(), text->value());
        return contents;
    });
}

}  // namespace clshade
