#include "cli/job_progress.hpp"

namespace clshade {

namespace {

// The tag of progress messages: apart from the tree reduction's (0), which only starts after
// every final message has been received.
constexpr int progress_tag = 1;

}  // namespace

JobProgress::JobProgress(const Distributed& job, uint64_t total, std::ostream& out)
    : job_(job),
      total_(total),
      out_(out),
      done_(size_t(job.size()), 0),
      last_print_(std::chrono::steady_clock::now()) {}

void JobProgress::update(uint32_t samples) {
    mine_ = samples;
    if (finished_) return;
#ifdef CLSHADE_HAVE_MPI
    if (job_.several() && job_.rank() != 0) {
        int sent = 1;
        if (request_ != MPI_REQUEST_NULL) MPI_Test(&request_, &sent, MPI_STATUS_IGNORE);
        if (!sent) return;  // the last count is still on its way: this one waits for the next pass
        outgoing_[0] = samples, outgoing_[1] = 0;
        MPI_Isend(outgoing_, 2, MPI_UNSIGNED_LONG_LONG, 0, progress_tag, MPI_COMM_WORLD, &request_);
        return;
    }
#endif
    done_[0] = samples;
    receive_available(false);
    if (std::chrono::steady_clock::now() - last_print_ >= std::chrono::seconds(1)) print();
}

void JobProgress::finish() {
    if (finished_) return;
    finished_ = true;
#ifdef CLSHADE_HAVE_MPI
    if (job_.several() && job_.rank() != 0) {
        if (request_ != MPI_REQUEST_NULL) MPI_Wait(&request_, MPI_STATUS_IGNORE);
        outgoing_[0] = mine_, outgoing_[1] = 1;
        MPI_Send(outgoing_, 2, MPI_UNSIGNED_LONG_LONG, 0, progress_tag, MPI_COMM_WORLD);
        return;
    }
#endif
    done_[0] = mine_;
    receive_available(true);
    if (job_.several()) print();
}

void JobProgress::receive_available(bool wait_for_finals) {
#ifdef CLSHADE_HAVE_MPI
    if (!job_.several()) return;
    const unsigned others = unsigned(job_.size() - 1);
    for (;;) {
        int waiting = 0;
        MPI_Status status;
        if (wait_for_finals && finals_ < others) {
            MPI_Probe(MPI_ANY_SOURCE, progress_tag, MPI_COMM_WORLD, &status);
            waiting = 1;
        } else {
            MPI_Iprobe(MPI_ANY_SOURCE, progress_tag, MPI_COMM_WORLD, &waiting, &status);
        }
        if (!waiting) return;
        unsigned long long message[2];
        MPI_Recv(message, 2, MPI_UNSIGNED_LONG_LONG, status.MPI_SOURCE, progress_tag, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
        done_[size_t(status.MPI_SOURCE)] = message[0];
        finals_ += message[1] != 0;
    }
#else
    (void)wait_for_finals;
#endif
}

void JobProgress::print() {
    last_print_ = std::chrono::steady_clock::now();
    uint64_t sum = 0;
    for (uint64_t d : done_) sum += d;
    out_ << "job: " << sum << " of " << total_ << " samples per pixel on " << job_.size() << " ranks"
         << std::endl;
}

}  // namespace clshade
