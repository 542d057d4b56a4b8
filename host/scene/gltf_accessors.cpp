// Typed reads of glTF accessors. validate_model() has already proven that every element
// lies inside its buffer, so these only decode: component type, normalisation, byteStride,
// accessors without a bufferView (zeros, per the spec) and sparse substitution.
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "scene/gltf_internal.hpp"

namespace clshade::gltf {
namespace {

double read_component(const unsigned char* p, int component_type, bool normalized) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            std::int8_t v;
            std::memcpy(&v, p, 1);
            return normalized ? std::fmax(v / 127.0, -1.0) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
            std::uint8_t v;
            std::memcpy(&v, p, 1);
            return normalized ? v / 255.0 : v;
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            std::int16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? std::fmax(v / 32767.0, -1.0) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            std::uint16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? v / 65535.0 : v;
        }
        case TINYGLTF_COMPONENT_TYPE_INT: {
            std::int32_t v;
            std::memcpy(&v, p, 4);
            return v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            std::uint32_t v;
            std::memcpy(&v, p, 4);
            return v;
        }
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            float v;
            std::memcpy(&v, p, 4);
            return v;
        }
        case TINYGLTF_COMPONENT_TYPE_DOUBLE: {
            double v;
            std::memcpy(&v, p, 8);
            return v;
        }
        default:
            return 0.0;  // unreachable: validate_model() rejected unknown types
    }
}

// Start of the data a bufferView-relative offset points at.
const unsigned char* view_data(const tinygltf::Model& m, int view, std::uint64_t offset) {
    const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(view)];
    const tinygltf::Buffer& b = m.buffers[static_cast<std::size_t>(v.buffer)];
    return b.data.data() + v.byteOffset + offset;
}

// All components of a vector/scalar accessor, element-major (count * components).
std::vector<double> read_accessor(const tinygltf::Model& m, int index, int components,
                                  const Context& ctx, const std::string& what) {
    const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(index)];
    const auto n = static_cast<std::size_t>(components);
    const auto cs = static_cast<std::size_t>(
        tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType)));
    std::vector<double> out(a.count * n, 0.0);
    if (a.bufferView >= 0 && a.count > 0) {
        const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
        const std::size_t stride = v.byteStride == 0 ? cs * n : v.byteStride;
        const unsigned char* base = view_data(m, a.bufferView, a.byteOffset);
        for (std::size_t i = 0; i < a.count; ++i) {
            for (std::size_t c = 0; c < n; ++c) {
                out[i * n + c] =
                    read_component(base + i * stride + c * cs, a.componentType, a.normalized);
            }
        }
    }
    if (a.sparse.isSparse) {
        const auto& s = a.sparse;
        const auto ics = static_cast<std::size_t>(
            tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(s.indices.componentType)));
        const unsigned char* indices =
            view_data(m, s.indices.bufferView, static_cast<std::uint64_t>(s.indices.byteOffset));
        const unsigned char* values =
            view_data(m, s.values.bufferView, static_cast<std::uint64_t>(s.values.byteOffset));
        for (std::size_t k = 0; k < static_cast<std::size_t>(s.count); ++k) {
            const double target = read_component(indices + k * ics, s.indices.componentType, false);
            if (!(target < static_cast<double>(a.count))) {
                ctx.fail(what + ": sparse index " +
                         std::to_string(static_cast<std::uint64_t>(target)) +
                         " out of range (count " + std::to_string(a.count) + ")");
            }
            const auto t = static_cast<std::size_t>(target);
            for (std::size_t c = 0; c < n; ++c) {
                out[t * n + c] =
                    read_component(values + (k * n + c) * cs, a.componentType, a.normalized);
            }
        }
    }
    return out;
}

}  // namespace

namespace {

// read_accessor's values, each required finite.
std::vector<double> read_finite(const tinygltf::Model& model, int accessor, int components,
                                const Context& ctx, const std::string& what) {
    std::vector<double> raw = read_accessor(model, accessor, components, ctx, what);
    for (std::size_t i = 0; i < raw.size(); ++i)
        if (!std::isfinite(raw[i]))
            ctx.fail(what + " element " + std::to_string(i / std::size_t(components)) +
                     " is not finite (NaN or inf)");
    return raw;
}

}  // namespace

std::vector<glm::dvec3> read_float_vec3(const tinygltf::Model& model, int accessor,
                                        const Context& ctx, const std::string& what) {
    const std::vector<double> raw = read_finite(model, accessor, 3, ctx, what);
    std::vector<glm::dvec3> out(raw.size() / 3);
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = {raw[3 * i], raw[3 * i + 1], raw[3 * i + 2]};
    return out;
}

std::vector<double> read_float_matrices(const tinygltf::Model& model, int accessor, const Context& ctx,
                                        const std::string& what) {
    return read_finite(model, accessor, 16, ctx, what);
}

std::vector<glm::dvec4> read_float_vec4(const tinygltf::Model& model, int accessor, const Context& ctx,
                                        const std::string& what) {
    const std::vector<double> raw = read_finite(model, accessor, 4, ctx, what);
    std::vector<glm::dvec4> out(raw.size() / 4);
    for (std::size_t i = 0; i < out.size(); ++i)
        out[i] = {raw[4 * i], raw[4 * i + 1], raw[4 * i + 2], raw[4 * i + 3]};
    return out;
}

std::vector<glm::vec4> read_colours(const tinygltf::Model& model, int accessor, const Context& ctx,
                                    const std::string& what) {
    const tinygltf::Accessor& a = model.accessors[static_cast<std::size_t>(accessor)];
    const int components = a.type == TINYGLTF_TYPE_VEC3 ? 3 : 4;  // the type rule allows VEC3 and VEC4
    const std::vector<double> raw = read_finite(model, accessor, components, ctx, what);
    std::vector<glm::vec4> out(raw.size() / std::size_t(components));
    for (std::size_t i = 0; i < out.size(); ++i) {
        for (int c = 0; c < components; ++c) {
            const double v = raw[i * std::size_t(components) + std::size_t(c)];
            // A negative factor would make a negative reflectance; glTF gives no upper bound.
            if (v < 0.0)
                ctx.fail(what + " element " + std::to_string(i) + " has a negative component (" +
                         std::to_string(v) + "): a colour multiplies the base colour");
            out[i][c] = to_finite_float(v, ctx, what);
        }
        if (components == 3) out[i].a = 1.0f;
    }
    return out;
}

std::vector<glm::vec2> read_texcoords(const tinygltf::Model& model, int accessor,
                                      const Context& ctx, const std::string& what) {
    const std::vector<double> raw = read_finite(model, accessor, 2, ctx, what);
    std::vector<glm::vec2> out(raw.size() / 2);
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = {float(raw[2 * i]), float(raw[2 * i + 1])};
    return out;
}

std::vector<std::uint32_t> read_indices(const tinygltf::Model& model, int accessor,
                                        const Context& ctx, const std::string& what) {
    const std::vector<double> raw = read_accessor(model, accessor, 1, ctx, what);
    std::vector<std::uint32_t> out(raw.size());
    for (std::size_t i = 0; i < raw.size(); ++i) {
        out[i] = static_cast<std::uint32_t>(raw[i]);  // exact: unsigned types up to 32 bits
    }
    return out;
}

}  // namespace clshade::gltf
