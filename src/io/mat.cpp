// MATLAB .mat v4, v5 and (through HDF5) v7.3, read with libmatio (docs/io.md says why), after phm
// has checked every size libmatio would trust (docs/error_handling.md, "Limits").
#include "hdf5_walk.hpp"
#include "recording_readers.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <span>

#include <sys/mman.h>
#include <unistd.h>

#ifdef PHM_HAVE_MATIO
#include <matio.h>
#endif
#ifdef PHM_HAVE_ZLIB
#include <zlib.h>
#endif

namespace phm::io::detail {

#ifdef PHM_HAVE_MATIO
namespace {

thread_local std::string matio_message;
void matio_log(int /*level*/, char* message) { matio_message = message ? message : ""; }

template <class T>
void convert(const void* data, std::size_t n, std::vector<double>& out) {
  const T* p = static_cast<const T*>(data);
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<double>(p[i]);
}

bool numeric_class(matio_classes c) {
  return c == MAT_C_DOUBLE || c == MAT_C_SINGLE || c == MAT_C_INT8 || c == MAT_C_UINT8 || c == MAT_C_INT16 ||
         c == MAT_C_UINT16 || c == MAT_C_INT32 || c == MAT_C_UINT32 || c == MAT_C_INT64 || c == MAT_C_UINT64;
}

// libmatio 1.5.23's Mat_VarFree frees nothing of a function handle (class 16), neither its list of
// functions nor the arrays in that list (mat.c; LeakSanitizer, fuzz_mat: every file holding one
// leaked them). So phm frees them, in a handle found anywhere in a variable (cells and struct fields
// hold arrays of their own, which Mat_VarFree frees), and then the variable with Mat_VarFree. Only
// in v5 files, where a handle's data is the list ReadNextFunctionHandle makes; v7.3 handles are not
// read into lists by libmatio's info calls.
void free_functions(matvar_t* v) {
  if (v == nullptr || v->data == nullptr || v->data_size != sizeof(matvar_t*)) return;
  if (v->class_type != MAT_C_FUNCTION && v->class_type != MAT_C_CELL && v->class_type != MAT_C_STRUCT) return;
  auto** children = static_cast<matvar_t**>(v->data);
  for (std::size_t i = 0; i < v->nbytes / sizeof(matvar_t*); ++i) {
    free_functions(children[i]);
    if (v->class_type == MAT_C_FUNCTION) Mat_VarFree(children[i]);
  }
  if (v->class_type == MAT_C_FUNCTION) {
    std::free(v->data);
    v->data = nullptr;
  }
}
void free_matvar(mat_t* mat, matvar_t* v) {
  if (Mat_GetVersion(mat) == MAT_FT_MAT5) free_functions(v);
  Mat_VarFree(v);
}

// Variable `index` of the file, read whole. Not Mat_VarRead by name: it lists the variables before
// the one named with libmatio's own Mat_VarFree (above); phm skips them itself.
Variable mat_variable(mat_t* mat, std::size_t index, const std::string& name, std::string_view where) {
  Mat_Rewind(mat);
  for (std::size_t k = 0; k < index; ++k) free_matvar(mat, Mat_VarReadNextInfo(mat));
  matvar_t* v = Mat_VarReadNext(mat);
  if (v == nullptr)
    detail::raise<invalid_argument>(where, ": cannot read variable '", name, "' (corrupt or truncated file",
                                    matio_message.empty() ? "" : ": " + matio_message, ")");
  struct Freer {
    mat_t* mat;
    matvar_t* v;
    ~Freer() { free_matvar(mat, v); }
  } freer{mat, v};
  if (!numeric_class(v->class_type) || v->isComplex || v->rank != 2 || v->data == nullptr)
    detail::raise<invalid_argument>(where, ": variable '", name, "' is not a real numeric vector or matrix (",
                                    v->isComplex ? "complex" : v->rank != 2 ? "more than 2 dimensions" : "class ",
                                    v->isComplex || v->rank != 2 ? "" : std::to_string(static_cast<int>(v->class_type)),
                                    ")");
  Variable out;
  out.name = name;
  std::size_t r = v->dims[0], c = v->dims[1];
  // The dimensions come from the file: the data matio read must hold r x c items of its type.
  const std::size_t item = Mat_SizeOf(v->data_type);
  if (item == 0 || (c != 0 && r > v->nbytes / c) || r * c > v->nbytes / item)
    detail::raise<invalid_argument>(where, ": variable '", name, "' is corrupt (", r, " x ", c, " items in ",
                                    v->nbytes, " bytes)");
  check_memory(256.0 * static_cast<double>(r == 1 ? 1 : c), std::string(where) + ": variable '" + name + "'",
               "read a smaller variable");  // its columns: a 0 x 4e9 variable stores nothing
  const std::size_t n = r * c;
  switch (v->data_type) {
    case MAT_T_DOUBLE: convert<double>(v->data, n, out.values); break;
    case MAT_T_SINGLE: convert<float>(v->data, n, out.values); break;
    case MAT_T_INT8: convert<std::int8_t>(v->data, n, out.values); break;
    case MAT_T_UINT8: convert<std::uint8_t>(v->data, n, out.values); break;
    case MAT_T_INT16: convert<std::int16_t>(v->data, n, out.values); break;
    case MAT_T_UINT16: convert<std::uint16_t>(v->data, n, out.values); break;
    case MAT_T_INT32: convert<std::int32_t>(v->data, n, out.values); break;
    case MAT_T_UINT32: convert<std::uint32_t>(v->data, n, out.values); break;
    case MAT_T_INT64: convert<std::int64_t>(v->data, n, out.values); break;
    case MAT_T_UINT64: convert<std::uint64_t>(v->data, n, out.values); break;
    default: detail::raise<invalid_argument>(where, ": variable '", name, "' has an unsupported storage type");
  }
  if (r == 1) std::swap(r, c);  // a row vector is one channel too
  out.rows = r;
  out.cols = c;
  return out;
}

// libmatio trusts the sizes a .mat file declares and allocates them before reading (fuzz_mat:
// 3 GB for a 720-byte file, docs/fuzzing.md). So before the file is handed to it, phm walks its
// top level the way libmatio tells the versions apart (Mat_Open: the endian indicator "IM"/"MI" at
// byte 126 and the version at 124, 0x0100 = v5, 0x0200 = v7.3 through HDF5, anything else is tried
// as v4; the header text is not looked at) and checks that every element fits in the file. The
// result bounds the data of any one variable: `largest` bytes (a compressed element at most 1032
// times its size, the deflate bound of RFC 1951).
struct MatLayout {
  bool hdf5 = false;        // v7.3: sizes are libhdf5's (checked against memory only)
  std::size_t largest = 0;  // the most bytes one variable's data can occupy
  // v5: the most bytes the data of the variable of each name can occupy (its own element, the
  // largest of that name); a name phm did not find falls back to `largest`.
  std::map<std::string, std::size_t, std::less<>> capacity;
};

std::uint32_t mat_u32(std::string_view bytes, std::size_t at, bool swap) {
  std::uint32_t v;
  std::memcpy(&v, bytes.data() + at, 4);
  return swap ? __builtin_bswap32(v) : v;
}

// Whether libmatio reads dimensions from the tag at `at` (an array's second tag). An uncompressed
// array's (mat5.c ReadRankDims) only if the whole type word is miINT32 (5); a compressed one's
// (inflate.c InflateRankDims) if its low 16 bits are, and then it takes the second word as the byte
// count even where the upper bits mark a small element (fuzz_mat: type 0x08000005 and a count of
// 0x42000000 made it calloc 4.4 GB for a 712-byte file).
bool mat5_reads_dims(std::string_view bytes, std::size_t at, bool swap, bool compressed) {
  const std::uint32_t type = mat_u32(bytes, at, swap);
  return compressed ? (type & 0xffff) == 5 || (type >> 16) == 0 : (type >> 16) == 0;
}

// The number of fields of a struct whose name tag is at `at`: the field name length (an int32
// element) and the names that follow (mat5.c ReadNextStructField: names bytes / name length).
double mat5_struct_fields(std::string_view bytes, std::size_t at, std::size_t end, bool swap) {
  const auto element = [&](std::size_t& p, std::uint32_t& type, std::uint32_t& count, std::size_t& data) {
    if (p + 8 > end) return false;
    type = mat_u32(bytes, p, swap);
    const bool small = (type >> 16) != 0;
    count = small ? type >> 16 : mat_u32(bytes, p + 4, swap);
    data = small ? p + 4 : p + 8;
    p = small ? p + 8 : p + 8 + (static_cast<std::size_t>(count) + 7) / 8 * 8;
    type &= 0xffff;
    return true;
  };
  std::uint32_t type = 0, count = 0;
  std::size_t data = 0, p = at;
  if (!element(p, type, count, data)) return 0;  // the struct's own name
  if (!element(p, type, count, data) || type != 5 || data + 4 > end) return 0;
  const std::uint32_t name_length = mat_u32(bytes, data, swap);
  if (name_length == 0 || !element(p, type, count, data) || type != 1) return 0;
  return static_cast<double>(count / name_length);
}

// A function handle (class 16) holds as many arrays after its name as its dimensions multiply to:
// libmatio 1.5.23 reads that many with Mat_VarReadNextInfo from wherever the name ends (mat5.c,
// ReadNextFunctionHandle), the variables after it if they are missing, and when one of those reads
// fails it frees its list but not the arrays already read (fuzz_mat: a 1 x 1 handle with nothing
// after its name, two arrays leaked). Each must be an array element (miMATRIX, or miCOMPRESSED) of
// the handle's own body.
template <class Refuse>
void check_mat5_functions(std::string_view bytes, std::size_t begin, std::size_t name_at, std::size_t body_end,
                          double functions, bool swap, const Refuse& refuse) {
  const std::uint32_t name_type = mat_u32(bytes, name_at, swap);
  std::size_t at = name_at + 8;
  if ((name_type >> 16) == 0) at += (static_cast<std::size_t>(mat_u32(bytes, name_at + 4, swap)) + 7) / 8 * 8;
  double arrays = 0;
  for (; at + 8 <= body_end; at += 8) {
    const std::uint32_t type = mat_u32(bytes, at, swap);
    if ((type >> 16) != 0) continue;  // a small element: its bytes are in its tag
    if (type == 14 || type == 15) ++arrays;
    at += std::min<std::size_t>((static_cast<std::size_t>(mat_u32(bytes, at + 4, swap)) + 7) / 8 * 8, body_end - at - 8);
  }
  if (arrays < functions)
    refuse(begin, "is a function handle of ", functions, " functions holding ", arrays,
           " arrays after its name (libmatio would read the rest from the variables after it)");
}

// What libmatio reads of an array's header is fixed, not walked by the tags (mat5.c,
// Mat_VarReadNextInfo5 and ReadNextCell of 1.5.23): the array flags tag and 8 bytes whatever the tag
// declares, the dimensions tag, the dimensions only if that tag says miINT32 (rank = bytes / 4, padded
// to 8), then the name tag. A dimensions tag of any other type leaves the dimensions unread and their
// bytes are taken for the name's tag (fuzz_mat: a 4.3 GB name from the dimensions 1 x 4278190086).
// So the header must be laid out the way libmatio reads it. The element counts libmatio allocates
// pointers for while listing (cells, struct fields, function handles: 8 bytes each, mat5.c
// ReadNextCell/ReadNextStructField) must fit in the array, since each is at least an 8-byte tag.
// `begin`/`end` bound the array body; `body` is the size it declares (larger than end - begin when
// only a prefix of an inflated element is at hand).
void check_mat5_header(std::string_view bytes, std::size_t begin, std::size_t end, std::size_t body, bool swap,
                       bool compressed, const std::string& where) {
  const auto refuse = [&](std::size_t at, const auto&... what) {
    detail::raise<invalid_argument>(where, ": corrupt .mat file: the array at byte ", at, " ", what...);
  };
  if (end - begin < 32) refuse(begin, "has ", end - begin, " bytes, less than its flags, dimensions and name tags");
  const std::uint32_t flags_type = mat_u32(bytes, begin, swap), flags_count = mat_u32(bytes, begin + 4, swap);
  if ((flags_type >> 16) != 0 || flags_count != 8)
    refuse(begin, "has array flags of ", (flags_type >> 16) != 0 ? flags_type >> 16 : flags_count, " bytes (8)");
  const std::uint32_t cls = mat_u32(bytes, begin + 8, swap) & 0xff;
  const std::uint32_t dims_type = mat_u32(bytes, begin + 16, swap), dims_count = mat_u32(bytes, begin + 20, swap);
  double elements = 1;
  std::size_t name_at = begin + 24;  // a small dimensions element: no dimensions read, the name follows
  if (mat5_reads_dims(bytes, begin + 16, swap, compressed)) {
    if ((dims_type & 0xffff) != 5 || dims_count % 4 != 0)
      refuse(begin, "has dimensions of type ", dims_type, " and ", dims_count,
             " bytes (libmatio reads miINT32 dimensions, 4 bytes each)");
    if (dims_count > end - begin - 24) refuse(begin, "declares ", dims_count, " bytes of dimensions, it has ", end - begin - 24);
    for (std::size_t k = 0; k < dims_count / 4; ++k) elements *= mat_u32(bytes, begin + 24 + 4 * k, swap);
    name_at += (static_cast<std::size_t>(dims_count) + 7) / 8 * 8;
  }
  // libmatio reads the name tag at its fixed place whatever the array declares: it must lie in the
  // array, and so must the name it declares (fuzz_mat: a 35-byte array whose name tag straddled its
  // end declared a 4.1 GB name). A small name element (upper 16 bits set) holds its bytes in the tag.
  if (name_at + 8 > begin + body) refuse(begin, "of ", body, " bytes has no room for its name tag at byte ", name_at);
  if (name_at + 8 <= end && (mat_u32(bytes, name_at, swap) >> 16) == 0 &&
      mat_u32(bytes, name_at + 4, swap) > begin + body - name_at - 8)
    refuse(begin, "declares a name of ", mat_u32(bytes, name_at + 4, swap), " bytes in ", begin + body - name_at - 8);
  if (cls == 16 && end >= begin + body) check_mat5_functions(bytes, begin, name_at, begin + body, elements, swap, refuse);
  if (cls != 1 && cls != 2 && cls != 16) return;  // only cells, structs and function handles list elements
  double listed = elements;
  if (cls == 2 && name_at + 8 <= end) listed *= mat5_struct_fields(bytes, name_at, end, swap);
  if (8.0 * listed > static_cast<double>(body))
    refuse(begin, "declares ", listed < 1e18 ? std::to_string(static_cast<std::uint64_t>(listed)) : std::to_string(listed),
           cls == 2 ? " struct fields" : " elements", " in ", body, " bytes");
}

// The subelements of an uncompressed miMATRIX element (array flags, dimensions, name, data, and
// the nested miMATRIX of cells and struct fields) must fit in their parent: libmatio allocates a
// name of the length its tag declares (fuzz_mat: 3.9 GB for a 463-byte file). A tag whose upper 16
// bits are set is a small element holding at most 4 bytes in the tag itself. An empty nested array
// (0 bytes: an empty cell) is skipped by libmatio.
void check_mat5_matrix(std::string_view bytes, std::size_t begin, std::size_t end, bool swap, bool compressed,
                       int depth, const std::string& where) {
  if (depth > 64) detail::raise<invalid_argument>(where, ": corrupt .mat file: arrays nested more than 64 deep");
  if (depth > 1 && begin == end) return;
  for (std::size_t at = begin; at + 8 <= end;) {
    const std::uint32_t type = mat_u32(bytes, at, swap);
    if ((type >> 16) != 0) {
      if ((type >> 16) > 4)
        detail::raise<invalid_argument>(where, ": corrupt .mat file: the small element at byte ", at, " declares ",
                                        type >> 16, " bytes (at most 4)");
      at += 8;
      continue;
    }
    const std::uint32_t count = mat_u32(bytes, at + 4, swap);
    const std::size_t left = end - at - 8;
    if (count > left)
      detail::raise<invalid_argument>(where, ": corrupt .mat file: the subelement at byte ", at, " declares ", count,
                                      " bytes, its array has ", left, " after it");
    if (type == 14) check_mat5_matrix(bytes, at + 8, at + 8 + count, swap, compressed, depth + 1, where);
    at += 8 + std::min<std::size_t>((static_cast<std::size_t>(count) + 7) / 8 * 8, left);
  }
  check_mat5_header(bytes, begin, end, end - begin, swap, compressed, where);
}

// The name of the array whose body (after its miMATRIX tag) starts at `begin`, as libmatio reads it
// (mat5.c, Mat_VarReadNextInfo5): the third tag, after 16 bytes of flags and the dimensions; a small
// element holds it in its tag; it ends at its first zero byte. Empty if it is not within `end`.
std::string mat5_array_name(std::string_view bytes, std::size_t begin, std::size_t end, bool swap, bool compressed) {
  if (begin + 32 > end) return {};
  std::size_t at = begin + 24;
  if (mat5_reads_dims(bytes, begin + 16, swap, compressed))
    at += (static_cast<std::size_t>(mat_u32(bytes, begin + 20, swap)) + 7) / 8 * 8;
  if (at + 8 > end) return {};
  const std::uint32_t type = mat_u32(bytes, at, swap);
  const bool small = (type >> 16) != 0;
  const std::size_t length = small ? type >> 16 : mat_u32(bytes, at + 4, swap), data = small ? at + 4 : at + 8;
  if (data > end || length > end - data) return {};
  const std::string_view name = bytes.substr(data, length);
  return std::string(name.substr(0, name.find('\0')));
}

#ifdef PHM_HAVE_ZLIB
// libmatio inflates a compressed element (miCOMPRESSED, a zlib stream of one miMATRIX) and reads
// its header as above, allocating the name length it declares. phm inflates only the first
// 64 kB (zlib's own inflate, RFC 1950/1951) and checks that header: the inner array may declare
// no more than deflate can expand the compressed bytes to (1032:1, RFC 1951: a 258-byte match per
// 2 bits), and its name must lie in those 64 kB (MATLAB names have at most 63 characters).
// The first `limit` bytes (or fewer) the zlib stream of `count` bytes at `begin` inflates to. The
// buffer grows with what the stream really holds, not with what a header declares.
std::string inflate_prefix(std::string_view bytes, std::size_t begin, std::size_t count, std::size_t limit,
                           const std::string& where) {
  std::string inner;
  z_stream z{};
  if (inflateInit(&z) != Z_OK) detail::raise<runtime_error>(where, ": cannot initialise zlib");
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data() + begin));
  z.avail_in = static_cast<uInt>(count);
  int status = Z_OK;
  while (status == Z_OK && inner.size() < limit) {
    const std::size_t done = inner.size();
    inner.resize(std::min(limit, std::max<std::size_t>(65536, 2 * done)));
    z.next_out = reinterpret_cast<Bytef*>(inner.data() + done);
    z.avail_out = static_cast<uInt>(inner.size() - done);
    status = inflate(&z, Z_SYNC_FLUSH);
    inner.resize(inner.size() - z.avail_out);
  }
  const std::string reason = z.msg != nullptr ? z.msg : "zlib error " + std::to_string(status);
  inflateEnd(&z);
  if (status != Z_OK && status != Z_STREAM_END && status != Z_BUF_ERROR)
    detail::raise<invalid_argument>(where, ": corrupt .mat file: the compressed element at byte ", begin - 8,
                                    " does not inflate (", reason, ")");
  return inner;
}

// Returns the inner array's name (empty if there is none).
std::string check_mat5_compressed(std::string_view bytes, std::size_t begin, std::size_t count, bool swap,
                                  const std::string& where) {
  const std::string inner = inflate_prefix(bytes, begin, count, std::min<std::size_t>(65536, 1032 * count + 1024), where);
  if (inner.size() < 8 || mat_u32(inner, 0, swap) != 14) return {};  // libmatio skips what is not an array
  const std::size_t declared = mat_u32(inner, 4, swap);
  if (declared > 1032 * count + 1024)
    detail::raise<invalid_argument>(where, ": corrupt .mat file: the compressed element at byte ", begin - 8,
                                    " declares an array of ", declared, " bytes, its ", count,
                                    " compressed bytes inflate to at most ", 1032 * count + 1024);
  const std::size_t end = std::min(inner.size(), 8 + declared);
  const std::string inner_where = where + " (inside the compressed element at byte " + std::to_string(begin - 8) + ")";
  check_mat5_header(inner, 8, end, declared, swap, true, inner_where);
  // The name: the third tag, after 16 bytes of flags and the dimensions.
  std::size_t at = 8 + 24;
  if (mat5_reads_dims(inner, 8 + 16, swap, true))
    at += (static_cast<std::size_t>(mat_u32(inner, 8 + 20, swap)) + 7) / 8 * 8;
  if (at + 8 <= end && mat_u32(inner, at, swap) == 1 && mat_u32(inner, at + 4, swap) > end - at - 8)
    detail::raise<invalid_argument>(inner_where, ": corrupt .mat file: the variable name at byte ", at, " declares ",
                                    mat_u32(inner, at + 4, swap), " bytes (names of more than ", end - at - 8,
                                    " bytes are refused)");
  // Cells, structs and function handles hold arrays of their own, which libmatio inflates and lists
  // one after the other (mat5.c ReadNextCell, ReadNextStructField), allocating what each header
  // declares. Their headers lie beyond the first 64 kB in general: the whole array is inflated
  // (at most the bound above, checked against memory) and walked as an uncompressed one is.
  const std::uint32_t cls = inner.size() >= 20 ? mat_u32(inner, 16, swap) & 0xff : 0;
  if ((cls == 1 || cls == 2 || cls == 16) && 8 + declared > inner.size()) {
    check_memory(static_cast<double>(declared), inner_where, "store the cells uncompressed");
    const std::string whole = inflate_prefix(bytes, begin, count, 8 + declared, where);
    check_mat5_matrix(whole, 8, whole.size(), swap, true, 1, inner_where);
  } else if (cls == 1 || cls == 2 || cls == 16) {
    check_mat5_matrix(inner, 8, end, swap, true, 1, inner_where);
  }
  return mat5_array_name(inner, 8, end, swap, true);
}
#endif

MatLayout check_mat5_elements(std::string_view bytes, bool swap, const std::string& where) {
  MatLayout layout;
  std::vector<std::pair<std::size_t, std::size_t>> matrices, compressed;  // element bodies
  std::size_t offset = 128;
  while (offset + 8 <= bytes.size()) {
    const std::uint32_t type = mat_u32(bytes, offset, swap), count = mat_u32(bytes, offset + 4, swap);
    const std::size_t left = bytes.size() - offset - 8;
    if (count > left)
      detail::raise<invalid_argument>(where, ": corrupt .mat file: the element at byte ", offset, " declares ", count,
                                      " bytes, the file has ", left, " after it");
    const bool is_compressed = type == 15;  // miCOMPRESSED, not padded
    if (type == 14) matrices.emplace_back(offset + 8, offset + 8 + count);
    if (is_compressed) compressed.emplace_back(offset + 8, count);
    layout.largest = std::max(layout.largest, is_compressed ? 1032 * static_cast<std::size_t>(count) + 1024 : count);
    const std::size_t padded = is_compressed ? count : (static_cast<std::size_t>(count) + 7) / 8 * 8;
    offset += 8 + std::min(padded, left);
  }
  // Inside the arrays only once every top-level element fits (that message names the element).
  const auto note = [&](std::string name, std::size_t capacity) {
    auto& c = layout.capacity[std::move(name)];
    c = std::max(c, capacity);
  };
  for (const auto& [begin, end] : matrices) {
    check_mat5_matrix(bytes, begin, end, swap, false, 1, where);
    note(mat5_array_name(bytes, begin, end, swap, false), end - begin);
  }
#ifdef PHM_HAVE_ZLIB
  for (const auto& [begin, count] : compressed)
    note(check_mat5_compressed(bytes, begin, count, swap, where), 1032 * count + 1024);
#else
  for (const auto& [begin, count] : compressed) note({}, 1032 * count + 1024);  // no name without zlib
#endif
  return layout;
}

// A v4 file is a sequence of variables, each a header of five int32 (type MOPT, rows, columns,
// imaginary flag, name length), the name and rows x columns items (twice if complex). Walked exactly
// as libmatio 1.5.23 walks it (mat4.c, Mat_VarReadNextInfo4), since any other reading can differ
// from its own: the type is taken as stored if it lies in [0, 4052], else byte-swapped; the byte
// order of the other fields is then the one its digit M names (0: little endian, 1: big endian),
// not the one the type was found in (fuzz_mat: a type stored big endian as 1 made libmatio read the
// rest little endian, a 150,994,944-byte name from a 615-byte file). The listing ends at a type,
// imaginary flag or name length it would not accept.
MatLayout check_mat4_variables(std::string_view bytes, const std::string& where) {
  MatLayout layout;
  constexpr std::size_t item_size[] = {8, 4, 4, 2, 2, 1};  // P: double, single, int32, int16, uint16, uint8
  std::size_t offset = 0;
  while (offset + 20 <= bytes.size()) {
    auto type = static_cast<std::int32_t>(mat_u32(bytes, offset, false));
    if (type < 0 || type > 4052) type = static_cast<std::int32_t>(mat_u32(bytes, offset, true));
    if (type < 0 || type > 4052) break;  // libmatio: a negative swapped type gives no valid M either
    const std::int32_t m = type / 1000, o = type / 100 % 10, p = type / 10 % 10, t = type % 10;
    if (m > 1 || o != 0 || p > 5 || t > 2) break;
    const bool swap = m == 1;  // big endian (on a little-endian host)
    const auto field = [&](std::size_t k, bool swapped) {
      return static_cast<std::int32_t>(mat_u32(bytes, offset + 4 * k, swapped));
    };
    // libmatio reads the imaginary flag without swapping it: any non-zero value is complex.
    const std::int32_t rows = field(1, swap), cols = field(2, swap), imaginary = field(3, false),
                       name = field(4, swap);
    if ((imaginary != 0 && t == 1) || name < 1) break;  // a complex text variable or no name ends the listing
    const std::size_t left = bytes.size() - offset - 20;
    const double data = static_cast<double>(rows) * static_cast<double>(cols) *
                        static_cast<double>(item_size[p]) * (imaginary != 0 ? 2.0 : 1.0);
    if (rows < 0 || cols < 0 || static_cast<std::size_t>(name) > left ||
        data > static_cast<double>(left - static_cast<std::size_t>(name)))
      detail::raise<invalid_argument>(where, ": corrupt .mat (v4) file: the variable at byte ", offset, " declares ", rows,
                                      " x ", cols, " items and a ", name, "-byte name, the file has ", left, " after it");
    // A sparse variable (T = 2) is stored as N x 3 (or N x 4, complex) triplets whose last row
    // holds the dimensions; libmatio reads that row while listing, and spent 30 s and 2 GB on a
    // 0 x 35360 one (fuzz_mat). phm reads no sparse variable, so any other shape is refused.
    if (t == 2 && (rows < 1 || (cols != 3 && cols != 4)))
      detail::raise<invalid_argument>(where, ": corrupt .mat (v4) file: the sparse variable at byte ", offset, " is ",
                                      rows, " x ", cols, " (triplets are N x 3 or N x 4)");
    layout.largest = std::max(layout.largest, static_cast<std::size_t>(data));
    offset += 20 + static_cast<std::size_t>(name) + static_cast<std::size_t>(data);
  }
  return layout;
}

MatLayout check_mat_layout(std::string_view bytes, const std::string& where) {
  if (bytes.size() >= 128) {
    const bool native = bytes[126] == 'I' && bytes[127] == 'M', swap = bytes[126] == 'M' && bytes[127] == 'I';
    std::uint16_t version;
    std::memcpy(&version, bytes.data() + 124, 2);
    if (swap) version = __builtin_bswap16(version);
    if ((native || swap) && version == 0x0100) return check_mat5_elements(bytes, swap, where);
    if ((native || swap) && version == 0x0200) {
      // libmatio lists and reads a v7.3 file through libhdf5 on its own, so every object reachable
      // from the root is walked first, as the HDF5 reader walks each before libhdf5 reads it.
      H5HeaderCheck walk(bytes, where);
      if (walk.usable()) walk.everything();
      MatLayout v73;
      v73.hdf5 = true;
      return v73;
    }
  }
  return check_mat4_variables(bytes, where);
}

// The variables of the file libmatio opens by `name` (its layout checked first).
Table read_mat_checked(const char* name, const MatLayout& layout, const std::string& where, const ReadOptions& o) {
  Mat_LogInitFunc("phm", matio_log);
  matio_message.clear();
  mat_t* mat = Mat_Open(name, MAT_ACC_RDONLY);
  if (mat == nullptr) {
    // libmatio's message quotes the name it opened (a /proc/self/fd name for bytes in memory).
    for (auto at = matio_message.find(name); at != std::string::npos; at = matio_message.find(name, at + where.size()))
      matio_message.replace(at, std::strlen(name), where);
    detail::raise<invalid_argument>(where, ": not a MATLAB .mat file (v4, v5 or v7.3) or corrupt",
                                    matio_message.empty() ? "" : ": " + matio_message);
  }
  struct Closer {
    mat_t* m;
    ~Closer() { Mat_Close(m); }
  } closer{mat};
  std::vector<std::string> names, numeric;
  std::vector<double> items;  // declared items of each name, what reading it allocates (x its class size)
  std::vector<std::size_t> positions;  // of each name among the file's variables (some have none)
  for (std::size_t position = 0; matvar_t* info = Mat_VarReadNextInfo(mat); ++position) {
    if (info->name != nullptr) {
      names.emplace_back(info->name);
      positions.push_back(position);
      double n = 1;
      for (int k = 0; k < info->rank; ++k) n *= static_cast<double>(info->dims[k]);
      items.push_back(info->rank > 0 ? n : 0.0);
      if (numeric_class(info->class_type) && !info->isComplex) numeric.emplace_back(info->name);
    }
    free_matvar(mat, info);
  }
  // Each stored item takes at least one byte of its element, so a variable declaring more items
  // than the largest element can hold is corrupt; it is refused before libmatio allocates for it.
  // libmatio allocates the declared items of each variable and phm keeps their doubles until the
  // table is made, so what must fit memory is the sum over every variable read, not each one alone
  // (fuzz_mat: 40 uncompressed variables of 8 stored bytes, each declaring 3 million items against a
  // 3 kB compressed element, took 2.4 GB resident from a 6 kB file).
  std::vector<std::string> chosen;
  for (const auto& s : o.variables) chosen.push_back(pick(names, variable_of(s), where, "variable"));
  if (o.variables.empty()) chosen = numeric;
  double total = 0;
  for (const auto& n : chosen) {
    const double declared = items[static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin())];
    const auto own = layout.capacity.find(n);
    if (!layout.hdf5 && own != layout.capacity.end() && declared > static_cast<double>(own->second))
      detail::raise<invalid_argument>(where, ": corrupt .mat file: variable '", n, "' declares ", declared,
                                      " items but its element holds at most ", own->second, " bytes");
    if (!layout.hdf5 && declared > static_cast<double>(layout.largest))
      detail::raise<invalid_argument>(where, ": corrupt .mat file: variable '", n, "' declares ", declared,
                                      " items but no element of the file holds more than ", layout.largest, " bytes");
    check_memory(16.0 * declared, where + ": variable '" + n + "'", "read a smaller variable");
    total += 16.0 * declared;
  }
  check_memory(total, where + ": its " + std::to_string(chosen.size()) + " variables together",
               "select fewer variables");
  std::vector<Variable> vars;
  for (const auto& n : chosen) {
    const auto index = static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin());
    vars.push_back(mat_variable(mat, positions[index], n, where));
  }
  return assemble(std::move(vars), o.variables.empty(), where);
}


}  // namespace

Table read_mat(const std::filesystem::path& path, const ReadOptions& o) {
  const MatLayout layout = check_mat_layout(read_file(path), path.string());  // read_file: the OS reason for a missing file or a folder
  return read_mat_checked(path.c_str(), layout, path.string(), o);
}

// libmatio opens by name only: the bytes become an anonymous in-memory file (memfd_create, no
// file system entry) that it opens through /proc/self/fd.
Table read_mat_bytes(std::span<const std::byte> bytes, const std::string& where, const ReadOptions& o) {
  const MatLayout layout =
      check_mat_layout(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), where);
  // A v7.3 file is reopened by libmatio through libhdf5, which lists nothing through the
  // /proc/self/fd name: it gets a temporary file instead, removed at once after reading.
  std::string temporary = (std::filesystem::temp_directory_path() / "phm-mat-XXXXXX").string();
  const int fd = layout.hdf5 ? ::mkstemp(temporary.data()) : ::memfd_create("phm-mat", MFD_CLOEXEC);
  struct Remover {
    const std::string* path;
    ~Remover() {
      if (path) std::remove(path->c_str());
    }
  } remover{layout.hdf5 && fd >= 0 ? &temporary : nullptr};
  if (fd < 0) detail::raise<runtime_error>(where, ": cannot create an in-memory file: ", std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) detail::raise<runtime_error>(where, ": cannot fill the in-memory file: ", std::strerror(errno));
    done += static_cast<std::size_t>(n);
  }
  const std::string name = layout.hdf5 ? temporary : "/proc/self/fd/" + std::to_string(fd);
  return read_mat_checked(name.c_str(), layout, where, o);
}
#else
Table read_mat(const std::filesystem::path& path, const ReadOptions&) {
  missing_library(path, "MATLAB .mat files", "libmatio-dev");
}
Table read_mat_bytes(std::span<const std::byte>, const std::string& where, const ReadOptions&) {
  missing_library(where, "MATLAB .mat files", "libmatio-dev");
}
#endif

}  // namespace phm::io::detail
