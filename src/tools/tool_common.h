/**
 * @file tool_common.h
 * @brief Command-line handling shared by the tools (`rosrun semantic_places <tool> --help`).
 *
 * Exit codes of every tool: 0 success, 2 bad arguments or bad input (the message names the file and the problem),
 * 1 any other failure. Tools never leave partial output: files are written through writeFileAtomic().
 */
#ifndef SEMANTIC_PLACES_TOOLS_TOOL_COMMON_H
#define SEMANTIC_PLACES_TOOLS_TOOL_COMMON_H

#include <map>
#include <string>
#include <vector>

namespace semantic_places
{
namespace tools
{
constexpr int EXIT_OK = 0;
constexpr int EXIT_FAILURE_OTHER = 1;
constexpr int EXIT_BAD_INPUT = 2;

/// A small GNU-style parser: `--name value`, `--name=value`, repeated or multi-valued options, flags.
class ArgParser
{
public:
  ArgParser(std::string program, std::string summary);

  /// An option taking values. multi: all following non-option words are values too (`--maps a.yaml b.yaml`).
  void option(const std::string& name, const std::string& value_name, const std::string& help,
              const std::string& default_value = "", bool multi = false, bool required = false);
  void flag(const std::string& name, const std::string& help);

  /// Parses argv. Returns false when the tool should exit now with *exit_code (after --help: 0; on error: 2, and the
  /// error and the usage are printed to stderr).
  bool parse(int argc, char** argv, int* exit_code);

  bool has(const std::string& name) const;
  std::string get(const std::string& name) const;
  std::vector<std::string> getAll(const std::string& name) const;
  /// Typed access; on a malformed number prints an error and returns false.
  bool getDouble(const std::string& name, double* value) const;
  bool getInt(const std::string& name, long long* value) const;

  void printUsage(std::ostream& os) const;

private:
  struct Spec
  {
    std::string value_name, help, default_value;
    bool is_flag = false, multi = false, required = false;
  };
  std::string program_, summary_;
  std::vector<std::string> order_;
  std::map<std::string, Spec> specs_;
  std::map<std::string, std::vector<std::string>> values_;
};

/**
 * The path of a file in the package's config/ folder: the source tree's in a devel space, the installed share folder
 * otherwise (both fixed at build time). Empty when neither exists.
 */
std::string packageConfigFile(const std::string& name);

/// Splits "a,b,c" into its non-empty, trimmed parts.
std::vector<std::string> splitList(const std::string& text, char sep = ',');

}  // namespace tools
}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_TOOLS_TOOL_COMMON_H
