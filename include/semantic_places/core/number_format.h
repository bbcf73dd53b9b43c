/**
 * @file number_format.h
 * @brief The one decimal format of floating-point numbers in the files the package writes (YAML, JSON Lines).
 */
#ifndef SEMANTIC_PLACES_CORE_NUMBER_FORMAT_H
#define SEMANTIC_PLACES_CORE_NUMBER_FORMAT_H

#include <string>

namespace semantic_places
{
/**
 * Shortest decimal that reads back as the same double, laid out as Python's repr() does (fixed notation for
 * 1e-4 <= |v| < 1e16, so 80 is "80.0", not "8e+01"); integral values get ".0" so they stay floats. v must be finite
 * (each file format spells NaN and infinity its own way).
 */
std::string formatShortestDouble(double v);

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_NUMBER_FORMAT_H
