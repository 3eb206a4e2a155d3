// The output policy of phm (include/phm/io/output.hpp, docs/error_handling.md).
#include <phm/core/error.hpp>
#include <phm/io/output.hpp>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <functional>
#include <mutex>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <utility>
#include <vector>

namespace phm::io {

namespace fs = std::filesystem;

namespace {

std::string os_reason() { return std::strerror(errno); }

// One lock for the registry of live sets: staging (file creation), commits and the interrupt
// cleanup are mutually exclusive, so a signal never sees a half-registered temporary.
std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}
std::vector<OutputSet::Impl*>& live_sets() {
  static std::vector<OutputSet::Impl*> sets;
  return sets;
}
bool interrupted = false;  // guarded by registry_mutex()
std::atomic<OutputSet*> current_set{nullptr};
std::atomic<unsigned long> temp_counter{0};

// Follow a chain of symlinks to the file that would be written ("write through").
fs::path resolve_links(fs::path p) {
  for (int hops = 0; hops < 40; ++hops) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    std::error_code ec;
    const fs::path link = fs::read_symlink(p, ec);
    if (ec) detail::raise<runtime_error>("cannot read the symlink '", p.string(), "': ", ec.message());
    p = link.is_absolute() ? link : p.parent_path() / link;
  }
  detail::raise<runtime_error>("'", p.string(), "': too many levels of symbolic links");
}

fs::path temp_name(const fs::path& target) {
  fs::path tmp = target;
  tmp += ".phm-tmp-" + std::to_string(::getpid()) + "-" + std::to_string(temp_counter.fetch_add(1));
  return tmp;
}

void write_all(int fd, std::string_view content, const std::string& shown) {
  while (!content.empty()) {
    const ssize_t n = ::write(fd, content.data(), content.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      detail::raise<runtime_error>("cannot write '", shown, "': ", os_reason());
    }
    content.remove_prefix(static_cast<std::size_t>(n));
  }
}

bool same_file(const struct stat& a, const struct stat& b) { return a.st_dev == b.st_dev && a.st_ino == b.st_ino; }

}  // namespace

struct OutputSet::Impl {
  enum class Kind { file, direct, standard_output, folder };
  struct Entry {
    Kind kind;
    fs::path shown;   // as the user named it
    fs::path target;  // symlinks resolved
    fs::path temp;    // staged file or folder (file, folder)
    std::string content;  // direct and standard_output: written at commit
  };
  std::vector<Entry> entries;
  std::vector<struct stat> inputs;
  std::vector<fs::path> input_paths;  // absolute, for inputs inside a replaced folder

  void check_not_input(const fs::path& shown, const fs::path& target) const {
    struct stat st {};
    if (::stat(target.c_str(), &st) != 0) return;
    for (std::size_t i = 0; i < inputs.size(); ++i)
      if (same_file(st, inputs[i]))
        detail::raise<invalid_argument>("output '", shown.string(), "' is also an input of this command ('",
                                        input_paths[i].string(), "'); write to another file");
  }
  void check_new_target(const fs::path& shown, const fs::path& target) const {
    const fs::path key = fs::absolute(target).lexically_normal();
    for (const auto& e : entries)
      if (e.kind != Kind::standard_output && fs::absolute(e.target).lexically_normal() == key)
        detail::raise<invalid_argument>("output '", shown.string(), "' is written twice by this command (",
                                        "two outputs have the same name)");
    check_not_input(shown, target);
  }
  void check_no_input_inside(const fs::path& shown, const fs::path& folder) const {
    std::error_code ec;
    fs::path absolute = fs::weakly_canonical(folder, ec);
    if (ec) absolute = fs::absolute(folder).lexically_normal();
    for (const auto& input : input_paths) {
      const auto rel = input.lexically_relative(absolute);
      if (!rel.empty() && *rel.begin() != "..")
        detail::raise<invalid_argument>("output folder '", shown.string(), "' contains the input '", input.string(),
                                        "'; choose another folder");
    }
  }
  void remove_temporaries() noexcept {
    for (auto& e : entries) {
      std::error_code ignored;
      if (e.kind == Kind::file) fs::remove(e.temp, ignored);
      if (e.kind == Kind::folder)
        for (int attempt = 0; attempt < 5 && fs::exists(e.temp, ignored); ++attempt) fs::remove_all(e.temp, ignored);
    }
    entries.clear();
  }
};

OutputSet::OutputSet() : impl_(std::make_unique<Impl>()) {
  const std::lock_guard lock(registry_mutex());
  live_sets().push_back(impl_.get());
}

OutputSet::~OutputSet() {
  const std::lock_guard lock(registry_mutex());
  impl_->remove_temporaries();
  auto& sets = live_sets();
  sets.erase(std::remove(sets.begin(), sets.end(), impl_.get()), sets.end());
}

void OutputSet::discard() noexcept {
  const std::lock_guard lock(registry_mutex());
  impl_->remove_temporaries();
}

void OutputSet::note_input(const fs::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return;  // the reader reports the failure itself
  const std::lock_guard lock(registry_mutex());
  impl_->inputs.push_back(st);
  std::error_code ec;
  const fs::path absolute = fs::weakly_canonical(path, ec);
  impl_->input_paths.push_back(ec ? path : absolute);
}

bool OutputSet::inside_staged_folder(const fs::path& path) const {
  const std::string p = fs::absolute(path).lexically_normal().string();
  const std::lock_guard lock(registry_mutex());
  for (const auto& e : impl_->entries) {
    if (e.kind != Impl::Kind::folder) continue;
    const std::string dir = fs::absolute(e.temp).lexically_normal().string() + "/";
    if (p.compare(0, dir.size(), dir) == 0) return true;
  }
  return false;
}

void OutputSet::add(const fs::path& shown, std::string_view content) {
  add_streamed(shown, [&](OutputStream& out) { out.write(content); });
}

namespace {

/// Bytes kept for a commit-time write (standard output, devices).
class BufferStream final : public OutputStream {
 public:
  void write(std::string_view bytes) override { buffer.append(bytes); }
  void overwrite(std::size_t offset, std::string_view bytes) override {
    PHM_CHECK(offset + bytes.size() <= buffer.size(), "phm::io::OutputStream::overwrite", "past the end");
    buffer.replace(offset, bytes.size(), bytes);
  }
  [[nodiscard]] std::size_t size() const noexcept override { return buffer.size(); }
  std::string buffer;
};

/// Bytes written through to the staged temporary file, in blocks of 1 MiB.
class FileStream final : public OutputStream {
 public:
  FileStream(int fd, std::string shown) : fd_(fd), shown_(std::move(shown)) {}
  void write(std::string_view bytes) override {
    size_ += bytes.size();
    if (pending_.size() + bytes.size() < block) {
      pending_.append(bytes);
      return;
    }
    flush();
    write_all(fd_, bytes, shown_);
  }
  void overwrite(std::size_t offset, std::string_view bytes) override {
    flush();
    PHM_CHECK(offset + bytes.size() <= size_, "phm::io::OutputStream::overwrite", "past the end");
    if (::pwrite(fd_, bytes.data(), bytes.size(), static_cast<off_t>(offset)) != static_cast<ssize_t>(bytes.size()))
      detail::raise<runtime_error>("cannot write '", shown_, "': ", os_reason());
  }
  [[nodiscard]] std::size_t size() const noexcept override { return size_; }
  void flush() {
    write_all(fd_, pending_, shown_);
    pending_.clear();
  }

 private:
  static constexpr std::size_t block = std::size_t{1} << 20;
  int fd_;
  std::string shown_;
  std::string pending_;
  std::size_t size_ = 0;
};

}  // namespace

void OutputSet::add_streamed(const fs::path& shown, const std::function<void(OutputStream&)>& produce) {
  if (shown.empty()) detail::raise<invalid_argument>("output path is empty");
  if (shown == "-") {
    {
      const std::lock_guard lock(registry_mutex());
      for (const auto& e : impl_->entries)
        if (e.kind == Impl::Kind::standard_output)
          detail::raise<invalid_argument>("only one output can go to standard output ('-')");
    }
    BufferStream buffer;
    produce(buffer);
    const std::lock_guard relock(registry_mutex());
    impl_->entries.push_back({Impl::Kind::standard_output, shown, shown, {}, std::move(buffer.buffer)});
    return;
  }
  const fs::path target = resolve_links(shown);
  struct stat st {};
  const bool exists = ::stat(target.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode))
    detail::raise<invalid_argument>("output '", shown.string(), "' is a folder; give a file name");
  if (!exists) {
    const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
    struct stat pst {};
    if (::stat(parent.c_str(), &pst) != 0)
      detail::raise<runtime_error>("cannot write '", shown.string(), "': folder '", parent.string(), "': ", os_reason());
    if (!S_ISDIR(pst.st_mode))
      detail::raise<runtime_error>("cannot write '", shown.string(), "': '", parent.string(), "' is not a folder");
  }
  if (exists && !S_ISREG(st.st_mode)) {  // device node, FIFO, socket: written as they are, at commit
    {
      const std::lock_guard lock(registry_mutex());
      impl_->check_new_target(shown, target);
    }
    BufferStream buffer;
    produce(buffer);
    const std::lock_guard lock(registry_mutex());
    impl_->check_new_target(shown, target);
    impl_->entries.push_back({Impl::Kind::direct, shown, target, {}, std::move(buffer.buffer)});
    return;
  }
  int fd = -1;
  fs::path temp;
  {
    const std::lock_guard lock(registry_mutex());
    if (interrupted) detail::raise<runtime_error>("interrupted");
    impl_->check_new_target(shown, target);
    temp = temp_name(target);
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) detail::raise<runtime_error>("cannot write '", shown.string(), "': ", os_reason());
    impl_->entries.push_back({Impl::Kind::file, shown, target, temp, {}});
  }
  try {
    if (exists) {
      // Keep the permission bits of the file being replaced (fchmod ignores the umask), and its
      // owner where the process may set it.
      if (::fchmod(fd, st.st_mode & 07777) != 0)
        detail::raise<runtime_error>("cannot set the permissions of '", temp.string(), "': ", os_reason());
      [[maybe_unused]] const int ignored = ::fchown(fd, st.st_uid, st.st_gid);
    }
    FileStream stream(fd, shown.string());
    produce(stream);
    stream.flush();
    if (::close(fd) != 0) {
      fd = -1;
      detail::raise<runtime_error>("cannot write '", shown.string(), "': ", os_reason());
    }
    fd = -1;
  } catch (...) {
    if (fd >= 0) ::close(fd);
    throw;  // the temporary stays registered and is removed with the set
  }
}

fs::path OutputSet::add_folder(const fs::path& shown) {
  if (shown.empty() || shown == "-") detail::raise<invalid_argument>("a folder output needs a folder name, got '", shown.string(), "'");
  const fs::path target = resolve_links(shown);
  std::error_code ec;
  const auto status = fs::status(target, ec);
  if (fs::exists(status)) {
    if (!fs::is_directory(status))
      detail::raise<invalid_argument>("output folder '", shown.string(), "' exists and is not a folder; phm replaces only "
                                      "folders it made (choose another name or remove it)");
    const bool empty = fs::is_empty(target, ec);
    if (!empty && !fs::exists(target / folder_marker, ec))
      detail::raise<invalid_argument>("output folder '", shown.string(), "' exists and was not made by phm (no ",
                                      folder_marker, " inside); choose another name or remove it yourself");
  }
  const fs::path parent = target.parent_path();
  if (!parent.empty()) {
    fs::create_directories(parent, ec);
    if (ec) detail::raise<runtime_error>("cannot create the folder '", parent.string(), "': ", ec.message());
  }
  const std::lock_guard lock(registry_mutex());
  if (interrupted) detail::raise<runtime_error>("interrupted");
  impl_->check_new_target(shown, target);
  impl_->check_no_input_inside(shown, target);
  const fs::path temp = temp_name(target);
  if (::mkdir(temp.c_str(), 0777) != 0)
    detail::raise<runtime_error>("cannot create the folder '", temp.string(), "': ", os_reason());
  impl_->entries.push_back({Impl::Kind::folder, shown, target, temp, {}});
  const fs::path marker = temp / folder_marker;
  const int fd = ::open(marker.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) detail::raise<runtime_error>("cannot write '", marker.string(), "': ", os_reason());
  const std::string_view text = "This folder was written by phm; phm may replace it as a whole.\n";
  const ssize_t n = ::write(fd, text.data(), text.size());
  ::close(fd);
  if (n != static_cast<ssize_t>(text.size()))
    detail::raise<runtime_error>("cannot write '", marker.string(), "': ", os_reason());
  return temp;
}

namespace {

std::function<bool(const fs::path&)>& rename_fault() {
  static std::function<bool(const fs::path&)> hook;
  return hook;
}

// rename(2), or the failure the test hook injects for `to` (errno EIO).
int checked_rename(const fs::path& from, const fs::path& to) {
  if (rename_fault() && rename_fault()(to)) {
    errno = EIO;
    return -1;
  }
  return ::rename(from.c_str(), to.c_str());
}

// Swap `a` and `b` atomically when the file system can (renameat2 RENAME_EXCHANGE); false if it
// cannot (the caller falls back to a link or a two-step rename).
bool exchange(const fs::path& a, const fs::path& b) {
#ifdef RENAME_EXCHANGE
  if (rename_fault() && rename_fault()(b)) {
    errno = EIO;
    return false;
  }
  return ::renameat2(AT_FDCWD, a.c_str(), AT_FDCWD, b.c_str(), RENAME_EXCHANGE) == 0;
#else
  (void)a;
  (void)b;
  return false;
#endif
}

[[noreturn]] void raise_move(const OutputSet::Impl::Entry& e, const std::string& reason) {
  const bool folder = e.kind == OutputSet::Impl::Kind::folder;
  detail::raise<runtime_error>("cannot move the finished ", folder ? "folder" : "file", " into place at '",
                               e.shown.string(), "': ", reason);
}

// The target may have changed since it was staged: a file output whose target became a folder
// (rename(2) would fail, but RENAME_EXCHANGE would swap the folder out and delete it) and a
// folder output whose target became a folder phm did not make are refused, as at staging.
void check_target_at_commit(const OutputSet::Impl::Entry& e) {
  std::error_code ec;
  const auto status = fs::status(e.target, ec);
  if (!fs::exists(status)) return;
  if (e.kind == OutputSet::Impl::Kind::file && fs::is_directory(status))
    detail::raise<invalid_argument>("output '", e.shown.string(), "' is a folder; give a file name");
  if (e.kind != OutputSet::Impl::Kind::folder) return;
  if (!fs::is_directory(status))
    detail::raise<invalid_argument>("output folder '", e.shown.string(), "' exists and is not a folder; phm replaces "
                                    "only folders it made (choose another name or remove it)");
  if (!fs::is_empty(e.target, ec) && !fs::exists(e.target / folder_marker, ec))
    detail::raise<invalid_argument>("output folder '", e.shown.string(), "' exists and was not made by phm (no ",
                                    folder_marker, " inside); choose another name or remove it yourself");
}

// Move one staged file or folder into place. The previous version (if any) is kept at
// `previous` until the whole commit succeeds, so that a later failure can put it back.
// Returns whether a previous version was kept.
bool move_into_place(const OutputSet::Impl::Entry& e, const fs::path& previous) {
  std::error_code ec;
  const bool existed = fs::symlink_status(e.target, ec).type() != fs::file_type::not_found;
  if (!existed) {
    if (checked_rename(e.temp, e.target) != 0) raise_move(e, os_reason());
    return false;
  }
  // Old and new swap names atomically; the old version then sits at the temporary name.
  if (exchange(e.temp, e.target)) {
    if (checked_rename(e.temp, previous) != 0) {  // same folder: cannot fail short of I/O errors
      const std::string reason = os_reason();
      (void)exchange(e.temp, e.target);
      raise_move(e, reason);
    }
    return true;
  }
  if (errno == EIO) raise_move(e, os_reason());
  // No RENAME_EXCHANGE (e.g. an old kernel or file system): keep the old version under
  // `previous` (a hard link for a file, a rename for a folder), then rename the new one in.
  const bool folder = e.kind == OutputSet::Impl::Kind::folder;
  const bool kept = folder ? ::rename(e.target.c_str(), previous.c_str()) == 0
                           : ::link(e.target.c_str(), previous.c_str()) == 0 ||
                                 fs::copy_file(e.target, previous, ec);  // no hard links here: a copy
  if (!kept)
    detail::raise<runtime_error>("cannot keep the previous version of '", e.shown.string(), "': ",
                                 ec ? ec.message() : os_reason());
  if (checked_rename(e.temp, e.target) != 0) {
    const std::string reason = os_reason();
    if (folder) (void)::rename(previous.c_str(), e.target.c_str());
    else (void)::unlink(previous.c_str());
    raise_move(e, reason);
  }
  return true;
}

void write_direct(const OutputSet::Impl::Entry& e) {
  if (e.kind == OutputSet::Impl::Kind::standard_output) {
    write_all(STDOUT_FILENO, e.content, "<standard output>");
    return;
  }
  const int fd = ::open(e.target.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) detail::raise<runtime_error>("cannot write '", e.shown.string(), "': ", os_reason());
  try {
    write_all(fd, e.content, e.shown.string());
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
}

// One output already moved into place by a commit in progress.
struct Placed {
  fs::path target;
  fs::path previous;  // empty: there was nothing at target before
  bool folder = false;
};

// Undo the renames of a failed commit, newest first: every output gets its previous version
// back (or disappears if it did not exist). Best effort: it runs while an error is propagating.
void roll_back(const std::vector<Placed>& placed) noexcept {
  for (auto it = placed.rbegin(); it != placed.rend(); ++it) {
    std::error_code ec;
    if (it->previous.empty()) {
      if (it->folder) fs::remove_all(it->target, ec);
      else fs::remove(it->target, ec);
      continue;
    }
    if (it->folder) {
      // The new folder moves aside first: a folder cannot be renamed over a non-empty one.
      const fs::path aside = temp_name(it->target);
      if (::rename(it->target.c_str(), aside.c_str()) == 0) {
        (void)::rename(it->previous.c_str(), it->target.c_str());
        fs::remove_all(aside, ec);
      }
    } else {
      (void)::rename(it->previous.c_str(), it->target.c_str());
    }
  }
}

}  // namespace

void OutputSet::commit() {
  const std::lock_guard lock(registry_mutex());
  if (interrupted) detail::raise<runtime_error>("interrupted");
  auto& entries = impl_->entries;
  for (const auto& e : entries)
    if (e.kind == Impl::Kind::file || e.kind == Impl::Kind::direct) impl_->check_not_input(e.shown, e.target);
    else if (e.kind == Impl::Kind::folder) impl_->check_no_input_inside(e.shown, e.target);
  for (const auto& e : entries)
    if (e.kind == Impl::Kind::file || e.kind == Impl::Kind::folder) check_target_at_commit(e);
  for (const auto& e : entries)
    if (e.kind == Impl::Kind::direct || e.kind == Impl::Kind::standard_output) write_direct(e);
  // Renames last, all or nothing: a failing rename restores the outputs already moved.
  std::vector<Placed> placed;
  try {
    for (auto& e : entries) {
      if (e.kind != Impl::Kind::file && e.kind != Impl::Kind::folder) continue;
      const fs::path previous = temp_name(e.target);
      const bool folder = e.kind == Impl::Kind::folder;
      const bool kept = move_into_place(e, previous);
      placed.push_back({e.target, kept ? previous : fs::path(), folder});
      e.kind = Impl::Kind::direct;  // moved: nothing left to remove with the set
    }
  } catch (...) {
    roll_back(placed);
    throw;
  }
  for (const auto& p : placed) {
    std::error_code ignored;
    if (!p.previous.empty()) fs::remove_all(p.previous, ignored);
  }
  entries.clear();
}

void set_rename_fault_for_tests(std::function<bool(const std::filesystem::path&)> fail) { rename_fault() = std::move(fail); }

OutputSet::Scope::Scope(OutputSet& set) : previous_(current_set.exchange(&set)) {}
OutputSet::Scope::~Scope() { current_set.store(previous_); }
OutputSet* OutputSet::current() noexcept { return current_set.load(); }

void write_file_streamed(const fs::path& path, const std::function<void(OutputStream&)>& produce) {
  OutputSet* outputs = OutputSet::current();
  if (outputs && !outputs->inside_staged_folder(path)) {
    outputs->add_streamed(path, produce);
    return;
  }
  OutputSet single;
  single.add_streamed(path, produce);
  single.commit();
}

void discard_all_outputs() noexcept {
  const std::lock_guard lock(registry_mutex());
  interrupted = true;
  for (auto* set : live_sets()) set->remove_temporaries();
}

std::string safe_file_name(std::string_view label) {
  std::string out;
  for (const char c : label.substr(0, 100)) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                      c == '_' || c == '+' || c == '-';
    out.push_back(keep ? c : '_');
  }
  if (out.empty()) out = "_";
  if (out.front() == '.') out.front() = '_';
  return out;
}

}  // namespace phm::io
