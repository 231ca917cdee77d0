#pragma once
// Every file check and every file write of soty, in one place (docs/errors.md):
//  - inputs: RequireInputFile says in one line why a path cannot be read (no such file, a
//    folder, permission denied), before any reader looks at its bytes;
//  - outputs: CheckOutputFile refuses, before any long work, to write over one of the
//    command's own inputs (compared by device and inode after links, so ./x, x and a link to
//    x are the same file), to replace an existing file without --overwrite, to write where a
//    folder is, or into a folder that is missing or not writable;
//  - writes: WriteFileAtomically fills a temporary file in the same folder and renames it over
//    the destination, so a reader sees the old file or the new one, never half of one; on
//    failure the temporary file is removed and the destination is untouched.
// Messages carry the OS reason in the user's words ("No space left on device").
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>

namespace soty::io {

/// Throws DataError(path, "", reason) unless `path` (links followed) is an existing regular
/// file this process may read. `what` names the expected input for the message ("game log",
/// "model", "key file"). With `allow_pipe`, a named pipe (FIFO) is accepted too: inputs read
/// as a stream (a --keys script driven by another program); HDF5 files never are.
void RequireInputFile(const std::string& path, std::string_view what, bool allow_pipe = false);

/// True if both paths name the same existing file (same st_dev and st_ino after links).
bool SameFile(const std::string& a, const std::string& b);

/// The rule every command applies to each output before it starts work. `flag` is how the
/// user named the output (an option as `out`, or a flag an app passes), for the message. Throws UsageError
/// ("`out` ./g.h5: is the input game log g.h5; ...") when `path`
///  - is the same file as one of `inputs` (whatever `overwrite` says);
///  - is a folder;
///  - exists and `overwrite` is false;
///  - lies in a folder that does not exist (unless `create_folder`) or cannot be written.
void CheckOutputFile(const std::string& path, std::string_view flag,
                     std::span<const std::string> inputs, bool overwrite,
                     bool create_folder = false);

/// The same for an output folder (`--render DIR`, `--out-dir DIR`): it may exist (as a
/// folder) or be creatable; it must not be an existing non-folder; it must be writable.
void CheckOutputFolder(const std::string& path, std::string_view flag);

struct AtomicWriteOptions {
  /// Before replacing PATH, keep its previous content as PATH.bak (labels files).
  bool keep_backup = false;
  /// fsync the temporary file before the rename and the folder after it (durable on power
  /// loss); off for bulk outputs such as PNG frames.
  bool sync = true;
  /// About how many bytes the file will take (0: unknown). When the folder's file system has
  /// less free space, the write is refused before it starts ("No space left on device"):
  /// HDF5 1.10.8 can crash at exit after a write that ran out of space (docs/errors.md).
  std::uint64_t expected_bytes = 0;
  /// Create the destination's folder (and its parents) if missing.
  bool create_folder = false;
};

/// Writes `path` atomically: `write(tmp)` fills a new temporary file in the same folder
/// (".NAME.tmp-XXXXXX.EXT", the extension kept so writers that choose a format by it still
/// work), which then replaces `path` by rename(2); `path`'s folder must exist unless
/// options.create_folder. If
/// `write` throws, or the sync or rename fails, the temporary file is removed, `path` is left
/// as it was and the error propagates (a DataError naming `path` and the OS reason).
void WriteFileAtomically(const std::string& path,
                         const std::function<void(const std::string& tmp)>& write,
                         const AtomicWriteOptions& options = {});

/// WriteFileAtomically of a whole text (CSV, C header).
void WriteTextFileAtomically(const std::string& path, std::string_view text,
                             const AtomicWriteOptions& options = {});

/// The OS reason for an errno value, in one line ("Read-only file system").
std::string OsReason(int errno_value);

}  // namespace soty::io
