// The sanitizer pass's canary (ctest "sanitizers: ...", WILL_FAIL): a signed overflow
// UBSan reports. Built with the tests' flags, the report must abort the program
// (-fno-sanitize-recover=all, cmake/UavrelayTargets.cmake). If recovery were on again,
// UBSan would print the report and the program exit 0, and ctest would fail the entry.
#include <climits>
#include <cstdio>

int main() {
  volatile int big = INT_MAX;
  volatile int one = 1;
  const int sum = big + one;  // undefined: UBSan's signed-integer-overflow
  std::printf("canary: %d (UBSan recovered from a signed overflow)\n", sum);
  return 0;
}
