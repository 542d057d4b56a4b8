// tinygltf compiled into the fuzz target, instrumented like the loader: Debian's
// libtinygltf.so is not, and the fuzzer should see coverage and memory errors inside the
// parser too. Images are never decoded (the loader installs its own image callback), so
// the target is built with TINYGLTF_NO_STB_IMAGE(_WRITE) in every file (fuzz/CMakeLists.txt).
#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
