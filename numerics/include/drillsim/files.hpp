// Shared by the writer post-processors: result names as safe relative paths, and writing a file so that a
// reader never sees half of it (write a temporary sibling, then rename it over the target).
// Header-only (no plugin of its own: this folder has no CMakeLists).
#pragma once

#include <unistd.h>

#include <drillsim/status.hpp>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <system_error>

namespace drillsim::post {

/// A result name used as a relative path ("density/slip"): not empty, not absolute, no empty, "." or
/// ".." component, so no writer can be made to write outside its results folder.
inline Status check_relative_name(const std::string& writer, const std::string& what, const std::string& name) {
  const auto bad = [&](const std::string& rule) {
    return Status::invalid(writer + ": " + what + " name '" + name + "' " + rule);
  };
  if (name.empty()) return bad("must not be empty");
  if (name.front() == '/') return bad("must be a relative path (it starts with '/')");
  std::size_t start = 0;
  while (start <= name.size()) {
    std::size_t end = name.find('/', start);
    if (end == std::string::npos) end = name.size();
    const std::string part = name.substr(start, end - start);
    if (part.empty() || part == "." || part == "..") return bad("must not contain an empty, '.' or '..' component");
    start = end + 1;
  }
  return Status::ok();
}

/// A temporary sibling of `target` (same folder, so the final rename is atomic on POSIX file systems).
inline std::filesystem::path temporary_sibling(const std::filesystem::path& target) {
  return target.parent_path() / ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()));
}

/// Moves a finished temporary file onto `target`, or removes it and returns an error naming `target`.
inline Status commit_file(const std::string& writer, const std::filesystem::path& temporary,
                          const std::filesystem::path& target) {
  std::error_code error;
  std::filesystem::rename(temporary, target, error);
  if (error) {
    std::filesystem::remove(temporary, error);
    return Status::failure(writer + ": cannot write '" + target.string() + "': " + error.message());
  }
  return Status::ok();
}

/// Creates the folder that will hold `target`, or returns an error naming it.
inline Status make_parent(const std::string& writer, const std::filesystem::path& target) {
  std::error_code error;
  std::filesystem::create_directories(target.parent_path(), error);
  if (error) {
    return Status::failure(writer + ": cannot create folder '" + target.parent_path().string() + "' for '" +
                           target.filename().string() + "': " + error.message());
  }
  return Status::ok();
}

/// Writes `target` through `body` into a temporary sibling and renames it into place. A failed open,
/// write or close leaves no file behind (neither the temporary nor a partial target) and names `target`.
inline Status write_text_file(const std::string& writer, const std::filesystem::path& target,
                              const std::function<void(std::ostream&)>& body) {
  DRILLSIM_TRY(make_parent(writer, target));
  const std::filesystem::path temporary = temporary_sibling(target);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) return Status::failure(writer + ": cannot open '" + target.string() + "' for writing");
    body(out);
    out.close();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      return Status::failure(writer + ": writing '" + target.string() + "' failed (disk full or I/O error)");
    }
  }
  return commit_file(writer, temporary, target);
}

}  // namespace drillsim::post
