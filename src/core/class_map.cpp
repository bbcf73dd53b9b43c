#include "semantic_places/core/class_map.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace semantic_places
{
namespace
{
std::string trim(const std::string& s)
{
  std::size_t b = 0;
  std::size_t e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b])))
  {
    ++b;
  }
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1])))
  {
    --e;
  }
  return s.substr(b, e - b);
}

bool endsWith(const std::string& s, const std::string& suffix)
{
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
}  // namespace

bool isValidClassName(const std::string& name)
{
  if (name.empty())
  {
    return false;
  }
  return std::all_of(name.begin(), name.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-'; });
}

bool ClassMap::add(const std::string& source, const std::string& target, std::string* error)
{
  std::string local_error;
  std::string* err = error != nullptr ? error : &local_error;
  const std::string pair = "'" + source + "=" + target + "'";
  if (!isValidClassName(source) || !isValidClassName(target))
  {
    *err = "class map pair " + pair + ": names must be non-empty and use only letters, digits, '_' and '-'";
    return false;
  }
  if (source == UNLABELLED_CLASS)
  {
    *err = std::string("class map pair ") + pair + ": '" + UNLABELLED_CLASS + "' cannot be renamed";
    return false;
  }
  const auto existing = mapping_.find(source);
  if (existing != mapping_.end())
  {
    if (existing->second == target)
    {
      return true;
    }
    *err = "class map pair " + pair + ": '" + source + "' is already mapped to '" + existing->second + "'";
    return false;
  }
  if (source != target)
  {
    // Not transitive: a target may not be a (non-identity) source, and vice versa.
    const auto as_source = mapping_.find(target);
    if (as_source != mapping_.end() && as_source->second != target)
    {
      *err = "class map pair " + pair + ": '" + target + "' is itself mapped to '" + as_source->second +
             "' (chained mappings are ambiguous; map '" + source + "' to the final name)";
      return false;
    }
    for (const auto& entry : mapping_)
    {
      if (entry.second == source && entry.first != source)
      {
        *err = "class map pair " + pair + ": '" + source + "' is already the target of '" + entry.first +
               "' (chained mappings are ambiguous)";
        return false;
      }
    }
  }
  mapping_[source] = target;
  return true;
}

bool ClassMap::parse(const std::string& spec, ClassMap* out, std::string* error)
{
  std::string local_error;
  std::string* err = error != nullptr ? error : &local_error;
  ClassMap result;
  if (trim(spec).empty())
  {
    *out = result;
    return true;
  }
  std::size_t start = 0;
  std::size_t index = 0;
  while (start <= spec.size())
  {
    std::size_t comma = spec.find(',', start);
    if (comma == std::string::npos)
    {
      comma = spec.size();
    }
    const std::string item = trim(spec.substr(start, comma - start));
    ++index;
    if (item.empty())
    {
      *err = "class map '" + spec + "': empty entry number " + std::to_string(index) +
             " (stray comma?); expected source=target";
      return false;
    }
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos)
    {
      *err = "class map '" + spec + "': entry '" + item + "' has no '='; expected source=target";
      return false;
    }
    if (item.find('=', eq + 1) != std::string::npos)
    {
      *err = "class map '" + spec + "': entry '" + item + "' has more than one '='";
      return false;
    }
    if (!result.add(trim(item.substr(0, eq)), trim(item.substr(eq + 1)), err))
    {
      return false;
    }
    start = comma + 1;
  }
  *out = result;
  return true;
}

bool ClassMap::parseYaml(const std::string& yaml_text, ClassMap* out, std::string* error)
{
  std::string local_error;
  std::string* err = error != nullptr ? error : &local_error;
  YAML::Node doc;
  try
  {
    doc = YAML::Load(yaml_text);
  }
  catch (const YAML::Exception& e)
  {
    *err = "class map YAML: bad YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg;
    return false;
  }
  ClassMap result;
  if (doc.IsNull())
  {
    *out = result;
    return true;
  }
  if (!doc.IsMap())
  {
    *err = "class map YAML: the root must be a mapping {source: target, ...}";
    return false;
  }
  for (const auto& entry : doc)
  {
    if (!entry.first.IsScalar() || !entry.second.IsScalar())
    {
      *err = "class map YAML: every entry must be source: target with plain names";
      return false;
    }
    if (!result.add(entry.first.Scalar(), entry.second.Scalar(), err))
    {
      return false;
    }
  }
  *out = result;
  return true;
}

bool ClassMap::loadYamlFile(const std::string& path, ClassMap* out, std::string* error)
{
  std::ifstream in(path);
  if (!in)
  {
    if (error != nullptr)
    {
      *error = path + ": cannot open class map file";
    }
    return false;
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string problem;
  if (!parseYaml(buffer.str(), out, &problem))
  {
    if (error != nullptr)
    {
      *error = path + ": " + problem;
    }
    return false;
  }
  return true;
}

bool ClassMap::fromArgument(const std::string& argument, ClassMap* out, std::string* error)
{
  const std::string arg = trim(argument);
  std::error_code ec;
  if ((endsWith(arg, ".yaml") || endsWith(arg, ".yml")) && std::filesystem::is_regular_file(arg, ec))
  {
    return loadYamlFile(arg, out, error);
  }
  if (!arg.empty() && arg.front() == '{')
  {
    return parseYaml(arg, out, error);
  }
  return parse(arg, out, error);
}

const std::string& ClassMap::apply(const std::string& name) const
{
  const auto it = mapping_.find(name);
  return it == mapping_.end() ? name : it->second;
}

std::vector<std::string> ClassMap::targetClasses(const std::vector<std::string>& source_classes) const
{
  std::vector<std::string> targets;
  for (const std::string& source : source_classes)
  {
    const std::string& target = apply(source);
    if (target == UNLABELLED_CLASS)
    {
      continue;
    }
    if (std::find(targets.begin(), targets.end(), target) == targets.end())
    {
      targets.push_back(target);
    }
  }
  return targets;
}

std::string ClassMap::toString() const
{
  std::string s;
  for (const auto& entry : mapping_)
  {
    if (!s.empty())
    {
      s += ',';
    }
    s += entry.first + "=" + entry.second;
  }
  return s;
}

}  // namespace semantic_places
