// Run directory: creation policy (refuse non-empty without --force), atomic files, log.
#include "granrt/run_directory.hpp"

#include <filesystem>

#include "granrt/atomic_file.hpp"
#include "granrt/case.hpp"
#include "granrt/errors.hpp"

namespace fs = std::filesystem;

namespace granrt {

RunDirectory::RunDirectory(const std::string& path, bool force, bool writes) : path_(path), writes_(writes) {
  if (!writes_) return;
  std::error_code ec;
  if (fs::exists(path, ec)) {
    if (!fs::is_directory(path, ec))
      throw InputError("--out '" + path + "' exists and is not a directory");
    if (!fs::is_empty(path, ec) && !force)
      throw InputError("--out '" + path + "' is a non-empty run directory; refusing to overwrite it (use --force)");
  } else {
    fs::create_directories(path, ec);
    if (ec) throw InputError("--out '" + path + "': cannot create directory: " + ec.message());
  }
  // Probe writability now: a non-writable output directory is bad input, found before any work.
  const std::string probe = temp_path_for(file("probe"));
  {
    std::ofstream p(probe);
    if (!p) throw InputError("--out '" + path + "': directory is not writable");
  }
  fs::remove(probe, ec);
  fs::create_directories(figures_dir(), ec);
  log_.open(file("log.txt"), force ? std::ios::app : std::ios::trunc);
  if (!log_) throw InputError("--out '" + path + "': cannot open log.txt for writing");
}

std::string RunDirectory::file(const std::string& name) const { return (fs::path(path_) / name).string(); }

void RunDirectory::write_text(const std::string& name, const std::string& content) const {
  if (!writes_) return;
  write_file_atomic(file(name), content);
}

void RunDirectory::write_case(const Case& c) const { write_text("case.resolved.toml", c.to_toml()); }

void RunDirectory::log(const std::string& line) {
  if (!writes_) return;
  log_ << line << '\n';
  log_.flush();
}

std::string RunDirectory::default_path(const Case& c, const std::string& solver) {
  return (fs::path("runs") / (c.name + "-" + solver)).string();
}

}  // namespace granrt
