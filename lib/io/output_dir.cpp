#include "lib/io/output_dir.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

namespace shotdyn {
namespace fs = std::filesystem;
namespace {

/// `path` + suffix + "-<pid>": unique among concurrent runs on one machine.
fs::path Sibling(const fs::path& path, std::string_view suffix) {
  fs::path sibling = path;
  sibling += std::string(suffix) + "-" + std::to_string(::getpid());
  return sibling;
}

/// "out/run/" names the directory "out/run": drop a trailing separator so that
/// siblings are formed next to the directory, not inside it.
fs::path WithoutTrailingSeparator(fs::path path) {
  path = path.lexically_normal();
  if (!path.has_filename() && path.has_parent_path()) path = path.parent_path();
  return path;
}

}  // namespace

OutputDirectory::OutputDirectory(fs::path final_path) : final_path_(WithoutTrailingSeparator(std::move(final_path))) {
  if (final_path_.empty() || final_path_.filename() == "." || final_path_.filename() == "..") {
    throw std::invalid_argument("output directory '" + final_path_.string() + "' does not name a directory");
  }
  if (final_path_.has_parent_path()) fs::create_directories(final_path_.parent_path());
  if (fs::exists(final_path_) && !fs::is_directory(final_path_)) {
    throw std::runtime_error("output path '" + final_path_.string() +
                             "' exists and is not a directory; refusing to replace it");
  }
  const fs::path staging = Sibling(final_path_, ".partial");
  fs::remove_all(staging);  // left by an earlier run that had the same pid and was killed
  fs::create_directory(staging);
  staging_path_ = staging;
}

OutputDirectory::~OutputDirectory() {
  if (!committed_ && !staging_path_.empty()) {
    std::error_code ignored;  // a destructor must not throw; a leftover staging directory is harmless
    fs::remove_all(staging_path_, ignored);
  }
}

OutputDirectory::OutputDirectory(OutputDirectory&& other) noexcept
    : final_path_(std::move(other.final_path_)),
      staging_path_(std::exchange(other.staging_path_, fs::path())),
      committed_(other.committed_) {}

fs::path OutputDirectory::Path(std::string_view name) const {
  if (committed_ || staging_path_.empty()) {
    throw std::logic_error("OutputDirectory::Path('" + std::string(name) + "') after Commit()");
  }
  const fs::path relative(name);
  bool escapes = relative.empty() || relative.has_root_path();
  for (const fs::path& component : relative) escapes = escapes || component == "..";
  if (escapes) {
    throw std::invalid_argument("output file name '" + std::string(name) +
                                "' must be a relative path inside the output directory");
  }
  const fs::path path = staging_path_ / relative;
  if (relative.has_parent_path()) fs::create_directories(path.parent_path());
  return path;
}

void OutputDirectory::Commit() {
  if (committed_ || staging_path_.empty()) throw std::logic_error("OutputDirectory::Commit() called twice");
  if (!fs::exists(final_path_)) {
    fs::rename(staging_path_, final_path_);
    committed_ = true;
    return;
  }
  if (!fs::is_directory(final_path_)) {
    throw std::runtime_error("output path '" + final_path_.string() +
                             "' exists and is not a directory; refusing to replace it");
  }
  // POSIX rename() cannot replace a non-empty directory, so the previous output
  // is moved aside first and deleted only once the new one is in place.
  const fs::path old = Sibling(final_path_, ".old");
  fs::remove_all(old);
  fs::rename(final_path_, old);
  try {
    fs::rename(staging_path_, final_path_);
  } catch (...) {
    std::error_code ignored;  // best effort: the original error is the one to report
    fs::rename(old, final_path_, ignored);
    throw;
  }
  committed_ = true;
  std::error_code ignored;  // the new output is in place; an undeletable old copy is not a failed run
  fs::remove_all(old, ignored);
}

void WriteTextFileAtomically(const fs::path& path, std::string_view contents) {
  const fs::path temporary = Sibling(path, ".tmp");
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw std::runtime_error("cannot create '" + temporary.string() + "': " + std::strerror(errno));
    }
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.close();
    if (!out) {
      const std::string reason = std::strerror(errno);
      std::error_code ignored;
      fs::remove(temporary, ignored);
      throw std::runtime_error("cannot write '" + temporary.string() + "': " + reason);
    }
  }
  std::error_code ec;
  fs::rename(temporary, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw fs::filesystem_error("cannot move the written file into place", temporary, path, ec);
  }
}

}  // namespace shotdyn
