/**
 * @file tool_test_support.h
 * @brief Running the package's command-line tools from GoogleTest: exit code and output of one run, temp folders.
 *
 * Header-only, for the tool tests in test/unit (test_tools.cpp, test_*_tools.cpp). The test target must define
 * TOOLS_DIR, the folder holding the tool binaries (the devel space's lib/semantic_places).
 */
#ifndef SEMANTIC_PLACES_TEST_TOOL_TEST_SUPPORT_H
#define SEMANTIC_PLACES_TEST_TOOL_TEST_SUPPORT_H

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

#ifndef TOOLS_DIR
#error "tool_test_support.h needs TOOLS_DIR (the folder of the tool binaries) defined by the test target"
#endif

namespace semantic_places
{
namespace test
{
/// The outcome of one tool run.
struct ToolResult
{
  int code = -1;       ///< exit code, -1 if the command could not be started or did not exit normally
  std::string output;  ///< stdout and stderr, interleaved as the tool wrote them
};

/**
 * @brief Runs a shell command line and captures its exit code and its stdout and stderr.
 * @param command the command line, given to /bin/sh (`2>&1` is appended)
 */
inline ToolResult runCommand(const std::string& command)
{
  ToolResult result;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr)
  {
    return result;
  }
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
  {
    result.output.append(buffer.data(), n);
  }
  const int status = pclose(pipe);
  result.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

/**
 * @brief Runs one of the package's tools, TOOLS_DIR/<tool> <args>.
 * @param tool the binary's name, e.g. "train"
 * @param args the arguments, one string as typed on a shell (empty: none)
 */
inline ToolResult runTool(const std::string& tool, const std::string& args = "")
{
  return runCommand(std::string(TOOLS_DIR) + "/" + tool + " " + args);
}

/// True if @p path names an existing file or folder.
inline bool fileExists(const std::string& path)
{
  return access(path.c_str(), F_OK) == 0;
}

/**
 * @brief Creates a fresh, uniquely named folder under testing::TempDir() (several engineers run the suite on one
 * machine at once).
 * @param prefix the start of the folder's name, e.g. "test_fusion_tools."
 * @return the folder's path, or an empty string if it could not be created
 */
inline std::string makeTempDir(const std::string& prefix)
{
  std::string pattern = ::testing::TempDir() + prefix + "XXXXXX";
  if (mkdtemp(pattern.data()) == nullptr)
  {
    return {};
  }
  return pattern;
}

/**
 * @brief Removes a folder and everything in it (e.g. one made by makeTempDir()).
 * @return false if @p dir is empty or could not be removed
 */
inline bool removeTree(const std::string& dir)
{
  if (dir.empty())
  {
    return false;
  }
  std::error_code error;
  std::filesystem::remove_all(dir, error);
  return !error;
}

}  // namespace test
}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_TEST_TOOL_TEST_SUPPORT_H
