#include "core/file_access.h"

#include <algorithm>

#include "core/message_text.h"
#include "illum/error.h"

namespace illum {

namespace fs = std::filesystem;

namespace {

bool has_nul(const fs::path& path) {
  return path.native().find('\0') != std::string::npos;
}

// Whether `path` (resolved) is `folder` (resolved) or below it, by whole
// components: /srv/up is not inside /srv/u.
bool is_within(const fs::path& path, const fs::path& folder) {
  auto p = path.begin(), f = folder.begin();
  for (; f != folder.end(); ++f, ++p) {
    if (f->empty()) continue;  // a trailing separator
    if (p == path.end() || *p != *f) return false;
  }
  return true;
}

}  // namespace

FileAccess::FileAccess(const std::optional<fs::path>& folder) {
  if (!folder) return;
  std::error_code ec;
  if (has_nul(*folder) || !fs::is_directory(*folder, ec))
    throw InputError(folder->string(), "", "the folder given to --confine is not a folder");
  folder_ = fs::canonical(*folder, ec);
  if (ec) throw InputError(folder->string(), "", "cannot resolve the folder given to --confine");
}

fs::path FileAccess::check(const fs::path& path, const std::string& name) const {
  if (has_nul(path))
    throw InputError(name, "", "the path " + quoted_value(path.native()) + " holds a NUL byte");
  if (!folder_) return path;
  // weakly_canonical: symlinks and ".." resolved as far as the path exists,
  // so a missing file is still placed (and refused) by its folder.
  std::error_code ec;
  fs::path resolved = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (ec || !is_within(resolved, *folder_))
    throw InputError(
        name, "",
        quoted_value(path.native()) + " is outside " + quoted_value(folder_->native()) +
            " (--confine)" +
            (ec || resolved == path ? "" : ": it resolves to " + quoted_value(resolved.native())));
  return resolved;
}

std::string FileAccess::read(const fs::path& path, const std::string& name,
                             std::uintmax_t max_bytes, Pipes pipes) const {
  return read_regular_file(check(path, name), name, max_bytes, pipes);
}

}  // namespace illum
