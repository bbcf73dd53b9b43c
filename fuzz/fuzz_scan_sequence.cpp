// libFuzzer harness: the `*.scans.jsonl` reader (scan_sequence.h) on arbitrary text. Checked: no crash, hang or
// sanitizer report; every error names the source; every sequence that reads can be written and reads back to the
// same values (NaN beams stay NaN).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>

#include "fuzz_common.h"
#include "semantic_places/core/scan_sequence.h"

using semantic_places::ScanEntry;
using semantic_places::ScanSequence;
using semantic_places::fuzz::invariantFailed;

namespace
{
bool sameDouble(double a, double b)
{
  return (std::isnan(a) && std::isnan(b)) || a == b;
}

bool sameEntry(const ScanEntry& a, const ScanEntry& b)
{
  if (!sameDouble(a.t, b.t) || !sameDouble(a.scan.angle_min, b.scan.angle_min) ||
      !sameDouble(a.scan.angle_increment, b.scan.angle_increment) || !sameDouble(a.scan.range_min, b.scan.range_min) ||
      !sameDouble(a.scan.range_max, b.scan.range_max) || a.label != b.label || a.pose != b.pose || a.odom != b.odom ||
      a.scan.ranges.size() != b.scan.ranges.size())
  {
    return false;
  }
  for (std::size_t i = 0; i < a.scan.ranges.size(); ++i)
  {
    if (!sameDouble(a.scan.ranges[i], b.scan.ranges[i]))
    {
      return false;
    }
  }
  return true;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size)
{
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  ScanSequence seq;
  std::string error;
  if (!semantic_places::readScanSequence(in, "fuzz.scans.jsonl", &seq, &error))
  {
    if (error.rfind("fuzz.scans.jsonl:", 0) != 0)
    {
      invariantFailed("the error does not name the source: " + error);
    }
    return 0;
  }
  for (const ScanEntry& e : seq.entries)
  {
    const std::string line = semantic_places::formatScanEntry(e);
    if (line.find('\n') != std::string::npos)
    {
      invariantFailed("a formatted entry spans several lines");
    }
    ScanEntry back;
    if (!semantic_places::parseScanEntry(line, &back, &error))
    {
      invariantFailed("a formatted entry does not parse: " + error + "\n" + line);
    }
    if (!sameEntry(e, back))
    {
      invariantFailed("an entry does not survive format/parse: " + line);
    }
  }
  return 0;
}
