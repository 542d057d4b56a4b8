// mpirun -np N clshade render --method path: N ranks render one frame (host/cli/distributed.hpp,
// docs/SCALING.md). Against one process with the same seed and samples, within the merge
// bound; the same N twice gives the same image bit for bit; a rank that fails ends the job
// with a message and writes nothing.
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "image/image.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace clshade {
namespace {

// One process sums each pixel's samples in float with Kahan compensation (<= 2 eps of the
// sum); each rank does the same for its share and rank 0 adds the shares in double: with
// the final float roundings, 8 eps (eps = 2^-24) of the pixel bounds the difference.
constexpr double ranks_relative_tolerance = 8.0 / (1 << 24);

using test::quoted;

#ifdef CLSHADE_MPIEXEC
// CI runs as root, which Open MPI refuses unless told; --oversubscribe: more ranks than cores.
std::string mpirun(int ranks) {
    std::string command = "env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ";
    command += quoted(CLSHADE_MPIEXEC);
    command += " --oversubscribe -np " + std::to_string(ranks) + " ";
    return command;
}

// " render <the Cornell box> --method path --width S --height S " and `options`.
std::string cornell_path_render(uint32_t size, const std::string& options) {
    std::string arguments = " render ";
    arguments += quoted(std::filesystem::path(CLSHADE_SOURCE_DIR) / "scenes/cornell.gltf");
    arguments += " --method path --width " + std::to_string(size) + " --height " + std::to_string(size) + " ";
    return arguments + options;
}

std::string frame_arguments() { return cornell_path_render(24, "--seed 9 --bounces 4 --spp 7 "); }

const std::string clshade = quoted(CLSHADE_BINARY);

TEST(Mpi, RanksRenderTheFrameOneProcessRenders) {
    test::TempDir dir;
    auto one = test::run_shell(clshade + frame_arguments() + "-o " + quoted(dir / "one.exr"));
    ASSERT_EQ(one.status, 0) << one.output;
    const Image reference = read_image(dir / "one.exr");
    for (int ranks : {2, 3, 5}) {  // 5: a tree of three levels, one rank without a partner
        SCOPED_TRACE(std::to_string(ranks) + " ranks");
        const auto out = dir / ("ranks" + std::to_string(ranks) + ".exr");
        auto r = test::run_shell(mpirun(ranks) + clshade + frame_arguments() + "-o " + quoted(out));
        ASSERT_EQ(r.status, 0) << r.output;
        EXPECT_NE(r.output.find("merged the samples of " + std::to_string(ranks) + " ranks"), std::string::npos)
            << r.output;
        const Image image = read_image(out);
        ASSERT_EQ(image.rgba.size(), reference.rgba.size());
        for (size_t i = 0; i < image.rgba.size(); ++i)
            ASSERT_LE(std::abs(double(image.rgba[i]) - reference.rgba[i]),
                      ranks_relative_tolerance * std::abs(reference.rgba[i]))
                << "value " << i << ": " << image.rgba[i] << " vs one process " << reference.rgba[i];
    }
    // The same number of ranks again: the same image, bit for bit.
    auto again = test::run_shell(mpirun(2) + clshade + frame_arguments() + "-o " + quoted(dir / "again.exr"));
    ASSERT_EQ(again.status, 0) << again.output;
    EXPECT_EQ(read_image(dir / "again.exr").rgba, read_image(dir / "ranks2.exr").rgba);
}

TEST(Mpi, AFailingRankEndsTheJobWithAMessage) {
    test::TempDir dir;
    const std::string out = " -o " + quoted(dir / "never.exr");
    // Rank 1 asks for a device that does not exist (MPMD: one command line per rank).
    auto r = test::run_shell(mpirun(1) + "-x CLSHADE_DEVICE=0 " + clshade + frame_arguments() + out + " : -np 1 " +
                             "-x CLSHADE_DEVICE=no-such-device " + clshade + frame_arguments() + out);
    EXPECT_NE(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("rank 1 of 2 failed"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("no OpenCL device matches 'no-such-device'"), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "never.exr"));
    size_t left = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir.path())) left += 1, (void)entry;
    EXPECT_EQ(left, 0u) << "a temporary was left";
}

// Rank 0 shows the job's progress: every rank's passes added up (a line about once a second,
// and the total at the end, when every rank's last count has arrived).
TEST(Mpi, RankZeroShowsTheWholeJobsProgress) {
    test::TempDir dir;
    const std::string frame = cornell_path_render(16, "--spp 3000 -o " + quoted(dir / "progress.exr"));
    auto r = test::run_shell(mpirun(3) + clshade + frame);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("job: 3000 of 3000 samples per pixel on 3 ranks"), std::string::npos) << r.output;
}

// --time-limit applies to every rank: each stops after the pass that reaches it, and rank 0
// merges what all did (far fewer than the 16 million samples asked for).
TEST(Mpi, TimeLimitStopsEveryRankAndRankZeroMergesTheirSamples) {
    test::TempDir dir;
    const std::string frame =
        cornell_path_render(16, "--spp 16000000 --time-limit 1 -o " + quoted(dir / "limited.exr"));
    auto r = test::run_shell(mpirun(2) + clshade + frame);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("time limit reached"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("merged the samples of 2 ranks: 0:"), std::string::npos) << r.output;
    EXPECT_EQ(read_image(dir / "limited.exr").width, 16u);
}

// Ctrl-C on mpirun: mpirun passes the stop on to every rank (Open MPI sends SIGTERM), each
// stops after its pass, rank 0 gathers what every rank accumulated and writes it, marked as
// interrupted, and the job ends: no rank left running, no hang (a watchdog kills it after 30 s
// and the test then fails on the missing output).
TEST(Mpi, CtrlCOnMpirunStopsEveryRankAndRankZeroWritesWhatWasDone) {
    test::TempDir dir;
    const auto out = dir / "stopped.exr";
    const std::string frame = cornell_path_render(24, "--spp 16000000 -o " + quoted(out));
    auto r = test::signal_when_ready(dir.path(), mpirun(2) + clshade + frame, "job:", "INT");
    EXPECT_NE(r.output.find("interrupted by SIG"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("merged the samples of 2 ranks"), std::string::npos) << r.output;
    ASSERT_TRUE(std::filesystem::exists(out)) << r.output;
    const Image image = read_image(out);
    EXPECT_EQ(image.width, 24u);
    size_t lit = 0;
    for (float v : image.rgba) lit += v > 0;
    EXPECT_GT(lit, image.rgba.size() / 2);
    // ("[s]topped" matches the ranks' command lines, not this shell's own.)
    const auto left = test::run_shell("pgrep -f '[s]topped.exr' || true");
    EXPECT_EQ(left.output, "") << "a rank is still running";
}
#else
TEST(Mpi, BuiltWithoutMpi) { GTEST_SKIP() << "clshade was built without MPI (libopenmpi-dev not found)"; }
#endif

}  // namespace
}  // namespace clshade
