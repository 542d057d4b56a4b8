# One GoogleTest executable per file tests/*_test.cpp, registered with CTest test by test.
include(GoogleTest)
file(GLOB CLSHADE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
file(GLOB CLSHADE_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(clshade_test_support STATIC ${CLSHADE_TEST_SUPPORT})
target_include_directories(clshade_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(clshade_test_support PUBLIC clshade_core GTest::gtest OpenImageIO::OpenImageIO)
target_compile_options(clshade_test_support PRIVATE ${CLSHADE_WARNINGS})
target_compile_definitions(clshade_test_support PUBLIC
  CLSHADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}" CLSHADE_BINARY="$<TARGET_FILE:clshade>"
  CLSHADE_VERSION_FOR_TESTS="${PROJECT_VERSION}")
if(CLSHADE_MPI AND MPI_CXX_FOUND)
  target_compile_definitions(clshade_test_support PUBLIC CLSHADE_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()

foreach(src IN LISTS CLSHADE_TEST_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${CLSHADE_WARNINGS})
  target_link_libraries(${name} PRIVATE clshade_test_support GTest::gtest_main)
  add_dependencies(${name} clshade)
  # Discovered when ctest runs, not at build time: the device-parameterised test names depend
  # on the OpenCL devices present then (POCL_DEVICES set by scripts/test.sh).
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()
