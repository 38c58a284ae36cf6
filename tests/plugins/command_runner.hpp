// Plugin tests: runs a shell command and captures its exit code, stdout and stderr.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace decant::plugin::test {

struct CommandResult {
  int exit_code = -1;
  std::string out, err;
};

inline CommandResult run_command(const std::string& command) {
  const std::filesystem::path err_file =
      std::filesystem::temp_directory_path() / ("decant_test_stderr_" + std::to_string(::getpid()));
  CommandResult result;
  if (std::FILE* pipe = ::popen((command + " 2>'" + err_file.string() + "'").c_str(), "r")) {
    char buffer[4096];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) result.out.append(buffer, n);
    const int status = ::pclose(pipe);
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::ifstream err(err_file);
  std::ostringstream text;
  text << err.rdbuf();
  result.err = text.str();
  std::filesystem::remove(err_file);
  return result;
}

inline std::string quote(const std::string& s) { return "'" + s + "'"; }

}  // namespace decant::plugin::test
