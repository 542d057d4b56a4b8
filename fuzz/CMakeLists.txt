# The loader's libFuzzer target (clang only): the scene sources compiled again with
# coverage instrumentation, so that the fuzzer sees the loader's branches. scripts/fuzz.sh
# configures a separate build folder with -DCLSHADE_FUZZ=ON and builds only this target.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CLSHADE_FUZZ needs clang (CXX=clang++): libFuzzer is part of clang")
endif()
file(GLOB CLSHADE_SCENE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/host/scene/*.cpp)
add_executable(scene_loader_fuzzer scene_loader_fuzzer.cpp tinygltf_instrumented.cpp ${CLSHADE_SCENE_SOURCES})
target_include_directories(scene_loader_fuzzer PRIVATE ${CMAKE_SOURCE_DIR}/host ${CMAKE_SOURCE_DIR}/kernels)
target_compile_definitions(scene_loader_fuzzer PRIVATE GLM_FORCE_CXX17 TINYGLTF_NO_STB_IMAGE TINYGLTF_NO_STB_IMAGE_WRITE)
target_compile_options(scene_loader_fuzzer PRIVATE -fsanitize=fuzzer)
# Project code with the project's warnings; tinygltf's implementation is not ours to fix.
set_source_files_properties(scene_loader_fuzzer.cpp ${CLSHADE_SCENE_SOURCES} PROPERTIES
                            COMPILE_OPTIONS "${CLSHADE_WARNINGS}")
target_link_options(scene_loader_fuzzer PRIVATE -fsanitize=fuzzer)
# tinygltf's headers only: its implementation is compiled in above.
get_target_property(CLSHADE_TINYGLTF_INCLUDES TinyGLTF::TinyGLTF INTERFACE_INCLUDE_DIRECTORIES)
if(CLSHADE_TINYGLTF_INCLUDES)
  target_include_directories(scene_loader_fuzzer SYSTEM PRIVATE ${CLSHADE_TINYGLTF_INCLUDES})
endif()
target_link_libraries(scene_loader_fuzzer PRIVATE glm::glm PNG::PNG JPEG::JPEG)
