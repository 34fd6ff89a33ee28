// Checkpoint writing, pruning and restart compatibility (the cadence: run_loop.cpp).
#include "granrt/checkpoint.hpp"

#include <cstdio>
#include <filesystem>

#include "granrt/errors.hpp"
#include "granrt/run_directory.hpp"
#include "granrt/version.hpp"

namespace fs = std::filesystem;

namespace granrt {

Checkpointer::Checkpointer(RunDirectory& dir, const Case& c, std::string solver)
    : dir_(dir), case_(c), solver_(std::move(solver)) {
  std::error_code ec;
  if (dir_.writes()) fs::create_directories(dir_.checkpoints_dir(), ec);
}

std::string Checkpointer::write(double t, long long step, const std::function<void(H5File&)>& fill, MPI_Comm comm) {
  char name[64];
  std::snprintf(name, sizeof name, "ckpt_%012lld.h5", step);
  const std::string path = (fs::path(dir_.checkpoints_dir()) / name).string();
  int ranks = 1;
  if (comm != MPI_COMM_NULL) MPI_Comm_size(comm, &ranks);
  if (ranks > 1 || dir_.writes()) {
    H5File f = ranks > 1 ? H5File(path, comm) : H5File(path);
    f.write_attribute("/", "solver", solver_);
    f.write_attribute("/", "granrt_version", std::string(kVersionString));
    f.write_attribute("/", "resolved_toml", case_.to_toml());
    f.write_attribute("/", "case_hash", case_.hash({"run.", "title", "description"}));
    f.write_attribute("/", "time", t);
    f.write_attribute("/", "step", static_cast<double>(step));
    fill(f);
    f.close();
  }
  last_ = path;
  if (written_.empty() || written_.back() != path) written_.push_back(path);
  const size_t keep = static_cast<size_t>(case_.integer("run.keep_checkpoints"));
  while (written_.size() > keep) {
    std::error_code ec;
    if (dir_.writes()) fs::remove(written_.front(), ec);
    written_.erase(written_.begin());
  }
  return path;
}

const std::vector<std::string>& keys_unread_by(const std::string& solver) {
  static const std::vector<std::string> dem = {"continuum.", "stability.", "map."};
  static const std::vector<std::string> none;
  return solver == "dem" ? dem : none;
}

bool restart_may_change(const std::string& key, const std::string& solver) {
  static const char* allowed[] = {"run.", "dem.snapshot_interval", "title", "description", "dem.threads"};
  for (const char* a : allowed)
    if (key.rfind(a, 0) == 0) return true;
  for (const auto& p : keys_unread_by(solver))
    if (key.rfind(p, 0) == 0) return true;
  return false;
}

Case checkpoint_case(const std::string& path) {
  H5File f(path, H5File::Mode::Read);
  return parse_case_text(f.read_string_attribute("/", "resolved_toml"), path);
}

H5File open_checkpoint(const std::string& path, const Case& current, const std::string& solver) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError("--restart '" + path + "': checkpoint does not exist");
  if (fs::is_directory(path, ec)) throw InputError("--restart '" + path + "' is a directory, not a checkpoint file");
  H5File f(path, H5File::Mode::Read);
  std::string s;
  try {
    s = f.read_string_attribute("/", "solver");
  } catch (const InputError&) {
    throw InputError("--restart '" + path + "' is not a granrt checkpoint");
  }
  if (s != solver) throw InputError("--restart '" + path + "' is a " + s + " checkpoint, not a " + solver + " one");
  const Case old = parse_case_text(f.read_string_attribute("/", "resolved_toml"), path);
  std::string bad;
  for (const auto& k : old.differing_keys(current))
    if (!restart_may_change(k, solver)) bad += (bad.empty() ? "" : ", ") + k;
  if (!bad.empty())
    throw InputError("--restart '" + path + "': the case differs from the checkpoint's in " + bad +
                     " (a restart may only change run.* settings)");
  return f;
}

}  // namespace granrt
