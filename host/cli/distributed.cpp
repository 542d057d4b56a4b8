#include "cli/distributed.hpp"

#include <algorithm>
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

#ifdef CLSHADE_HAVE_MPI
namespace {

// MPI counts are ints: a buffer goes in pieces of at most this many doubles (1 GiB).
constexpr size_t max_message = size_t(1) << 27;

void send_doubles(const std::vector<double>& v, int to) {
    for (size_t at = 0; at < v.size(); at += max_message)
        MPI_Send(v.data() + at, int(std::min(max_message, v.size() - at)), MPI_DOUBLE, to, 0, MPI_COMM_WORLD);
}

void receive_doubles(std::vector<double>& v, int from) {
    for (size_t at = 0; at < v.size(); at += max_message)
        MPI_Recv(v.data() + at, int(std::min(max_message, v.size() - at)), MPI_DOUBLE, from, 0, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
}

}  // namespace
#endif

PartialFrame Distributed::gather(const PartialFrame& mine) const {
#ifdef CLSHADE_HAVE_MPI
    if (initialised_) {
        // Per pixel 8 doubles (sums, squares) and the count, summed up a binary tree: at step
        // k (1, 2, 4, ...) rank r with r mod 2k = 0 adds what rank r + k holds, which then has
        // no more to do. Each rank sends its buffer once; rank 0 receives log2(N) of them, and
        // no rank holds more than two. The grouping depends only on N, so the same N gives the
        // same sums, bit for bit.
        const size_t pixels = mine.samples.size();
        std::vector<double> values(pixels * 9), incoming;
        for (size_t p = 0; p < pixels; ++p) {
            for (size_t c = 0; c < 4; ++c) values[p * 9 + c] = mine.sum[p][c];
            for (size_t c = 0; c < 4; ++c) values[p * 9 + 4 + c] = mine.squares[p][c];
            values[p * 9 + 8] = double(mine.samples[p]);
        }
        for (int step = 1; step < size_; step *= 2) {
            if (rank_ % (2 * step) == step) {
                send_doubles(values, rank_ - step);
                break;
            }
            if (rank_ + step < size_) {
                incoming.resize(values.size());
                receive_doubles(incoming, rank_ + step);
                for (size_t i = 0; i < values.size(); ++i) values[i] += incoming[i];
            }
        }
        // The ranges and settings travel as text, so that rank 0 can refuse parts of another
        // frame, or overlapping ones, as merge does.
        std::string text = to_string(mine.ranges) + "\n";
        for (const auto& [name, value] : mine.settings) text += name + "=" + value + "\n";
        int length = int(text.size());
        std::vector<int> lengths(static_cast<size_t>(size_));
        MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
        std::vector<int> offsets(static_cast<size_t>(size_), 0);
        for (size_t r = 1; r < offsets.size(); ++r) offsets[r] = offsets[r - 1] + lengths[r - 1];
        std::string texts(rank_ == 0 ? size_t(offsets.back() + lengths.back()) : 0, '\0');
        MPI_Gatherv(text.data(), length, MPI_CHAR, texts.data(), lengths.data(), offsets.data(), MPI_CHAR, 0,
                    MPI_COMM_WORLD);
        if (rank_ != 0) return {};
        // Merge the parts' descriptions (no pixels: merge_partial_frames checks and joins
        // them), then take the pixels from the tree's sums.
        std::vector<PartialFrame> headers;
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
            headers.push_back(std::move(part));
            names.push_back("rank " + std::to_string(r));
        }
        PartialFrame merged = merge_partial_frames(headers, names);
        merged.sum.assign(pixels, {0, 0, 0, 0});
        merged.squares.assign(pixels, {0, 0, 0, 0});
        merged.samples.assign(pixels, 0);
        for (size_t p = 0; p < pixels; ++p) {
            for (size_t c = 0; c < 4; ++c) merged.sum[p][c] = values[p * 9 + c];
            for (size_t c = 0; c < 4; ++c) merged.squares[p][c] = values[p * 9 + 4 + c];
            merged.samples[p] = uint32_t(values[p * 9 + 8]);  // exact: a sum of counts <= 2^24
        }
        return merged;
    }
#endif
    return mine;
}

}  // namespace clshade
