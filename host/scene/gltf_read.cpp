// Reading a .gltf/.glb file into a tinygltf::Model, safely.
//
// tinygltf parses JSON and loads external buffers and images itself, so the dangers are
// handled around it:
//  - we read the scene file ourselves (size-checked) and hand tinygltf the bytes;
//  - JSON nesting is bounded before anything recursive (tinygltf's Value conversion
//    recurses once per level) sees the text;
//  - buffer and image URIs are checked in the raw JSON: data: URIs and relative paths
//    only, no "..", no absolute paths, no other schemes;
//  - tinygltf's file-system callbacks are replaced by ones that refuse any path whose
//    canonical form leaves the scene's folder (this also catches symbolic links);
//  - images are kept encoded here; only those a material uses as a texture are decoded
//    later (material_textures.cpp, libpng or libjpeg with a pixel limit), and a broken one
//    is a warning, not a failure.
#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

#include "scene/gltf_internal.hpp"

namespace clshade::gltf {
namespace {

namespace fs = std::filesystem;

std::string lowercase(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

std::vector<unsigned char> read_file_bytes(const fs::path& path, const Context& ctx) {
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (ec || !fs::exists(status)) ctx.fail("file not found");
    if (!fs::is_regular_file(status)) ctx.fail("not a regular file");
    const std::uintmax_t size = fs::file_size(path, ec);
    if (ec) ctx.fail("cannot determine the file size: " + ec.message());
    if (size > kMaxFileBytes) ctx.fail("file is too large (" + std::to_string(size) + " bytes)");
    std::vector<unsigned char> bytes(static_cast<std::size_t>(size));
    std::ifstream in(path, std::ios::binary);
    if (!in || !in.read(reinterpret_cast<char*>(bytes.data()),
                        static_cast<std::streamsize>(bytes.size()))) {
        ctx.fail("cannot read the file");
    }
    return bytes;
}

// Deepest nesting of arrays/objects, ignoring brackets inside strings. Stops counting once
// past the limit, so it is linear and cheap.
std::size_t json_depth(const unsigned char* text, std::size_t size) {
    std::size_t depth = 0, deepest = 0;
    bool in_string = false;
    for (std::size_t i = 0; i < size; ++i) {
        const unsigned char c = text[i];
        if (in_string) {
            if (c == '\\') {
                ++i;
            } else if (c == '"') {
                in_string = false;
            }
        } else if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            deepest = std::max(deepest, ++depth);
            if (deepest > kMaxJsonDepth) return deepest;
        } else if ((c == ']' || c == '}') && depth > 0) {
            --depth;
        }
    }
    return deepest;
}

std::uint32_t read_u32_le(const unsigned char* p) {
    return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
           (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

// Locates the JSON chunk of a GLB container and checks that the chunks fit in it; tinygltf
// re-checks the container, but clear messages for truncated or foreign files are ours.
std::pair<std::size_t, std::size_t> glb_json_chunk(const std::vector<unsigned char>& bytes,
                                                   const Context& ctx) {
    const std::uint64_t size = bytes.size();
    if (size < 12) ctx.fail("truncated .glb: " + std::to_string(size) + " bytes, header needs 12");
    if (std::memcmp(bytes.data(), "glTF", 4) != 0) ctx.fail("not a binary glTF (bad magic)");
    const std::uint32_t version = read_u32_le(bytes.data() + 4);
    if (version != 2) ctx.fail("unsupported .glb version " + std::to_string(version));
    const std::uint64_t length = read_u32_le(bytes.data() + 8);
    if (length > size) {
        ctx.fail("truncated .glb: header says " + std::to_string(length) +
                 " bytes but the file has " + std::to_string(size));
    }
    if (length < 20) ctx.fail("truncated .glb: no room for the JSON chunk");
    const std::uint64_t json_length = read_u32_le(bytes.data() + 12);
    const std::uint32_t json_type = read_u32_le(bytes.data() + 16);
    if (json_type != 0x4E4F534Au) ctx.fail(".glb: first chunk is not JSON");
    if (20 + json_length > length) {
        ctx.fail("truncated .glb: JSON chunk of " + std::to_string(json_length) +
                 " bytes does not fit in " + std::to_string(length) + " bytes");
    }
    // The BIN chunk, when present, must fit with its 8-byte header: tinygltf 2.7.0 checks
    // its data length against the container without the header, so a BIN chunk claiming up
    // to 8 bytes past the end would be read past the end of the file.
    const std::uint64_t bin_start = 20 + json_length;
    if (bin_start < length) {
        if (bin_start + 8 > length) ctx.fail("truncated .glb: no room for the BIN chunk's header");
        const std::uint64_t bin_length = read_u32_le(bytes.data() + bin_start);
        if (bin_start + 8 + bin_length > length) {
            ctx.fail("truncated .glb: BIN chunk of " + std::to_string(bin_length) + " bytes does not fit in " +
                     std::to_string(length) + " bytes");
        }
    }
    return {20, static_cast<std::size_t>(json_length)};
}

nlohmann::json parse_json(const unsigned char* text, std::size_t size, const Context& ctx) {
    if (json_depth(text, size) > kMaxJsonDepth) {
        ctx.fail("JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    }
    try {
        nlohmann::json j = nlohmann::json::parse(text, text + size);
        if (!j.is_object()) ctx.fail("not a glTF file: the JSON root is not an object");
        return j;
    } catch (const nlohmann::json::exception& e) {
        ctx.fail(std::string("not valid JSON: ") + e.what());
    }
}

std::string percent_decode(const std::string& s) {
    auto hex = [](char c) -> int {
        if (c >= '0' && c <= '9') return c - '0';
        if (c >= 'a' && c <= 'f') return c - 'a' + 10;
        if (c >= 'A' && c <= 'F') return c - 'A' + 10;
        return -1;
    };
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '%' && i + 2 < s.size() && hex(s[i + 1]) >= 0 && hex(s[i + 2]) >= 0) {
            out.push_back(static_cast<char>(hex(s[i + 1]) * 16 + hex(s[i + 2])));
            i += 2;
        } else {
            out.push_back(s[i]);
        }
    }
    return out;
}

// URIs may only name files inside the scene's folder (or be data: URIs).
void check_uri(const std::string& uri, const std::string& what, const Context& ctx) {
    if (uri.rfind("data:", 0) == 0) return;
    const std::string name = what + " URI '" + uri + "'";
    const std::size_t colon = uri.find(':');
    const std::size_t slash = uri.find_first_of("/\\");
    if (colon != std::string::npos && (slash == std::string::npos || colon < slash)) {
        ctx.fail(name + ": only data: URIs and relative paths are supported");
    }
    const std::string decoded = percent_decode(uri);
    if (decoded.empty()) ctx.fail(what + " has an empty URI");
    if (decoded.front() == '/' || decoded.front() == '\\') {
        ctx.fail(name + " is an absolute path; only paths inside the scene's folder are allowed");
    }
    std::size_t start = 0;
    while (start <= decoded.size()) {
        std::size_t end = decoded.find_first_of("/\\", start);
        if (end == std::string::npos) end = decoded.size();
        if (decoded.compare(start, end - start, "..") == 0) {
            ctx.fail(name + " contains '..'; only paths inside the scene's folder are allowed");
        }
        start = end + 1;
    }
}

const nlohmann::json* array_member(const nlohmann::json& j, const char* key) {
    auto it = j.find(key);
    return (it != j.end() && it->is_array()) ? &*it : nullptr;
}

std::uint64_t unsigned_member(const nlohmann::json& j, const char* key) {
    auto it = j.find(key);
    if (it == j.end() || !it->is_number_unsigned()) return 0;
    return it->get<std::uint64_t>();
}

// Checks on the raw JSON that must happen before tinygltf acts on it.
void prescan(const nlohmann::json& root, const Context& ctx) {
    const nlohmann::json* buffers = array_member(root, "buffers");
    const nlohmann::json* views = array_member(root, "bufferViews");
    if (buffers) {
        for (std::size_t i = 0; i < buffers->size(); ++i) {
            const nlohmann::json& b = (*buffers)[i];
            auto uri = b.is_object() ? b.find("uri") : b.end();
            if (b.is_object() && uri != b.end() && uri->is_string()) {
                check_uri(uri->get<std::string>(), "buffer " + std::to_string(i), ctx);
            }
        }
    }
    const nlohmann::json* images = array_member(root, "images");
    if (!images) return;
    for (std::size_t i = 0; i < images->size(); ++i) {
        const nlohmann::json& img = (*images)[i];
        if (!img.is_object()) continue;  // tinygltf reports it
        const std::string what = "image " + std::to_string(i);
        auto uri = img.find("uri");
        if (uri != img.end() && uri->is_string()) check_uri(uri->get<std::string>(), what, ctx);
        // tinygltf takes the address of the image's bytes inside its buffer without a
        // bounds check, so an image bufferView must be proven to fit first.
        auto bv = img.find("bufferView");
        if (bv == img.end()) continue;
        if (!bv->is_number_unsigned() || !views || bv->get<std::uint64_t>() >= views->size()) {
            ctx.fail(what + ": bufferView index out of range");
        }
        const nlohmann::json& view = (*views)[bv->get<std::size_t>()];
        if (!view.is_object()) ctx.fail(what + ": bufferView is not an object");
        auto buf = view.find("buffer");
        if (buf == view.end() || !buf->is_number_unsigned() || !buffers ||
            buf->get<std::uint64_t>() >= buffers->size()) {
            ctx.fail(what + ": bufferView's buffer index out of range");
        }
        const nlohmann::json& buffer = (*buffers)[buf->get<std::size_t>()];
        const std::uint64_t offset = unsigned_member(view, "byteOffset");
        const std::uint64_t length = unsigned_member(view, "byteLength");
        const std::uint64_t buffer_length =
            buffer.is_object() ? unsigned_member(buffer, "byteLength") : 0;
        if (offset > kMaxFileBytes || length > kMaxFileBytes || offset + length > buffer_length) {
            ctx.fail(what + ": bufferView does not fit in its buffer");
        }
    }
}

// File-system callbacks confining tinygltf to the scene's folder.
struct Sandbox {
    fs::path root;        // canonical scene folder
    std::string refused;  // first path refused, for the error message
};

// True when `path` resolves (symbolic links included) to a file inside the folder. A
// refusal is remembered only for paths tinygltf built from the scene's folder; its other
// lookups (relative to the working directory) are silently answered "no such file".
bool inside_sandbox(Sandbox& box, const std::string& path) {
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(fs::path(path), ec);
    bool inside = !ec;
    if (inside) {
        auto [root_end, p_end] =
            std::mismatch(box.root.begin(), box.root.end(), p.begin(), p.end());
        inside = root_end == box.root.end() && p_end != p.end();
    }
    const std::string prefix = box.root.string() + "/";
    if (!inside && box.refused.empty() && path.rfind(prefix, 0) == 0) {
        box.refused = path.substr(prefix.size());
    }
    return inside;
}

bool sandbox_file_exists(const std::string& path, void* user) {
    Sandbox& box = *static_cast<Sandbox*>(user);
    if (!inside_sandbox(box, path)) return false;
    std::error_code ec;
    return fs::is_regular_file(fs::path(path), ec);
}

std::string sandbox_expand(const std::string& path, void*) {
    return path;
}

bool sandbox_read(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                  void* user) {
    Sandbox& box = *static_cast<Sandbox*>(user);
    if (!inside_sandbox(box, path)) {
        if (err) *err += "refused to read '" + path + "' outside the scene's folder\n";
        return false;
    }
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(fs::path(path), ec);
    if (ec || size > kMaxFileBytes) {
        if (err) *err += "cannot read '" + path + "'\n";
        return false;
    }
    out->assign(static_cast<std::size_t>(size), 0);
    std::ifstream in(fs::path(path), std::ios::binary);
    if (!in ||
        !in.read(reinterpret_cast<char*>(out->data()), static_cast<std::streamsize>(out->size()))) {
        if (err) *err += "cannot read '" + path + "'\n";
        return false;
    }
    return true;
}

bool sandbox_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) *err += "writing files is disabled while loading\n";
    return false;
}

// Keeps every image's encoded bytes (from a data: URI, a bufferView or a file in the scene's
// folder) undecoded: material_textures.cpp decodes the ones a material uses, with its own
// size limits and messages, and an unused or broken image costs nothing here.
bool keep_image_bytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void*) {
    if (bytes && size > 0) image->image.assign(bytes, bytes + size);
    return true;
}

// tinygltf's messages can quote a whole data: URI (megabytes of base64) and span lines;
// shorten them to one readable line.
std::string one_line(std::string s) {
    constexpr std::size_t kKeep = 48, kMaxLength = 1000;
    for (std::size_t at = s.find("data:"); at != std::string::npos; at = s.find("data:", at + 1)) {
        std::size_t end = s.find_first_of(" \n\r'\"", at);
        if (end == std::string::npos) end = s.size();
        if (end - at > kKeep) s.replace(at + kKeep, end - at - kKeep, "...");
    }
    for (char& c : s) {
        if (c == '\n' || c == '\r') c = ';';
    }
    while (!s.empty() && (s.back() == ';' || s.back() == ' ')) s.pop_back();
    if (s.size() > kMaxLength) s = s.substr(0, kMaxLength) + "...";
    return s;
}

}  // namespace

LoadedFile read_gltf(const fs::path& path, const Context& ctx) {
    const std::string ext = lowercase(path.extension().string());
    const bool binary = ext == ".glb";
    if (!binary && ext != ".gltf") {
        ctx.fail("unsupported file type '" + path.extension().string() +
                 "' (expected .gltf or .glb)");
    }
    const std::vector<unsigned char> bytes = read_file_bytes(path, ctx);
    std::error_code ec;
    const fs::path folder = fs::absolute(path, ec).parent_path();
    if (ec) ctx.fail("cannot resolve the scene's folder: " + ec.message());
    return read_gltf_bytes(bytes, binary, folder, ctx);
}

LoadedFile read_gltf_bytes(const std::vector<unsigned char>& bytes, bool binary, const fs::path& folder,
                           const Context& ctx) {
    if (bytes.empty()) ctx.fail("file is empty");
    if (bytes.size() > kMaxFileBytes) ctx.fail("file is too large (" + std::to_string(bytes.size()) + " bytes)");
    std::size_t json_offset = 0, json_size = bytes.size();
    if (binary) {
        std::tie(json_offset, json_size) = glb_json_chunk(bytes, ctx);
    } else if (bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0) {
        ctx.fail("this is a binary glTF; name it .glb");
    }

    LoadedFile file;
    file.json = parse_json(bytes.data() + json_offset, json_size, ctx);
    check_raw_json(file.json, ctx);
    prescan(file.json, ctx);

    Sandbox box;
    std::error_code ec;
    box.root = fs::weakly_canonical(folder, ec);
    if (ec) ctx.fail("cannot resolve the scene's folder: " + ec.message());

    tinygltf::TinyGLTF loader;
    loader.SetFsCallbacks(tinygltf::FsCallbacks{&sandbox_file_exists, &sandbox_expand,
                                                &sandbox_read, &sandbox_write, &box});
    loader.SetImageLoader(&keep_image_bytes, nullptr);

    std::string err, warn;
    bool ok = false;
    try {
        const std::string base_dir = box.root.string();
        const auto size = static_cast<unsigned int>(bytes.size());
        if (binary) {
            ok =
                loader.LoadBinaryFromMemory(&file.model, &err, &warn, bytes.data(), size, base_dir);
        } else {
            ok = loader.LoadASCIIFromString(&file.model, &err, &warn,
                                            reinterpret_cast<const char*>(bytes.data()), size,
                                            base_dir);
        }
    } catch (const std::exception& e) {
        ctx.fail(std::string("glTF parse failed: ") + e.what());
    }
    if (!box.refused.empty()) {
        ctx.fail("external file '" + box.refused + "' is outside the scene's folder");
    }
    // tinygltf requires a skin's inverseBindMatrices, which glTF leaves optional (identity
    // matrices); it reads such a skin as -1 (none) all the same, so that complaint is dropped.
    for (const std::string missing = "'inverseBindMatrices' property is missing in Skin.";;) {
        const std::size_t at = err.find(missing);
        if (at == std::string::npos) break;
        const std::size_t end = at + missing.size();
        err.erase(at, end - at + (end < err.size() && err[end] == '\n' ? 1 : 0));
    }
    // tinygltf reports some problems (e.g. a buffer without a URI in a .gltf) in `err`
    // while still returning true; treat them as failures too.
    if (!ok || !err.empty()) {
        std::string msg = "invalid glTF: " + (err.empty() ? std::string("unknown error") : err);
        if (!warn.empty()) msg += " (warnings: " + one_line(warn) + ")";
        ctx.fail(one_line(msg));
    }
    return file;
}

}  // namespace clshade::gltf
