// HDF5 datasets chosen by path, read with libhdf5 (docs/io.md says why), with the sample rate
// from the documented `sample_rate` attribute and the sizes libhdf5 would trust checked first.
#include "hdf5_walk.hpp"
#include "recording_readers.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <memory>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#ifdef PHM_HAVE_HDF5
#include <hdf5.h>
#endif
#if __has_include(<zlib.h>)
#include <zlib.h>
#endif

namespace phm::io::detail {

#ifdef PHM_HAVE_HDF5
namespace {

struct H5Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  ~H5Handle() {
    if (id >= 0) close(id);
  }
};

// The links H5Lvisit walks, in its order. A hard link's object header is checked before libhdf5
// reads it: H5Lvisit calls back for a link before it opens the group it leads to, and the parent
// groups of a path are met before the path. Soft and external links are resolved after the walk, once
// every object reachable by a hard link has been checked. Nothing is thrown through libhdf5's frames:
// a failed check stops the walk and is rethrown after it.
struct Listing {
  H5HeaderCheck* check;
  std::vector<std::pair<std::string, bool>> links;  // name, whether a hard link
  std::exception_ptr failure;
};

#if H5_VERSION_GE(1, 12, 0)
using LinkInfo = H5L_info2_t;  // the address is in a token from 1.12 on
std::uint64_t link_address(hid_t group, const LinkInfo* link) {
  haddr_t address = HADDR_UNDEF;
  H5VLnative_token_to_addr(group, link->u.token, &address);
  return address;
}
#else
using LinkInfo = H5L_info_t;
std::uint64_t link_address(hid_t, const LinkInfo* link) { return link->u.address; }
#endif

herr_t check_link(hid_t group, const char* name, const LinkInfo* link, void* data) {
  auto& listing = *static_cast<Listing*>(data);
  const bool hard = link->type == H5L_TYPE_HARD;
  try {
    // libhdf5 skips a group it has visited only if its header counts more than one link, so a corrupt
    // count on a group linked into itself made H5Lvisit recurse until the stack overflowed (fuzz_hdf5);
    // it calls back before each step down, so the depth is bounded here.
    if (std::count(name, name + std::strlen(name), '/') >= 64)
      detail::raise<invalid_argument>(listing.check->where(),
                                      ": corrupt HDF5 file: groups nested more than 64 deep at '/",
                                      std::string_view(name).substr(0, 200), "...' (a link cycle)");
    if (hard) listing.check->object(link_address(group, link), std::string("/") + name);
  } catch (...) {
    listing.failure = std::current_exception();
    return -1;
  }
  listing.links.emplace_back(name, hard);
  return 0;
}

// The object's type comes from its header (H5Oget_info), without opening it: opening a dataset
// decodes its layout message, and libhdf5 1.10.8 leaks that message when it is corrupt
// (docs/fuzzing.md, "Findings"). Only the datasets asked for are opened.
bool is_dataset(hid_t file, const std::string& name) {
#if H5_VERSION_GE(1, 12, 0)
  H5O_info2_t info;
  return H5Oget_info_by_name3(file, name.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) >= 0 &&
         info.type == H5O_TYPE_DATASET;
#else
  H5O_info_t info;
  return H5Oget_info_by_name2(file, name.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) >= 0 &&
         info.type == H5O_TYPE_DATASET;
#endif
}

// The datasets of the file as "/group/name", in H5Lvisit's order, every object header checked first.
std::vector<std::string> list_datasets(hid_t file, H5HeaderCheck& check) {
  Listing listing{&check, {}, nullptr};
  const herr_t visited = H5Lvisit(file, H5_INDEX_NAME, H5_ITER_NATIVE, check_link, &listing);
  if (listing.failure) std::rethrow_exception(listing.failure);
  // libhdf5 stops at a group it cannot read (a link name outside its heap, a node it refuses); the
  // links met before would be a silent part of the file.
  if (visited < 0)
    detail::raise<invalid_argument>(check.where(), ": corrupt HDF5 file: libhdf5 cannot list its groups after ",
                                    listing.links.size(), " links (a group's index or names are damaged)");
  std::vector<std::string> datasets;
  for (const auto& [name, hard] : listing.links)
    if (is_dataset(file, name)) datasets.push_back("/" + name);
  return datasets;
}

std::optional<double> h5_rate(hid_t file, const std::string& path, std::string& origin) {
  // The dataset's own attribute first, then each parent group up to the root.
  std::string p = path;
  while (true) {
    const hid_t obj = H5Oopen(file, p.empty() ? "/" : p.c_str(), H5P_DEFAULT);
    if (obj >= 0) {
      const H5Handle o{obj, H5Oclose};
      if (H5Aexists(obj, "sample_rate") > 0) {
        const H5Handle a{H5Aopen(obj, "sample_rate", H5P_DEFAULT), H5Aclose};
        double v = 0;
        if (a.id >= 0 && H5Aread(a.id, H5T_NATIVE_DOUBLE, &v) >= 0) {
          origin = "HDF5 attribute sample_rate of '" + (p.empty() ? std::string("/") : p) + "'";
          return v;
        }
      }
    }
    if (p.empty() || p == "/") return std::nullopt;
    p = p.substr(0, p.rfind('/'));
  }
}

// A recording is data the file holds. A dataset whose chunks were never written reads as its fill
// value, so a few kB can declare hundreds of MB that libhdf5 would fill and phm transpose (the
// fuzz_hdf5 timeout): the declared bytes must be stored, or, through a filter pipeline, be within
// deflate's largest compression ratio of what is stored (1032:1, RFC 1951: a 258-byte match per
// 2-bit code at best).
// What is stored is what the chunk index claims, so it must itself fit in the file (fuzz_hdf5: 160 MB
// "stored" in a 4.5 kB file), unless the values live in external files.
void check_stored_size(hid_t dataset, hid_t type, double elements, double file_size, const std::string& path,
                       std::string_view where) {
  if (elements == 0) return;
  const double declared = elements * static_cast<double>(H5Tget_size(type));
  const double stored = static_cast<double>(H5Dget_storage_size(dataset));
  const H5Handle plist{H5Dget_create_plist(dataset), H5Pclose};
  if (stored > file_size && plist.id >= 0 && H5Pget_external_count(plist.id) == 0)
    detail::raise<invalid_argument>(where, ": corrupt HDF5 file: dataset '", path, "' claims ", format_bytes(stored),
                                    " stored in a file of ", format_bytes(file_size));
  // Filters apply to chunked storage only: a compact dataset claiming a filter (fuzz_hdf5: 0 bytes
  // stored, 32 doubles declared) made libhdf5 copy from a null buffer.
  const bool filtered = plist.id >= 0 && H5Pget_layout(plist.id) == H5D_CHUNKED && H5Pget_nfilters(plist.id) > 0;
  const double reach = filtered ? 1032.0 * stored + 1024.0 : stored;
  if (declared > reach)
    detail::raise<invalid_argument>(where, ": dataset '", path, "' declares ", format_bytes(declared),
                                    " but the file stores ", format_bytes(stored), filtered ? " (compressed)" : "",
                                    ": chunks never written or a truncated file");
}

#if __has_include(<zlib.h>)
// The bytes a deflate stream inflates to, counted up to `limit` + 1 (zlib, RFC 1950) through a 64 kB
// scratch buffer: only the size matters, so nothing of the chunk's size is allocated.
std::size_t inflated_size(std::vector<unsigned char>& in, std::size_t size, std::size_t limit) {
  std::vector<unsigned char> scratch(1 << 16);
  z_stream z{};
  if (inflateInit(&z) != Z_OK) return 0;
  z.next_in = in.data();
  z.avail_in = static_cast<uInt>(size);
  int status = Z_OK;
  while (status == Z_OK && z.total_out <= limit) {
    z.next_out = scratch.data();
    z.avail_out = static_cast<uInt>(scratch.size());
    status = inflate(&z, Z_NO_FLUSH);
    if (status == Z_BUF_ERROR && z.avail_out > 0) break;  // the input ended before the stream
    if (status == Z_BUF_ERROR) status = Z_OK;
  }
  const std::size_t got = z.total_out;
  inflateEnd(&z);
  return got;
}

// libhdf5 1.10.8 copies a whole chunk out of its unfiltered buffer without comparing their sizes
// (fuzz_hdf5: a 295-byte deflate stream inflating to 75 bytes for a 256-byte chunk, a heap buffer
// overflow in H5D__select_read; a pipeline of fletcher32 alone, 75 bytes stored for a chunk of
// 1.5 GB, the same overflow). For the pipelines phm can undo itself (deflate, shuffle and
// fletcher32, undone in reverse order and skipped per chunk by its filter mask), every chunk must
// give the chunk's size once undone: deflate is inflated (so only with it are the chunks read),
// shuffle keeps the size, fletcher32 removes its 4 bytes. Other filters are left to libhdf5, and
// unfiltered chunks to the walk of the chunk B-tree (hdf5_walk.hpp).
void check_chunks_inflate(hid_t dataset, hid_t plist, hid_t type, const std::string& path, std::string_view where) {
  const int filters = H5Pget_nfilters(plist);
  std::vector<H5Z_filter_t> ids;
  for (int i = 0; i < filters; ++i) {
    unsigned flags = 0, config = 0;
    std::size_t values = 0;
    ids.push_back(H5Pget_filter2(plist, static_cast<unsigned>(i), &flags, &values, nullptr, 0, nullptr, &config));
    if (ids.back() != H5Z_FILTER_DEFLATE && ids.back() != H5Z_FILTER_SHUFFLE && ids.back() != H5Z_FILTER_FLETCHER32)
      return;
  }
  if (ids.empty()) return;
  const bool deflate = std::find(ids.begin(), ids.end(), H5Z_FILTER_DEFLATE) != ids.end();
  hsize_t dims[H5S_MAX_RANK];
  const int rank = H5Pget_chunk(plist, H5S_MAX_RANK, dims);
  // In doubles: dimensions of a crafted layout may overflow 64 bits in product; a chunk passing the
  // bound below fits easily.
  double chunk_bytes = static_cast<double>(H5Tget_size(type));
  for (int k = 0; k < rank; ++k) chunk_bytes *= static_cast<double>(dims[k]);
  hsize_t count = 0;
  const auto unreadable = [&] {
    detail::raise<invalid_argument>(where, ": corrupt HDF5 file: cannot read the chunks of dataset '", path, "'");
  };
  const H5Handle space{H5Dget_space(dataset), H5Sclose};  // H5S_ALL is refused by these calls in 1.10.8
  if (rank < 1 || space.id < 0 || H5Dget_num_chunks(dataset, space.id, &count) < 0) unreadable();
  std::vector<unsigned char> raw;
  for (hsize_t c = 0; c < count; ++c) {
    hsize_t offset[H5S_MAX_RANK];
    unsigned mask = 0;
    haddr_t address = 0;
    hsize_t stored = 0;
    // H5Dread_chunk reads the chunk its index finds at this offset, which may not be the c-th (fuzz_hdf5:
    // four chunks all at offset 0), so the buffer is sized by the same lookup.
    if (H5Dget_chunk_info(dataset, space.id, c, offset, &mask, &address, &stored) < 0 ||
        H5Dget_chunk_storage_size(dataset, offset, &stored) < 0)
      unreadable();
    if (chunk_bytes > 1032.0 * static_cast<double>(stored) + 1024.0)  // deflate's bound, no allocation
      detail::raise<invalid_argument>(where, ": corrupt HDF5 file: chunk ", c, " of dataset '", path, "' stores ",
                                      stored, " bytes for a chunk of ", chunk_bytes);
    const auto chunk = static_cast<std::size_t>(chunk_bytes);
    std::size_t size = static_cast<std::size_t>(stored);
    if (deflate) {
      raw.resize(size);
      if (H5Dread_chunk(dataset, H5P_DEFAULT, offset, &mask, raw.data()) < 0) unreadable();
    }
    for (auto i = ids.size(); i-- > 0;) {
      if ((mask >> i) & 1U) continue;
      if (ids[i] == H5Z_FILTER_FLETCHER32) size = size < 4 ? 0 : size - 4;
      if (ids[i] == H5Z_FILTER_DEFLATE) size = inflated_size(raw, size, chunk);
    }
    if (size != chunk)
      detail::raise<invalid_argument>(where, ": corrupt HDF5 file: chunk ", c, " of dataset '", path, "' holds ", size,
                                      deflate ? " bytes once inflated" : " bytes once its filters are undone",
                                      ", its chunks are ", chunk);
  }
}
#else
void check_chunks_inflate(hid_t, hid_t, hid_t, const std::string&, std::string_view) {}  // without zlib: libhdf5's
#endif

Variable h5_variable(hid_t file, const std::string& path, double file_size, std::string_view where) {
  const H5Handle d{H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose};
  if (d.id < 0)
    detail::raise<invalid_argument>(where, ": cannot open dataset '", path, "' (corrupt or truncated file)");
  const H5Handle type{H5Dget_type(d.id), H5Tclose};
  const H5T_class_t cls = H5Tget_class(type.id);
  if (cls != H5T_FLOAT && cls != H5T_INTEGER)
    detail::raise<invalid_argument>(where, ": dataset '", path, "' is not numeric (integer or float)");
  // libhdf5 sizes its conversion buffer by the file's element size (fuzz_hdf5: a 268,435,464-byte
  // "double" made it allocate 2 GB for 32 values); no integer or float phm can use is wider than 16.
  if (H5Tget_size(type.id) > 16)
    detail::raise<invalid_argument>(where, ": dataset '", path, "' has elements of ", H5Tget_size(type.id),
                                    " bytes; phm reads integers and floats of at most 16 bytes");
  const H5Handle space{H5Dget_space(d.id), H5Sclose};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  if (rank < 1 || rank > 2)
    detail::raise<invalid_argument>(where, ": dataset '", path, "' must be 1-D or 2-D, it is ", rank, "-D");
  hsize_t dims[2] = {1, 1};
  if (H5Sget_simple_extent_dims(space.id, dims, nullptr) < 0)
    detail::raise<invalid_argument>(where, ": cannot read the shape of dataset '", path, "'");
  // A dataspace may declare far more elements than the file stores (chunks never written read as
  // the fill value): the size is checked before the allocation, as a table of doubles (two copies)
  // and its columns (~256 bytes each, as for .npy: a 0 x 10^12 dataset stores nothing).
  const double columns = rank == 2 ? static_cast<double>(dims[1]) : 1.0;
  check_memory(16.0 * static_cast<double>(dims[0]) * static_cast<double>(dims[1]) + 256.0 * columns,
               std::string(where) + ": dataset '" + path + "'", "read a smaller dataset");
  check_stored_size(d.id, type.id, static_cast<double>(dims[0]) * static_cast<double>(dims[1]), file_size, path, where);
  if (const H5Handle plist{H5Dget_create_plist(d.id), H5Pclose};
      plist.id >= 0 && H5Pget_layout(plist.id) == H5D_CHUNKED)
    check_chunks_inflate(d.id, plist.id, type.id, path, where);
  std::vector<double> rowmajor(static_cast<std::size_t>(dims[0] * dims[1]));
  if (H5Dread(d.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, rowmajor.data()) < 0)
    detail::raise<invalid_argument>(where, ": cannot read dataset '", path, "' (corrupt or truncated file)");
  Variable v;
  v.name = path.substr(path.rfind('/') + 1);
  v.rows = static_cast<std::size_t>(dims[0]);
  v.cols = rank == 2 ? static_cast<std::size_t>(dims[1]) : 1;
  if (v.cols == 1) {  // one column: row-major is column-major, no second copy of the values
    v.values = std::move(rowmajor);
    return v;
  }
  v.values.resize(rowmajor.size());
  // Not a loop over declared rows: an N x 0 dataset declares any N and holds nothing (fuzz_hdf5:
  // 5.6e14 rows of nothing, 10^14 empty iterations).
  if (!rowmajor.empty())
    for (std::size_t i = 0; i < v.rows; ++i)
      for (std::size_t j = 0; j < v.cols; ++j) v.values[j * v.rows + i] = rowmajor[i * v.cols + j];
  return v;
}

// Every open creates libhdf5's metadata cache, a ~1 MB structure (H5C_create) taken from its
// "regular" free list, whose default limit (64 kB per list, 1 MB in all) is below that size: so each
// open freed it back to malloc and the next allocated it afresh, fresh pages each time (56 % of
// fuzz_hdf5's time in page faults and zeroing, docs/fuzzing.md). Raised once so the structure is
// kept for the next open; the array and block lists keep libhdf5's defaults.
void keep_hdf5_cache_structure() {
  static const bool done = H5set_free_list_limits(4 << 20, 2 << 20, 4 << 20, 256 << 10, 16 << 20, 1 << 20) >= 0;
  (void)done;
}

// The datasets of an open file, as read_recording() describes.
Recording read_hdf5_file(const H5Handle& file, H5HeaderCheck& check, const std::string& where, const ReadOptions& o) {
  const std::vector<std::string> datasets = list_datasets(file.id, check);
  std::vector<std::string> chosen;
  for (auto s : o.variables) {
    s = variable_of(s);
    if (!s.starts_with("/")) s = "/" + s;
    chosen.push_back(pick(datasets, s, where, "dataset"));
  }
  std::vector<Variable> vars;
  if (o.variables.empty()) {
    for (const auto& p : datasets) {
      const H5Handle d{H5Dopen2(file.id, p.c_str(), H5P_DEFAULT), H5Dclose};
      if (d.id < 0)
        detail::raise<invalid_argument>(where, ": cannot open dataset '", p, "' (corrupt or truncated file)");
      const H5Handle type{H5Dget_type(d.id), H5Tclose};
      const H5T_class_t cls = H5Tget_class(type.id);
      if (cls == H5T_FLOAT || cls == H5T_INTEGER) chosen.push_back(p);
    }
  }
  for (const auto& p : chosen) vars.push_back(h5_variable(file.id, p, check.file_size(), where));
  Recording r;
  r.table = assemble(std::move(vars), o.variables.empty(), where);
  if (!chosen.empty()) r.sample_rate = h5_rate(file.id, chosen.front(), r.rate_origin);
  return r;
}

}  // namespace

// The file's bytes for the header walk, mapped rather than read: the walk touches the pages of the
// headers only, and libhdf5 reads the values once (a 200 MB file was read whole by phm, then again
// by libhdf5: docs/fuzzing.md, "Findings"). The mapping is private and read-only. Errors give the
// OS reason, as read_file's do.
class MappedFile {
 public:
  explicit MappedFile(const std::filesystem::path& path) {
    if (auto* outputs = OutputSet::current()) outputs->note_input(path);  // outputs may not alias inputs
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) detail::raise<runtime_error>("cannot open '", path.string(), "' for reading: ", std::strerror(errno));
    struct stat info {};
    if (::fstat(fd_, &info) != 0)
      detail::raise<runtime_error>("cannot read '", path.string(), "': ", std::strerror(errno));
    if (S_ISDIR(info.st_mode))
      detail::raise<runtime_error>("cannot read '", path.string(), "': ", std::strerror(EISDIR),
                                   " (a folder was given where a file is expected)");
    size_ = static_cast<std::size_t>(info.st_size);
    if (!S_ISREG(info.st_mode) || size_ == 0) return;
    void* at = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd_, 0);
    if (at == MAP_FAILED) detail::raise<runtime_error>("cannot read '", path.string(), "': ", std::strerror(errno));
    data_ = static_cast<const char*>(at);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  ~MappedFile() {
    if (data_ != nullptr) ::munmap(const_cast<char*>(data_), size_);
    if (fd_ >= 0) ::close(fd_);
  }
  [[nodiscard]] std::string_view bytes() const {
    return data_ == nullptr ? std::string_view() : std::string_view(data_, size_);
  }

 private:
  int fd_ = -1;
  std::size_t size_ = 0;
  const char* data_ = nullptr;
};

Recording read_hdf5(const std::filesystem::path& path, const ReadOptions& o) {
  const std::string where = path.string();
  // A pipe is read once, into memory (it cannot be mapped, and its writer may be gone before a second
  // open): told apart before any open.
  struct stat info {};
  if (::stat(path.c_str(), &info) == 0 && !S_ISREG(info.st_mode) && !S_ISDIR(info.st_mode)) {
    const std::string bytes = read_file(path);
    return read_hdf5_image(std::as_bytes(std::span(bytes.data(), bytes.size())), where, o);
  }
  const MappedFile mapped(path);
  H5HeaderCheck check(mapped.bytes(), where);
  if (check.usable()) check.object(check.root(), "/");
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // the library never prints
  keep_hdf5_cache_structure();
  if (H5Fis_hdf5(path.c_str()) <= 0) detail::raise<invalid_argument>(where, ": not an HDF5 file (or corrupt)");
  const H5Handle file{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  if (file.id < 0) detail::raise<invalid_argument>(where, ": cannot open the HDF5 file (corrupt or truncated)");
  return read_hdf5_file(file, check, where, o);
}

// HDF5 from bytes: the core (in-memory) driver opened on a copy of the bytes as its file image,
// without a backing store, so nothing touches the file system. libhdf5 refuses an image whose
// name exists as a file and identifies open files by that name, so each open gets a fresh name
// that cannot exist (nothing can be created under /proc/self).
Recording read_hdf5_image(std::span<const std::byte> bytes, const std::string& where, const ReadOptions& o) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  keep_hdf5_cache_structure();
  static std::atomic<unsigned long> opened{0};
  const std::string name = "/proc/self/phm-hdf5-image-" + std::to_string(++opened);
  const H5Handle fapl{H5Pcreate(H5P_FILE_ACCESS), H5Pclose};
  if (fapl.id < 0 || H5Pset_fapl_core(fapl.id, 1 << 16, false) < 0 ||
      H5Pset_file_image(fapl.id, bytes.empty() ? nullptr : const_cast<std::byte*>(bytes.data()), bytes.size()) < 0)
    detail::raise<runtime_error>(where, ": libhdf5 refused the in-memory file image");
  // The messages of the file reader: H5Fis_hdf5 looks for the signature at byte 0, 512, 1024, ...
  bool signature = false;
  for (std::size_t at = 0; at + 8 <= bytes.size() && !signature; at = at == 0 ? 512 : 2 * at)
    signature = std::memcmp(bytes.data() + at, "\x89HDF\r\n\x1a\n", 8) == 0;
  if (!signature) detail::raise<invalid_argument>(where, ": not an HDF5 file (or corrupt)");
  H5HeaderCheck check(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), where);
  if (check.usable()) check.object(check.root(), "/");
  const H5Handle file{H5Fopen(name.c_str(), H5F_ACC_RDONLY, fapl.id), H5Fclose};
  if (file.id < 0) detail::raise<invalid_argument>(where, ": cannot open the HDF5 file (corrupt or truncated)");
  return read_hdf5_file(file, check, where, o);
}
#else
Recording read_hdf5(const std::filesystem::path& path, const ReadOptions&) {
  missing_library(path, "HDF5 files", "libhdf5-dev");
}
Recording read_hdf5_image(std::span<const std::byte>, const std::string& where, const ReadOptions&) {
  missing_library(where, "HDF5 files", "libhdf5-dev");
}
#endif

}  // namespace phm::io::detail
