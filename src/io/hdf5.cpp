// HDF5 datasets chosen by path, read with libhdf5 (docs/io.md says why), with the sample rate
// from the documented `sample_rate` attribute and the sizes libhdf5 would trust checked first.
#include "recording_readers.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <span>

#ifdef PHM_HAVE_HDF5
#include <hdf5.h>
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

// The object's type comes from its header (H5Oget_info), without opening it: opening a dataset
// decodes its layout message, and libhdf5 1.10.8 leaks that message when it is corrupt
// (docs/fuzzing.md, "Findings"). Only the datasets asked for are opened.
herr_t collect_dataset(hid_t group, const char* name, const H5L_info_t*, void* data) {
#if H5_VERSION_GE(1, 12, 0)
  H5O_info2_t info;
  if (H5Oget_info_by_name3(group, name, &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0) return 0;
#else
  H5O_info_t info;
  if (H5Oget_info_by_name2(group, name, &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0) return 0;
#endif
  if (info.type == H5O_TYPE_DATASET) static_cast<std::vector<std::string>*>(data)->push_back(std::string("/") + name);
  return 0;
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
void check_stored_size(hid_t dataset, hid_t type, double elements, const std::string& path, std::string_view where) {
  if (elements == 0) return;
  const double declared = elements * static_cast<double>(H5Tget_size(type));
  const double stored = static_cast<double>(H5Dget_storage_size(dataset));
  const H5Handle plist{H5Dget_create_plist(dataset), H5Pclose};
  // Filters apply to chunked storage only: a compact dataset claiming a filter (fuzz_hdf5: 0 bytes
  // stored, 32 doubles declared) made libhdf5 copy from a null buffer.
  const bool filtered =
      plist.id >= 0 && H5Pget_layout(plist.id) == H5D_CHUNKED && H5Pget_nfilters(plist.id) > 0;
  const double reach = filtered ? 1032.0 * stored + 1024.0 : stored;
  if (declared > reach)
    detail::raise<invalid_argument>(where, ": dataset '", path, "' declares ", format_bytes(declared), " but the file stores ",
                                    format_bytes(stored), filtered ? " (compressed)" : "",
                                    ": chunks never written or a truncated file");
}

Variable h5_variable(hid_t file, const std::string& path, std::string_view where) {
  const H5Handle d{H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose};
  if (d.id < 0) detail::raise<invalid_argument>(where, ": cannot open dataset '", path, "' (corrupt or truncated file)");
  const H5Handle type{H5Dget_type(d.id), H5Tclose};
  const H5T_class_t cls = H5Tget_class(type.id);
  if (cls != H5T_FLOAT && cls != H5T_INTEGER)
    detail::raise<invalid_argument>(where, ": dataset '", path, "' is not numeric (integer or float)");
  const H5Handle space{H5Dget_space(d.id), H5Sclose};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  if (rank < 1 || rank > 2) detail::raise<invalid_argument>(where, ": dataset '", path, "' must be 1-D or 2-D, it is ", rank, "-D");
  hsize_t dims[2] = {1, 1};
  if (H5Sget_simple_extent_dims(space.id, dims, nullptr) < 0)
    detail::raise<invalid_argument>(where, ": cannot read the shape of dataset '", path, "'");
  // A dataspace may declare far more elements than the file stores (chunks never written read as
  // the fill value): the size is checked before the allocation, as a table of doubles (two copies)
  // and its columns (~256 bytes each, as for .npy: a 0 x 10^12 dataset stores nothing).
  const double columns = rank == 2 ? static_cast<double>(dims[1]) : 1.0;
  check_memory(16.0 * static_cast<double>(dims[0]) * static_cast<double>(dims[1]) + 256.0 * columns,
               std::string(where) + ": dataset '" + path + "'", "read a smaller dataset");
  check_stored_size(d.id, type.id, static_cast<double>(dims[0]) * static_cast<double>(dims[1]), path, where);
  std::vector<double> rowmajor(static_cast<std::size_t>(dims[0] * dims[1]));
  if (H5Dread(d.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, rowmajor.data()) < 0)
    detail::raise<invalid_argument>(where, ": cannot read dataset '", path, "' (corrupt or truncated file)");
  Variable v;
  v.name = path.substr(path.rfind('/') + 1);
  v.rows = static_cast<std::size_t>(dims[0]);
  v.cols = rank == 2 ? static_cast<std::size_t>(dims[1]) : 1;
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

// libhdf5 1.10.8 allocates a group's local heap (the names of its links) at the size the heap's
// header declares before reading it (H5Lvisit -> H5HL_protect; fuzz_hdf5: 9.5e17 bytes asked for by
// a 4.7 kB file). So every local heap header in the file (HDF5 file format specification, III.D:
// "HEAP", version 0, three reserved zero bytes, then the data segment size in the superblock's "size
// of lengths") must declare a data segment that fits in the file. The superblock (at byte 0, 512,
// 1024, ...) gives the size of lengths: byte 14 in versions 0 and 1, byte 10 in versions 2 and 3.
void check_hdf5_local_heaps(std::string_view bytes, const std::string& where) {
  std::size_t lengths = 0;
  for (std::size_t at = 0; at + 16 <= bytes.size(); at = at == 0 ? 512 : 2 * at)
    if (bytes.substr(at, 8) == std::string_view("\x89HDF\r\n\x1a\n", 8)) {
      lengths = static_cast<unsigned char>(bytes[at + (static_cast<unsigned char>(bytes[at + 8]) < 2 ? 14 : 10)]);
      break;
    }
  if (lengths != 2 && lengths != 4 && lengths != 8) return;  // no superblock, or one libhdf5 refuses itself
  for (auto at = bytes.find("HEAP"); at != std::string_view::npos; at = bytes.find("HEAP", at + 1)) {
    if (at + 8 + lengths > bytes.size() || bytes.substr(at + 4, 4) != std::string_view("\0\0\0\0", 4)) continue;
    std::uint64_t size = 0;
    for (std::size_t k = lengths; k-- > 0;) size = size << 8 | static_cast<unsigned char>(bytes[at + 8 + k]);
    if (size > bytes.size())
      detail::raise<invalid_argument>(where, ": corrupt HDF5 file: the local heap at byte ", at, " declares ", size,
                                      " bytes of link names, the file has ", bytes.size());
  }
}

// The datasets of an open file, as read_recording() describes.
Recording read_hdf5_file(const H5Handle& file, const std::string& where, const ReadOptions& o) {
  std::vector<std::string> datasets;
  H5Lvisit(file.id, H5_INDEX_NAME, H5_ITER_NATIVE, collect_dataset, &datasets);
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
      if (d.id < 0) detail::raise<invalid_argument>(where, ": cannot open dataset '", p, "' (corrupt or truncated file)");
      const H5Handle type{H5Dget_type(d.id), H5Tclose};
      const H5T_class_t cls = H5Tget_class(type.id);
      if (cls == H5T_FLOAT || cls == H5T_INTEGER) chosen.push_back(p);
    }
  }
  for (const auto& p : chosen) vars.push_back(h5_variable(file.id, p, where));
  Recording r;
  r.table = assemble(std::move(vars), o.variables.empty(), where);
  if (!chosen.empty()) r.sample_rate = h5_rate(file.id, chosen.front(), r.rate_origin);
  return r;
}


}  // namespace

Recording read_hdf5(const std::filesystem::path& path, const ReadOptions& o) {
  const std::string where = path.string();
  check_hdf5_local_heaps(read_file(path), where);  // read_file: the OS reason for a missing file or a folder
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // the library never prints
  keep_hdf5_cache_structure();
  if (H5Fis_hdf5(path.c_str()) <= 0) detail::raise<invalid_argument>(where, ": not an HDF5 file (or corrupt)");
  const H5Handle file{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  if (file.id < 0) detail::raise<invalid_argument>(where, ": cannot open the HDF5 file (corrupt or truncated)");
  return read_hdf5_file(file, where, o);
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
  check_hdf5_local_heaps(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), where);
  const H5Handle file{H5Fopen(name.c_str(), H5F_ACC_RDONLY, fapl.id), H5Fclose};
  if (file.id < 0) detail::raise<invalid_argument>(where, ": cannot open the HDF5 file (corrupt or truncated)");
  return read_hdf5_file(file, where, o);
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
