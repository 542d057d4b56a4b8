// Kernel sources embedded at build time (cmake/embed_kernels.cmake) and assembled into
// a single program text: `#include "name"` lines between embedded files are expanded in
// place, each piece preceded by a #line marker so the OpenCL compiler reports errors as
// kernels/<file>.cl:<line>.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace clshade {

struct EmbeddedFile {
    const char* name;  // path relative to the source root, e.g. "kernels/gbuffer_view.cl"
    const char* text;
};

// Every file of kernels/ (generated).
const std::vector<EmbeddedFile>& embedded_kernel_files();

// Assembles `name` (e.g. "kernels/gbuffer_view.cl") and what it includes from `files`.
// Includes resolve relative to the including file's folder and expand wherever they stand,
// as the preprocessor would (so an include inside an inactive #if stays inactive); include
// guards keep headers single. Angle-bracket includes, and quoted ones naming no embedded
// file, are left to the OpenCL compiler (which fails on them only in an active branch).
// Throws RuntimeError for an unknown `name` or an include cycle.
std::string assemble_kernel_source(std::string_view name,
                                   const std::vector<EmbeddedFile>& files = embedded_kernel_files());

}  // namespace clshade
