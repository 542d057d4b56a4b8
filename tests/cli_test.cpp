// The clshade command line end to end: the default render gives a PNG and an EXR of the
// right size with no NaN; bad arguments and bad scenes exit 2 with a message and leave
// existing outputs alone.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <OpenImageIO/imageio.h>
#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "image/image.hpp"
#include "support/encoded_files.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace clshade {
namespace {

using test::run_clshade;
using test::run_clshade_with;

using test::quoted;

std::string read_file(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Cli, DefaultRenderWritesPngAndExrOfTheRightSize) {
    test::TempDir dir;
    auto png = dir / "default.png", exr = dir / "default.exr";
    auto r = run_clshade("render --width 160 --height 90 --aov normal,depth -o " + quoted(png) + " -o " + quoted(exr));
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char* stage :
         {"load + device", "raster", "upload", "build", "first launch", "kernel", "readback", "write"})
        EXPECT_NE(r.output.find(std::string(stage) + " "), std::string::npos) << "stage " << stage << ":\n" << r.output;
    for (const auto& file : {png, exr}) {
        Image image = read_image(file);
        EXPECT_EQ(image.width, 160u);
        EXPECT_EQ(image.height, 90u);
        size_t lit = 0;
        for (size_t i = 0; i < image.rgba.size(); ++i) {
            ASSERT_FALSE(std::isnan(image.rgba[i])) << file << " value " << i;
            lit += i % 4 == 3 && image.rgba[i] > 0;
        }
        // The default scene fills most of the frame.
        EXPECT_GT(lit, 160u * 90u / 3) << file;
    }
    // No temporary files are left behind.
    size_t files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir.path())) files += entry.is_regular_file();
    EXPECT_EQ(files, 2u);
}

// --threads sets the host threads of the rasterizer and the PNG writer: one thread and three
// (the PNG's image data in three parts, 210 rows) give the same pixels.
TEST(Cli, ThreadCountDoesNotChangeThePng) {
    test::TempDir dir;
    for (const char* threads : {"1", "3"}) {
        auto r = run_clshade(std::string("render --width 96 --height 210 --threads ") + threads + " -o " +
                             quoted(dir / (std::string(threads) + ".png")));
        ASSERT_EQ(r.status, 0) << r.output;
    }
    const Image one = read_image(dir / "1.png"), three = read_image(dir / "3.png");
    ASSERT_EQ(one.width, 96u);
    ASSERT_EQ(one.height, 210u);
    EXPECT_EQ(one.rgba, three.rgba);
}

TEST(Cli, ReferenceOptionReportsTheError) {
    test::TempDir dir;
    auto r = run_clshade("render --width 64 --height 36 --reference --model phong -o " + quoted(dir / "a.exr"));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("error against the double-precision reference: max relative"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("(channels at least 0.001 of the brightest)"), std::string::npos) << r.output;
}

TEST(Cli, DevicesListsEachDevice) {
    auto r = run_clshade("devices");
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char* field : {"0: ", "compute units", "max work-group size", "local memory", "global memory", "fp64",
                              "OpenCL C"})
        EXPECT_NE(r.output.find(field), std::string::npos) << field << "\n" << r.output;
}

TEST(Cli, CompareReportsMetricsAndWritesAHeatmap) {
    test::TempDir dir;
    ASSERT_EQ(run_clshade("render --width 48 --height 27 --model lambert -o " + quoted(dir / "a.exr")).status, 0);
    ASSERT_EQ(run_clshade("render --width 48 --height 27 --model phong -o " + quoted(dir / "b.exr")).status, 0);
    auto r = run_clshade("compare " + quoted(dir / "a.exr") + " " + quoted(dir / "b.exr") + " --heatmap " +
                         quoted(dir / "heat.png"));
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char* field : {"max abs", "RMSE", "rel. RMSE", "PSNR", "worst pixel"})
        EXPECT_NE(r.output.find(field), std::string::npos) << field << "\n" << r.output;
    EXPECT_EQ(read_image(dir / "heat.png").width, 48u);
}

struct BadCase {
    const char* name;
    std::string arguments;  // "%s" stands for the temporary folder
    const char* message;    // expected in the output
};

TEST(Cli, BadInputExitsTwoWithAMessageAndKeepsOldOutputs) {
    test::TempDir dir;
    const auto old_output = dir.write("keep.png", "an older file that must survive");
    dir.write("broken.gltf", "{ this is not json");
    dir.write("escape.gltf", R"({"asset":{"version":"2.0"},"buffers":[{"uri":"../../etc/passwd","byteLength":4}]})");
    const std::string keep = " -o " + quoted(old_output);
    for (const char* fifo : {"fifo.exr", "fifo.gltf"}) ASSERT_EQ(mkfifo((dir / fifo).c_str(), 0600), 0);
    std::filesystem::create_directory(dir / "folder.png");
    auto in_dir = [&](const char* name) { return quoted(dir / name); };
    const BadCase cases[] = {
        {"zero width", "render --width 0" + keep, "--width"},
        {"huge width", "render --width 100000" + keep, "--width"},
        {"unknown model", "render --model toon" + keep, "--model"},
        {"unknown falloff", "render --falloff linear" + keep, "--falloff"},
        {"no falloff in the path tracer", "render --method path --falloff none" + keep, "fall off as 1/d^2"},
        {"missing scene", "render " + in_dir("missing.gltf") + keep, "missing.gltf"},
        {"malformed scene", "render " + in_dir("broken.gltf") + keep, "broken.gltf"},
        {"scene escaping its folder", "render " + in_dir("escape.gltf") + keep, "escape.gltf"},
        {"unsupported output format", "render -o " + in_dir("out.bmp"), "unsupported format"},
        {"missing output folder", "render -o " + in_dir("no/such/folder/out.png"), "does not exist"},
        {"one output named twice", "render" + keep + " -o " + quoted(dir / "." / "keep.png"),
         "is named twice"},
        {"no such device", "render --device no-such-device" + keep, "no OpenCL device matches"},
        {"a material variant the scene lacks", "render --variant dusk" + keep,
         "no material variant 'dusk' (KHR_materials_variants): the file has none"},
        // The device is found beside the scene's load; a scene that fails is what gets reported.
        {"a malformed scene and no such device",
         "render " + in_dir("broken.gltf") + " --device no-such-device" + keep, "broken.gltf"},
        {"more than the device holds", "render --width 65536 --height 65536" + keep, "device memory"},
        {"no output", "render", "--output"},
        {"unknown command", "paint", "paint"},
        {"unknown sampler", "render --method path --sampler halton" + keep, "--sampler"},
        {"unknown filter", "render --method path --filter mitchell" + keep, "--filter"},
        {"filter too wide", "render --method path --filter-width 40" + keep, "--filter-width"},
        {"noise threshold without path tracing", "render --noise-threshold 0.05" + keep, "--method path"},
        {"negative target error", "render --method path --target-error -1" + keep, "--target-error"},
        {"filter width without a filter", "render --method path --filter none --filter-width 2" + keep,
         "pixel filter"},
        {"antialiasing for the path tracer", "render --method path --aa 4" + keep, "--aa"},
        {"too many sub-pixel positions", "render --aa 100000" + keep, "--aa"},
        {"sample counts without path tracing", "render --aov samples" + keep, "--method path"},
        {"NaN ambient", "render --ambient nan" + keep, "--ambient"},
        {"ambient overflowing float", "render --ambient 1e39" + keep, "not a finite single-precision number"},
        {"NaN environment", "render --method path --environment 1,nan,1" + keep, "--environment"},
        {"environment overflowing float", "render --method path --environment 1e39" + keep, "--environment"},
        {"NaN time limit", "render --method path --time-limit nan" + keep, "--time-limit"},
        {"infinite time limit", "render --method path --time-limit inf" + keep, "--time-limit"},
        {"NaN noise threshold", "render --method path --noise-threshold nan" + keep, "--noise-threshold"},
        {"NaN filter width", "render --method path --filter-width nan" + keep, "--filter-width"},
        {"infinite exposure", "render --exposure -inf" + keep, "--exposure"},
        {"not a number at all", "render --ambient 0.5x" + keep, "is not a number"},
        {"an unwritable second output", "render" + keep + " -o /proc/x.png", "/proc/x.png"},
        {"an output that is a directory", "render" + keep + " -o " + in_dir("folder.png"), "is a directory"},
        {"a heatmap in a missing folder",
         "compare " + in_dir("keep.png") + " " + in_dir("keep.png") + " --heatmap " + in_dir("no/such/h.png"),
         "does not exist"},
        {"compare a device file", "compare /dev/zero /dev/zero", "not a regular file"},
        {"compare a FIFO", "compare " + in_dir("fifo.exr") + " " + in_dir("keep.png"), "not a regular file"},
        {"a FIFO as the scene", "render " + in_dir("fifo.gltf") + keep, "not a regular file"},
        {"a device file as the scene", "render /dev/zero" + keep, "/dev/zero: unsupported file type"},
        {"compare with a missing file", "compare " + in_dir("nothing.exr") + " " + in_dir("keep.png"),
         "nothing.exr"},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.name);
        auto r = run_clshade(c.arguments);
        EXPECT_EQ(r.status, 2) << r.output;
        EXPECT_NE(r.output.find(c.message), std::string::npos) << r.output;
        EXPECT_EQ(read_file(old_output), "an older file that must survive");
        for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
            EXPECT_NE(entry.path().filename().string()[0], '.') << "temporary left: " << entry.path();
    }
}

TEST(Cli, PathTracingReportsProgressAndWritesTheImage) {
    test::TempDir dir;
    auto r = run_clshade("render " + quoted(std::filesystem::path(CLSHADE_SOURCE_DIR) / "scenes/cornell.gltf") + " --method path --model lambert --spp 8 --width 40 --height 40 --aov variance,depth -o " +
                         quoted(dir / "cornell.exr"));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("samples: 8/8 (100%)"), std::string::npos) << r.output;  // not a terminal: plain lines
    Image image = read_image(dir / "cornell.exr");
    double sum = 0;
    for (size_t i = 0; i < image.rgba.size(); i += 4) sum += image.rgba[i];
    EXPECT_GT(sum, 0.0);
}

// One named channel of an EXR file (empty if it is not there).
std::vector<float> read_exr_channel(const std::filesystem::path& path, const std::string& name) {
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) return {};
    const OIIO::ImageSpec& spec = in->spec();
    const size_t pixels = size_t(spec.width) * size_t(spec.height), channels = size_t(spec.nchannels);
    std::vector<float> all(pixels * channels), values;
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, all.data())) return {};
    for (size_t c = 0; c < channels; ++c)
        if (spec.channelnames[c] == name)
            for (size_t p = 0; p < pixels; ++p) values.push_back(all[p * channels + c]);
    return values;
}

TEST(Cli, AdaptiveSamplingReportsLivePixelsAndWritesSampleCounts) {
    test::TempDir dir;
    auto r = run_clshade("render " + quoted(std::filesystem::path(CLSHADE_SOURCE_DIR) / "scenes/cornell.gltf") +
                         " --method path --model lambert --spp 256 --width 32 --height 32 --noise-threshold 0.2 "
                         "--min-spp 8 --filter gaussian --aov samples -o " + quoted(dir / "adaptive.exr"));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("pixels live"), std::string::npos) << r.output;  // in the progress lines
    EXPECT_NE(r.output.find("estimated relative RMSE"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("sobol sampler"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("gaussian filter"), std::string::npos) << r.output;
    // The sample-count AOV: every pixel between the minimum and the maximum, and not all equal
    // (a loose threshold stops the smooth pixels early).
    std::vector<float> counts = read_exr_channel(dir / "adaptive.exr", "samples");
    ASSERT_EQ(counts.size(), 32u * 32u);
    float lo = counts[0], hi = counts[0];
    for (float c : counts) lo = std::min(lo, c), hi = std::max(hi, c);
    EXPECT_GE(lo, 8.0f);
    EXPECT_LE(hi, 256.0f);
    EXPECT_LT(lo, hi);
}

TEST(Cli, DirectPassAntialiasingGivesEdgesFractionalAlpha) {
    test::TempDir dir;
    auto r = run_clshade("render --width 64 --height 36 --aa 8 -o " + quoted(dir / "aa.exr"));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("8 sub-pixel positions"), std::string::npos) << r.output;
    Image image = read_image(dir / "aa.exr");
    size_t partial = 0;
    for (size_t i = 3; i < image.rgba.size(); i += 4) partial += image.rgba[i] > 0 && image.rgba[i] < 1;
    EXPECT_GT(partial, 0u);
}

// A long path-traced render, signalled once it reports progress (test::signal_when_ready).
test::CommandResult signal_render(const test::TempDir& dir, const char* signal, const std::filesystem::path& output) {
    const std::string command = quoted(std::filesystem::path(CLSHADE_BINARY)) + " render " +
                                quoted(std::filesystem::path(CLSHADE_SOURCE_DIR) / "scenes/cornell.gltf") +
                                " --method path --spp 16000000 --width 32 --height 32 -o " + quoted(output);
    return test::signal_when_ready(dir.path(), command, "samples:", signal);
}

size_t temporaries_in(const test::TempDir& dir) {
    size_t count = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
        count += entry.path().filename().string().rfind(".", 0) == 0;
    return count;
}

// SIGINT, SIGTERM and SIGHUP stop the render after the current pass; the image is written,
// marked in its metadata, no temporary is left, and the status is 128 + the signal.
TEST(Cli, StopSignalsWriteTheSamplesSoFar) {
    for (const auto& [signal, number] : {std::pair{"INT", 2}, std::pair{"TERM", 15}, std::pair{"HUP", 1}}) {
        SCOPED_TRACE(signal);
        test::TempDir dir;
        const test::CommandResult run = signal_render(dir, signal, dir / "partial.exr");
        EXPECT_EQ(run.status, 128 + number) << run.output;
        EXPECT_NE(run.output.find(std::string("interrupted by SIG") + signal + ": writing the"), std::string::npos)
            << run.output;
        EXPECT_EQ(read_image(dir / "partial.exr").width, 32u);
        auto in = OIIO::ImageInput::open((dir / "partial.exr").string());
        ASSERT_TRUE(in);
        const std::string mark = in->spec().get_string_attribute("clshade:interrupted");
        EXPECT_EQ(mark.rfind(std::string("SIG") + signal + " after ", 0), 0u) << mark;
        EXPECT_EQ(temporaries_in(dir), 0u);
    }
}

// Signals clshade does not handle act as they normally do, although PoCL's LLVM installs
// handlers for them (without reassert_signal_actions the render went on after SIGQUIT and
// SIGUSR1): the process ends by the signal and writes no output. (Its reserved temporary
// stays behind, as after SIGKILL: such a signal runs no handler.)
TEST(Cli, UnhandledSignalsKeepTheirDefaultAction) {
    for (const auto& [signal, number] : {std::pair{"QUIT", 3}, std::pair{"USR1", 10}}) {
        SCOPED_TRACE(signal);
        test::TempDir dir;
        const test::CommandResult run = signal_render(dir, signal, dir / "never.exr");
        EXPECT_EQ(run.status, 128 + number) << run.output;
        EXPECT_FALSE(std::filesystem::exists(dir / "never.exr"));
    }
}

// SIGKILL runs no handler, so the killed render's temporary stays; the next run with the same
// output removes it, says so, and leaves alone what is not provably its own and stale: a
// temporary of a running process (this test's), one from another host, other dot-files.
TEST(Cli, StaleTemporariesOfAKilledRunAreRemovedByTheNext) {
    test::TempDir dir;
    const test::CommandResult killed = signal_render(dir, "KILL", dir / "out.exr");
    ASSERT_EQ(killed.status, 128 + 9) << killed.output;
    std::filesystem::path stale;
    for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
        if (entry.path().filename().string().rfind(".out.tmp-", 0) == 0) stale = entry.path();
    ASSERT_FALSE(stale.empty()) << "SIGKILL left no temporary";
    // ".out.tmp-<host>-<pid>-<16 hex>.exr": the same host, this (running) process.
    const std::string name = stale.filename().string();
    const std::string owner = name.substr(9, name.size() - 9 - 4);  // <host>-<pid>-<hex>
    const std::string host = owner.substr(0, owner.rfind('-', owner.size() - 18));
    const std::vector<std::string> decoys = {
        ".out.tmp-" + host + "-" + std::to_string(getpid()) + "-0123456789abcdef.exr",  // alive
        ".out.tmp-another_host-" + owner.substr(host.size() + 1) + ".exr",             // elsewhere
        ".out.tmp-notes.exr",                                                            // not ours
    };
    for (const auto& d : decoys) dir.write(d, "");
    auto r = run_clshade("render --width 16 --height 16 -o " + quoted(dir / "out.exr"));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_FALSE(std::filesystem::exists(stale)) << name;
    EXPECT_NE(r.output.find("removed " + stale.string() + ", a temporary left by process"), std::string::npos)
        << r.output;
    for (const auto& d : decoys) EXPECT_TRUE(std::filesystem::exists(dir / d)) << d;
    EXPECT_TRUE(std::filesystem::exists(dir / "out.exr"));
}

// The Cornell box is lit by its emissive lamp alone: the direct pass shows the lamp and
// lights nothing else, and says so (the image is as the scene asks: no default light); the
// path tracer, which lights the box with it, does not warn.
TEST(Cli, DirectPassWarnsWhenEmissionIsTheOnlyLight) {
    test::TempDir dir;
    const std::string cornell = quoted(std::filesystem::path(CLSHADE_SOURCE_DIR) / "scenes/cornell.gltf");
    const std::string warning = "its only light is emissive materials";
    auto direct = run_clshade("render " + cornell + " --width 16 --height 16 -o " + quoted(dir / "d.exr"));
    EXPECT_EQ(direct.status, 0) << direct.output;
    EXPECT_NE(direct.output.find(warning), std::string::npos) << direct.output;
    EXPECT_EQ(direct.output.find("adding a headlight"), std::string::npos) << direct.output;
    auto path = run_clshade("render " + cornell + " --method path --spp 2 --width 16 --height 16 -o " +
                            quoted(dir / "p.exr"));
    EXPECT_EQ(path.status, 0) << path.output;
    EXPECT_EQ(path.output.find(warning), std::string::npos) << path.output;
}

// A scene with nothing that gives light (the Cornell box without its lamp, as most glTF
// sample models are) is lit by a headlight by default, with a warning; --default-light none
// renders it black, still with the warning; environment lights it from everywhere.
TEST(Cli, SceneWithoutLightsGetsADefaultLightAndAWarning) {
    test::TempDir dir;
    std::ifstream in(std::filesystem::path(CLSHADE_SOURCE_DIR) / "scenes/cornell.gltf");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (const std::string& key : {std::string("\"emissiveFactor\""), std::string("\"emissiveStrength\"")}) {
        const size_t at = text.find(key);
        ASSERT_NE(at, std::string::npos) << key;
        text.replace(at, key.size(), "\"unused\"");  // no emission left: extras-style junk is ignored
    }
    const auto scene = dir.write("unlit.gltf", text);
    auto mean_red = [&](const std::string& arguments) {
        auto r = run_clshade("render " + quoted(scene) + " --width 32 --height 32 " + arguments + " -o " +
                             quoted(dir / "out.exr"));
        EXPECT_EQ(r.status, 0) << r.output;
        EXPECT_NE(r.output.find("has no lights, no emissive materials and no ambient light"), std::string::npos)
            << r.output;
        const Image image = read_image(dir / "out.exr");
        double sum = 0;
        for (size_t i = 0; i < image.rgba.size(); i += 4) sum += image.rgba[i];
        return sum / double(image.width * image.height);
    };
    EXPECT_GT(mean_red(""), 0.05);
    EXPECT_GT(mean_red("--method path --spp 4"), 0.02);
    EXPECT_GT(mean_red("--default-light environment"), 0.05);
    EXPECT_GT(mean_red("--default-light environment --method path --spp 4"), 0.05);
    EXPECT_EQ(mean_red("--default-light none"), 0.0);
}

// A quad in front of the automatic camera with a 2 x 2 RGBA texture (`texels`, row by row from
// the top), sampled NEAREST, on material 0 = `material` with baseColorTexture 0 and metallic 0
// added; the file's path in `dir`.
std::filesystem::path textured_quad(const test::TempDir& dir, const std::vector<uint8_t>& texels,
                                    nlohmann::json material = nlohmann::json::object()) {
    material["pbrMetallicRoughness"] = {{"baseColorTexture", {{"index", 0}}}, {"metallicFactor", 0.0}};
    const std::string png = test::png_bytes(2, 2, texels);
    std::string bin;
    const float positions[] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
    const float uvs[] = {0, 1, 1, 1, 1, 0, 0, 0};  // v = 0 is the image's top row
    const uint16_t indices[] = {0, 1, 2, 0, 2, 3};
    bin.append(reinterpret_cast<const char*>(positions), sizeof positions);
    bin.append(reinterpret_cast<const char*>(uvs), sizeof uvs);
    bin.append(reinterpret_cast<const char*>(indices), sizeof indices);
    nlohmann::json doc = {
        {"asset", {{"version", "2.0"}}},
        {"buffers",
         {{{"byteLength", bin.size()},
           {"uri", "data:application/octet-stream;base64," + test::base64(bin)}}}},
        {"bufferViews",
         {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", sizeof positions}},
          {{"buffer", 0}, {"byteOffset", sizeof positions}, {"byteLength", sizeof uvs}},
          {{"buffer", 0}, {"byteOffset", sizeof positions + sizeof uvs}, {"byteLength", sizeof indices}}}},
        {"accessors",
         {{{"bufferView", 0},
           {"componentType", 5126},
           {"count", 4},
           {"type", "VEC3"},
           {"min", {-1, -1, 0}},
           {"max", {1, 1, 0}}},
          {{"bufferView", 1}, {"componentType", 5126}, {"count", 4}, {"type", "VEC2"}},
          {{"bufferView", 2}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}}}},
        {"meshes",
         {{{"primitives",
            {{{"attributes", {{"POSITION", 0}, {"TEXCOORD_0", 1}}}, {"indices", 2}, {"material", 0}}}}}}},
        {"materials", {material}},
        {"textures", {{{"source", 0}, {"sampler", 0}}}},
        {"samplers", {{{"magFilter", 9728}}}},
        {"images", {{{"uri", "data:image/png;base64," + test::base64(png)}}}},
        {"nodes", {{{"mesh", 0}}}},
        {"scenes", {{{"nodes", {0}}}}},
        {"scene", 0},
    };
    return dir.write("textured.gltf", doc.dump());
}

// The colour at (fx, fy) of a 64 x 64 image, as fractions of its width and height.
glm::vec3 pixel_at(const Image& image, double fx, double fy) {
    const size_t at = (size_t(fy * 64) * 64 + size_t(fx * 64)) * 4;
    return glm::vec3(image.rgba[at], image.rgba[at + 1], image.rgba[at + 2]);
}

// The textured quad's four quarters in a 64 x 64 image (it fills the middle of the frame;
// sampled well inside each quarter): top left, top right, bottom left, bottom right.
void expect_quarters(const Image& image, glm::vec3 top_left, glm::vec3 top_right, glm::vec3 bottom_left,
                     glm::vec3 bottom_right) {
    EXPECT_EQ(pixel_at(image, 0.4, 0.4), top_left);
    EXPECT_EQ(pixel_at(image, 0.6, 0.4), top_right);
    EXPECT_EQ(pixel_at(image, 0.4, 0.6), bottom_left);
    EXPECT_EQ(pixel_at(image, 0.6, 0.6), bottom_right);
}

// The quad with red | green over blue | white: the direct pass and the path tracer show the four
// colours in the four quarters, and so does per-vertex shading (the light per vertex, the
// texture per pixel), without a warning: the quad has no roughness or normal texture.
TEST(Cli, BaseColourTextureShowsInTheDirectPass) {
    test::TempDir dir;
    const auto scene =
        textured_quad(dir, {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255});
    auto r = run_clshade("render " + quoted(scene) + " --width 64 --height 64 --model lambert --ambient 1 "
                         "--default-light none -o " + quoted(dir / "out.exr"));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(r.output.find("textures"), std::string::npos) << r.output;
    // Ambient 1 and k_a = k_d = the texel (linear 1 or 0): each quarter's centre is its colour.
    expect_quarters(read_image(dir / "out.exr"), {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1});
    // The path tracer's G-buffer first hits under a uniform environment: each quarter's colour
    // again (a texel of 0 reflects nothing), with no warning.
    r = run_clshade("render " + quoted(scene) +
                    " --width 64 --height 64 --method path --model lambert --spp 4 --filter none "
                    "--environment 1 -o " + quoted(dir / "path.exr"));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(r.output.find("textures"), std::string::npos) << r.output;
    const Image path = read_image(dir / "path.exr");
    const auto path_pixel = [&](double fx, double fy) { return pixel_at(path, fx, fy); };
    EXPECT_GT(path_pixel(0.4, 0.4).r, 0.1f);
    EXPECT_EQ(path_pixel(0.4, 0.4).g, 0.0f);
    EXPECT_EQ(path_pixel(0.6, 0.4).r, 0.0f);
    EXPECT_GT(path_pixel(0.6, 0.4).g, 0.1f);
    EXPECT_EQ(path_pixel(0.4, 0.6).r, 0.0f);
    EXPECT_GT(path_pixel(0.4, 0.6).b, 0.1f);
    r = run_clshade("render " + quoted(scene) +
                    " --width 64 --height 64 --model lambert --ambient 1 "
                    "--default-light none --shading vertex -o " +
                    quoted(dir / "vertex.exr"));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(r.output.find("textures"), std::string::npos) << r.output;
    expect_quarters(read_image(dir / "vertex.exr"), {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1});
}

// KHR_materials_unlit on the textured quad, in a file without lights: each quarter shows its
// texel times the base colour factor as it is, in both shadings and in the path tracer's first
// hits (a white texel times (0.5, 0.25, 1)), and a scene of nothing but unlit surfaces gets no
// default light and no warning.
TEST(Cli, UnlitMaterialsShowTheirColourWithoutLight) {
    test::TempDir dir;
    nlohmann::json material = {{"extensions", {{"KHR_materials_unlit", nlohmann::json::object()}}}};
    const auto scene =
        textured_quad(dir, {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255}, material);
    // textured_quad sets the base colour texture; the factor goes beside it.
    nlohmann::json doc = nlohmann::json::parse(read_file(scene));
    doc["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"] = {0.5, 0.25, 1.0, 1.0};
    const auto unlit = dir.write("unlit.gltf", doc.dump());
    for (const char* pass : {"", "--shading vertex", "--method path --spp 4 --filter none"}) {
        SCOPED_TRACE(pass);
        auto r = run_clshade("render " + quoted(unlit) + " --width 64 --height 64 " + pass + " -o " +
                             quoted(dir / "out.exr"));
        ASSERT_EQ(r.status, 0) << r.output;
        EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;
        expect_quarters(read_image(dir / "out.exr"), {0.5f, 0, 0}, {0, 0.25f, 0}, {0, 0, 1},
                        {0.5f, 0.25f, 1});
    }
}

// What per-vertex shading leaves per vertex is said where it matters: scenes/textured.gltf's
// metallic-roughness texture shapes fragment highlights, not vertex ones. Textures in both
// passes and both storages give the same image bit for bit (tests/texel_storage_test.cpp).
TEST(Cli, VertexShadingSaysWhichTexturesStayPerVertex) {
    test::TempDir dir;
    const std::string textured = quoted(std::filesystem::path(CLSHADE_SOURCE_DIR) / "scenes/textured.gltf");
    auto r = run_clshade("render " + textured + " --width 32 --height 18 --shading vertex -o " +
                         quoted(dir / "v.exr"));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("roughness (or glossiness) textures do not shape the highlight"),
              std::string::npos)
        << r.output;
    r = run_clshade("render " + textured + " --width 32 --height 18 -o " + quoted(dir / "f.exr"));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(r.output.find("roughness textures"), std::string::npos) << r.output;
}

// alphaMode MASK on the quad: the green quarter's texels have alpha 0 and are cut out of the
// G-buffer (the background shows there); the others (alpha 1) stay. No warning about alpha, with
// or without shadows: shadow rays and paths test it too (tests/alpha_mask_test.cpp).
TEST(Cli, MaskTextureAlphaCutsFragmentsOut) {
    test::TempDir dir;
    const auto scene = textured_quad(dir, {255, 0, 0, 255, 0, 255, 0, 0, 0, 0, 255, 255, 255, 255, 255, 255},
                                     {{"alphaMode", "MASK"}});
    auto r = run_clshade("render " + quoted(scene) +
                         " --width 64 --height 64 --model lambert --ambient 1 "
                         "--default-light none --background 0.25,0.5,0.75 -o " +
                         quoted(dir / "out.exr"));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(r.output.find("alpha"), std::string::npos) << r.output;
    // The top right quarter is cut out: the background shows.
    expect_quarters(read_image(dir / "out.exr"), {1, 0, 0}, {0.25f, 0.5f, 0.75f}, {0, 0, 1}, {1, 1, 1});
    r = run_clshade("render " + quoted(scene) + " --width 16 --height 16 --shadows -o " +
                    quoted(dir / "s.exr"));
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(r.output.find("alpha"), std::string::npos) << r.output;
}

// Parts of a frame's samples (render --sample-range) merge into the frame one process
// renders with the same seed and sample count. The single process sums each pixel's samples
// in float with Kahan compensation (error <= 2 eps of the sum); each part does the same,
// and merge adds the parts in double: with the final float roundings, 8 eps of the pixel
// (eps = 2^-24) bounds the difference. A part that is the whole range is the same frame,
// bit for bit.
constexpr double merge_relative_tolerance = 8.0 / (1 << 24);

TEST(Cli, SampleRangesMergeToTheSingleProcessFrame) {
    test::TempDir dir;
    const std::string common = "render " + quoted(std::filesystem::path(CLSHADE_SOURCE_DIR) / "scenes/cornell.gltf") +
                               " --method path --width 24 --height 24 --seed 5 --bounces 4 ";
    auto run = [&](const std::string& arguments) {
        auto r = run_clshade(arguments);
        EXPECT_EQ(r.status, 0) << arguments << "\n" << r.output;
        return r;
    };
    run(common + "--spp 7 -o " + quoted(dir / "full.exr"));
    run(common + "--sample-range 0:7 -o " + quoted(dir / "whole.exr"));
    run(common + "--sample-range 0:3 -o " + quoted(dir / "a.exr"));
    run(common + "--sample-range 3:7 -o " + quoted(dir / "b.exr"));
    auto merged = run("merge " + quoted(dir / "b.exr") + " " + quoted(dir / "a.exr") + " -o " + quoted(dir / "m.exr") +
                      " -o " + quoted(dir / "m.png"));
    EXPECT_NE(merged.output.find("merged 2 parts: samples 0:3,3:7 (7 per pixel)"), std::string::npos)
        << merged.output;
    const Image full = read_image(dir / "full.exr"), whole = read_image(dir / "whole.exr"),
                m = read_image(dir / "m.exr");
    EXPECT_EQ(whole.rgba, full.rgba);
    ASSERT_EQ(m.rgba.size(), full.rgba.size());
    size_t lit = 0;
    for (size_t i = 0; i < full.rgba.size(); ++i) {
        ASSERT_LE(std::abs(double(m.rgba[i]) - full.rgba[i]), merge_relative_tolerance * std::abs(full.rgba[i]))
            << "value " << i << ": merged " << m.rgba[i] << ", single process " << full.rgba[i];
        lit += full.rgba[i] > 0;
    }
    EXPECT_GT(lit, full.rgba.size() / 2);
    EXPECT_TRUE(std::filesystem::exists(dir / "m.png"));
    // A merged frame is a partial frame again.
    run(common + "--sample-range 7:9 -o " + quoted(dir / "c.exr"));
    auto again = run("merge " + quoted(dir / "m.exr") + " " + quoted(dir / "c.exr") + " -o " + quoted(dir / "m9.exr"));
    EXPECT_NE(again.output.find("samples 0:3,3:7,7:9 (9 per pixel)"), std::string::npos) << again.output;
}

TEST(Cli, MismatchedOrOverlappingPartsAreRefused) {
    test::TempDir dir;
    const std::string scene = quoted(std::filesystem::path(CLSHADE_SOURCE_DIR) / "scenes/cornell.gltf");
    auto part = [&](const std::string& name, const std::string& arguments) {
        auto r = run_clshade("render " + scene + " --method path --height 16 " + arguments + " -o " +
                             quoted(dir / name));
        EXPECT_EQ(r.status, 0) << r.output;
    };
    part("a.exr", "--width 16 --seed 1 --sample-range 0:2");
    part("overlap.exr", "--width 16 --seed 1 --sample-range 1:3");
    part("seed.exr", "--width 16 --seed 2 --sample-range 2:4");
    part("size.exr", "--width 17 --seed 1 --sample-range 2:4");
    part("bounces.exr", "--width 16 --seed 1 --sample-range 2:4 --bounces 2");
    part("whole.exr", "--width 16 --seed 1 --spp 2");
    const std::vector<std::pair<std::string, std::string>> bad = {
        {"overlap.exr", "overlap samples 0:2"},
        {"seed.exr", "seed 2 instead of 1"},
        {"size.exr", "is 17x16 but"},
        {"bounces.exr", "bounces 2 instead of 5"},
        {"whole.exr", "is not a partial frame"},
    };
    for (const auto& [file, words] : bad) {
        auto r = run_clshade("merge " + quoted(dir / "a.exr") + " " + quoted(dir / file) + " -o " +
                             quoted(dir / "never.exr"));
        EXPECT_EQ(r.status, 2) << file << "\n" << r.output;
        EXPECT_NE(r.output.find(words), std::string::npos) << file << "\n" << r.output;
        EXPECT_FALSE(std::filesystem::exists(dir / "never.exr")) << file;
    }
    for (const auto& [arguments, words] : std::vector<std::pair<std::string, std::string>>{
             {"--method path --sample-range 3:3 -o x.exr", "must have A < B"},
             {"--method path --sample-range 3 -o x.exr", "is not A:B"},
             {"--sample-range 0:2 -o x.exr", "needs --method path"},
             {"--method path --sample-range 0:2 -o x.png", "written as .exr"},
             {"--method path --sample-range 0:2 --noise-threshold 0.1 -o x.exr", "fixed amount of work"}}) {
        auto r = run_clshade("render " + scene + " --width 8 --height 8 " + arguments);
        EXPECT_EQ(r.status, 2) << arguments << "\n" << r.output;
        EXPECT_NE(r.output.find(words), std::string::npos) << arguments << "\n" << r.output;
    }
}

// Every output says how it was made, in EXR header attributes that oiiotool --info -v shows.
TEST(Cli, EveryRenderRecordsHowItWasMade) {
    test::TempDir dir;
    for (const std::string& method : {std::string("direct"), std::string("path")}) {
        SCOPED_TRACE(method);
        auto r = run_clshade("render --width 24 --height 16 --method " + method + " --spp 3 -o " +
                             quoted(dir / "out.exr"));
        ASSERT_EQ(r.status, 0) << r.output;
        auto in = OIIO::ImageInput::open((dir / "out.exr").string());
        ASSERT_TRUE(in);
        auto attribute = [&](const char* name) { return in->spec().get_string_attribute(name); };
        EXPECT_EQ(attribute("clshade:version"), CLSHADE_VERSION_FOR_TESTS);
        EXPECT_NE(attribute("clshade:scene").find("default.gltf"), std::string::npos);
        EXPECT_EQ(attribute("clshade:model"), "blinn-phong");
        EXPECT_EQ(attribute("clshade:interrupted"), "no");
        EXPECT_FALSE(attribute("clshade:device").empty());
        EXPECT_FALSE(attribute("clshade:pass").empty());
        EXPECT_GT(std::stod(attribute("clshade:render_seconds")), 0.0);
        if (method == "path") {
            EXPECT_EQ(attribute("clshade:samples_per_pixel"), "3 of 3 asked for");
            EXPECT_EQ(attribute("clshade:seed"), "1");
            EXPECT_EQ(attribute("clshade:normalization"), "physical");
        } else {
            EXPECT_EQ(attribute("clshade:shading"), "fragment");
        }
    }
}

// The wavefront schedule renders the megakernel's image, bit for bit, through the whole
// command (both first-hit modes), and says which schedule made it.
TEST(Cli, WavefrontPathKernelRendersTheMegakernelsImage) {
    test::TempDir dir;
    for (const std::string filter : {"box", "none"}) {
        SCOPED_TRACE(filter);
        std::vector<Image> images;
        for (const std::string kernel : {"megakernel", "wavefront"}) {
            const auto out = dir / (kernel + "_" + filter + ".exr");
            auto r = run_clshade("render " +
                                 quoted(std::filesystem::path(CLSHADE_SOURCE_DIR) / "scenes/cornell.gltf") +
                                 " --method path --width 32 --height 24 --spp 5 --filter " + filter +
                                 " --path-kernel " + kernel + " -o " + quoted(out));
            ASSERT_EQ(r.status, 0) << r.output;
            images.push_back(read_image(out));
            auto in = OIIO::ImageInput::open(out.string());
            ASSERT_TRUE(in);
            EXPECT_EQ(in->spec().get_string_attribute("clshade:path_kernel"), kernel);
        }
        EXPECT_EQ(images[0].rgba, images[1].rgba);
        size_t lit = 0;
        for (size_t i = 0; i < images[0].rgba.size(); i += 4) lit += images[0].rgba[i] > 0;
        EXPECT_GT(lit, images[0].rgba.size() / 8);
    }
    auto bad = run_clshade("render --method path --path-kernel warp -o " + quoted(dir / "x.exr"));
    EXPECT_EQ(bad.status, 2);
    EXPECT_NE(bad.output.find("--path-kernel"), std::string::npos) << bad.output;
}

// A PNG is opaque over black unless asked otherwise (viewers showed the transparent
// background white); an EXR keeps alpha = coverage; --background composites every output.
TEST(Cli, PngIsOpaqueByDefaultAndBackgroundComposites) {
    test::TempDir dir;
    auto render = [&](const std::string& arguments) {
        auto r = run_clshade("render --width 48 --height 27 " + arguments);
        EXPECT_EQ(r.status, 0) << arguments << "\n" << r.output;
    };
    render("-o " + quoted(dir / "plain.exr") + " -o " + quoted(dir / "plain.png"));
    const Image exr = read_image(dir / "plain.exr"), png = read_image(dir / "plain.png");
    size_t uncovered = exr.rgba.size();
    for (size_t i = 3; i < exr.rgba.size(); i += 4) {
        EXPECT_EQ(png.rgba[i], 1.0f) << "PNG alpha of pixel " << i / 4;
        if (exr.rgba[i] == 0.0f && uncovered == exr.rgba.size()) uncovered = i - 3;
    }
    ASSERT_LT(uncovered, exr.rgba.size()) << "the default scene should leave some background";
    render("--background 1,0,0 -o " + quoted(dir / "red.exr"));
    const Image red = read_image(dir / "red.exr");
    EXPECT_EQ((std::vector<float>(red.rgba.begin() + long(uncovered), red.rgba.begin() + long(uncovered) + 4)),
              (std::vector<float>{1, 0, 0, 1}));
    render("--background 0,0,1,0.5 -o " + quoted(dir / "half.png"));
    const Image half = read_image(dir / "half.png");
    EXPECT_NEAR(half.rgba[uncovered + 2], 1.0f, 1e-6f);  // straight colour: blue
    EXPECT_NEAR(half.rgba[uncovered + 3], 0.5f, 0.5f / 255 + 1e-6f);
    auto bad = run_clshade("render --background 0,0,1,2 -o " + quoted(dir / "x.png"));
    EXPECT_EQ(bad.status, 2) << bad.output;
}

// The path tracer has no ambient term: --ambient with it is refused, a scene's ambient light
// is named as ignored, and a scene lit only by ambient light gets the default light.
TEST(Cli, PathTracerNeverIgnoresAmbientLightSilently) {
    test::TempDir dir;
    auto refused = run_clshade("render --method path --ambient 0.5 -o " + quoted(dir / "x.exr"));
    EXPECT_EQ(refused.status, 2) << refused.output;
    EXPECT_NE(refused.output.find("--environment"), std::string::npos) << refused.output;
    // The default scene has extras.ambient 0.05 and two lights.
    auto r = run_clshade("render --method path --spp 2 --width 16 --height 9 -o " + quoted(dir / "x.exr"));
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("the path tracer has no ambient term; the scene's ambient light is ignored"),
              std::string::npos)
        << r.output;
    EXPECT_EQ(r.output.find("has no lights"), std::string::npos) << r.output;  // its lights light it
}

// A time limit shorter than one sample still writes an image of one sample, not a black one
// of none, and says so; its metadata counts it.
TEST(Cli, AShortTimeLimitWritesTheFirstSample) {
    test::TempDir dir;
    const std::string cornell = quoted(std::filesystem::path(CLSHADE_SOURCE_DIR) / "scenes/cornell.gltf");
    auto r = run_clshade("render " + cornell +
                         " --method path --width 24 --height 24 --spp 4096 --time-limit 0.000001 -o " +
                         quoted(dir / "brief.exr"));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("time limit reached: writing 1 sample per pixel"), std::string::npos) << r.output;
    const Image image = read_image(dir / "brief.exr");
    size_t lit = 0;
    for (size_t i = 0; i < image.rgba.size(); i += 4)
        lit += image.rgba[i] + image.rgba[i + 1] + image.rgba[i + 2] > 0;
    EXPECT_GT(lit, image.rgba.size() / 8);  // a quarter of the pixels or more: the box is lit
    auto in = OIIO::ImageInput::open((dir / "brief.exr").string());
    ASSERT_TRUE(in);
    EXPECT_EQ(in->spec().get_string_attribute("clshade:samples_per_pixel"), "1 of 4096 asked for");
}

// --camera N looks through another of the file's cameras; a number it does not have is an
// error that lists them.
TEST(Cli, CameraChoosesAmongTheFilesCameras) {
    test::TempDir dir;
    std::ifstream in(std::filesystem::path(CLSHADE_SOURCE_DIR) / "scenes/default.gltf");
    nlohmann::json doc = nlohmann::json::parse(in);
    doc["cameras"].push_back({{"type", "perspective"}, {"name", "close"}, {"perspective", {{"yfov", 0.3}, {"znear", 0.1}}}});
    doc["nodes"].push_back({{"camera", int(doc["cameras"].size()) - 1}, {"translation", {0.0, 0.5, 4.0}}});
    doc["scenes"][0]["nodes"].push_back(int(doc["nodes"].size()) - 1);
    const auto scene = dir.write("two_cameras.gltf", doc.dump());
    auto render = [&](const std::string& camera, const std::string& out) {
        return run_clshade("render " + quoted(scene) + " --width 32 --height 18 " + camera + " -o " + quoted(dir / out));
    };
    ASSERT_EQ(render("", "first.exr").status, 0);
    ASSERT_EQ(render("--camera 0", "zero.exr").status, 0);
    ASSERT_EQ(render("--camera 1", "second.exr").status, 0);
    EXPECT_EQ(read_image(dir / "zero.exr").rgba, read_image(dir / "first.exr").rgba);
    EXPECT_NE(read_image(dir / "second.exr").rgba, read_image(dir / "first.exr").rgba);
    auto bad = render("--camera 2", "never.exr");
    EXPECT_EQ(bad.status, 2) << bad.output;
    EXPECT_NE(bad.output.find("has 2 cameras"), std::string::npos) << bad.output;
    EXPECT_NE(bad.output.find("1: camera 1 'close'"), std::string::npos) << bad.output;
}

// An orthographic camera of the file renders with either method, and its picture is its own.
TEST(Cli, OrthographicCameraRendersWithBothMethods) {
    test::TempDir dir;
    std::ifstream in(std::filesystem::path(CLSHADE_SOURCE_DIR) / "scenes/default.gltf");
    nlohmann::json doc = nlohmann::json::parse(in);
    doc["cameras"].push_back({{"type", "orthographic"},
                              {"name", "plan"},
                              {"orthographic", {{"xmag", 2.0}, {"ymag", 1.5}, {"znear", 0.0}, {"zfar", 20.0}}}});
    doc["nodes"].push_back({{"camera", int(doc["cameras"].size()) - 1}, {"translation", {0.0, 0.5, 6.0}}});
    doc["scenes"][0]["nodes"].push_back(int(doc["nodes"].size()) - 1);
    const auto scene = dir.write("ortho.gltf", doc.dump());
    for (const char* method : {"direct", "path"}) {
        SCOPED_TRACE(method);
        const std::string common = "render " + quoted(scene) + " --width 32 --height 18 --method " + method +
                                   " --spp 4 -o ";
        auto perspective = run_clshade(common + quoted(dir / "perspective.exr"));
        ASSERT_EQ(perspective.status, 0) << perspective.output;
        auto orthographic = run_clshade(common + quoted(dir / "orthographic.exr") + " --camera 1");
        ASSERT_EQ(orthographic.status, 0) << orthographic.output;
        EXPECT_EQ(orthographic.output.find("not supported"), std::string::npos) << orthographic.output;
        const Image o = read_image(dir / "orthographic.exr");
        EXPECT_NE(o.rgba, read_image(dir / "perspective.exr").rgba);
        size_t covered = 0;
        for (size_t p = 0; p < o.rgba.size() / 4; ++p) covered += o.rgba[p * 4 + 3] > 0;
        EXPECT_GT(covered, 0u) << "the camera looks at the scene: something is seen";
        EXPECT_LT(covered, 32u * 18u) << "and the scene does not fill the frame";
    }
}

TEST(Cli, NoOpenClDeviceIsAClearError) {
    test::TempDir dir;  // an ICD vendor folder with no driver in it
    for (const char* command : {"devices", "render -o out.png"}) {
        auto r = run_clshade_with("OCL_ICD_VENDORS=" + quoted(dir.path()), command);
        EXPECT_EQ(r.status, 1) << command << "\n" << r.output;
        EXPECT_NE(r.output.find("no OpenCL device found"), std::string::npos) << command << "\n" << r.output;
    }
}

TEST(Cli, BenchLightingCullingAndLanesRowsGiveTheSameImageBitForBit) {
    test::TempDir dir;
    const auto json_path = dir / "culling.json";
    auto r = run_clshade("bench lighting --culling-only --width 96 --height 54 --repeats 1 --json " + quoted(json_path));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("light culling"), std::string::npos) << r.output;
    const nlohmann::json j = nlohmann::json::parse(read_file(json_path));
    ASSERT_EQ(j.at("culling").size(), 4u);  // 64 and 256 lamps, culled and not
    for (const auto& row : j.at("culling")) {
        EXPECT_TRUE(row.at("same_as_unculled").get<bool>()) << row.dump();
        EXPECT_GT(row.at("kernel").at("median_ms").get<double>(), 0.0);
    }
    // The lanes table under the 256 lamps: the fragment kernel in 8 and in 16 lanes, the same image.
    EXPECT_NE(r.output.find("lanes (blinn-phong"), std::string::npos) << r.output;
    ASSERT_EQ(j.at("lanes").size(), 2u);
    EXPECT_EQ(j.at("lanes")[0].at("lanes").get<unsigned>(), 8u);
    EXPECT_EQ(j.at("lanes")[1].at("lanes").get<unsigned>(), 16u);
    for (const auto& row : j.at("lanes")) {
        EXPECT_TRUE(row.at("same_as_other_width").get<bool>()) << row.dump();
        EXPECT_EQ(row.at("lights").get<unsigned>(), 256u);
    }
}

TEST(Cli, DeviceAllSpreadsThePathTracersSamplesAndRefusesWhatItCannotShare) {  // and stops at --time-limit
    test::TempDir dir;
    const std::string cornell = quoted(std::filesystem::path(CLSHADE_SOURCE_DIR) / "scenes/cornell.gltf");
    const std::string common = "render " + cornell + " --method path --width 24 --height 24 --seed 5 --bounces 4 --spp 12 ";
    auto all = run_clshade(common + "--device all -o " + quoted(dir / "all.exr"));
    ASSERT_EQ(all.status, 0) << all.output;
    EXPECT_NE(all.output.find("samples per pixel in"), std::string::npos) << all.output;  // a line per device
    auto one = run_clshade(common + "-o " + quoted(dir / "one.exr"));
    ASSERT_EQ(one.status, 0) << one.output;
    const Image a = read_image(dir / "all.exr"), b = read_image(dir / "one.exr");
    ASSERT_EQ(a.rgba.size(), b.rgba.size());
    for (size_t i = 0; i < a.rgba.size(); ++i)
        ASSERT_LE(std::abs(double(a.rgba[i]) - b.rgba[i]), merge_relative_tolerance * std::abs(b.rgba[i])) << "value " << i;
    // A time limit ends the chunks: far fewer than the 16 million samples asked for.
    const std::string huge = "render " + cornell + " --method path --width 16 --height 16 --spp 16000000 ";
    auto limited = run_clshade(huge + "--device all --time-limit 1 -o " + quoted(dir / "limited.exr"));
    ASSERT_EQ(limited.status, 0) << limited.output;
    EXPECT_NE(limited.output.find("time limit reached: writing the samples the devices finished: 0:"), std::string::npos)
        << limited.output;
    // A limit shorter than a sample still writes a frame: its first chunk.
    auto brief = run_clshade(huge + "--device all --time-limit 0.000001 -o " + quoted(dir / "brief.exr"));
    ASSERT_EQ(brief.status, 0) << brief.output;
    EXPECT_NE(brief.output.find("time limit reached: writing the samples the devices finished: 0:"),
              std::string::npos)
        << brief.output;
    // A list naming one device twice works too; an empty item, the direct pass and the
    // adaptive modes are refused with exit status 2 and nothing written.
    EXPECT_EQ(run_clshade(common + "--device 0,0 -o " + quoted(dir / "twice.exr")).status, 0);
    for (const std::string& bad : {common + "--device 0,", "render " + cornell + " --device all",
                                   common + "--device all --target-error 0.01", common + "--device all --noise-threshold 0.1"}) {
        auto r = run_clshade(bad + " -o " + quoted(dir / "bad.exr"));
        EXPECT_EQ(r.status, 2) << bad << "\n" << r.output;
        EXPECT_NE(r.output.find("--device"), std::string::npos) << r.output;
        EXPECT_FALSE(std::filesystem::exists(dir / "bad.exr"));
    }
}

TEST(Cli, HelpExitsZero) {
    for (const char* command : {"--help", "render --help", "devices --help", "compare --help"}) {
        auto r = run_clshade(command);
        EXPECT_EQ(r.status, 0) << command << "\n" << r.output;
        EXPECT_NE(r.output.find("Usage"), std::string::npos) << command;
    }
}

}  // namespace
}  // namespace clshade
