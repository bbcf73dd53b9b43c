#include "tool_common.h"

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace semantic_places
{
namespace tools
{
ArgParser::ArgParser(std::string program, std::string summary)
    : program_(std::move(program)), summary_(std::move(summary))
{
  flag("help", "print this help and exit");
}

void ArgParser::option(const std::string& name, const std::string& value_name, const std::string& help,
                       const std::string& default_value, bool multi, bool required)
{
  Spec s;
  s.value_name = value_name;
  s.help = help;
  s.default_value = default_value;
  s.multi = multi;
  s.required = required;
  specs_[name] = s;
  order_.push_back(name);
}

void ArgParser::flag(const std::string& name, const std::string& help)
{
  Spec s;
  s.help = help;
  s.is_flag = true;
  specs_[name] = s;
  order_.push_back(name);
}

bool ArgParser::parse(int argc, char** argv, int* exit_code)
{
  auto fail = [&](const std::string& msg)
  {
    std::cerr << program_ << ": error: " << msg << "\n\n";
    printUsage(std::cerr);
    *exit_code = EXIT_BAD_INPUT;
    return false;
  };
  for (int i = 1; i < argc; ++i)
  {
    std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0 || arg.size() < 3)
    {
      return fail("unexpected argument '" + arg + "'");
    }
    std::string name = arg.substr(2);
    std::string inline_value;
    bool has_inline = false;
    const auto eq = name.find('=');
    if (eq != std::string::npos)
    {
      inline_value = name.substr(eq + 1);
      name = name.substr(0, eq);
      has_inline = true;
    }
    const auto it = specs_.find(name);
    if (it == specs_.end())
    {
      return fail("unknown option '--" + name + "'");
    }
    const Spec& s = it->second;
    if (s.is_flag)
    {
      if (has_inline)
      {
        return fail("option '--" + name + "' takes no value");
      }
      values_[name].push_back("1");
      continue;
    }
    if (has_inline)
    {
      values_[name].push_back(inline_value);
      continue;
    }
    int taken = 0;
    while (i + 1 < argc && (taken == 0 || s.multi) && std::string(argv[i + 1]).rfind("--", 0) != 0)
    {
      values_[name].push_back(argv[++i]);
      ++taken;
    }
    if (taken == 0)
    {
      return fail("option '--" + name + "' needs a value (" + s.value_name + ")");
    }
  }
  if (has("help"))
  {
    printUsage(std::cout);
    *exit_code = EXIT_OK;
    return false;
  }
  for (const auto& name : order_)
  {
    if (specs_[name].required && !has(name))
    {
      return fail("missing required option '--" + name + "'");
    }
  }
  return true;
}

bool ArgParser::has(const std::string& name) const
{
  const auto it = values_.find(name);
  return it != values_.end() && !it->second.empty();
}

std::string ArgParser::get(const std::string& name) const
{
  const auto it = values_.find(name);
  if (it != values_.end() && !it->second.empty())
  {
    return it->second.back();
  }
  const auto s = specs_.find(name);
  return s == specs_.end() ? std::string() : s->second.default_value;
}

std::vector<std::string> ArgParser::getAll(const std::string& name) const
{
  const auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>() : it->second;
}

bool ArgParser::getDouble(const std::string& name, double* value) const
{
  const std::string text = get(name);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || errno != 0 || *end != '\0')
  {
    std::cerr << program_ << ": error: --" << name << " expects a number, got '" << text << "'\n";
    return false;
  }
  *value = v;
  return true;
}

bool ArgParser::getInt(const std::string& name, long long* value) const
{
  const std::string text = get(name);
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || errno != 0 || *end != '\0')
  {
    std::cerr << program_ << ": error: --" << name << " expects an integer, got '" << text << "'\n";
    return false;
  }
  *value = v;
  return true;
}

void ArgParser::printUsage(std::ostream& os) const
{
  os << "usage: " << program_ << " [options]\n" << summary_ << "\n\noptions:\n";
  for (const auto& name : order_)
  {
    const Spec& s = specs_.at(name);
    std::string left = "  --" + name + (s.is_flag ? "" : " " + s.value_name + (s.multi ? "..." : ""));
    os << std::left << std::setw(34) << left << " " << s.help;
    if (!s.default_value.empty())
    {
      os << " (default: " << s.default_value << ")";
    }
    if (s.required)
    {
      os << " [required]";
    }
    os << "\n";
  }
  os << "\nexit codes: 0 success, 2 bad arguments or bad input, 1 other failure\n";
}

std::string packageConfigFile(const std::string& name)
{
  for (const char* dir : {SEMANTIC_PLACES_SOURCE_CONFIG_DIR, SEMANTIC_PLACES_INSTALL_CONFIG_DIR})
  {
    const std::string path = std::string(dir) + "/" + name;
    if (access(path.c_str(), R_OK) == 0)
    {
      return path;
    }
  }
  return std::string();
}

std::vector<std::string> splitList(const std::string& text, char sep)
{
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, sep))
  {
    const auto b = item.find_first_not_of(" \t");
    const auto e = item.find_last_not_of(" \t");
    if (b != std::string::npos)
    {
      out.push_back(item.substr(b, e - b + 1));
    }
  }
  return out;
}

}  // namespace tools
}  // namespace semantic_places
