// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Output files that never lie: bytes go to a temporary file beside the target, which is renamed
/// onto the target only once everything was written and flushed. An interrupted run (a signal, an
/// exception, a full disk) leaves the previous file, or none, under the final name, never a
/// truncated one; a reader running beside a writer sees the old file or the new one.
///
/// The temporary is `.<name>.tmp-<pid>-<nonce>` in the target's folder (a rename within one file
/// system is atomic on POSIX), so concurrent writers of one target never share a temporary; the
/// last rename wins.

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

#include "descry/core/error.hpp"

namespace descry {

/// A file written under a temporary name and moved onto `target` by `commit()`. Without a
/// successful `commit()` (an exception on the way, say) the destructor removes the temporary and
/// the target is untouched. Not copyable; one writer per object.
class AtomicFile {
 public:
  /// Opens the temporary. \throws IoError naming `target` if its folder cannot be written.
  explicit AtomicFile(std::filesystem::path target, std::ios::openmode mode = std::ios::binary)
      : target_(std::move(target)), temp_(temporary_name(target_, this)) {
    os_.open(temp_, mode | std::ios::out | std::ios::trunc);
    if (!os_)
      throw IoError(target_.string(), "", std::string("cannot open for writing: ") + std::strerror(errno));
  }
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile() {
    if (committed_) return;
    os_.close();
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }

  /// The stream to write to.
  std::ostream& stream() { return os_; }
  const std::filesystem::path& target() const { return target_; }

  /// Flushes and closes the temporary, then renames it onto the target.
  /// \throws IoError naming the target if a write failed (disk full) or the rename failed; the
  ///         target is then unchanged and the temporary removed.
  void commit() {
    os_.flush();
    os_.close();
    if (!os_) throw IoError(target_.string(), "", "write failed (disk full?)");
    std::error_code ec;
    std::filesystem::rename(temp_, target_, ec);
    if (ec) throw IoError(target_.string(), "", "cannot move the written file into place: " + ec.message());
    committed_ = true;
  }

 private:
  static std::filesystem::path temporary_name(const std::filesystem::path& target, const void* self) {
    const auto ticks =
        static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
    const auto nonce = ticks ^ static_cast<std::uint64_t>(reinterpret_cast<std::uintptr_t>(self));
    std::string name(1, '.');  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "." + string
    name.append(target.filename().string()).append(".tmp-").append(std::to_string(::getpid()));
    name.append("-").append(std::to_string(nonce % 1000000007u));
    return target.parent_path() / name;
  }

  std::filesystem::path target_, temp_;
  std::ofstream os_;
  bool committed_ = false;
};

/// Writes `bytes` to `target` through an `AtomicFile`. \throws IoError as `AtomicFile` does.
inline void write_file_atomically(const std::filesystem::path& target, std::string_view bytes,
                                  std::ios::openmode mode = std::ios::binary) {
  AtomicFile f(target, mode);
  f.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  f.commit();
}

}  // namespace descry
