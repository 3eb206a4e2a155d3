// The .npz reader on libzip (phm/io/npy.hpp, io::read_npz): built into the module
// libphm_io_npz.so, the only one linking libzip (and its libbz2, libcrypto), which the core opens
// the first time an archive is read (docs/io.md, "Backends"). Each entry is a .npy file that
// io::parse_npy reads.
#include "backend.hpp"

#include <phm/core/limits.hpp>
#include <phm/io.hpp>
#include <phm/io/npy.hpp>

#include <zip.h>

#include <algorithm>
#include <string>

namespace phm::io::detail {

namespace {

// The arrays of an open archive (discarded here); `source` names it in messages.
NpzArrays read_npz_archive(zip_t* archive, const std::string& source) {
  struct Closer {
    zip_t* z;
    ~Closer() { zip_discard(z); }
  } closer{archive};
  NpzArrays out;
  const zip_int64_t n = zip_get_num_entries(archive, 0);
  if (n <= 0) phm::detail::raise<invalid_argument>(source, ": empty .npz archive (no arrays)");
  for (zip_int64_t i = 0; i < n; ++i) {
    const auto index = static_cast<zip_uint64_t>(i);
    zip_stat_t st;
    if (zip_stat_index(archive, index, 0, &st) != 0) continue;
    std::string name = st.name;
    const std::string where = source + ":" + name;
    // The sizes come from the archive's directory: bounded before anything is allocated. Deflate
    // expands at most 1032:1 (RFC 1951: 258 bytes per 2-bit code), so a larger claim is corrupt.
    if ((st.valid & ZIP_STAT_SIZE) == 0 || (st.valid & ZIP_STAT_COMP_SIZE) == 0)
      phm::detail::raise<invalid_argument>(where, ": entry without a size in the zip directory");
    if ((st.size - std::min<zip_uint64_t>(st.size, 1024)) / 1032 > st.comp_size)
      phm::detail::raise<invalid_argument>(where, ": corrupt entry (", st.size, " bytes from ", st.comp_size, " compressed)");
    check_memory(2.0 * static_cast<double>(st.size), where + ": the entry", "use a smaller archive");
    zip_file_t* file = zip_fopen_index(archive, index, 0);
    if (file == nullptr) phm::detail::raise<invalid_argument>(where, ": cannot read the entry: ", zip_strerror(archive));
    std::string bytes(static_cast<std::size_t>(st.size), '\0');
    const zip_int64_t got = zip_fread(file, bytes.data(), st.size);
    const std::string reason = got < 0 ? zip_file_strerror(file) : "";
    zip_fclose(file);
    if (got < 0 || static_cast<zip_uint64_t>(got) != st.size)
      phm::detail::raise<invalid_argument>(where, ": truncated or corrupt entry ", reason);
    if (name.size() > 4 && name.ends_with(".npy")) name.resize(name.size() - 4);
    out.emplace_back(name, parse_npy(bytes, where));
  }
  return out;
}

std::string zip_reason(zip_error_t* error) {
  std::string reason = zip_error_strerror(error);
  zip_error_fini(error);
  return reason;
}

}  // namespace

NpzArrays read_npz_file(const std::filesystem::path& path) {
  int error = 0;
  zip_t* archive = zip_open(path.c_str(), ZIP_RDONLY, &error);
  if (archive == nullptr) {
    // Tell a missing or unreadable file (OS reason) from one that is not a zip archive.
    (void)read_file(path);
    zip_error_t ze;
    zip_error_init_with_code(&ze, error);
    phm::detail::raise<invalid_argument>(path.string(), ": not a readable .npz (zip) archive: ", zip_reason(&ze));
  }
  return read_npz_archive(archive, path.string());
}

NpzArrays read_npz_bytes(std::span<const std::byte> bytes, std::string_view source) {
  // libzip reads the bytes in place (zip_source_buffer, no copy); the archive owns the source.
  // No bytes: the file reader's message (libzip opens an empty source as an empty archive).
  if (bytes.empty()) phm::detail::raise<invalid_argument>(source, ": not a readable .npz (zip) archive: Not a zip archive");
  zip_error_t ze;
  zip_error_init(&ze);
  zip_source_t* src = zip_source_buffer_create(bytes.empty() ? nullptr : bytes.data(), bytes.size(), 0, &ze);
  if (src == nullptr) phm::detail::raise<runtime_error>(source, ": libzip refused the buffer: ", zip_reason(&ze));
  zip_t* archive = zip_open_from_source(src, ZIP_RDONLY, &ze);
  if (archive == nullptr) {
    zip_source_free(src);
    phm::detail::raise<invalid_argument>(source, ": not a readable .npz (zip) archive: ", zip_reason(&ze));
  }
  zip_error_fini(&ze);
  return read_npz_archive(archive, std::string(source));
}

}  // namespace phm::io::detail
