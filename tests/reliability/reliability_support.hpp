#pragma once
// Helpers for the reliability tests (header only; not a test executable):
//   - run_granrt(): fork/exec the granrt binary with stdout/stderr on pipes (so a
//     file-size limit in the child does not touch them), optional RLIMIT_FSIZE
//     (disk full), optional uid drop (unreadable files when the tests run as root; the
//     binary is then run through a descriptor opened as root, so `nobody` needs no access
//     to the directories above the build tree),
//     a watchdog (a hang is reported, not waited for) and an address-space cap
//     (a runaway allocation fails inside the child instead of taking the machine);
//   - start_granrt()/wait_granrt(): the same, asynchronously, to send signals;
//   - tree snapshots (to prove that nothing outside a run directory changed);
//   - check_run_files(): every file under its final name is complete.
#include <fcntl.h>
#include <grp.h>
#include <poll.h>
#include <pwd.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../common/test_support.hpp"
#include "granrt/case.hpp"
#include "granrt/errors.hpp"
#include "granrt/h5_file.hpp"
#include "granrt/timeseries.hpp"

namespace reliability {

namespace fs = std::filesystem;

inline rlim_t default_address_space() {
  const char* e = std::getenv("GRANRT_TEST_AS_LIMIT_GB");
  const double gb = e && *e ? std::atof(e) : 12.0;
  return gb > 0 ? static_cast<rlim_t>(gb * 1073741824.0) : RLIM_INFINITY;
}

struct RunSpec {
  std::string cwd;
  std::vector<std::string> args;
  std::optional<rlim_t> fsize_limit;      ///< RLIMIT_FSIZE in bytes (SIGXFSZ ignored): "disk full"
  bool drop_privileges = false;           ///< run as `nobody` when started as root
  double timeout_s = 180;                 ///< watchdog: SIGKILL after this long (reported as a hang)
  /// RLIMIT_AS of the child (0 = none): a runaway allocation fails there instead of taking the
  /// machine. $GRANRT_TEST_AS_LIMIT_GB overrides (0 under ASan, whose shadow memory needs it uncapped).
  rlim_t address_space = default_address_space();
  std::vector<std::string> env;           ///< extra NAME=VALUE
};

struct Result {
  int status = -1;  ///< exit status (-1 if killed by a signal)
  int signal = 0;   ///< terminating signal, if any
  bool timed_out = false;
  std::string out, err;
  std::vector<std::string> err_lines() const {
    std::vector<std::string> lines;
    std::istringstream is(err);
    std::string l;
    while (std::getline(is, l))
      if (!l.empty()) lines.push_back(l);
    return lines;
  }
  std::string first_err_line() const {
    const auto l = err_lines();
    return l.empty() ? "" : l.front();
  }
};

/// A started granrt process with its output pipes.
struct Child {
  pid_t pid = -1;
  int out_fd = -1, err_fd = -1;
  std::chrono::steady_clock::time_point started;
  double timeout_s = 180;
  Result r;
};

inline uid_t nobody_uid() {
  const passwd* pw = ::getpwnam("nobody");
  return pw ? pw->pw_uid : 65534;
}

/// A descriptor of the granrt binary that `nobody` can execute, opened while still root.
/// A clone under a mode-0700 directory (`mktemp -d`) is out of `nobody`'s reach by path, but
/// exec through a descriptor checks only the file itself. If the binary is not executable by
/// others (a build under umask 077), an in-memory copy (mode 0777) is executed instead.
/// Returns -1 (and the child then reports exec failure, exit 127) if neither works.
inline int exec_fd_for_nobody(const char* path) {
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return -1;
  struct stat st {};
  if (::fstat(fd, &st) == 0 && (st.st_mode & S_IXOTH)) return fd;
#ifdef MFD_EXEC
  const unsigned flags = MFD_CLOEXEC | MFD_EXEC;
#else
  const unsigned flags = MFD_CLOEXEC;
#endif
  const int mem = ::memfd_create("granrt", flags);
  if (mem < 0) {
    ::close(fd);
    return -1;
  }
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n == 0) break;
    if (n < 0 || ::write(mem, buf, static_cast<size_t>(n)) != n) {
      ::close(mem);
      ::close(fd);
      return -1;
    }
  }
  ::close(fd);
  return mem;
}

inline Child start_granrt(const RunSpec& spec) {
  int out[2], err[2];
  if (::pipe2(out, O_CLOEXEC) != 0 || ::pipe2(err, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
  std::vector<std::string> argv_s = {GRANRT_BINARY};
  argv_s.insert(argv_s.end(), spec.args.begin(), spec.args.end());
  std::vector<std::string> env_s;
  for (char** e = environ; *e; ++e) env_s.push_back(*e);
  for (const char* e : {"GRANRT_PLOT_SCRIPT=/nonexistent/plot_run.py", "OMP_WAIT_POLICY=PASSIVE", "OMP_NUM_THREADS=1",
                        "OMPI_ALLOW_RUN_AS_ROOT=1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1",
                        "OMPI_MCA_rmaps_base_oversubscribe=1"})
    env_s.push_back(e);
  env_s.insert(env_s.end(), spec.env.begin(), spec.env.end());
  std::vector<char*> argv, envp;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  for (auto& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);
  const uid_t nobody = nobody_uid();
  const bool drop = spec.drop_privileges && ::geteuid() == 0;
  const int exec_fd = drop ? exec_fd_for_nobody(GRANRT_BINARY) : -1;

  Child c;
  c.started = std::chrono::steady_clock::now();
  c.timeout_s = spec.timeout_s;
  c.pid = ::fork();
  if (c.pid < 0) {
    if (exec_fd >= 0) ::close(exec_fd);
    throw std::runtime_error("fork failed");
  }
  if (c.pid == 0) {
    // child: only async-signal-safe calls from here on
    ::setpgid(0, 0);
    int devnull = ::open("/dev/null", O_RDONLY);
    ::dup2(devnull, 0);
    ::dup2(out[1], 1);
    ::dup2(err[1], 2);
    if (::chdir(spec.cwd.c_str()) != 0) ::_exit(126);
    if (spec.address_space != RLIM_INFINITY) {
      struct rlimit as {spec.address_space, spec.address_space};
      ::setrlimit(RLIMIT_AS, &as);
    }
    if (spec.fsize_limit) {
      ::signal(SIGXFSZ, SIG_IGN);  // write() then fails with EFBIG, as on a full disk
      struct rlimit fs_lim {*spec.fsize_limit, *spec.fsize_limit};
      ::setrlimit(RLIMIT_FSIZE, &fs_lim);
    }
    if (drop) {
      // The working directory was entered above as root; from here on `nobody` needs only
      // search permission on it, not on the directories above it.
      if (::setgroups(0, nullptr) != 0 || ::setgid(65534) != 0 || ::setuid(nobody) != 0) ::_exit(125);
      if (exec_fd >= 0) ::fexecve(exec_fd, argv.data(), envp.data());
      static const char msg[] = "reliability test: cannot execute granrt as nobody\n";
      [[maybe_unused]] const ssize_t w = ::write(2, msg, sizeof msg - 1);
      ::_exit(127);
    }
    ::execve(argv[0], argv.data(), envp.data());
    ::_exit(127);
  }
  if (exec_fd >= 0) ::close(exec_fd);
  ::close(out[1]);
  ::close(err[1]);
  c.out_fd = out[0];
  c.err_fd = err[0];
  return c;
}

/// Drain the pipes for up to `max_s` seconds (or until both are closed). Returns true when closed.
inline bool drain(Child& c, double max_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(max_s);
  char buf[4096];
  while (c.out_fd >= 0 || c.err_fd >= 0) {
    const auto left = std::chrono::duration<double>(until - std::chrono::steady_clock::now()).count();
    if (left <= 0) return false;
    pollfd p[2];
    int n = 0;
    if (c.out_fd >= 0) p[n++] = {c.out_fd, POLLIN, 0};
    if (c.err_fd >= 0) p[n++] = {c.err_fd, POLLIN, 0};
    const int rc = ::poll(p, static_cast<nfds_t>(n), static_cast<int>(std::min(left, 0.2) * 1000) + 1);
    if (rc <= 0) continue;
    for (int i = 0; i < n; ++i) {
      if (!(p[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t k = ::read(p[i].fd, buf, sizeof buf);
      std::string& dst = p[i].fd == c.out_fd ? c.r.out : c.r.err;
      if (k > 0) {
        dst.append(buf, static_cast<size_t>(k));
      } else {
        int& fd = p[i].fd == c.out_fd ? c.out_fd : c.err_fd;
        ::close(fd);
        fd = -1;
      }
    }
  }
  return true;
}

inline double elapsed_s(const Child& c) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - c.started).count();
}

/// Wait for the child to end (watchdog: SIGKILL to its process group after timeout_s).
inline Result wait_granrt(Child& c) {
  if (!drain(c, c.timeout_s - elapsed_s(c))) {
    c.r.timed_out = true;
    ::kill(-c.pid, SIGKILL);
    drain(c, 10);
  }
  int st = 0;
  ::waitpid(c.pid, &st, 0);
  // Anything left in the process group (e.g. an MPI helper) goes too.
  ::kill(-c.pid, SIGKILL);
  if (WIFEXITED(st)) c.r.status = WEXITSTATUS(st);
  if (WIFSIGNALED(st)) c.r.signal = WTERMSIG(st);
  return c.r;
}

inline Result run_granrt(const RunSpec& spec) {
  Child c = start_granrt(spec);
  return wait_granrt(c);
}

inline bool contains(const std::string& hay, const std::string& needle) { return hay.find(needle) != std::string::npos; }

/// Text that must never appear on stderr: crashes, aborts, sanitizer reports.
inline std::vector<std::string> crash_markers() {
  return {"terminate called", "Aborted", "Segmentation", "core dumped", "internal error", "AddressSanitizer",
          "runtime error:", "LeakSanitizer", "PETSC ERROR", "MPI_ABORT", "free(): ", "double free", "stack smashing"};
}

// ---- file-tree snapshots ----------------------------------------------------------

struct Entry {
  bool dir = false;
  uintmax_t size = 0;
  long long mtime_ns = 0;
  bool operator==(const Entry& o) const { return dir == o.dir && size == o.size && mtime_ns == o.mtime_ns; }
};

/// Every entry under `root` (relative path -> kind, size, mtime); `skip` prefixes are left out.
inline std::map<std::string, Entry> snapshot_tree(const std::string& root, const std::vector<std::string>& skip = {}) {
  std::map<std::string, Entry> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(root, fs::directory_options::skip_permission_denied, ec);
       it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) break;
    const std::string rel = it->path().lexically_relative(root).string();
    bool skipped = false;
    for (const auto& s : skip) skipped |= rel == s || rel.rfind(s + "/", 0) == 0;
    if (skipped) {
      if (it->is_directory(ec)) it.disable_recursion_pending();
      continue;
    }
    struct stat st {};
    if (::lstat(it->path().c_str(), &st) != 0) continue;
    Entry e;
    e.dir = S_ISDIR(st.st_mode);
    e.size = e.dir ? 0 : static_cast<uintmax_t>(st.st_size);
    e.mtime_ns = e.dir ? 0 : static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
    out[rel] = e;
  }
  return out;
}

/// Human-readable differences between two snapshots ("" if none).
inline std::string tree_diff(const std::map<std::string, Entry>& before, const std::map<std::string, Entry>& after) {
  std::string d;
  for (const auto& [k, v] : before) {
    auto it = after.find(k);
    if (it == after.end()) d += "  removed " + k + "\n";
    else if (!(it->second == v)) d += "  changed " + k + "\n";
  }
  for (const auto& [k, v] : after)
    if (!before.count(k)) d += "  created " + k + "\n";
  return d;
}

// ---- run-directory integrity -------------------------------------------------------

/// Check every file under its final name in `dir` (recursively) is complete:
///   *.h5 pass h5_full_read_check; timeseries.csv parses (header, finite rows, ends in a
///   newline); summary.json parses as JSON; case.resolved.toml parses as a case; data.xdmf
///   is a complete XML document. Temporaries (".NAME.tmp-PID-N") are reported separately by
///   `temps` (a SIGKILL can leave one; it never carries a final name).
/// Returns a list of problems ("" if none). `files_checked` counts the files opened.
inline std::string check_run_files(const std::string& dir, size_t* files_checked = nullptr,
                                   std::vector<std::string>* temps = nullptr) {
  std::string problems;
  size_t n = 0;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return "";
  for (const auto& e : fs::recursive_directory_iterator(dir, ec)) {
    std::error_code fec;
    if (!e.is_regular_file(fec)) continue;
    const std::string p = e.path().string();
    const std::string name = e.path().filename().string();
    const std::string rel = e.path().lexically_relative(dir).string();
    if (name.find(".tmp-") != std::string::npos) {
      if (temps) temps->push_back(rel);
      continue;
    }
    try {
      if (e.path().extension() == ".h5") {
        granrt::h5_full_read_check(p);
        ++n;
      } else if (name == "timeseries.csv") {
        const std::string t = testsupport::slurp(p);
        if (t.empty() || t.back() != '\n') throw std::runtime_error("does not end with a newline (truncated)");
        const auto ts = granrt::TimeSeries::from_csv(t);
        if (!ts.has("t")) throw std::runtime_error("no column t");
        ++n;
      } else if (name == "summary.json" || e.path().extension() == ".json") {
        (void)testsupport::MiniJson::parse(testsupport::slurp(p));
        ++n;
      } else if (name == "case.resolved.toml") {
        (void)granrt::parse_case_text(testsupport::slurp(p), p);
        ++n;
      } else if (e.path().extension() == ".xdmf") {
        const std::string t = testsupport::slurp(p);
        if (!contains(t, "</Xdmf>")) throw std::runtime_error("no closing </Xdmf> (truncated)");
        ++n;
      }
    } catch (const std::exception& ex) {
      problems += "  " + rel + ": " + ex.what() + "\n";
    }
  }
  if (files_checked) *files_checked += n;
  return problems;
}

}  // namespace reliability
