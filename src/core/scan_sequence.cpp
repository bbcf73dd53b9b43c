#include "semantic_places/core/scan_sequence.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "semantic_places/core/atomic_file.h"
#include "semantic_places/core/number_format.h"

namespace semantic_places
{
namespace
{
using nlohmann::json;

/// Shortest round-trip decimal (number_format.h), with this format's spelling of non-finite values.
std::string formatDouble(double v)
{
  if (!std::isfinite(v))
  {
    return "null";
  }
  return formatShortestDouble(v);
}

/// Shortest decimal that reads back as the same float (1.09f is "1.09", not 1.0900000333786011), repr() layout.
std::string formatFloat(float v)
{
  if (std::isnan(v))
  {
    return "null";
  }
  if (std::isinf(v))
  {
    return v > 0 ? "\"inf\"" : "\"-inf\"";
  }
  const double dv = static_cast<double>(v);
  char buf[64];
  int precision = 1;
  for (; precision < 9; ++precision)
  {
    std::snprintf(buf, sizeof(buf), "%.*e", precision - 1, dv);
    if (std::strtof(buf, nullptr) == v)
    {
      break;
    }
  }
  std::snprintf(buf, sizeof(buf), "%.*e", precision - 1, dv);
  const int exponent = std::atoi(std::strchr(buf, 'e') + 1);
  std::string s = buf;
  if (exponent >= -4 && exponent < 16)
  {
    char fixed_buf[64];
    std::snprintf(fixed_buf, sizeof(fixed_buf), "%.*f", std::max(0, precision - 1 - exponent), dv);
    if (std::strtof(fixed_buf, nullptr) == v)
    {
      s = fixed_buf;
    }
  }
  if (s.find_first_of(".eE") == std::string::npos)
  {
    s += ".0";
  }
  return s;
}

bool isIdentChar(char c)
{
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
}

/**
 * Quotes the non-standard tokens NaN, Infinity and -Infinity (Python's json.dumps output) that appear outside
 * strings, so that a strict JSON parser accepts the line. Returns false when there was nothing to rewrite.
 */
bool quoteNonStandardNumbers(const std::string& line, std::string* out)
{
  static const char* const TOKENS[] = {"-Infinity", "Infinity", "NaN"};
  out->clear();
  out->reserve(line.size() + 16);
  bool in_string = false;
  bool changed = false;
  for (std::size_t i = 0; i < line.size(); ++i)
  {
    const char c = line[i];
    if (in_string)
    {
      out->push_back(c);
      if (c == '\\' && i + 1 < line.size())
      {
        out->push_back(line[++i]);
      }
      else if (c == '"')
      {
        in_string = false;
      }
      continue;
    }
    if (c == '"')
    {
      in_string = true;
      out->push_back(c);
      continue;
    }
    bool replaced = false;
    if (i == 0 || !isIdentChar(line[i - 1]))
    {
      for (const char* token : TOKENS)
      {
        const std::size_t n = std::char_traits<char>::length(token);
        if (line.compare(i, n, token) == 0 && (i + n >= line.size() || !isIdentChar(line[i + n])))
        {
          *out += '"';
          *out += token;
          *out += '"';
          i += n - 1;
          replaced = true;
          changed = true;
          break;
        }
      }
    }
    if (!replaced)
    {
      out->push_back(c);
    }
  }
  return changed;
}

const char* typeName(const json& j)
{
  switch (j.type())
  {
    case json::value_t::null:
      return "null";
    case json::value_t::boolean:
      return "a boolean";
    case json::value_t::string:
      return "a string";
    case json::value_t::array:
      return "an array";
    case json::value_t::object:
      return "an object";
    default:
      return "a number";
  }
}

bool readNumber(const json& obj, const char* key, double* value, std::string* error)
{
  const auto it = obj.find(key);
  if (it == obj.end())
  {
    *error = std::string("missing key '") + key + "'";
    return false;
  }
  if (!it->is_number())
  {
    *error = std::string("key '") + key + "' must be a number (it is " + typeName(*it) + ")";
    return false;
  }
  *value = it->get<double>();
  if (!std::isfinite(*value))
  {
    *error = std::string("key '") + key + "' must be finite";
    return false;
  }
  return true;
}

bool readPose(const json& obj, const char* key, std::optional<PoseArray>* pose, std::string* error)
{
  pose->reset();
  const auto it = obj.find(key);
  if (it == obj.end() || it->is_null())
  {
    return true;
  }
  if (!it->is_array() || it->size() != 3)
  {
    *error = std::string("key '") + key + "' must be null or [x, y, theta]";
    return false;
  }
  PoseArray p{};
  for (std::size_t i = 0; i < 3; ++i)
  {
    const json& v = (*it)[i];
    if (!v.is_number() || !std::isfinite(v.get<double>()))
    {
      *error = std::string("key '") + key + "' must hold three finite numbers";
      return false;
    }
    p[i] = v.get<double>();
  }
  *pose = p;
  return true;
}

/// The documented rule for range values that are not plain numbers.
bool rangeFromString(std::string s, float* value)
{
  for (char& c : s)
  {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  if (s == "nan")
  {
    *value = std::numeric_limits<float>::quiet_NaN();
    return true;
  }
  if (s == "inf" || s == "+inf" || s == "infinity" || s == "+infinity")
  {
    *value = std::numeric_limits<float>::infinity();
    return true;
  }
  if (s == "-inf" || s == "-infinity")
  {
    *value = -std::numeric_limits<float>::infinity();
    return true;
  }
  return false;
}

bool entryFromJson(const json& obj, ScanEntry* entry, std::string* error)
{
  if (!obj.is_object())
  {
    *error = std::string("expected a JSON object (got ") + typeName(obj) + ")";
    return false;
  }
  ScanEntry e;
  if (!readNumber(obj, "t", &e.t, error) || !readNumber(obj, "angle_min", &e.scan.angle_min, error) ||
      !readNumber(obj, "angle_increment", &e.scan.angle_increment, error) ||
      !readNumber(obj, "range_min", &e.scan.range_min, error) ||
      !readNumber(obj, "range_max", &e.scan.range_max, error))
  {
    return false;
  }
  const auto ranges = obj.find("ranges");
  if (ranges == obj.end())
  {
    *error = "missing key 'ranges'";
    return false;
  }
  if (!ranges->is_array())
  {
    *error = std::string("key 'ranges' must be an array (it is ") + typeName(*ranges) + ")";
    return false;
  }
  e.scan.ranges.resize(ranges->size());
  for (std::size_t i = 0; i < ranges->size(); ++i)
  {
    const json& v = (*ranges)[i];
    float r = 0.0f;
    if (v.is_number())
    {
      r = static_cast<float>(v.get<double>());
    }
    else if (v.is_null())
    {
      r = std::numeric_limits<float>::quiet_NaN();
    }
    else if (!(v.is_string() && rangeFromString(v.get<std::string>(), &r)))
    {
      *error = "ranges[" + std::to_string(i) + "] is " + typeName(v) +
               (v.is_string() ? " '" + v.get<std::string>() + "'" : std::string()) +
               " (expected a number, null, \"nan\", \"inf\" or \"-inf\")";
      return false;
    }
    e.scan.ranges[i] = r;
  }
  const auto label = obj.find("label");
  if (label == obj.end())
  {
    *error = "missing key 'label'";
    return false;
  }
  if (!label->is_string() || label->get<std::string>().empty())
  {
    *error = "key 'label' must be a non-empty string";
    return false;
  }
  e.label = label->get<std::string>();
  if (!readPose(obj, "pose", &e.pose, error) || !readPose(obj, "odom", &e.odom, error))
  {
    return false;
  }
  *entry = std::move(e);
  return true;
}

/**
 * std::getline with a bound: reads up to '\n' (not stored) or the end of the stream into *line. Returns false at the
 * end of the stream when nothing was read; sets *too_long and stops (the rest of the line unread) when the line holds
 * more than max_bytes characters.
 */
bool readBoundedLine(std::istream& in, std::string* line, std::size_t max_bytes, bool* too_long)
{
  line->clear();
  *too_long = false;
  std::streambuf* buf = in.rdbuf();
  if (buf == nullptr || !in.good())
  {
    return false;
  }
  bool got_any = false;
  for (;;)
  {
    const int c = buf->sbumpc();
    if (c == std::char_traits<char>::eof())
    {
      in.setstate(std::ios::eofbit);
      return got_any;
    }
    got_any = true;
    if (c == '\n')
    {
      return true;
    }
    if (line->size() >= max_bytes)
    {
      *too_long = true;
      return true;
    }
    line->push_back(static_cast<char>(c));
  }
}

bool isBlank(const std::string& line)
{
  for (const char c : line)
  {
    if (!std::isspace(static_cast<unsigned char>(c)))
    {
      return false;
    }
  }
  return true;
}

std::string formatPose(const std::optional<PoseArray>& pose)
{
  if (!pose)
  {
    return "null";
  }
  return "[" + formatDouble((*pose)[0]) + ", " + formatDouble((*pose)[1]) + ", " + formatDouble((*pose)[2]) + "]";
}
}  // namespace

std::map<std::string, std::size_t> ScanSequence::labelCounts() const
{
  std::map<std::string, std::size_t> counts;
  for (const ScanEntry& e : entries)
  {
    ++counts[e.label];
  }
  return counts;
}

bool parseScanEntry(const std::string& line, ScanEntry* entry, std::string* error)
{
  std::string local_error;
  std::string* err = error != nullptr ? error : &local_error;
  json obj;
  try
  {
    obj = json::parse(line);
  }
  catch (const json::exception& first)  // parse_error, and out_of_range for a number like 1e999 (number overflow)
  {
    std::string rewritten;
    bool ok = false;
    if (quoteNonStandardNumbers(line, &rewritten))
    {
      try
      {
        obj = json::parse(rewritten);
        ok = true;
      }
      catch (const json::exception&)
      {
        ok = false;
      }
    }
    if (!ok)
    {
      *err = std::string("malformed JSON (") + first.what() + ")";
      return false;
    }
  }
  return entryFromJson(obj, entry, err);
}

bool readScanSequence(std::istream& in, const std::string& name, ScanSequence* sequence, std::string* error)
{
  std::string local_error;
  std::string* err = error != nullptr ? error : &local_error;
  ScanSequence seq;
  std::string line;
  std::size_t line_number = 0;
  bool too_long = false;
  while (readBoundedLine(in, &line, MAX_SCAN_LINE_BYTES, &too_long))
  {
    ++line_number;
    if (too_long)
    {
      *err = name + ":" + std::to_string(line_number) + ": line longer than " +
             std::to_string(MAX_SCAN_LINE_BYTES >> 20) + " MiB (corrupt file, or not a *.scans.jsonl file)";
      return false;
    }
    if (!line.empty() && line.back() == '\r')
    {
      line.pop_back();
    }
    if (isBlank(line))
    {
      continue;
    }
    ScanEntry entry;
    std::string problem;
    if (!parseScanEntry(line, &entry, &problem))
    {
      *err = name + ":" + std::to_string(line_number) + ": " + problem;
      return false;
    }
    seq.entries.push_back(std::move(entry));
  }
  if (in.bad())
  {
    *err = name + ": read error after line " + std::to_string(line_number);
    return false;
  }
  *sequence = std::move(seq);
  return true;
}

bool readScanSequence(const std::string& path, ScanSequence* sequence, std::string* error)
{
  std::ifstream in(path);
  if (!in)
  {
    if (error != nullptr)
    {
      *error = path + ": cannot open scan sequence (missing or unreadable)";
    }
    return false;
  }
  return readScanSequence(in, path, sequence, error);
}

std::string formatScanEntry(const ScanEntry& entry)
{
  std::string s;
  s.reserve(64 + entry.scan.ranges.size() * 7);
  s += "{\"t\": " + formatDouble(entry.t);
  s += ", \"angle_min\": " + formatDouble(entry.scan.angle_min);
  s += ", \"angle_increment\": " + formatDouble(entry.scan.angle_increment);
  s += ", \"range_min\": " + formatDouble(entry.scan.range_min);
  s += ", \"range_max\": " + formatDouble(entry.scan.range_max);
  s += ", \"ranges\": [";
  for (std::size_t i = 0; i < entry.scan.ranges.size(); ++i)
  {
    if (i > 0)
    {
      s += ", ";
    }
    s += formatFloat(entry.scan.ranges[i]);
  }
  s += "], \"label\": " + json(entry.label).dump(-1, ' ', false, json::error_handler_t::replace);
  s += ", \"pose\": " + formatPose(entry.pose);
  s += ", \"odom\": " + formatPose(entry.odom);
  s += "}";
  return s;
}

bool writeScanSequence(const std::string& path, const ScanSequence& sequence, std::string* error)
{
  std::string text;
  for (const ScanEntry& e : sequence.entries)
  {
    text += formatScanEntry(e);
    text += '\n';
  }
  return writeFileAtomic(path, text, error);
}

}  // namespace semantic_places
