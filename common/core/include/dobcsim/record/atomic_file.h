#pragma once
// Checked output files: every write, fsync, close and rename of a run's outputs is checked, and a file that
// could not be written whole never carries its final name.
//
//   write_file_atomic(path, bytes)  writes <path>.tmp in the same folder, fsyncs it, closes it, renames it to
//                                   <path> (atomic on POSIX) and fsyncs the folder; on any error <path>.tmp is
//                                   removed, an existing <path> is left as it was, and FileWriteError is thrown.
//   PartialFile(path)               a file written while a run goes on: it lives as <path>.partial, appends are
//                                   whole (a failed append is cut back off), and commit() renames it to <path>.
//
// Errors name the file, the operation and strerror(errno), e.g.
// "cannot write out/recording.csv.partial: No space left on device".
#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace dobcsim::record {

/// An output file could not be written: `path`, and `error` = errno of the failing call.
class FileWriteError : public std::runtime_error {
 public:
  FileWriteError(const std::filesystem::path& path, const std::string& operation, int error);
  const std::filesystem::path& path() const { return path_; }
  int error() const { return error_; }

 private:
  std::filesystem::path path_;
  int error_;
};

/// A file opened for writing (created or truncated) whose every operation is checked.
class CheckedFile {
 public:
  explicit CheckedFile(std::filesystem::path path);
  ~CheckedFile();  ///< closes if still open (unchecked: call close() to know)
  CheckedFile(const CheckedFile&) = delete;
  CheckedFile& operator=(const CheckedFile&) = delete;

  /// Writes all of `bytes` or throws; after a failed append a regular file is truncated back to its size before
  /// it, so the file holds whole appends only (e.g. whole CSV rows).
  void append(std::string_view bytes);
  /// fsync: the bytes are on the device (ENOSPC, EIO of delayed writes show here on some file systems).
  void sync();
  /// Checked close (NFS and others report write errors at close).
  void close();
  const std::filesystem::path& path() const { return path_; }
  std::uint64_t size() const { return size_; }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;  ///< bytes of whole appends
};

/// Writes `bytes` to `path` atomically (see the top of this header). Throws FileWriteError.
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes);
/// The same for bytes made a piece at a time: `write(append)` calls append(piece) for each piece, in order (a file
/// that is never whole in memory, e.g. a long run's network.csv).
void write_file_atomic_streamed(const std::filesystem::path& path,
                                const std::function<void(const std::function<void(std::string_view)>&)>& write);

/// An output written incrementally as <path>.partial and renamed to <path> by commit(). A stale <path> from an
/// earlier run is removed at construction, so <path> exists only once this run's file is whole.
class PartialFile {
 public:
  explicit PartialFile(const std::filesystem::path& path);
  /// See CheckedFile::append. After a failure every further append throws the same error again.
  void append(std::string_view bytes);
  /// fsync, close, rename to the final name, fsync the folder. Throws FileWriteError.
  void commit();
  bool committed() const { return committed_; }
  /// The name the bytes are under now: <path>.partial, or <path> once committed.
  const std::filesystem::path& current_path() const { return committed_ ? final_ : file_.path(); }
  const std::filesystem::path& final_path() const { return final_; }
  std::uint64_t size() const { return file_.size(); }

 private:
  std::filesystem::path final_;
  CheckedFile file_;
  bool committed_ = false;
  std::string failure_;  ///< the first error, repeated by later appends
  int failure_errno_ = 0;
};

}  // namespace dobcsim::record
