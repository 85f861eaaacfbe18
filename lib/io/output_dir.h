#pragma once
// Atomic run outputs: a run writes into a staging directory next to its final
// output directory and renames it into place only when everything is written,
// so a failed or interrupted run never leaves a half-written final folder (at
// worst a stale `FINAL.partial-<pid>` sibling, which nothing reads).

#include <filesystem>
#include <string_view>

namespace shotdyn {

class OutputDirectory {
 public:
  /// Creates the parent directories of `final_path` and an empty staging
  /// directory `FINAL.partial-<pid>` beside it (replacing a stale one of that
  /// name). Throws std::filesystem::filesystem_error when that fails, and
  /// std::runtime_error when `final_path` exists and is not a directory (it is
  /// never replaced by Commit()).
  explicit OutputDirectory(std::filesystem::path final_path);
  /// Removes the staging directory unless Commit() succeeded.
  ~OutputDirectory();

  OutputDirectory(OutputDirectory&& other) noexcept;
  OutputDirectory& operator=(OutputDirectory&&) = delete;
  OutputDirectory(const OutputDirectory&) = delete;
  OutputDirectory& operator=(const OutputDirectory&) = delete;

  /// Where to write the output file `name` (a relative path such as
  /// "history.csv" or "snapshots/t0.csv") before Commit(); creates the
  /// sub-directories it names. Throws std::invalid_argument for an empty or
  /// absolute name or one containing "..", std::logic_error after Commit().
  [[nodiscard]] std::filesystem::path Path(std::string_view name) const;

  /// Moves the staging directory to the final path. A previous output directory
  /// there is first renamed aside (`FINAL.old-<pid>`), then deleted once the new
  /// one is in place; if the rename fails it is put back and the error rethrown.
  void Commit();

  [[nodiscard]] const std::filesystem::path& final_path() const noexcept { return final_path_; }
  [[nodiscard]] const std::filesystem::path& staging_path() const noexcept { return staging_path_; }
  [[nodiscard]] bool committed() const noexcept { return committed_; }

 private:
  std::filesystem::path final_path_;
  std::filesystem::path staging_path_;  ///< empty once moved from
  bool committed_ = false;
};

/// Writes `contents` to `path` atomically: to `PATH.tmp-<pid>` in the same
/// directory, then renamed over `path`, so readers see the old file or the new
/// one, never a partial one. Throws std::runtime_error (or
/// std::filesystem::filesystem_error) on failure, leaving no temporary behind.
void WriteTextFileAtomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace shotdyn
