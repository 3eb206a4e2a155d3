// phm::io::OutputSet — the one output policy of phm (docs/error_handling.md, "Output policy").
//
//   io::OutputSet outputs;
//   io::OutputSet::Scope scope(outputs);   // write_csv/write_json/write_file_atomic now stage here,
//                                          // read_file records its inputs here
//   ... io::write_csv("a.csv", t); io::write_json("b.json", j); ...
//   outputs.commit();                      // all outputs appear, or (exception) none changes
//
// * every output is written to a temporary file next to its target (same folder, so the final
//   rename is atomic) and moved into place only by commit(), after every output is complete;
// * an existing symlink is written through: its target gets the new content, the link stays;
// * device nodes, FIFOs and sockets are written directly at commit (never replaced by a file),
//   "-" is standard output;
// * an existing file keeps its permission bits (and, when allowed, its owner);
// * an output that is the same file (inode) as an input of the command is refused;
// * a folder output (a report) replaces only an empty folder or one phm made (marker file);
// * temporary files of every live set are removed by discard_all_outputs(), which the tool
//   calls from its SIGINT/SIGTERM handler thread.
#ifndef PHM_IO_OUTPUT_HPP
#define PHM_IO_OUTPUT_HPP

#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

namespace phm::io {

/// Where a streamed output's bytes go (OutputSet::add_streamed): the staged temporary file, or a
/// memory buffer for outputs written only at commit (standard output, devices).
class OutputStream {
 public:
  virtual ~OutputStream() = default;
  /// Append bytes. @throws phm::runtime_error with the OS reason.
  virtual void write(std::string_view bytes) = 0;
  /// Replace bytes already written at `offset` (e.g. a header whose counts are known at the end).
  virtual void overwrite(std::size_t offset, std::string_view bytes) = 0;
  /// Bytes written so far.
  [[nodiscard]] virtual std::size_t size() const noexcept = 0;
};

/// File inside every folder made by OutputSet::add_folder(); only such folders are ever replaced.
inline constexpr const char* folder_marker = ".phm-output";

class OutputSet {
 public:
  OutputSet();
  ~OutputSet();  ///< discards whatever was not committed
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  /// Stage `content` for `target` ("-" = standard output). The temporary file is complete when
  /// this returns. @throws phm::invalid_argument for a folder, a missing parent folder, an output
  /// given twice or one that is an input; phm::runtime_error (with the OS reason) on I/O errors.
  void add(const std::filesystem::path& target, std::string_view content);
  /// As add(), with the content written piece by piece by `produce` into the staged temporary
  /// (memory stays bounded whatever the output length; standard output and devices are still
  /// buffered until commit). If `produce` throws, the temporary is removed with the set.
  void add_streamed(const std::filesystem::path& target, const std::function<void(OutputStream&)>& produce);
  /// Stage a folder output: returns an empty folder (with the marker file) next to `target`, to be
  /// filled by the caller and swapped into place by commit(). An existing `target` must be an
  /// empty folder or a folder phm made; a user's folder or file is refused.
  [[nodiscard]] std::filesystem::path add_folder(const std::filesystem::path& target);
  /// Record an input of the command; an output that resolves to the same file is refused.
  void note_input(const std::filesystem::path& path);
  /// Whether `path` lies inside a folder staged by add_folder() (written directly, not staged).
  [[nodiscard]] bool inside_staged_folder(const std::filesystem::path& path) const;

  /// Move every staged output into place. Outputs that can fail late (devices, stdout) are
  /// written first, the renames last; the previous version of each replaced file or folder is
  /// kept until every rename has succeeded, and a failing rename puts back the outputs already
  /// moved. @throws as add(); no file or folder output is changed on failure.
  void commit();
  /// Remove every staged temporary (also done by the destructor).
  void discard() noexcept;

  /// While alive, `set` receives the writes of write_file_atomic()/write_csv()/write_json() and
  /// the inputs of read_file().
  class Scope {
   public:
    explicit Scope(OutputSet& set);
    ~Scope();
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    OutputSet* previous_;
  };
  /// The set of the innermost live Scope, or nullptr.
  [[nodiscard]] static OutputSet* current() noexcept;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// write_file_atomic() for streamed content: joins the current OutputSet, or commits at once.
void write_file_streamed(const std::filesystem::path& path, const std::function<void(OutputStream&)>& produce);

/// Remove the temporaries of every live OutputSet and refuse further staging or commits. Safe to
/// call from another thread (the tool's signal thread) while a command is running.
void discard_all_outputs() noexcept;

/// `label` (a mode name, a unit, a label from data) as one safe file-name component: ASCII
/// letters, digits and . _ + - are kept, every other byte becomes '_', a leading '.' becomes '_'
/// (no "..", no hidden files), empty becomes "_", at most 100 bytes. Never contains a separator.
[[nodiscard]] std::string safe_file_name(std::string_view label);

/// Fault injection for tests: while set, every rename of a commit onto a target for which
/// `fail(target)` is true fails with EIO. An empty function removes the hook.
void set_rename_fault_for_tests(std::function<bool(const std::filesystem::path&)> fail);

}  // namespace phm::io

#endif  // PHM_IO_OUTPUT_HPP
