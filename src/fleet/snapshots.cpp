// phm::fleet snapshot folders: natural file order, a from_chars reader for the selected columns,
// per-file features computed by a pool of std::threads (one row per task: thread-count invariant).
#include <phm/features/time_domain.hpp>
#include <phm/fleet/snapshots.hpp>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

namespace phm::fleet {

namespace fs = std::filesystem;

namespace {

constexpr const char* where = "phm::fleet::read_snapshot";

const features::FeatureSet& snapshot_set() {
  static const features::FeatureSet set{.shape_statistics = true};
  return set;
}

/// The whole file in a per-thread buffer that is reused from file to file: fresh buffers would
/// page-fault on every snapshot, which costs more than parsing it (measured on FEMTO).
std::string_view slurp(const fs::path& file) {
  thread_local std::string buffer;
  std::FILE* f = std::fopen(file.c_str(), "rb");
  if (!f) detail::raise<runtime_error>("cannot open '", file.string(), "' for reading");
  std::size_t size = 0;
  for (;;) {
    if (buffer.size() < size + 65536) buffer.resize(std::max<std::size_t>(2 * buffer.size(), size + 65536));
    const std::size_t got = std::fread(buffer.data() + size, 1, buffer.size() - size, f);
    size += got;
    if (got == 0) break;
  }
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) detail::raise<runtime_error>("cannot read '", file.string(), "'");
  return {buffer.data(), size};
}

/// Delimiter of a line: the most frequent of , ; tab; space when none occurs.
char detect_delimiter(std::string_view line) {
  char best = ' ';
  std::size_t best_count = 0;
  for (const char c : {',', ';', '\t'}) {
    const auto n = static_cast<std::size_t>(std::count(line.begin(), line.end(), c));
    if (n > best_count) best = c, best_count = n;
  }
  return best;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

/// Split a line into fields (a space delimiter collapses runs of blanks).
void split(std::string_view line, char delimiter, std::vector<std::string_view>& fields) {
  fields.clear();
  line = trim(line);
  if (delimiter == ' ') {
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      const std::size_t start = i;
      while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
      if (i > start) fields.push_back(line.substr(start, i - start));
    }
    return;
  }
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = line.find(delimiter, start);
    fields.push_back(trim(line.substr(start, end == std::string_view::npos ? end : end - start)));
    if (end == std::string_view::npos) return;
    start = end + 1;
  }
}

bool parse_number(std::string_view field, double& value) {
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  return ec == std::errc{} && ptr == field.data() + field.size();
}

/// 0-based field positions of the requested columns (indices or header names).
std::vector<std::size_t> resolve_columns(const std::vector<std::string>& columns,
                                         const std::vector<std::string_view>& first, bool header,
                                         const fs::path& file) {
  std::vector<std::size_t> positions;
  for (const auto& column : columns) {
    std::size_t index = 0;
    const auto [ptr, ec] = std::from_chars(column.data(), column.data() + column.size(), index);
    if (ec == std::errc{} && ptr == column.data() + column.size()) {
      if (index < 1 || index > first.size())
        detail::raise<invalid_argument>(where, ": '", file.string(), "': column index ", column,
                                        " out of range (the file has ", first.size(), " columns, 1-based)");
      positions.push_back(index - 1);
      continue;
    }
    const auto it = header ? std::find(first.begin(), first.end(), std::string_view(column)) : first.end();
    if (it == first.end())
      detail::raise<invalid_argument>(where, ": '", file.string(), "': no column named '", column, "'",
                                      header ? "" : " (the file has no header; give 1-based column indices)");
    positions.push_back(static_cast<std::size_t>(it - first.begin()));
  }
  return positions;
}

struct Snapshot {
  Matrix samples;
  std::size_t fields = 0;  // field count of the file's rows
};

[[noreturn]] void bad_value(const fs::path& file, std::size_t line_no, std::size_t column, std::string_view text) {
  detail::raise<invalid_argument>(where, ": '", file.string(), "' line ", line_no, " column ", column, ": '", text,
                                  "' is not a finite number");
}

[[noreturn]] void bad_count(const fs::path& file, std::size_t line_no, std::size_t got, std::size_t want) {
  detail::raise<invalid_argument>(where, ": '", file.string(), "' line ", line_no, ": ", got,
                                  " fields, but the first line has ", want);
}

/// Reads the selected columns of one snapshot file in one pass over its text: lines are found
/// with memchr, fields that are not selected are skipped without parsing, selected ones go
/// through std::from_chars straight into the sample matrix.
class SnapshotParser {
 public:
  SnapshotParser(const fs::path& file, const std::vector<std::string>& columns) : file_(file), text_(slurp(file)) {
    std::string_view first;
    if (!next_line(first)) detail::raise<invalid_argument>(where, ": '", file.string(), "' is empty");
    delimiter_ = detect_delimiter(first);
    split(first, delimiter_, fields_);
    double probe = 0.0;
    header_ = std::any_of(fields_.begin(), fields_.end(), [&](auto f) { return !parse_number(f, probe); });
    positions_ = resolve_columns(columns, fields_, header_, file);
    target_.assign(fields_.size(), -1);
    for (std::size_t c = 0; c < positions_.size(); ++c) target_[positions_[c]] = static_cast<int>(c);
    if (!header_) pos_ = 0, line_no_ = 0;  // the first line is data: read it again
  }

  Snapshot read() {
    Snapshot snap;
    snap.fields = fields_.size();
    const auto upper = static_cast<Index>(std::count(text_.begin() + static_cast<std::ptrdiff_t>(pos_), text_.end(), '\n') + 1);
    snap.samples.resize(upper, static_cast<Index>(positions_.size()));
    Index r = 0;
    std::string_view line;
    while (next_line(line)) parse_row(line, snap, r++);
    if (r < 1) detail::raise<invalid_argument>(where, ": '", file_.string(), "' has a header but no data row");
    snap.samples.conservativeResize(r, Eigen::NoChange);
    return snap;
  }

 private:
  bool next_line(std::string_view& line) {
    const std::string_view all = text_;
    while (pos_ < all.size()) {
      const void* hit = std::memchr(all.data() + pos_, '\n', all.size() - pos_);
      const std::size_t end = hit ? static_cast<std::size_t>(static_cast<const char*>(hit) - all.data()) : all.size();
      line = trim(all.substr(pos_, end - pos_));
      pos_ = end + 1;
      ++line_no_;
      if (!line.empty()) return true;
    }
    return false;
  }

  void store(std::string_view field, std::size_t f, Snapshot& snap, Index r) const {
    double v = 0.0;
    if (!parse_number(field, v) || !std::isfinite(v)) bad_value(file_, line_no_, f + 1, field);
    snap.samples(r, target_[f]) = v;
  }

  void parse_row(std::string_view line, Snapshot& snap, Index r) {
    if (delimiter_ == ' ') {
      split(line, delimiter_, fields_);
      if (fields_.size() != snap.fields) bad_count(file_, line_no_, fields_.size(), snap.fields);
      for (const std::size_t p : positions_) store(fields_[p], p, snap, r);
      return;
    }
    std::size_t f = 0;
    const char* p = line.data();
    const char* const end = p + line.size();
    for (;;) {
      const void* hit = std::memchr(p, delimiter_, static_cast<std::size_t>(end - p));
      const char* q = hit ? static_cast<const char*>(hit) : end;
      if (f < target_.size() && target_[f] >= 0) store(trim(std::string_view(p, static_cast<std::size_t>(q - p))), f, snap, r);
      ++f;
      if (q == end) break;
      p = q + 1;
    }
    if (f != snap.fields) bad_count(file_, line_no_, f, snap.fields);
  }

  const fs::path& file_;
  std::string_view text_;  // the thread's read buffer
  std::size_t pos_ = 0, line_no_ = 0;
  char delimiter_ = ',';
  bool header_ = false;
  std::vector<std::string_view> fields_;
  std::vector<std::size_t> positions_;
  std::vector<int> target_;  // field -> output column, -1 when not selected
};

Snapshot parse_snapshot(const fs::path& file, const std::vector<std::string>& columns) {
  return SnapshotParser(file, columns).read();
}

void check_options(const SnapshotOptions& o) {
  constexpr const char* w = "phm::fleet::read_snapshot_folders";
  PHM_CHECK(!o.columns.empty(), w, "no channel column given");
  for (std::size_t i = 0; i < o.columns.size(); ++i)
    PHM_CHECK(std::find(o.columns.begin() + static_cast<std::ptrdiff_t>(i) + 1, o.columns.end(), o.columns[i]) ==
                  o.columns.end(),
              w, "channel '", o.columns[i], "' is given twice");
  PHM_CHECK(!o.pattern.empty(), w, "the file pattern is empty");
  PHM_CHECK(std::isfinite(o.sampling_rate) && o.sampling_rate > 0.0, w, "sampling_rate must be positive, got ",
            o.sampling_rate);
  PHM_CHECK(std::isfinite(o.interval) && o.interval > 0.0, w, "interval must be positive, got ", o.interval);
}

struct Task {
  std::size_t unit;
  Index row;
  fs::path file;
};

}  // namespace

const std::vector<std::string>& snapshot_feature_names() {
  static const std::vector<std::string> names = [] {
    auto n = snapshot_set().names();
    n.emplace_back("peak");
    return n;
  }();
  return names;
}

Vector snapshot_features(const Eigen::Ref<const Vector>& samples) {
  const Vector base = features::window_features(samples, snapshot_set());
  Vector out(base.size() + 1);
  out.head(base.size()) = base;
  out(base.size()) = samples.cwiseAbs().maxCoeff();
  return out;
}

std::string channel_prefix(std::string_view column) {
  const bool digits = !column.empty() && std::all_of(column.begin(), column.end(), [](char c) {
    return c >= '0' && c <= '9';
  });
  std::string prefix = digits ? "c" : "";
  prefix.append(column);
  return prefix;
}

bool glob_match(std::string_view pattern, std::string_view name) noexcept {
  // Iterative matcher with one backtrack point for the last '*' (linear in practice).
  std::size_t p = 0, n = 0, star = std::string_view::npos, mark = 0;
  while (n < name.size()) {
    if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == name[n])) {
      ++p, ++n;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++, mark = n;
    } else if (star != std::string_view::npos) {
      p = star + 1, n = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

bool natural_less(std::string_view a, std::string_view b) noexcept {
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (digit(a[i]) && digit(b[j])) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && digit(a[ie])) ++ie;
      while (je < b.size() && digit(b[je])) ++je;
      std::string_view da = a.substr(i, ie - i), db = b.substr(j, je - j);
      while (da.size() > 1 && da.front() == '0') da.remove_prefix(1);  // value, not leading zeros
      while (db.size() > 1 && db.front() == '0') db.remove_prefix(1);
      if (da.size() != db.size()) return da.size() < db.size();
      if (da != db) return da < db;
      i = ie, j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i, ++j;
    }
  }
  return (a.size() - i) < (b.size() - j);
}

std::vector<fs::path> snapshot_files(const fs::path& folder, std::string_view pattern) {
  constexpr const char* w = "phm::fleet::snapshot_files";
  PHM_CHECK(fs::is_directory(folder), w, "'", folder.string(), "' is not a directory");
  std::vector<fs::path> files;
  bool any = false;
  for (const auto& entry : fs::directory_iterator(folder)) {
    any = true;
    if (entry.is_regular_file() && glob_match(pattern, entry.path().filename().string())) files.push_back(entry.path());
  }
  PHM_CHECK(any, w, "folder '", folder.string(), "' is empty");
  PHM_CHECK(!files.empty(), w, "no file in '", folder.string(), "' matches '", pattern, "'");
  std::sort(files.begin(), files.end(), [](const fs::path& x, const fs::path& y) {
    return natural_less(x.filename().string(), y.filename().string());
  });
  return files;
}

Matrix read_snapshot(const fs::path& file, const std::vector<std::string>& columns) {
  return parse_snapshot(file, columns).samples;
}

prognostics::Fleet read_snapshot_folders(const std::vector<fs::path>& folders, const SnapshotOptions& options) {
  constexpr const char* w = "phm::fleet::read_snapshot_folders";
  check_options(options);
  PHM_CHECK(!folders.empty(), w, "no unit folder given");
  const auto& per_channel = snapshot_feature_names();
  const auto n_feat = static_cast<Index>(per_channel.size());
  prognostics::Fleet fleet;
  for (const auto& column : options.columns)
    for (const auto& f : per_channel) fleet.feature_names.push_back(channel_prefix(column) + "_" + f);

  std::vector<Task> tasks;
  for (std::size_t u = 0; u < folders.size(); ++u) {
    const auto files = snapshot_files(folders[u], options.pattern);
    PHM_CHECK(files.size() >= 2, w, "unit '", folders[u].string(), "' has a single snapshot (",
              files.front().filename().string(), "); a history needs at least two");
    prognostics::UnitHistory unit;
    unit.name = fs::path(folders[u]).lexically_normal().filename().string();
    if (unit.name.empty()) unit.name = fs::path(folders[u]).lexically_normal().parent_path().filename().string();
    const auto n = static_cast<Index>(files.size());
    unit.time = Vector::LinSpaced(n, 0.0, static_cast<double>(n - 1)) * options.interval;
    unit.features.resize(n, n_feat * static_cast<Index>(options.columns.size()));
    fleet.units.push_back(std::move(unit));
    for (Index k = 0; k < n; ++k) tasks.push_back({u, k, files[static_cast<std::size_t>(k)]});
  }

  std::vector<std::size_t> field_counts(tasks.size(), 0);
  std::vector<std::exception_ptr> errors(tasks.size());
  std::atomic<std::size_t> next{0};
  // Lowest failing task so far: tasks are handed out in increasing order and only those above it
  // are skipped, so every task below the final minimum ran and the reported error is deterministic.
  std::atomic<std::size_t> min_failed{tasks.size()};
  std::mutex progress_lock;
  std::size_t done = 0;
  auto work = [&] {
    for (std::size_t t = next++; t < tasks.size(); t = next++) {
      if (t > min_failed.load()) continue;
      try {
        const Snapshot snap = parse_snapshot(tasks[t].file, options.columns);
        field_counts[t] = snap.fields;
        auto& values = fleet.units[tasks[t].unit].features;
        for (Index c = 0; c < snap.samples.cols(); ++c)
          values.row(tasks[t].row).segment(c * n_feat, n_feat) = snapshot_features(snap.samples.col(c)).transpose();
      } catch (...) {
        errors[t] = std::current_exception();
        std::size_t seen = min_failed.load();
        while (t < seen && !min_failed.compare_exchange_weak(seen, t)) {
        }
      }
      if (options.progress) {
        const std::lock_guard lock(progress_lock);
        ++done;
        if (done % 64 == 0 || done == tasks.size()) options.progress("snapshots", done, tasks.size());
      }
    }
  };
  unsigned threads = options.threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : options.threads;
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, tasks.size()));
  std::vector<std::thread> pool;
  for (unsigned i = 1; i < threads; ++i) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);  // the first failing file in order

  for (std::size_t t = 0, first = 0; t < tasks.size(); ++t) {
    if (t == 0 || tasks[t].unit != tasks[t - 1].unit) first = t;
    PHM_CHECK(field_counts[t] == field_counts[first], w, "'", tasks[t].file.string(), "' has ", field_counts[t],
              " columns, but the first snapshot of its unit ('", tasks[first].file.filename().string(), "') has ",
              field_counts[first]);
  }
  return fleet;
}

}  // namespace phm::fleet
