#include "cli/distributed.hpp"

#include <cstdlib>
#include <string>
#include <vector>

#include "common/error.hpp"

#ifdef CLSHADE_HAVE_MPI
#include <mpi.h>
#endif

namespace clshade {
namespace {

const Distributed* job = nullptr;

int launched_ranks() {
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
        if (const char* value = std::getenv(name)) return std::max(1, std::atoi(value));
    return 1;
}

}  // namespace

const Distributed* current_job() { return job; }
void set_current_job(const Distributed* j) { job = j; }

Distributed::Distributed(int& argc, char**& argv) {
    if (launched_ranks() <= 1) return;
#ifdef CLSHADE_HAVE_MPI
    MPI_Init(&argc, &argv);
    initialised_ = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
#else
    (void)argc, (void)argv;
    throw RuntimeError("started as " + std::to_string(launched_ranks()) +
                       " ranks, but this clshade was built without MPI (install libopenmpi-dev and rebuild)");
#endif
}

Distributed::~Distributed() {
#ifdef CLSHADE_HAVE_MPI
    if (initialised_) MPI_Finalize();
#endif
}

SampleRange Distributed::share(uint32_t total) const {
    const uint64_t n = uint64_t(size_), r = uint64_t(rank_);
    const uint64_t base = total / n, extra = total % n;
    const uint64_t first = r * base + std::min(r, extra);
    return {uint32_t(first), uint32_t(first + base + (r < extra ? 1 : 0))};
}

bool Distributed::all_succeeded(bool succeeded) const {
#ifdef CLSHADE_HAVE_MPI
    if (initialised_) {
        int mine = succeeded ? 1 : 0, all = 0;
        MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
        return all == 1;
    }
#endif
    return succeeded;
}

PartialFrame Distributed::gather(const PartialFrame& mine) const {
#ifdef CLSHADE_HAVE_MPI
    if (initialised_) {
        // Per pixel 8 doubles (sums, squares) and the count; the range and the settings
        // travel as text, so that rank 0 can refuse parts of another frame as merge does.
        const size_t pixels = mine.samples.size();
        std::vector<double> values(pixels * 9);
        for (size_t p = 0; p < pixels; ++p) {
            for (size_t c = 0; c < 4; ++c) values[p * 9 + c] = mine.sum[p][c];
            for (size_t c = 0; c < 4; ++c) values[p * 9 + 4 + c] = mine.squares[p][c];
            values[p * 9 + 8] = double(mine.samples[p]);
        }
        std::string text = to_string(mine.ranges) + "\n";
        for (const auto& [name, value] : mine.settings) text += name + "=" + value + "\n";
        std::vector<double> all(rank_ == 0 ? values.size() * size_t(size_) : 0);
        MPI_Gather(values.data(), int(values.size()), MPI_DOUBLE, all.data(), int(values.size()), MPI_DOUBLE, 0,
                   MPI_COMM_WORLD);
        int length = int(text.size());
        std::vector<int> lengths(static_cast<size_t>(size_));
        MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
        std::vector<int> offsets(static_cast<size_t>(size_), 0);
        for (size_t r = 1; r < offsets.size(); ++r) offsets[r] = offsets[r - 1] + lengths[r - 1];
        std::string texts(rank_ == 0 ? size_t(offsets.back() + lengths.back()) : 0, '\0');
        MPI_Gatherv(text.data(), length, MPI_CHAR, texts.data(), lengths.data(), offsets.data(), MPI_CHAR, 0,
                    MPI_COMM_WORLD);
        if (rank_ != 0) return {};
        std::vector<PartialFrame> parts;
        std::vector<std::string> names;
        for (int r = 0; r < size_; ++r) {
            PartialFrame part;
            part.width = mine.width;
            part.height = mine.height;
            const std::string t = texts.substr(size_t(offsets[size_t(r)]), size_t(lengths[size_t(r)]));
            size_t line_end = t.find('\n');
            part.ranges = parse_sample_ranges(t.substr(0, line_end));
            for (size_t at = line_end + 1; at < t.size();) {
                const size_t end = t.find('\n', at), eq = t.find('=', at);
                part.settings.emplace_back(t.substr(at, eq - at), t.substr(eq + 1, end - eq - 1));
                at = end + 1;
            }
            part.sum.assign(pixels, {0, 0, 0, 0});
            part.squares.assign(pixels, {0, 0, 0, 0});
            part.samples.assign(pixels, 0);
            const double* v = all.data() + size_t(r) * pixels * 9;
            for (size_t p = 0; p < pixels; ++p) {
                for (size_t c = 0; c < 4; ++c) part.sum[p][c] = v[p * 9 + c];
                for (size_t c = 0; c < 4; ++c) part.squares[p][c] = v[p * 9 + 4 + c];
                part.samples[p] = uint32_t(v[p * 9 + 8]);
            }
            parts.push_back(std::move(part));
            names.push_back("rank " + std::to_string(r));
        }
        return merge_partial_frames(parts, names);
    }
#endif
    return mine;
}

}  // namespace clshade
