// The program binary cache (host/cl/program_cache.hpp): entries round-trip; another key, a
// damaged or truncated entry, an entry renamed onto another key's name and an unwritable
// folder are misses, never wrong binaries; concurrent writers and readers only ever see whole
// entries; and on every device a program built from a cached binary computes what the one
// built from source does.
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "cl/compute_context.hpp"
#include "cl/program_cache.hpp"
#include "support/devices.hpp"
#include "support/temp_dir.hpp"

namespace clshade {
namespace {

std::vector<unsigned char> bytes_of(const std::string& text) { return {text.begin(), text.end()}; }

std::vector<unsigned char> read_all(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_all(const std::filesystem::path& path, const std::vector<unsigned char>& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

TEST(ProgramBinaryCache, StoresAndLoadsByKey) {
    test::TempDir dir;
    const ProgramBinaryCache cache(dir / "cache");  // created on the first store
    EXPECT_FALSE(cache.load("key").has_value());
    cache.store("key", bytes_of("binary one"));
    cache.store("other key", bytes_of("binary two"));
    EXPECT_EQ(cache.load("key"), bytes_of("binary one"));
    EXPECT_EQ(cache.load("other key"), bytes_of("binary two"));
    EXPECT_FALSE(cache.load("key ").has_value());
    cache.store("key", bytes_of("binary three"));  // replaced whole
    EXPECT_EQ(cache.load("key"), bytes_of("binary three"));
    for (const auto& entry : std::filesystem::directory_iterator(dir / "cache"))
        EXPECT_NE(entry.path().filename().string().front(), '.') << "temporary left: " << entry.path();
}

TEST(ProgramBinaryCache, DamagedTruncatedOrMisplacedEntriesAreMisses) {
    test::TempDir dir;
    const ProgramBinaryCache cache(dir.path());
    const std::string binary(1000, 'b');
    cache.store("key", bytes_of(binary));
    const auto path = cache.entry_path("key");
    const std::vector<unsigned char> good = read_all(path);
    for (size_t at : {size_t(0), size_t(9), size_t(20), good.size() / 2, good.size() - 9, good.size() - 1}) {
        std::vector<unsigned char> bad = good;
        bad[at] ^= 0x20;  // one flipped bit anywhere: magic, sizes, key, binary, checksum
        write_all(path, bad);
        EXPECT_FALSE(cache.load("key").has_value()) << "flipped byte " << at;
    }
    for (size_t keep : {size_t(0), size_t(7), size_t(30), good.size() - 1}) {
        write_all(path, std::vector<unsigned char>(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(keep)));
        EXPECT_FALSE(cache.load("key").has_value()) << "truncated to " << keep;
    }
    // Key A's whole entry under key B's name (a hash collision, or a copied file): B misses.
    write_all(path, good);
    std::filesystem::copy_file(path, cache.entry_path("another key"));
    EXPECT_FALSE(cache.load("another key").has_value());
    EXPECT_EQ(cache.load("key"), bytes_of(binary));
}

TEST(ProgramBinaryCache, UnwritableOrDisabledCacheIsSilentlyEmpty) {
    test::TempDir dir;
    const auto file = dir.write("not-a-folder", "x");
    const ProgramBinaryCache blocked(file / "cache");  // cannot be created under a file
    blocked.store("key", bytes_of("binary"));
    EXPECT_FALSE(blocked.load("key").has_value());
    const ProgramBinaryCache disabled;
    EXPECT_FALSE(disabled.enabled());
    disabled.store("key", bytes_of("binary"));
    EXPECT_FALSE(disabled.load("key").has_value());
}

TEST(ProgramBinaryCache, ConcurrentWritersAndReadersSeeOnlyWholeEntries) {
    test::TempDir dir;
    const ProgramBinaryCache cache(dir.path());
    // Two versions of the same key's binary, each recognisable as a whole.
    const std::vector<unsigned char> a(200000, 'a'), b(300000, 'b');
    std::vector<std::thread> threads;
    std::atomic<int> wrong{0}, hits{0};
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([&, t] {
            for (int i = 0; i < 40; ++i) {
                if ((t + i) % 2) cache.store("key", t % 2 ? a : b);
                if (auto got = cache.load("key")) {
                    ++hits;
                    if (*got != a && *got != b) ++wrong;
                }
            }
        });
    for (auto& thread : threads) thread.join();
    EXPECT_EQ(wrong.load(), 0);
    EXPECT_GT(hits.load(), 0);
}

// Past its size limit the cache drops the least recently used entries (a hit is a use), down
// to 3/4 of the limit, and only its own entries.
TEST(ProgramBinaryCache, KeepsTheMostRecentlyUsedWithinItsLimit) {
    test::TempDir dir;
    const auto other = dir.write("not-an-entry.txt", std::string(5000, 'x'));
    // Entries of ~3030 bytes: three exceed 8500, two fit in its 3/4.
    const ProgramBinaryCache cache(dir.path(), 8500);
    const std::vector<unsigned char> binary(3000, 'b');
    const auto old_time = std::filesystem::file_time_type::clock::now() - std::chrono::hours(1);
    cache.store("a", binary);
    cache.store("b", binary);
    std::filesystem::last_write_time(cache.entry_path("a"), old_time - std::chrono::minutes(2));
    std::filesystem::last_write_time(cache.entry_path("b"), old_time - std::chrono::minutes(1));
    ASSERT_TRUE(cache.load("a").has_value());  // a used again: b is now the least recent
    cache.store("c", binary);                   // over the limit: b goes
    EXPECT_TRUE(cache.load("a").has_value());
    EXPECT_FALSE(cache.load("b").has_value());
    EXPECT_TRUE(cache.load("c").has_value());
    EXPECT_TRUE(std::filesystem::exists(other));  // not ours: never removed
}

TEST(ProgramBinaryCache, FolderComesFromTheEnvironment) {
    const char* saved_dir = std::getenv("CLSHADE_CACHE_DIR");
    const std::string saved = saved_dir ? saved_dir : "";
    setenv("CLSHADE_CACHE_DIR", "off", 1);
    EXPECT_FALSE(ProgramBinaryCache::from_environment().enabled());
    setenv("CLSHADE_CACHE_DIR", "/some/folder", 1);
    EXPECT_EQ(ProgramBinaryCache::from_environment().folder(), "/some/folder");
    unsetenv("CLSHADE_CACHE_DIR");
    setenv("XDG_CACHE_HOME", "/xdg", 1);
    EXPECT_EQ(ProgramBinaryCache::from_environment().folder(), "/xdg/clshade");
    unsetenv("XDG_CACHE_HOME");
    if (saved_dir) setenv("CLSHADE_CACHE_DIR", saved.c_str(), 1);
}

// A kernel whose result depends on its build options, so that a binary built with other
// options would show.
const char* kScaleKernel = R"(
kernel void scale(global float* x) { const size_t i = get_global_id(0); x[i] = x[i] * FACTOR + (float)i; }
)";

std::vector<float> run_scale(ComputeContext& compute, int factor) {
    BuildConfig config;
    config.defines.emplace_back("FACTOR", factor);
    cl::Program program = compute.program_from_text("scale", kScaleKernel, config);
    std::vector<float> x(256);
    for (size_t i = 0; i < x.size(); ++i) x[i] = 0.25f * float(i);
    cl::Buffer buffer = compute.allocate(x.size() * sizeof(float));
    cl::Kernel kernel(program, "scale");
    compute.queue().enqueueWriteBuffer(buffer, CL_TRUE, 0, x.size() * sizeof(float), x.data());
    kernel.setArg(0, buffer);
    compute.queue().enqueueNDRangeKernel(kernel, cl::NullRange, cl::NDRange(x.size()));
    compute.queue().enqueueReadBuffer(buffer, CL_TRUE, 0, x.size() * sizeof(float), x.data());
    return x;
}

class ProgramCacheOnDevice : public testing::TestWithParam<test::TestDevice> {};

TEST_P(ProgramCacheOnDevice, CachedBinaryComputesWhatTheSourceBuildDoes) {
    test::TempDir dir;
    const cl::Device device = all_devices().at(GetParam().index);
    std::vector<float> from_source, from_cache, other_options;
    {
        ComputeContext compute(device, ProgramBinaryCache(dir.path()));
        from_source = run_scale(compute, 3);
        EXPECT_EQ(compute.build_counts().from_source, 1u);
        EXPECT_EQ(compute.build_counts().from_binary_cache, 0u);
    }
    {
        ComputeContext compute(device, ProgramBinaryCache(dir.path()));
        from_cache = run_scale(compute, 3);
        EXPECT_EQ(compute.build_counts().from_source, 0u);
        EXPECT_EQ(compute.build_counts().from_binary_cache, 1u);
        other_options = run_scale(compute, 5);  // other options: another entry, built from source
        EXPECT_EQ(compute.build_counts().from_source, 1u);
    }
    EXPECT_EQ(from_cache, from_source);
    EXPECT_NE(other_options, from_source);
    for (size_t i = 0; i < from_source.size(); ++i) ASSERT_EQ(from_source[i], 0.75f * float(i) + float(i)) << i;
    // A damaged entry is rebuilt from source and replaced by a good one.
    for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
        std::vector<unsigned char> bytes = read_all(entry.path());
        bytes[bytes.size() / 2] ^= 0xff;
        write_all(entry.path(), bytes);
    }
    {
        ComputeContext compute(device, ProgramBinaryCache(dir.path()));
        EXPECT_EQ(run_scale(compute, 3), from_source);
        EXPECT_EQ(compute.build_counts().from_source, 1u);
    }
    {
        ComputeContext compute(device, ProgramBinaryCache(dir.path()));
        EXPECT_EQ(run_scale(compute, 3), from_source);
        EXPECT_EQ(compute.build_counts().from_binary_cache, 1u);
    }
}

INSTANTIATE_TEST_SUITE_P(AllDevices, ProgramCacheOnDevice, testing::ValuesIn(test::test_devices()),
                         test::device_test_name);

}  // namespace
}  // namespace clshade
