// Dispatch of phm::io::read_recording by format, and the readers built on optional
// libraries: MATLAB .mat through libmatio, HDF5 through libhdf5, WAV/FLAC through
// libsndfile (docs/io.md says why each is there). A library missing at build time leaves
// a reader that names the Debian package to install.
#include <phm/io.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <cstdint>
#include <cstring>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <filesystem>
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
#ifdef PHM_HAVE_HDF5
#include <hdf5.h>
#endif
#ifdef PHM_HAVE_SNDFILE
#include <sndfile.h>
#endif

namespace phm::io {

namespace {

[[noreturn]] [[maybe_unused]] void missing_library(const std::filesystem::path& path, std::string_view what, std::string_view package) {
  detail::raise<runtime_error>(path.string(), ": reading ", what, " needs a library this phm was built without (install "
                               "the Debian package ", package, " and rebuild)");
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// The variable a selector names: exact, else the only one ending with it.
std::string pick(const std::vector<std::string>& names, std::string_view selector, std::string_view where,
                 std::string_view kind) {
  if (std::find(names.begin(), names.end(), selector) != names.end()) return std::string(selector);
  std::vector<std::string> hits;
  for (const auto& n : names)
    if (n.size() > selector.size() && std::string_view(n).ends_with(selector)) hits.push_back(n);
  if (hits.size() == 1) return hits.front();
  if (hits.empty())
    detail::raise<invalid_argument>(where, ": no ", kind, " named '", selector, "' nor one ending with it (present: ",
                                    join(names), ")");
  detail::raise<invalid_argument>(where, ": '", selector, "' matches several ", kind, "s (", join(hits),
                                  "); give the full name");
}

// Columns of one variable (rows x cols, column-major values) added to `t`.
void add_variable(Table& t, const std::string& name, const std::vector<double>& values, std::size_t rows,
                  std::size_t cols) {
  if (cols == 1) {
    t.add_column(name, Eigen::Map<const Vector>(values.data(), static_cast<Index>(rows)));
    return;
  }
  for (std::size_t j = 0; j < cols; ++j)
    t.add_column(name + ":" + std::to_string(j + 1),
                 Eigen::Map<const Vector>(values.data() + j * rows, static_cast<Index>(rows)));
}

struct Variable {
  std::string name;
  std::vector<double> values;  // column-major
  std::size_t rows = 0, cols = 0;
};

// The variable part of a column selector: "acc:2" names column 2 of variable "acc".
std::string variable_of(const std::string& selector) {
  const auto colon = selector.rfind(':');
  if (colon == std::string::npos || colon + 1 == selector.size()) return selector;
  for (std::size_t i = colon + 1; i < selector.size(); ++i)
    if (selector[i] < '0' || selector[i] > '9') return selector;
  return selector.substr(0, colon);
}

// Variables chosen by the selectors (or, without selectors, those with the most rows).
Table assemble(std::vector<Variable> vars, bool all, std::string_view where) {
  if (all) {
    // An N x 0 variable holds no channel, whatever N it declares (fuzz_hdf5: 5.6e14 x 0).
    std::erase_if(vars, [](const Variable& v) { return v.cols == 0; });
    std::size_t longest = 0;
    for (const auto& v : vars) longest = std::max(longest, v.rows);
    std::erase_if(vars, [&](const Variable& v) { return v.rows != longest || longest < 2; });
    if (vars.empty()) detail::raise<invalid_argument>(where, ": no numeric variable with more than one sample");
  }
  Table t;
  for (const auto& v : vars) {
    if (!t.names().empty() && v.rows != t.rows())
      detail::raise<invalid_argument>(where, ": variable '", v.name, "' has ", v.rows, " samples but '", t.names().front(),
                                      "' has ", t.rows(), "; read them separately");
    add_variable(t, v.name, v.values, v.rows, v.cols);
  }
  return t;
}

// ---- MATLAB .mat (libmatio: v4, v5 and, through HDF5, v7.3) ---------------------------
#ifdef PHM_HAVE_MATIO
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

Variable mat_variable(mat_t* mat, const std::string& name, std::string_view where) {
  matvar_t* v = Mat_VarRead(mat, name.c_str());
  if (v == nullptr)
    detail::raise<invalid_argument>(where, ": cannot read variable '", name, "' (corrupt or truncated file",
                                    matio_message.empty() ? "" : ": " + matio_message, ")");
  struct Freer {
    matvar_t* v;
    ~Freer() { Mat_VarFree(v); }
  } freer{v};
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
};

std::uint32_t mat_u32(std::string_view bytes, std::size_t at, bool swap) {
  std::uint32_t v;
  std::memcpy(&v, bytes.data() + at, 4);
  return swap ? __builtin_bswap32(v) : v;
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
                       const std::string& where) {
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
  if ((dims_type >> 16) == 0) {
    if (dims_type != 5 || dims_count % 4 != 0)
      refuse(begin, "has dimensions of type ", dims_type, " and ", dims_count,
             " bytes (libmatio reads miINT32 dimensions, 4 bytes each)");
    if (dims_count > end - begin - 24) refuse(begin, "declares ", dims_count, " bytes of dimensions, it has ", end - begin - 24);
    for (std::size_t k = 0; k < dims_count / 4; ++k) elements *= mat_u32(bytes, begin + 24 + 4 * k, swap);
    name_at += (static_cast<std::size_t>(dims_count) + 7) / 8 * 8;
  }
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
void check_mat5_matrix(std::string_view bytes, std::size_t begin, std::size_t end, bool swap, int depth,
                       const std::string& where) {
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
    if (type == 14) check_mat5_matrix(bytes, at + 8, at + 8 + count, swap, depth + 1, where);
    at += 8 + std::min<std::size_t>((static_cast<std::size_t>(count) + 7) / 8 * 8, left);
  }
  check_mat5_header(bytes, begin, end, end - begin, swap, where);
}

#ifdef PHM_HAVE_ZLIB
// libmatio inflates a compressed element (miCOMPRESSED, a zlib stream of one miMATRIX) and reads
// its header as above, allocating the name length it declares. phm inflates only the first
// 64 kB (zlib's own inflate, RFC 1950/1951) and checks that header: the inner array may declare
// no more than deflate can expand the compressed bytes to (1032:1, RFC 1951: a 258-byte match per
// 2 bits), and its name must lie in those 64 kB (MATLAB names have at most 63 characters).
void check_mat5_compressed(std::string_view bytes, std::size_t begin, std::size_t count, bool swap,
                           const std::string& where) {
  std::string inner(std::min<std::size_t>(65536, 1032 * count + 1024), '\0');
  z_stream z{};
  if (inflateInit(&z) != Z_OK) detail::raise<runtime_error>(where, ": cannot initialise zlib");
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data() + begin));
  z.avail_in = static_cast<uInt>(count);
  z.next_out = reinterpret_cast<Bytef*>(inner.data());
  z.avail_out = static_cast<uInt>(inner.size());
  const int status = inflate(&z, Z_SYNC_FLUSH);
  const std::string reason = z.msg != nullptr ? z.msg : "zlib error " + std::to_string(status);
  inner.resize(inner.size() - z.avail_out);
  inflateEnd(&z);
  if (status != Z_OK && status != Z_STREAM_END && status != Z_BUF_ERROR)
    detail::raise<invalid_argument>(where, ": corrupt .mat file: the compressed element at byte ", begin - 8,
                                    " does not inflate (", reason, ")");
  if (inner.size() < 8 || mat_u32(inner, 0, swap) != 14) return;  // libmatio skips what is not an array
  const std::size_t declared = mat_u32(inner, 4, swap);
  if (declared > 1032 * count + 1024)
    detail::raise<invalid_argument>(where, ": corrupt .mat file: the compressed element at byte ", begin - 8,
                                    " declares an array of ", declared, " bytes, its ", count,
                                    " compressed bytes inflate to at most ", 1032 * count + 1024);
  const std::size_t end = std::min(inner.size(), 8 + declared);
  const std::string inner_where = where + " (inside the compressed element at byte " + std::to_string(begin - 8) + ")";
  check_mat5_header(inner, 8, end, declared, swap, inner_where);
  // The name: the third tag, after 16 bytes of flags and the dimensions.
  std::size_t at = 8 + 24;
  if ((mat_u32(inner, 8 + 16, swap) >> 16) == 0) at += (static_cast<std::size_t>(mat_u32(inner, 8 + 20, swap)) + 7) / 8 * 8;
  if (at + 8 <= end && mat_u32(inner, at, swap) == 1 && mat_u32(inner, at + 4, swap) > end - at - 8)
    detail::raise<invalid_argument>(inner_where, ": corrupt .mat file: the variable name at byte ", at, " declares ",
                                    mat_u32(inner, at + 4, swap), " bytes (names of more than ", end - at - 8,
                                    " bytes are refused)");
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
  for (const auto& [begin, end] : matrices) check_mat5_matrix(bytes, begin, end, swap, 1, where);
#ifdef PHM_HAVE_ZLIB
  for (const auto& [begin, count] : compressed) check_mat5_compressed(bytes, begin, count, swap, where);
#endif
  return layout;
}

// A v4 file is a sequence of variables, each a header of five int32 (type MOPT, rows, columns,
// imaginary flag, name length), the name and rows x columns items (twice if complex). Walked as
// libmatio walks it: the byte order from the type, and the walk ends at a type it would not accept.
MatLayout check_mat4_variables(std::string_view bytes, const std::string& where) {
  MatLayout layout;
  constexpr std::size_t item_size[] = {8, 4, 4, 2, 2, 1};  // P: double, single, int32, int16, uint16, uint8
  const auto valid = [](std::uint32_t t) { return t <= 4052 && (t / 100) % 10 == 0 && (t / 10) % 10 <= 5 && t % 10 <= 2; };
  std::size_t offset = 0;
  while (offset + 20 <= bytes.size()) {
    bool swap = false;
    if (!valid(mat_u32(bytes, offset, false))) {
      swap = true;
      if (!valid(mat_u32(bytes, offset, true))) break;
    }
    const std::uint32_t type = mat_u32(bytes, offset, swap);
    const auto field = [&](std::size_t k) { return static_cast<std::int32_t>(mat_u32(bytes, offset + 4 * k, swap)); };
    const std::int32_t rows = field(1), cols = field(2), imaginary = field(3), name = field(4);
    const std::size_t left = bytes.size() - offset - 20;
    const double data = static_cast<double>(rows) * static_cast<double>(cols) *
                        static_cast<double>(item_size[(type / 10) % 10]) * (imaginary != 0 ? 2.0 : 1.0);
    if (rows < 0 || cols < 0 || name < 1 || static_cast<std::size_t>(name) > left ||
        data > static_cast<double>(left - static_cast<std::size_t>(name)))
      detail::raise<invalid_argument>(where, ": corrupt .mat (v4) file: the variable at byte ", offset, " declares ", rows,
                                      " x ", cols, " items and a ", name, "-byte name, the file has ", left, " after it");
    // A sparse variable (T = 2) is stored as N x 3 (or N x 4, complex) triplets whose last row
    // holds the dimensions; libmatio reads that row while listing, and spent 30 s and 2 GB on a
    // 0 x 35360 one (fuzz_mat). phm reads no sparse variable, so any other shape is refused.
    if (type % 10 == 2 && (rows < 1 || (cols != 3 && cols != 4)))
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
    if ((native || swap) && version == 0x0200) return MatLayout{true, 0};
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
  std::vector<double> items;  // declared items of each name, what Mat_VarRead allocates (x its class size)
  while (matvar_t* info = Mat_VarReadNextInfo(mat)) {
    if (info->name != nullptr) {
      names.emplace_back(info->name);
      double n = 1;
      for (int k = 0; k < info->rank; ++k) n *= static_cast<double>(info->dims[k]);
      items.push_back(info->rank > 0 ? n : 0.0);
      if (numeric_class(info->class_type) && !info->isComplex) numeric.emplace_back(info->name);
    }
    Mat_VarFree(info);
  }
  // Each stored item takes at least one byte of its element, so a variable declaring more items
  // than the largest element can hold is corrupt; it is refused before libmatio allocates for it.
  const auto read = [&](const std::string& n) {
    const double declared = items[static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin())];
    if (!layout.hdf5 && declared > static_cast<double>(layout.largest))
      detail::raise<invalid_argument>(where, ": corrupt .mat file: variable '", n, "' declares ", declared,
                                      " items but no element of the file holds more than ", layout.largest, " bytes");
    check_memory(16.0 * declared, where + ": variable '" + n + "'", "read a smaller variable");
    return mat_variable(mat, n, where);
  };
  std::vector<Variable> vars;
  for (const auto& s : o.variables) vars.push_back(read(pick(names, variable_of(s), where, "variable")));
  if (o.variables.empty())
    for (const auto& n : numeric) vars.push_back(read(n));
  return assemble(std::move(vars), o.variables.empty(), where);
}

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

// ---- HDF5 (libhdf5) ------------------------------------------------------------------
#ifdef PHM_HAVE_HDF5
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

// ---- WAV / FLAC (libsndfile) ---------------------------------------------------------
#ifdef PHM_HAVE_SNDFILE
// The samples of an open sound file (closed here), as read_recording() describes.
Recording read_sound_open(SNDFILE* f, const SF_INFO& info, const std::string& where) {
  struct Closer {
    SNDFILE* f;
    ~Closer() { sf_close(f); }
  } closer{f};
  const auto channels = static_cast<std::size_t>(info.channels);
  if (channels == 0 || info.frames < 0)
    detail::raise<invalid_argument>(where, ": sound file header with ", info.channels, " channels and ", info.frames,
                                    " frames");
  // The header's frame count is not trusted for the allocation (a FLAC header may claim 2^36
  // frames in a few bytes, and compressed frames expand): read in blocks, checking the memory the
  // decoded samples need (as a table of doubles) before each block. A block is at most the
  // header's frame count + 1 and 4 MB: a fixed 65,536-frame block zeroed 512 KB per channel for
  // every input, most of fuzz_sound's time (docs/fuzzing.md).
  std::vector<double> interleaved;
  const auto most = std::max<sf_count_t>(1, (sf_count_t{1} << 19) / static_cast<sf_count_t>(channels));
  const sf_count_t block =
      std::clamp<sf_count_t>(std::min<sf_count_t>(info.frames, 65535) + 1, 1, std::min<sf_count_t>(most, 65536));
  std::vector<double> buffer(static_cast<std::size_t>(block) * channels);
  sf_count_t got = 0;
  for (;;) {
    const double bytes = 8.0 * static_cast<double>(got + block) * static_cast<double>(channels);
    check_memory(2.0 * bytes, where + ": the decoded sound", "use a shorter recording");
    const sf_count_t n = sf_readf_double(f, buffer.data(), block);
    if (n <= 0) break;
    const auto items = static_cast<std::ptrdiff_t>(n) * static_cast<std::ptrdiff_t>(channels);
    interleaved.insert(interleaved.end(), buffer.begin(), buffer.begin() + items);
    got += n;
  }
  interleaved.resize(static_cast<std::size_t>(got) * channels);
  if (got != info.frames)
    detail::raise<invalid_argument>(where, ": truncated sound file (", got, " of ", info.frames, " frames read)");
  const auto frames = static_cast<std::size_t>(got);
  Recording r;
  Vector column(static_cast<Index>(frames));
  for (std::size_t c = 0; c < channels; ++c) {
    for (std::size_t i = 0; i < frames; ++i) column[static_cast<Index>(i)] = interleaved[i * channels + c];
    r.table.add_column(std::to_string(c + 1), column);
  }
  r.sample_rate = static_cast<double>(info.samplerate);
  r.rate_origin = "the sound file header";
  return r;
}

Recording read_sound(const std::filesystem::path& path) {
  (void)read_file(path).size();
  SF_INFO info{};
  SNDFILE* f = sf_open(path.c_str(), SFM_READ, &info);
  if (f == nullptr)
    detail::raise<invalid_argument>(path.string(), ": not a readable sound file: ", sf_strerror(nullptr));
  return read_sound_open(f, info, path.string());
}

// libsndfile's virtual I/O over bytes in memory: a read-only cursor (sf_open_virtual).
struct SoundBytes {
  std::span<const std::byte> bytes;
  sf_count_t at = 0;
  static SoundBytes& of(void* user) { return *static_cast<SoundBytes*>(user); }
  static sf_count_t length(void* user) { return static_cast<sf_count_t>(of(user).bytes.size()); }
  static sf_count_t seek(sf_count_t offset, int whence, void* user) {
    SoundBytes& b = of(user);
    const sf_count_t base = whence == SEEK_CUR ? b.at : whence == SEEK_END ? length(user) : 0;
    if (offset < -base || offset > length(user) - base) return -1;  // outside the bytes: refused, not clamped
    return b.at = base + offset;
  }
  static sf_count_t read(void* out, sf_count_t count, void* user) {
    SoundBytes& b = of(user);
    const sf_count_t n = std::clamp<sf_count_t>(length(user) - b.at, 0, std::max<sf_count_t>(count, 0));
    if (n > 0) std::memcpy(out, b.bytes.data() + b.at, static_cast<std::size_t>(n));
    b.at += n;
    return n;
  }
  static sf_count_t write(const void*, sf_count_t, void*) { return 0; }
  static sf_count_t tell(void* user) { return of(user).at; }
};

Recording read_sound_bytes(std::span<const std::byte> bytes, const std::string& where) {
  SF_VIRTUAL_IO io{SoundBytes::length, SoundBytes::seek, SoundBytes::read, SoundBytes::write, SoundBytes::tell};
  SoundBytes cursor{bytes};
  SF_INFO info{};
  SNDFILE* f = sf_open_virtual(&io, SFM_READ, &info, &cursor);
  if (f == nullptr) detail::raise<invalid_argument>(where, ": not a readable sound file: ", sf_strerror(nullptr));
  return read_sound_open(f, info, where);
}
#else
Recording read_sound(const std::filesystem::path& path) { missing_library(path, "WAV/FLAC files", "libsndfile1-dev"); }
Recording read_sound_bytes(std::span<const std::byte>, const std::string& where) {
  missing_library(where, "WAV/FLAC files", "libsndfile1-dev");
}
#endif

Table read_text(std::shared_ptr<const std::string> text, const std::string& where, const ReadOptions& o) {
  const std::string_view body = detail::strip_bom(*text);
  const bool defaults = o.text.header == DelimitedOptions::Header::automatic && o.text.comment == '\0' &&
                        (o.text.delimiter == '\0' || o.text.delimiter == ',');
  if (defaults && !body.empty()) {
    const detail::DelimitedLayout layout = detail::detect_layout(body, o.text, where);
    // A comma file with a header keeps its text columns (labels) through io::Table.
    if (layout.delimiter == ',' && layout.had_header) return parse_csv_owned(std::move(text), where);
  }
  const NumericTable n = parse_delimited(*text, o.text, where);
  Table t;
  t.add_columns(n.names, n.values);
  return t;
}

Table read_npz_table(const std::vector<std::pair<std::string, NpyArray>>& arrays, const std::string& where,
                     const ReadOptions& o) {
  std::vector<std::string> names;
  for (const auto& [name, a] : arrays) names.push_back(name);
  std::vector<std::string> chosen;
  for (const auto& s : o.variables) chosen.push_back(pick(names, variable_of(s), where, "array"));
  if (o.variables.empty()) {
    std::size_t longest = 0;
    for (const auto& [name, a] : arrays)
      if (!a.structured() && !a.shape.empty()) longest = std::max(longest, a.shape[0]);
    for (const auto& [name, a] : arrays)
      if (!a.structured() && !a.shape.empty() && a.shape[0] == longest && longest > 1) chosen.push_back(name);
  }
  Table t;
  for (const auto& c : chosen) {
    const auto it = std::find_if(arrays.begin(), arrays.end(), [&](const auto& p) { return p.first == c; });
    const Table part = table_from_npy(it->second, c, where + ":" + c);
    for (const auto& n : part.names()) {
      if (!t.names().empty() && part.rows() != t.rows())
        detail::raise<invalid_argument>(where, ": array '", c, "' has ", part.rows(), " rows but the others have ",
                                        t.rows());
      if (part.is_numeric(part.index(n))) t.add_column(n, part.column(n));
      else t.add_column(n, part.text(n));
    }
  }
  return t;
}

}  // namespace

Format parse_format(std::string_view name) {
  const std::string n = lower(std::string(name));
  if (n == "auto" || n.empty()) return Format::automatic;
  if (n == "csv" || n == "txt" || n == "text") return Format::csv;
  if (n == "npy") return Format::npy;
  if (n == "npz") return Format::npz;
  if (n == "mat") return Format::mat;
  if (n == "hdf5" || n == "h5") return Format::hdf5;
  if (n == "wav") return Format::wav;
  if (n == "flac") return Format::flac;
  detail::raise<invalid_argument>("--format: unknown format '", name, "' (auto, csv, npy, npz, mat, hdf5, wav, flac)");
}

std::string_view to_string(Format f) noexcept {
  switch (f) {
    case Format::csv: return "csv";
    case Format::npy: return "npy";
    case Format::npz: return "npz";
    case Format::mat: return "mat";
    case Format::hdf5: return "hdf5";
    case Format::wav: return "wav";
    case Format::flac: return "flac";
    default: return "auto";
  }
}

Format format_of(const std::filesystem::path& path, Format given) {
  if (given != Format::automatic) return given;
  const std::string ext = lower(path.extension().string());
  if (ext == ".csv" || ext == ".txt" || ext == ".tsv" || ext == ".dat" || ext.empty()) return Format::csv;
  if (ext == ".npy") return Format::npy;
  if (ext == ".npz") return Format::npz;
  if (ext == ".mat") return Format::mat;
  if (ext == ".h5" || ext == ".hdf5" || ext == ".hdf") return Format::hdf5;
  if (ext == ".wav") return Format::wav;
  if (ext == ".flac") return Format::flac;
  detail::raise<invalid_argument>(path.string(), ": unknown file extension '", ext,
                                  "' (give --format csv, npy, npz, mat, hdf5, wav or flac)");
}

Recording read_recording(const std::filesystem::path& path, const ReadOptions& o) {
  switch (format_of(path, o.format)) {
    case Format::npy: return Recording{read_npy_table(path, o.variables.empty() ? "" : o.variables.front()), std::nullopt, ""};
    case Format::npz: return Recording{read_npz_table(read_npz(path), path.string(), o), std::nullopt, ""};
    case Format::mat: return Recording{read_mat(path, o), std::nullopt, ""};
    case Format::hdf5: return read_hdf5(path, o);
    case Format::wav:
    case Format::flac: return read_sound(path);
    default:
      return Recording{read_text(std::make_shared<const std::string>(read_file(path)), path.string(), o), std::nullopt, ""};
  }
}

Recording read_recording(std::span<const std::byte> bytes, const ReadOptions& o, std::string_view source) {
  const std::string where(source);
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  switch (o.format) {
    case Format::automatic:
      detail::raise<invalid_argument>(where, ": reading bytes in memory needs the format (csv, npy, npz, mat, hdf5, wav "
                                      "or flac); there is no file extension to take it from");
    case Format::npy: {
      const NpyArray a = parse_npy(text, where);
      return Recording{table_from_npy(a, a.shape.size() == 1 && !o.variables.empty() ? o.variables.front() : "", where),
                       std::nullopt, ""};
    }
    case Format::npz: return Recording{read_npz_table(read_npz(bytes, where), where, o), std::nullopt, ""};
    case Format::mat: return Recording{read_mat_bytes(bytes, where, o), std::nullopt, ""};
    case Format::hdf5: return read_hdf5_image(bytes, where, o);
    case Format::wav:
    case Format::flac: return read_sound_bytes(bytes, where);
    default: return Recording{read_text(std::make_shared<const std::string>(text), where, o), std::nullopt, ""};
  }
}

Table read_table(const std::filesystem::path& path, const ReadOptions& options) {
  return read_recording(path, options).table;
}

void write_table(const std::filesystem::path& path, const Table& table, Format format) {
  const Format f = format_of(path, format);
  if (f == Format::npy) return write_npy(path, table);
  if (f == Format::csv) return write_csv(path, table);
  detail::raise<invalid_argument>(path.string(), ": phm writes tables as .csv or .npy, not ", to_string(f));
}

std::string resolve_column(const Table& table, std::string_view selector, std::string_view where) {
  if (table.has(selector)) return std::string(selector);
  // An HDF5 path selects its dataset; the columns carry the dataset's name only.
  const auto slash = selector.rfind('/');
  if (slash != std::string_view::npos && table.has(selector.substr(slash + 1))) return std::string(selector.substr(slash + 1));
  return pick(table.names(), selector, where, "column");
}

double rate_from_time_axis(const Eigen::Ref<const Vector>& t, std::string_view name, std::string_view where) {
  const Index n = t.size();
  if (n < 2) detail::raise<invalid_argument>(where, ": time column '", name, "' has fewer than 2 rows");
  std::vector<double> steps(static_cast<std::size_t>(n - 1));
  for (Index i = 0; i + 1 < n; ++i) steps[static_cast<std::size_t>(i)] = t[i + 1] - t[i];
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double median = sorted[sorted.size() / 2];
  if (!(median > 0.0) || !std::isfinite(median))
    detail::raise<invalid_argument>(where, ": time column '", name, "' does not increase (median step ", median, ")");
  // 1e-6 relative: the rounding of time stamps written with ~9 significant digits passes,
  // a missing sample (a step of 2) or a gap between snapshots does not.
  for (std::size_t i = 0; i < steps.size(); ++i)
    if (!(std::abs(steps[i] - median) <= 1e-6 * median))
      detail::raise<invalid_argument>(where, ": time column '", name, "' is not uniformly sampled: the step from data row ",
                                      i + 1, " to row ", i + 2, " is ", steps[i], " s but the median step is ", median,
                                      " s (give --fs and drop the time column, or split the recording)");
  // The mean step over the whole axis is the most accurate estimate once uniformity holds.
  return static_cast<double>(n - 1) / (t[n - 1] - t[0]);
}

StreamedTimeAxis::StreamedTimeAxis(const Eigen::Ref<const Vector>& lead, std::string name, std::string where)
    : name_(std::move(name)), where_(std::move(where)) {
  rate_ = rate_from_time_axis(lead, name_, where_);
  step_ = 1.0 / rate_;
}

void StreamedTimeAxis::check(const Eigen::Ref<const Vector>& t) {
  for (Index i = 0; i < t.size(); ++i, ++rows_) {
    if (rows_ > 0) {
      const double step = t[i] - last_;
      if (!(std::abs(step - step_) <= 1e-6 * step_))
        detail::raise<invalid_argument>(where_, ": time column '", name_, "' is not uniformly sampled: the step from data row ",
                                        rows_, " to row ", rows_ + 1, " is ", step, " s but the step of the first rows is ",
                                        step_, " s (give --fs and drop the time column, or split the recording)");
    }
    last_ = t[i];
  }
}

double sample_rate(const Recording& r, double given, std::string_view time_column, std::string_view where) {
  if (given != 0.0 && !(given > 0.0 && std::isfinite(given)))
    detail::raise<invalid_argument>(where, ": --fs must be a positive number of Hz, got ", given);
  if (given > 0.0) {
    if (r.sample_rate && std::abs(*r.sample_rate - given) > 1e-9 * given)
      detail::raise<invalid_argument>(where, ": --fs ", given, " disagrees with ", r.rate_origin, " (", *r.sample_rate,
                                      " Hz)");
    return given;
  }
  if (r.sample_rate) {
    if (!(*r.sample_rate > 0.0) || !std::isfinite(*r.sample_rate))
      detail::raise<invalid_argument>(where, ": ", r.rate_origin, " gives an invalid sampling rate ", *r.sample_rate);
    return *r.sample_rate;
  }
  if (!time_column.empty() && r.table.has(time_column))
    return rate_from_time_axis(r.table.column(time_column), time_column, where);
  detail::raise<invalid_argument>(where, ": the sampling rate is unknown: give --fs (the file has no rate and no time "
                                  "column '", time_column, "')");
}

}  // namespace phm::io
