#include "semantic_places/core/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

namespace semantic_places
{
namespace
{
void setError(std::string* error, const std::string& path, const std::string& what)
{
  if (error != nullptr)
  {
    *error = path + ": " + what;
  }
}

std::string errnoText(const std::string& what)
{
  return what + " (" + std::strerror(errno) + ")";
}

std::string parentFolder(const std::string& path)
{
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos)
  {
    return ".";
  }
  if (slash == 0)
  {
    return "/";
  }
  return path.substr(0, slash);
}
}  // namespace

bool writeFileAtomic(const std::string& path, const void* data, std::size_t size, std::string* error)
{
  if (path.empty() || path.back() == '/')
  {
    setError(error, path, "not a file path");
    return false;
  }
  std::string tmp_name = path + ".tmp.XXXXXX";
  std::vector<char> tmp(tmp_name.begin(), tmp_name.end());
  tmp.push_back('\0');
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0)
  {
    setError(error, path, errnoText("cannot create a temporary file in " + parentFolder(path)));
    return false;
  }
  tmp_name.assign(tmp.data());

  bool ok = true;
  std::string reason;
  const char* bytes = static_cast<const char*>(data);
  std::size_t written = 0;
  while (ok && written < size)
  {
    const ssize_t n = ::write(fd, bytes + written, size - written);
    if (n < 0)
    {
      if (errno == EINTR)
      {
        continue;
      }
      ok = false;
      reason = errnoText("write failed");
    }
    else
    {
      written += static_cast<std::size_t>(n);
    }
  }
  if (ok && ::fchmod(fd, 0644) != 0)
  {
    ok = false;
    reason = errnoText("fchmod failed");
  }
  if (ok && ::fsync(fd) != 0)
  {
    ok = false;
    reason = errnoText("fsync failed");
  }
  if (::close(fd) != 0 && ok)
  {
    ok = false;
    reason = errnoText("close failed");
  }
  if (ok && ::rename(tmp_name.c_str(), path.c_str()) != 0)
  {
    ok = false;
    reason = errnoText("rename failed");
  }
  if (!ok)
  {
    ::unlink(tmp_name.c_str());
    setError(error, path, reason);
    return false;
  }
  // Make the rename itself durable. Failure to open the folder (e.g. no read permission) is not an error:
  // the data is already in place.
  const int dir_fd = ::open(parentFolder(path).c_str(), O_RDONLY | O_DIRECTORY);
  if (dir_fd >= 0)
  {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
  return true;
}

bool writeFileAtomic(const std::string& path, const std::string& contents, std::string* error)
{
  return writeFileAtomic(path, contents.data(), contents.size(), error);
}

}  // namespace semantic_places
