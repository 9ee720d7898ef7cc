#pragma once
// The source and build trees of this build, for every test (included by the compiler,
// -include, tests/CMakeLists.txt). They come from one small file (tests/test_paths.cpp)
// rather than a -D per test file: the test sources then compile to the same objects in
// any clone, so ccache shares them between clones at different paths.
namespace uavrelay_test {
[[nodiscard]] const char* source_dir();
[[nodiscard]] const char* binary_dir();
}  // namespace uavrelay_test
#define UAVRELAY_SOURCE_DIR (::uavrelay_test::source_dir())
#define UAVRELAY_BINARY_DIR (::uavrelay_test::binary_dir())
