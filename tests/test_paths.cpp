// The trees' paths (tests/support/test_paths.hpp): the one test file that knows them.
namespace uavrelay_test {
const char* source_dir() { return UAVRELAY_TEST_SOURCE_DIR; }
const char* binary_dir() { return UAVRELAY_TEST_BINARY_DIR; }
}  // namespace uavrelay_test
