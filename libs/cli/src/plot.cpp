#include "uavrelay/cli/plot.hpp"

#include "uavrelay/cli/paths.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

extern char** environ;

namespace uavrelay::cli {
namespace {
std::filesystem::path plot_dir(const std::string& argv0) {
  if (const char* env = std::getenv("UAVRELAY_PLOT_DIR")) return env;
  return share_dir(argv0) / "plot";
}
}  // namespace

bool run_plot(const std::string& argv0, const std::string& name, const std::vector<std::string>& args) {
  const char* py = std::getenv("UAVRELAY_PYTHON");
  const std::string python = py ? py : "/usr/bin/python3";
  const std::string script = (plot_dir(argv0) / name).string();
  std::vector<std::string> all{python, script};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> cargv;
  for (auto& a : all) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, python.c_str(), nullptr, nullptr, cargv.data(), environ) != 0) {
    std::cerr << "warning: could not start " << python << " for " << name << "\n";
    return false;
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::cerr << "warning: plot script " << script << " failed\n";
    return false;
  }
  return true;
}

}  // namespace uavrelay::cli
