/**
 * @file fuzz_common.h
 * @brief Small helpers shared by the libFuzzer harnesses in fuzz/ (not part of the package's libraries).
 */
#ifndef SEMANTIC_PLACES_FUZZ_FUZZ_COMMON_H
#define SEMANTIC_PLACES_FUZZ_FUZZ_COMMON_H

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

namespace semantic_places
{
namespace fuzz
{
/// Aborts with a message: libFuzzer records the input as a crash (a broken invariant, not a sanitizer report).
[[noreturn]] inline void invariantFailed(const std::string& what)
{
  std::fprintf(stderr, "fuzz invariant failed: %s\n", what.c_str());
  std::abort();
}

/// A private folder for the harness's temporary files, removed when the process exits normally.
class TempDir
{
public:
  TempDir()
  {
    const char* base = std::getenv("TMPDIR");
    std::string templ = std::string(base != nullptr && *base != '\0' ? base : "/tmp") + "/sp_fuzz.XXXXXX";
    if (mkdtemp(templ.data()) == nullptr)
    {
      invariantFailed("mkdtemp failed for " + templ);
    }
    path_ = templ;
  }
  ~TempDir()
  {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::string& path() const
  {
    return path_;
  }

  /// Writes bytes to <dir>/<name> (replacing it) and returns the full path.
  std::string write(const std::string& name, const uint8_t* data, std::size_t size) const
  {
    const std::string p = path_ + "/" + name;
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out)
    {
      invariantFailed("cannot write " + p);
    }
    return p;
  }

private:
  std::string path_;
};

/// Reads raw bytes from the front of the input (any bit pattern, so NaN, Inf and negative zero are reachable).
class ByteReader
{
public:
  ByteReader(const uint8_t* data, std::size_t size) : data_(data), size_(size)
  {
  }
  template <typename T>
  T take()
  {
    T v{};
    const std::size_t n = size_ < sizeof(T) ? size_ : sizeof(T);
    std::memcpy(&v, data_, n);
    data_ += n;
    size_ -= n;
    return v;
  }
  std::size_t remaining() const
  {
    return size_;
  }
  const uint8_t* data() const
  {
    return data_;
  }

private:
  const uint8_t* data_;
  std::size_t size_;
};

}  // namespace fuzz
}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_FUZZ_FUZZ_COMMON_H
