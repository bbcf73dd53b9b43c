/**
 * @file scan_sequence.h
 * @brief Reading and writing labelled laser scan sequences in the `*.scans.jsonl` format.
 *
 * Format (../shared/data/README.md "Scan sequence format"): one JSON object per line, in time order, with keys
 * t, angle_min, angle_increment, range_min, range_max (numbers), ranges (array), label (string, "unlabelled"
 * allowed), pose ([x, y, theta] or null) and odom ([x, y, theta] or null). Unknown extra keys are ignored;
 * pose and odom may also be absent (= null); every other key is required. Blank lines are skipped.
 *
 * Values inside `ranges` (the shared files hold only plain numbers, but other writers do not): a number is
 * converted to float; JSON null is NaN (an invalid beam, REP 117); the strings "nan", "inf", "+inf", "-inf",
 * "infinity", "+infinity", "-infinity" (any case) are NaN / +Inf / -Inf; the bare tokens NaN, Infinity and
 * -Infinity that Python's json.dumps writes are accepted too. Anything else (true, objects, other strings) is an
 * error naming the file, the line and the beam index.
 * When writing, NaN becomes null and +/-Inf the strings "inf" / "-inf", so the output is strict JSON; finite
 * ranges are written as the shortest decimal that reads back as the same float.
 */
#ifndef SEMANTIC_PLACES_CORE_SCAN_SEQUENCE_H
#define SEMANTIC_PLACES_CORE_SCAN_SEQUENCE_H

#include <array>
#include <cstddef>
#include <istream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "semantic_places/core/laser_scan.h"

namespace semantic_places
{
/// Longest line the reader accepts (16 MiB; a 100000-beam scan is about 1 MB): a longer one is an error, so a corrupt
/// or hostile file without newlines cannot make the reader hold gigabytes.
constexpr std::size_t MAX_SCAN_LINE_BYTES = std::size_t{16} << 20;

/// x (m), y (m), theta (rad).
using PoseArray = std::array<double, 3>;

/// One line of a scan sequence.
struct ScanEntry
{
  double t = 0.0;                    ///< seconds
  LaserScan scan;                    ///< as recorded
  std::string label = "unlabelled";  ///< a class name or "unlabelled"
  std::optional<PoseArray> pose;     ///< SLAM-corrected pose in the labelled map's frame, if known
  std::optional<PoseArray> odom;     ///< raw wheel odometry of the robot, if recorded
};

/// A whole sequence, in file order.
struct ScanSequence
{
  std::vector<ScanEntry> entries;

  std::size_t size() const
  {
    return entries.size();
  }
  /// Number of entries per label.
  std::map<std::string, std::size_t> labelCounts() const;
};

/**
 * Reads a `*.scans.jsonl` file.
 * @return false with "<path>:<line>: <problem>" (or "<path>: <problem>" for file errors) in *error; a line longer
 *         than MAX_SCAN_LINE_BYTES is such an error (it is not read to its end).
 */
bool readScanSequence(const std::string& path, ScanSequence* sequence, std::string* error);

/// Same, from a stream; name is used in messages in place of the path.
bool readScanSequence(std::istream& in, const std::string& name, ScanSequence* sequence, std::string* error);

/// Parses one line (no trailing newline needed). *error gets the problem without file/line prefix.
bool parseScanEntry(const std::string& line, ScanEntry* entry, std::string* error);

/// Formats one entry as a single JSON line (without the newline), keys in the README's order.
std::string formatScanEntry(const ScanEntry& entry);

/// Writes the sequence atomically (see atomic_file.h), one line per entry.
bool writeScanSequence(const std::string& path, const ScanSequence& sequence, std::string* error);

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_SCAN_SEQUENCE_H
