// OpenCL failures as clshade exceptions: every one names the API call and the error
// code's name, and a failed program build carries its whole build log.
#pragma once

#include <string>

#include "cl/opencl.hpp"
#include "common/error.hpp"

namespace clshade {

// "CL_OUT_OF_RESOURCES" for -5, "CL_UNKNOWN_ERROR(-1234)" for codes it doesn't know.
std::string cl_error_name(cl_int code);

class ClError : public RuntimeError {
public:
    ClError(std::string call, cl_int code);
    const std::string& call() const { return call_; }
    cl_int code() const { return code_; }

private:
    std::string call_;
    cl_int code_;
};

class KernelBuildError : public RuntimeError {
public:
    KernelBuildError(const std::string& source_name, const std::string& device,
                     const std::string& options, const std::string& log);
    const std::string& log() const { return log_; }

private:
    std::string log_;
};

// Runs `body`, turning the C++ bindings' cl::Error into ClError. Use it around every block
// that calls OpenCL, so no raw cl::Error escapes the library.
template <class Body>
decltype(auto) with_cl_errors(Body&& body) {
    try {
        return body();
    } catch (const cl::Error& e) {
        throw ClError(e.what(), e.err());
    }
}

}  // namespace clshade
