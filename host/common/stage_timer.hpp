// Wall-clock time of the named stages of one piece of work (load, raster, ...), printed as
// one line so a user sees where the time goes.
#pragma once

#include <chrono>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace clshade {

class StageTimer {
public:
    // Runs `body` and records its duration under `name`; returns what body returns.
    template <class Body>
    decltype(auto) time(const std::string& name, Body&& body) {
        auto start = std::chrono::steady_clock::now();
        struct Record {
            StageTimer* timer;
            const std::string* name;
            std::chrono::steady_clock::time_point start;
            ~Record() {
                std::chrono::duration<double, std::milli> ms = std::chrono::steady_clock::now() - start;
                timer->stages_.emplace_back(*name, ms.count());
            }
        } record{this, &name, start};
        return body();
    }

    const std::vector<std::pair<std::string, double>>& stages() const { return stages_; }

    // "load 12.3 ms, raster 45.6 ms, ..., total 78.9 ms"
    void print(std::ostream& out) const;

private:
    std::vector<std::pair<std::string, double>> stages_;  // name, milliseconds
};

}  // namespace clshade
