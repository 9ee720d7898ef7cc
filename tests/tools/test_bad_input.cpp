// The bad-input corpus (tests/bad-input/cases.txt): each case is a command line that a
// careless user could type; each must be refused with its exit status, a message on
// stderr naming the place, nothing on stdout, and nothing written in its output
// directory (refused before any work or process starts).
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "run_tool.hpp"
#include "temp_file.hpp"

namespace fs = std::filesystem;

namespace {

struct Case {
  int line;
  std::string name;
  int status;
  std::string stderr_contains;
  std::string command;
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (auto p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
  return s;
}

std::vector<Case> read_cases(const fs::path& file) {
  std::ifstream in(file);
  REQUIRE(in.good());
  std::vector<Case> out;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    if (trim(text).empty() || trim(text)[0] == '#') continue;
    // name | status | stderr contains | command (the message may hold '|': split at the
    // first two and the last separator)
    const auto a = text.find(" | ");
    const auto b = text.find(" | ", a + 3);
    const auto c = text.rfind(" | ");
    INFO(file.string() << ":" << line << ": " << text);
    REQUIRE((a != std::string::npos && b != std::string::npos && c > b));
    out.push_back({line, trim(text.substr(0, a)), std::stoi(text.substr(a + 3, b - a - 3)),
                   trim(text.substr(b + 3, c - b - 3)), trim(text.substr(c + 3))});
  }
  return out;
}

}  // namespace

TEST_CASE("bad-input corpus: every case refused with its status, a located message on stderr, nothing on stdout, "
          "nothing written",
          "[tools][errors]") {
  const fs::path dir = fs::path(UAVRELAY_SOURCE_DIR) / "tests" / "bad-input";
  const auto cases = read_cases(dir / "cases.txt");
  REQUIRE(cases.size() >= 20);
  const fs::path scratch = fs::temp_directory_path() / ("uavrelay-bad-input-" + std::to_string(getpid()));
  for (const Case& c : cases) {
    DYNAMIC_SECTION("cases.txt:" << c.line << ": " << c.name) {
      fs::remove_all(scratch);
      fs::create_directories(scratch);
      const fs::path out = scratch / "out";
      const fs::path err = scratch / "stderr.txt";
      std::string cmd = replace_all(c.command, "{bin}", std::string(UAVRELAY_BINARY_DIR) + "/bin");
      cmd = replace_all(cmd, "{out}", out.string());
      // (the mission files use domain 199 of the tests' range: a stray process, there
      // must be none, stays off other tests' traffic)
      const std::string shell = "cd '" + dir.string() + "' && " + cmd + " 2>'" + err.string() + "'";
      const auto r = uavrelay::test::run_shell(shell);
      const std::string stderr_text = uavrelay::test::slurp(err);
      INFO("command: " << cmd << "\nstderr: " << stderr_text << "\nstdout: " << r.out);
      CHECK(r.code == c.status);
      CHECK_THAT(stderr_text, Catch::Contains(c.stderr_contains));
      CHECK(r.out.empty());
      // Nothing written: the output directory is absent or empty.
      CHECK((!fs::exists(out) || fs::is_empty(out)));
    }
  }
  fs::remove_all(scratch);
}
