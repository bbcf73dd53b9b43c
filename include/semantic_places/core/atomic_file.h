/**
 * @file atomic_file.h
 * @brief Writing files so that no reader ever sees a half-written one.
 *
 * The bytes go to a temporary file in the same folder (so rename() stays on one file system), which is
 * flushed with fsync(); it is then renamed over the target and the folder is fsync'ed too. A crash leaves
 * either the old file or the new one, plus at worst a stray "<name>.tmp.XXXXXX" file, never a truncated target.
 * The new file gets mode 0644 (mkstemp()'s 0600 is widened explicitly; the process umask is not consulted,
 * because reading it would change global state).
 */
#ifndef SEMANTIC_PLACES_CORE_ATOMIC_FILE_H
#define SEMANTIC_PLACES_CORE_ATOMIC_FILE_H

#include <cstddef>
#include <string>

namespace semantic_places
{
/**
 * Atomically replaces (or creates) the file at path with size bytes from data.
 * @return false with "<path>: <reason>" in *error (when error is not null) if any step fails; the target is then
 *         untouched and the temporary file is removed.
 */
bool writeFileAtomic(const std::string& path, const void* data, std::size_t size, std::string* error);

/// Convenience overload for text or an encoded buffer held in a string.
bool writeFileAtomic(const std::string& path, const std::string& contents, std::string* error);

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_ATOMIC_FILE_H
