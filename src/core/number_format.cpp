#include "semantic_places/core/number_format.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace semantic_places
{
std::string formatShortestDouble(double v)
{
  char buf[64];
  int precision = 1;
  for (; precision < 17; ++precision)
  {
    std::snprintf(buf, sizeof(buf), "%.*e", precision - 1, v);
    if (std::strtod(buf, nullptr) == v)
    {
      break;
    }
  }
  std::snprintf(buf, sizeof(buf), "%.*e", precision - 1, v);
  const int exponent = std::atoi(std::strchr(buf, 'e') + 1);
  std::string s = buf;
  if (exponent >= -4 && exponent < 16)
  {
    char fixed_buf[64];
    std::snprintf(fixed_buf, sizeof(fixed_buf), "%.*f", std::max(0, precision - 1 - exponent), v);
    if (std::strtod(fixed_buf, nullptr) == v)
    {
      s = fixed_buf;
    }
  }
  if (s.find_first_of(".eEn") == std::string::npos)
  {
    s += ".0";
  }
  return s;
}

}  // namespace semantic_places
