// The lighting benchmark's results as a table for people and as JSON for
// scripts/plot_bench.py.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>

#include "bench/lighting_bench.hpp"

namespace clshade {

void print_lighting_table(std::ostream& out, const LightingBenchResult& result);

// `command`: the command line that produced the result, recorded with it. Throws
// RuntimeError when the file cannot be written.
void write_lighting_json(const std::filesystem::path& path, const LightingBenchResult& result,
                         const std::string& command);

}  // namespace clshade
