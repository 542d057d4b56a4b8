#include "cl/kernel_sources.hpp"

#include <sstream>

#include "common/error.hpp"

namespace clshade {

namespace {

const EmbeddedFile* find_file(std::string_view name, const std::vector<EmbeddedFile>& files) {
    for (const auto& f : files)
        if (name == f.name) return &f;
    return nullptr;
}

std::string folder_of(std::string_view name) {
    auto slash = name.rfind('/');
    return slash == std::string_view::npos ? std::string() : std::string(name.substr(0, slash + 1));
}

// Returns the quoted file name if `line` is `#include "file"` (spaces allowed).
bool parse_include(const std::string& line, std::string& included) {
    size_t i = line.find_first_not_of(" \t");
    if (i == std::string::npos || line[i] != '#') return false;
    i = line.find_first_not_of(" \t", i + 1);
    if (i == std::string::npos || line.compare(i, 7, "include") != 0) return false;
    size_t open = line.find('"', i + 7);
    if (open == std::string::npos) return false;
    size_t close = line.find('"', open + 1);
    if (close == std::string::npos) return false;
    included = line.substr(open + 1, close - open - 1);
    return true;
}

void append_file(std::string_view name, const std::vector<EmbeddedFile>& files,
                 std::vector<std::string>& stack, std::string& out) {
    const EmbeddedFile* file = find_file(name, files);
    if (!file) throw RuntimeError("kernel source " + std::string(name) + " is not embedded");
    for (const auto& open : stack)
        if (open == name) throw RuntimeError("kernel source include cycle at " + std::string(name));
    stack.emplace_back(name);

    out += "#line 1 \"" + std::string(name) + "\"\n";
    std::istringstream lines(file->text);
    std::string line, target;
    int number = 0;
    while (std::getline(lines, line)) {
        ++number;
        // An include that is not embedded stays for the OpenCL compiler: Random123 names
        // headers for compilers Debian does not ship, inside #if branches never taken.
        if (parse_include(line, target) && find_file(folder_of(name) + target, files)) {
            append_file(folder_of(name) + target, files, stack, out);
            out += "#line " + std::to_string(number + 1) + " \"" + std::string(name) + "\"\n";
        } else {
            out += line;
            out += '\n';
        }
    }
    stack.pop_back();
}

}  // namespace

std::string assemble_kernel_source(std::string_view name, const std::vector<EmbeddedFile>& files) {
    std::vector<std::string> stack;
    std::string out;
    append_file(name, files, stack, out);
    return out;
}

}  // namespace clshade
