cmake_minimum_required(VERSION 3.25)
project(clshade VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# --- Dependencies (all Debian packages; scripts/setup.sh installs them) ---------------
find_package(OpenCL REQUIRED)              # ocl-icd-opencl-dev (+ pocl-opencl-icd at run time)
find_package(OpenCLHeaders REQUIRED)       # opencl-headers (needed by the C++ bindings' config)
find_package(OpenCLHeadersCpp REQUIRED)    # opencl-clhpp-headers: CL/opencl.hpp
find_package(glm REQUIRED)                 # libglm-dev
find_package(OpenEXR REQUIRED)             # libopenexr-dev: EXR files
find_package(PNG REQUIRED)                 # libpng-dev: PNG files and textures
find_package(ZLIB REQUIRED)                # zlib1g-dev (libpng-dev's dependency): PNG image data on threads
find_package(JPEG REQUIRED)                # libjpeg-dev (libjpeg-turbo): JPEG textures
# OpenImageIO only for the tests, as an independent reader of what clshade writes: linked
# into clshade, Debian's OpenImageIO and its ~260 libraries cost 0.2 s per run before main().
find_package(OpenImageIO REQUIRED)         # libopenimageio-dev
# Debian 12's OpenImageIO config lists /usr/include/opencv4 among its include folders even
# when OpenCV is not installed, which CMake rejects; drop include folders that don't exist.
get_target_property(_oiio_includes OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
set(_oiio_existing "")
foreach(_dir IN LISTS _oiio_includes)
  if(EXISTS "${_dir}")
    list(APPEND _oiio_existing "${_dir}")
  endif()
endforeach()
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_existing}")
find_package(TinyGLTF REQUIRED)            # libtinygltf-dev
find_package(CLI11 REQUIRED)               # libcli11-dev
find_package(Threads REQUIRED)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)  # librandom123-dev (header only)
find_package(GTest REQUIRED)               # libgtest-dev
# Several ranks under mpirun share a path-traced frame; without Open MPI clshade still builds
# and refuses to run as several ranks (host/cli/distributed.hpp).
option(CLSHADE_MPI "Build MPI support (libopenmpi-dev)" ON)
if(CLSHADE_MPI)
  find_package(MPI COMPONENTS CXX)           # libopenmpi-dev + openmpi-bin
  if(NOT MPI_CXX_FOUND)
    message(STATUS "MPI not found: clshade builds without it (install libopenmpi-dev for mpirun)")
  endif()
endif()

# Warnings on and fatal for project code only (dependencies come in as SYSTEM includes).
set(CLSHADE_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror)

# --- Sanitizers and fuzzing (docs/RELIABILITY.md; scripts/sanitize.sh, scripts/fuzz.sh) -------
# -DCLSHADE_SANITIZE=address,undefined instruments every target; the first report ends the
# process (no recovery), and float-to-integer casts out of range are reported too.
set(CLSHADE_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined")
if(CLSHADE_SANITIZE)
  set(CLSHADE_SANITIZE_FLAGS -fsanitize=${CLSHADE_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  if(CLSHADE_SANITIZE MATCHES "undefined")
    list(APPEND CLSHADE_SANITIZE_FLAGS -fsanitize=float-cast-overflow)
  endif()
  add_compile_options(${CLSHADE_SANITIZE_FLAGS})
  add_link_options(${CLSHADE_SANITIZE_FLAGS})
endif()
option(CLSHADE_FUZZ "Build the loader's libFuzzer target fuzz/ (clang)" OFF)

# --- Kernel sources embedded in the binary -------------------------------------------
# Every file under kernels/ becomes a string in generated/embedded_kernels.cpp, so that
# clshade runs from any folder. host/cl/kernel_sources.cpp resolves #include between them
# and inserts #line markers so build errors name the .cl file and line.
# Random123's Philox (the stochastic pass's generator) is embedded too, as
# kernels/Random123/..., so that kernel and host draw the same numbers from the same library
# without the OpenCL compiler needing the package's include folder at run time.
file(GLOB CLSHADE_KERNEL_FILES CONFIGURE_DEPENDS
     ${CMAKE_SOURCE_DIR}/kernels/*.cl ${CMAKE_SOURCE_DIR}/kernels/*.h)
file(GLOB CLSHADE_RANDOM123_FILES ${RANDOM123_INCLUDE_DIR}/Random123/philox.h
     ${RANDOM123_INCLUDE_DIR}/Random123/array.h ${RANDOM123_INCLUDE_DIR}/Random123/features/*.h)
string(REPLACE ";" "|" CLSHADE_KERNEL_FILE_LIST "${CLSHADE_KERNEL_FILES}")  # survives the command line
string(REPLACE ";" "|" CLSHADE_RANDOM123_FILE_LIST "${CLSHADE_RANDOM123_FILES}")
set(CLSHADE_EMBEDDED_KERNELS ${CMAKE_BINARY_DIR}/generated/embedded_kernels.cpp)
add_custom_command(
  OUTPUT ${CLSHADE_EMBEDDED_KERNELS}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CLSHADE_EMBEDDED_KERNELS}
          -DSOURCE_ROOT=${CMAKE_SOURCE_DIR} "-DFILES=${CLSHADE_KERNEL_FILE_LIST}"
          -DEXTERNAL_ROOT=${RANDOM123_INCLUDE_DIR} -DEXTERNAL_PREFIX=kernels/
          "-DEXTERNAL_FILES=${CLSHADE_RANDOM123_FILE_LIST}"
          -P ${CMAKE_SOURCE_DIR}/cmake/embed_kernels.cmake
  DEPENDS ${CLSHADE_KERNEL_FILES} ${CLSHADE_RANDOM123_FILES} ${CMAKE_SOURCE_DIR}/cmake/embed_kernels.cmake
  COMMENT "Embedding OpenCL kernel sources"
  VERBATIM)

# --- Core library: everything but main() --------------------------------------------
file(GLOB_RECURSE CLSHADE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/host/*.cpp)
list(FILTER CLSHADE_CORE_SOURCES EXCLUDE REGEX "/host/cli/main\\.cpp$")
add_library(clshade_core STATIC ${CLSHADE_CORE_SOURCES} ${CLSHADE_EMBEDDED_KERNELS})
target_include_directories(clshade_core PUBLIC ${CMAKE_SOURCE_DIR}/host ${CMAKE_SOURCE_DIR}/kernels)
target_include_directories(clshade_core SYSTEM PUBLIC ${RANDOM123_INCLUDE_DIR})
target_compile_definitions(clshade_core PUBLIC
  CL_HPP_TARGET_OPENCL_VERSION=120 CL_HPP_MINIMUM_OPENCL_VERSION=120 CL_HPP_ENABLE_EXCEPTIONS
  CL_TARGET_OPENCL_VERSION=120 GLM_FORCE_CXX17)
target_compile_options(clshade_core PRIVATE ${CLSHADE_WARNINGS})
target_compile_definitions(clshade_core PRIVATE CLSHADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           CLSHADE_VERSION="${PROJECT_VERSION}")
target_link_libraries(clshade_core PUBLIC
  OpenCL::OpenCL OpenCL::HeadersCpp glm::glm OpenEXR::OpenEXR PNG::PNG ZLIB::ZLIB JPEG::JPEG TinyGLTF::TinyGLTF
  CLI11::CLI11 Threads::Threads)

if(CLSHADE_MPI AND MPI_CXX_FOUND)
  target_compile_definitions(clshade_core PUBLIC CLSHADE_HAVE_MPI)
  target_link_libraries(clshade_core PUBLIC MPI::MPI_CXX)
endif()

add_executable(clshade host/cli/main.cpp)
target_compile_options(clshade PRIVATE ${CLSHADE_WARNINGS})
target_link_libraries(clshade PRIVATE clshade_core)

# --- Tests ----------------------------------------------------------------------------
enable_testing()
add_subdirectory(tests)

if(CLSHADE_FUZZ)
  add_subdirectory(fuzz)
endif()
