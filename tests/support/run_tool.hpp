#pragma once
// Test helper: runs one of the built command-line tools and captures its output.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <string>

namespace uavrelay::test {

struct ToolRun {
  int code;         ///< exit status (-1 when killed by a signal)
  std::string out;  ///< standard output (and standard error: run_tool)
};

/// Runs a shell command line; `out` is its standard output only.
inline ToolRun run_shell(const std::string& cmd) {
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

/// Runs `<build>/bin/<command line>` through the shell.
inline ToolRun run_tool(const std::string& command_line) {
  return run_shell(std::string(UAVRELAY_BINARY_DIR) + "/bin/" + command_line + " 2>&1");
}

}  // namespace uavrelay::test
