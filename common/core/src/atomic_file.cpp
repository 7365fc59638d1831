#include "dobcsim/record/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace dobcsim::record {
namespace fs = std::filesystem;

namespace {
fs::path with_suffix(const fs::path& p, const char* suffix) {
  fs::path out = p;
  out += suffix;
  return out;
}

// fsync of the folder makes a rename durable. Folders that refuse fsync (EINVAL on some file systems) are not
// an error: the rename itself has been done.
void sync_folder(const fs::path& file) {
  const fs::path dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw FileWriteError(dir, "open the folder of", errno);
  if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) {
    const int e = errno;
    ::close(fd);
    throw FileWriteError(dir, "fsync the folder of", e);
  }
  ::close(fd);
}

void rename_checked(const fs::path& from, const fs::path& to) {
  if (::rename(from.c_str(), to.c_str()) != 0) throw FileWriteError(to, "rename " + from.string() + " to", errno);
}
}  // namespace

FileWriteError::FileWriteError(const fs::path& path, const std::string& operation, int error)
    : std::runtime_error("cannot " + operation + " " + path.string() + ": " + std::strerror(error)), path_(path), error_(error) {}

CheckedFile::CheckedFile(fs::path path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw FileWriteError(path_, "create", errno);
}

CheckedFile::~CheckedFile() {
  if (fd_ >= 0) ::close(fd_);
}

void CheckedFile::append(std::string_view bytes) {
  if (fd_ < 0) throw FileWriteError(path_, "write (already closed)", EBADF);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = n < 0 ? errno : ENOSPC;  // a write of 0 bytes for a non-empty buffer: the device is full
      struct stat st{};
      if (::fstat(fd_, &st) == 0 && S_ISREG(st.st_mode)) {  // cut the torn append back off: whole appends only
        if (::ftruncate(fd_, static_cast<off_t>(size_)) == 0) ::lseek(fd_, static_cast<off_t>(size_), SEEK_SET);
      }
      throw FileWriteError(path_, "write", e);
    }
    done += static_cast<std::size_t>(n);
  }
  size_ += bytes.size();
}

void CheckedFile::sync() {
  if (fd_ < 0) throw FileWriteError(path_, "fsync (already closed)", EBADF);
  // EINVAL: the file does not support fsync (a pipe, /dev/null); there is nothing more to make durable.
  if (::fsync(fd_) != 0 && errno != EINVAL) throw FileWriteError(path_, "fsync", errno);
}

void CheckedFile::close() {
  if (fd_ < 0) return;
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0 && errno != EINTR) throw FileWriteError(path_, "close", errno);
}

void write_file_atomic(const fs::path& path, std::string_view bytes) {
  write_file_atomic_streamed(path, [bytes](const std::function<void(std::string_view)>& append) { append(bytes); });
}

void write_file_atomic_streamed(const fs::path& path, const std::function<void(const std::function<void(std::string_view)>&)>& write) {
  const fs::path tmp = with_suffix(path, ".tmp");
  try {
    CheckedFile f(tmp);
    write([&f](std::string_view piece) { f.append(piece); });
    f.sync();
    f.close();
    rename_checked(tmp, path);
  } catch (...) {  // a failed write, or the producer's own error: no <path>.tmp is left
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
  sync_folder(path);
}

namespace {
fs::path fresh_partial(const fs::path& final_path) {
  std::error_code ec;
  fs::remove(final_path, ec);  // a recording.csv of an earlier run must not pass for this run's
  if (ec) throw FileWriteError(final_path, "remove the earlier", ec.value());
  return with_suffix(final_path, ".partial");
}
}  // namespace

PartialFile::PartialFile(const fs::path& path) : final_(path), file_(fresh_partial(path)) {}

void PartialFile::append(std::string_view bytes) {
  if (failure_errno_ != 0) throw FileWriteError(file_.path(), failure_, failure_errno_);
  try {
    file_.append(bytes);
  } catch (const FileWriteError& e) {
    failure_ = "write";
    failure_errno_ = e.error();
    throw;
  }
}

void PartialFile::commit() {
  if (committed_) return;
  if (failure_errno_ != 0) throw FileWriteError(file_.path(), failure_, failure_errno_);
  file_.sync();
  file_.close();
  rename_checked(file_.path(), final_);
  committed_ = true;
  sync_folder(final_);
}

}  // namespace dobcsim::record
