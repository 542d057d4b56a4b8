// Small helpers shared by the loader's files: the error context and checked conversions
// of JSON numbers (glTF JSON carries doubles; the scene stores floats).
#include <cmath>
#include <string>

#include "common/error.hpp"
#include "scene/gltf_internal.hpp"

namespace clshade::gltf {

void Context::fail(const std::string& problem) const {
    // Messages stay on one line: tinygltf's own errors come with embedded newlines.
    std::string line = problem;
    while (!line.empty() && (line.back() == '\n' || line.back() == ' ')) {
        line.pop_back();
    }
    for (char& c : line) {
        if (c == '\n' || c == '\r') c = ' ';
    }
    throw InputError(file + ": " + line);
}

float to_finite_float(double v, const Context& ctx, const std::string& what) {
    // A double that is finite can still overflow float (JSON cannot spell NaN or inf, so
    // this is how non-finite values reach us from the JSON side).
    if (!std::isfinite(v) || std::fabs(v) > 3.4028234663852886e38) {
        ctx.fail(what + " is not finite");
    }
    return static_cast<float>(v);
}

namespace {

float checked_component(const tinygltf::Value& v, const Context& ctx, const std::string& what) {
    if (!v.IsNumber()) ctx.fail(what + " must be a number");
    float f = to_finite_float(v.GetNumberAsDouble(), ctx, what);
    if (f < 0.0f) ctx.fail(what + " must not be negative");
    return f;
}

}  // namespace

bool read_extras_vec3(const tinygltf::Value& extras, const std::string& key, glm::vec3& out,
                      const Context& ctx, const std::string& what) {
    if (!extras.IsObject() || !extras.Has(key)) return false;
    const tinygltf::Value& v = extras.Get(key);
    const std::string name = what + " extras." + key;
    if (v.IsNumber()) {
        out = glm::vec3(checked_component(v, ctx, name));
        return true;
    }
    if (!v.IsArray() || v.ArrayLen() != 3) {
        ctx.fail(name + " must be a number or an array of 3 numbers");
    }
    for (int i = 0; i < 3; ++i) {
        out[i] = checked_component(v.Get(i), ctx, name);
    }
    return true;
}

bool read_extras_number(const tinygltf::Value& extras, const std::string& key, float& out,
                        const Context& ctx, const std::string& what) {
    if (!extras.IsObject() || !extras.Has(key)) return false;
    out = checked_component(extras.Get(key), ctx, what + " extras." + key);
    return true;
}

}  // namespace clshade::gltf
