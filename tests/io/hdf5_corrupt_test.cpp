// A corrupt HDF5 file found by fuzz_hdf5 (tests/data/io/make_corrupt_layout.py: the fuzz seed
// chunked.h5 with one byte of its dataset's layout message changed). libhdf5 1.10.8 fails to open
// the dataset and leaks the decoded message inside H5Dopen (docs/fuzzing.md, "Findings"); phm must
// still refuse the file with one clear message naming it. The leak itself is libhdf5's, suppressed by
// fuzz/lsan.supp in the sanitizer presets.
#include <phm/io.hpp>

#include <catch2/catch.hpp>

#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace fs = std::filesystem;
namespace io = phm::io;

namespace {

// `file` is refused with `message` after its name, read from its path and from memory (as `format`).
void check_refused(const fs::path& file, const std::string& message, io::Format format = io::Format::hdf5) {
  INFO(file.filename().string());
  REQUIRE_THROWS_AS(io::read_table(file, io::ReadOptions{}), phm::invalid_argument);
  REQUIRE_THROWS_WITH(io::read_table(file, io::ReadOptions{}),
                      Catch::Contains(file.filename().string() + ": " + message));
  std::ifstream in(file, std::ios::binary);
  const std::string raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::byte> bytes(raw.size());
  std::memcpy(bytes.data(), raw.data(), raw.size());
  io::ReadOptions o;
  o.format = format;
  const std::string image = "image" + file.extension().string();
  REQUIRE_THROWS_WITH(io::read_recording(bytes, o, image), Catch::Contains(image + ": " + message));
}

const fs::path fixtures = fs::path(PHM_TEST_DATA_DIR) / "io" / "hdf5";

}  // namespace

TEST_CASE("a dataset with a corrupt layout message is refused with the file and dataset named", "[io][hdf5]") {
  const fs::path file = fs::path(PHM_TEST_DATA_DIR) / "io" / "corrupt_layout.h5";
  io::ReadOptions o;
  REQUIRE_THROWS_AS(io::read_table(file, o), phm::invalid_argument);
  REQUIRE_THROWS_WITH(io::read_table(file, o), Catch::Contains("corrupt_layout.h5"));
  o.variables = {"x"};
  REQUIRE_THROWS_WITH(io::read_table(file, o),
                      Catch::Contains("corrupt_layout.h5") && Catch::Contains("cannot open dataset '/x'"));
}

// The shape of the fuzz_hdf5 timeout (fuzz/corpus/hdf5/sparse-declared-timeout): a few kB declaring
// tens of MB in chunks never written, which libhdf5 would fill and phm transpose. Refused before
// the read, naming what is declared and what is stored (make_sparse_chunks.py: 40 MB declared,
// one 800-byte chunk written).
TEST_CASE("a dataset whose declared bytes the file does not store is refused", "[io][hdf5]") {
  const fs::path file = fs::path(PHM_TEST_DATA_DIR) / "io" / "sparse_chunks.h5";
  io::ReadOptions o;
  o.variables = {"x"};
  REQUIRE_THROWS_AS(io::read_table(file, o), phm::invalid_argument);
  REQUIRE_THROWS_WITH(io::read_table(file, o),
                      Catch::Contains("sparse_chunks.h5") &&
                          Catch::Contains("dataset '/x' declares 40.0 MB but the file stores 800 bytes") &&
                          Catch::Contains("chunks never written"));
}

// The fuzz_hdf5 timeout of fuzz/corpus/hdf5/timeout-95b88b10…: a dataset of 5.6e14 x 0 elements
// (nothing stored, so no size check fires) whose declared rows phm's transpose looped over. An
// N x 0 dataset holds no channel: it is passed over, not read as the longest variable
// (make_empty_extents.py).
TEST_CASE("an N x 0 dataset holds no channel and costs nothing, whatever N it declares", "[io][hdf5]") {
  const fs::path file = fs::path(PHM_TEST_DATA_DIR) / "io" / "empty_rows.h5";
  const io::Table t = io::read_table(file, io::ReadOptions{});
  REQUIRE(t.names() == std::vector<std::string>{"x"});
  REQUIRE(t.rows() == 64);
  CHECK(t.column("x")(63) == 63.0);
}

TEST_CASE("a 0 x N dataset declaring 10^12 empty columns is refused before any column is made", "[io][hdf5]") {
  const fs::path file = fs::path(PHM_TEST_DATA_DIR) / "io" / "empty_columns.h5";
  REQUIRE_THROWS_AS(io::read_table(file, io::ReadOptions{}), phm::invalid_argument);
  REQUIRE_THROWS_WITH(io::read_table(file, io::ReadOptions{}),
                      Catch::Contains("empty_columns.h5: dataset '/wide'") && Catch::Contains("would need"));
}

// A fuzz_hdf5 finding: libhdf5 allocates a group's local heap at the size its header declares
// (malloc of 9.5e17 bytes in H5HL_protect while phm listed the links; make_corrupt_heap.py sets 2^60).
// Refused before libhdf5 opens the file, from a file and from memory, naming the heap and the sizes.
TEST_CASE("a local heap declaring more bytes than the file is refused before libhdf5 allocates it", "[io][hdf5]") {
  check_refused(fs::path(PHM_TEST_DATA_DIR) / "io" / "corrupt_heap.h5",
                "corrupt HDF5 file: the local heap at byte 680 declares 1152921504606846976 bytes of link names, the "
                "file has 4752");
}

// A fuzz_hdf5 finding (the reproducer, byte for byte; a mutation of the chunked + gzip seed): a
// compact dataset of 32 doubles storing 0 bytes and still listing the seed's filter. The filter's
// allowance (1032 x stored + 1 kB) let it pass, and libhdf5 copied from a null buffer (SIGSEGV).
// Filters apply to chunked storage only, so a compact dataset must store what it declares. The
// layout libhdf5 takes is the first: the seed's fill value message with its type changed to layout
// (version 2, compact, rank 3 in 8 bytes), whose dimensions libhdf5 decoded from past the message.
// Since phm walks the object headers first (hdf5_attribute_test.cpp), that is where it is refused.
TEST_CASE("a compact dataset storing fewer bytes than it declares is refused, whatever filters it lists",
          "[io][hdf5]") {
  const fs::path file = fs::path(PHM_TEST_DATA_DIR) / "io" / "compact_filtered.h5";
  REQUIRE_THROWS_AS(io::read_table(file, io::ReadOptions{}), phm::invalid_argument);
  REQUIRE_THROWS_WITH(io::read_table(file, io::ReadOptions{}),
                      Catch::Contains("compact_filtered.h5: corrupt HDF5 file: the object header of '/x', message of "
                                      "type 0x08 at byte 880: a field runs past its message or chunk"));
}

// A fuzz_hdf5 out-of-memory (tests/data/io/hdf5/make_chunk_claims_h5.py): 32 floats of 268,435,464
// bytes each, for which libhdf5 asked for a 2 GB conversion buffer inside H5Dread (76 s in main's
// release tool); and the same file with 8-byte floats, whose chunk index claims 160 MB stored in
// 4.5 kB, so the filtered dataset's allowance (1032 x stored) let it through. Both refused before
// H5Dread. The reproducer's layout still says 8-byte elements, which the walk refuses first (session 9);
// element_size_wide.h5 makes the two agree, for the bound on element sizes.
TEST_CASE("a dataset of oversized elements, or claiming more stored bytes than the file, is refused", "[io][hdf5]") {
  check_refused(fixtures / "element_size_oom.h5",
                "corrupt HDF5 file: the object header of '/x', message of type 0x08 at byte 936: a chunked layout "
                "whose last dimension (8) is not the size of an element (268435464 bytes)");
  check_refused(fixtures / "element_size_wide.h5",
                "dataset '/x' has elements of 268435464 bytes; phm reads integers and floats of at most 16 bytes");
  check_refused(fixtures / "chunk_claims.h5",
                "corrupt HDF5 file: dataset '/x' claims 168 MB stored in a file of 4.52 kB");
}

// Two findings of the runs with hdf5 back in the CI pass, the reproducers byte for byte: a chunked
// layout with a chunk dimension of 0 (libhdf5 divides by it in H5D__chunk_set_info under H5Dopen2:
// SIGFPE, main's phm exits 136), and a local heap whose three reserved bytes are not zero, which
// the heap check passed over although libhdf5 reads it and allocated its 1.1e19 declared bytes.
TEST_CASE("a zero chunk dimension, and a local heap with non-zero reserved bytes, are refused", "[io][hdf5]") {
  check_refused(fixtures / "chunk_dim_zero.h5",
                "corrupt HDF5 file: the object header of '/x', message of type 0x08 at byte "
                "936: a chunk dimension of 0");
  check_refused(fixtures / "heap_reserved.h5",
                "corrupt HDF5 file: the local heap at byte 680 declares 11227082719138713760 "
                "bytes of link names, the file has 4634");
}

// A fuzz_hdf5 stack overflow (the reproducer, seed 7 of the 200,000-run run): the group
// /bearing1/acc links to itself and its header counts one link, so libhdf5's H5Lvisit does not
// remember it and recurses until the stack overflows (main's phm never ends: killed after 20 s).
// The reproducer's /bearing1/acc shares its parent's B-tree, which the group B-tree walk refuses
// first; selfref_count1.h5 (make_btree_h5.py) is the same cycle through a link to the group
// itself, refused at 64 levels, while the valid cycle it was made from (link count 2) reads.
TEST_CASE("a group linked into itself is refused at 64 levels instead of recursing without end", "[io][hdf5]") {
  check_refused(fixtures / "link_cycle.h5",
                "corrupt HDF5 file: the object header of '/bearing1/acc', message of type 0x11 at byte 1848: "
                "the group B-tree reaches its node at byte 840 twice");
  check_refused(fixtures / "selfref_count1.h5",
                "corrupt HDF5 file: groups nested more than 64 deep at '/bearing1/self/self/self/self/self");
  const io::Table t = io::read_table(fixtures / "selfref.h5", io::ReadOptions{});
  REQUIRE(t.names() == std::vector<std::string>{"x"});
  CHECK(t.column("x")(3) == 3.0);
}

// A group's B-tree and symbol table nodes are walked before libhdf5 iterates them
// (make_btree_h5.py: 12 links with K = 1, a B-tree ten levels deep). Main's tool crashed on
// btree_self.h5 (the root listing itself: SIGSEGV, a stack overflow in libhdf5), and read
// snod_symbols.h5 (3 links in a node libhdf5 allocates for 2: a write past its array that ASan cannot
// see inside the uninstrumented library), snod_name.h5 and btree_level.h5 without complaint.
TEST_CASE("hdf5: a group B-tree that loops, skips levels, or overfills its nodes is refused; a deep valid one reads",
          "[io][hdf5]") {
  const std::string at = "corrupt HDF5 file: the object header of '/', message of type 0x11 at byte 112: ";
  check_refused(fixtures / "btree_self.h5", at + "the group B-tree reaches its node at byte 136 twice");
  check_refused(fixtures / "btree_level.h5",
                at + "the group B-tree node at byte 10112 has level 8, its parent's children have level 4");
  check_refused(fixtures / "btree_entries.h5",
                at + "the group B-tree node at byte 136 lists 3 children, at most 2K = 2");
  check_refused(fixtures / "snod_symbols.h5", at + "the symbol table node at byte 232 holds 3 links, at most 2K = 2");
  check_refused(fixtures / "snod_name.h5", at + "link 0 of the symbol table node at byte 232 has its name at offset "
                                                "1000000, which does not end within the 176-byte local heap");
  // A node the walk passes but libhdf5 refuses (its version): H5Lvisit fails part way, which main's tool
  // took for the end of the listing ("no dataset named '/d05' ... (present: )" on a damaged file).
  check_refused(
      fixtures / "snod_version.h5",
      "corrupt HDF5 file: libhdf5 cannot list its groups after 7 links (a group's index or names are damaged)");
  const io::Table t = io::read_table(fixtures / "group_btree.h5", io::ReadOptions{});
  REQUIRE(t.names().size() == 12);
  for (int k = 0; k < 12; ++k) {
    const std::string name = (k < 10 ? "d0" : "d") + std::to_string(k);
    CHECK(t.column(name)(0) == static_cast<double>(k));
    CHECK(t.column(name)(1) == static_cast<double>(k) + 0.5);
  }
}

// A fuzz_hdf5 heap-buffer-overflow (the reproducer, seed 3): a gzip dataset whose chunks declare 72
// elements (576 bytes) and inflate to 63 or 64; libhdf5 copied whole chunks out of the shorter buffer in
// H5D__select_read. phm inflates every chunk of a deflate pipeline first (main's phm read it).
TEST_CASE("a compressed chunk that inflates to fewer bytes than a chunk is refused before H5Dread", "[io][hdf5]") {
  check_refused(fixtures / "chunk_inflate.h5",
                "corrupt HDF5 file: chunk 0 of dataset '/x' holds 64 bytes once inflated, its chunks are 576");
}

// A fuzz_hdf5 out-of-memory (the campaign of 2026-12-17, seed 31, after 176,040 executions; the
// reproducer byte for byte): the root group's local heap has one free block, which names itself as
// the next. libhdf5 follows the list without looking back and allocated 32 bytes per step (1 GB in
// 33.5 million steps; main's tool did not end in 120 s). A valid list of three blocks out of offset
// order (make_heap_free_list_h5.py) still reads.
TEST_CASE("a local heap whose free list returns to an earlier block is refused; a valid list reads", "[io][hdf5]") {
  check_refused(fixtures / "heap_free_cycle.h5",
                "corrupt HDF5 file: the free list of the local heap at byte 680 returns to an earlier block");
  const io::Table t = io::read_table(fixtures / "heap_free_list.h5", io::ReadOptions{});
  REQUIRE(t.names() == std::vector<std::string>{"alpha_long_name_1", "charlie_long_name_3", "echo_long_name_5"});
  for (phm::Index i = 0; i < 8; ++i) {
    CHECK(t.column("charlie_long_name_3")(i) == static_cast<double>(i) + 20.0);
    CHECK(t.column("echo_long_name_5")(i) == static_cast<double>(i) + 40.0);
  }
}

// The chunk index of layouts 1-3 is a version 1 B-tree too (node type 1), walked the same way before
// H5Dopen: chunk_btree_self.h5 (make_btree_h5.py, 200 chunks of 2 values) lists its root as a child,
// on which main's tool crashed (SIGSEGV, the stack overflowing in libhdf5); the valid file reads.
TEST_CASE("hdf5: a chunk B-tree that loops is refused; a valid two-level one reads", "[io][hdf5]") {
  check_refused(fixtures / "chunk_btree_self.h5",
                "corrupt HDF5 file: the object header of '/x' (byte 1400): the chunk B-tree reaches its node at byte "
                "1400 twice");
  const io::Table t = io::read_table(fixtures / "chunk_btree.h5", io::ReadOptions{});
  REQUIRE(t.rows() == 400);
  for (phm::Index i = 0; i < 400; ++i) CHECK(t.column("x")(i) == static_cast<double>(i));
}

// libmatio reads a MATLAB v7.3 file through libhdf5 with no callback before each step, so the walk
// covers every object reachable from the root before libmatio opens it (make_mat73_walk.py). Main's
// tool crashed on the looping chunk B-tree (SIGSEGV) and did not end on the looping heap free list.
TEST_CASE("MATLAB v7.3: the HDF5 walk runs before libmatio; loops in a nested object are refused", "[io][hdf5][mat]") {
  check_refused(
      fixtures / "mat73_chunk_loop.mat",
      "corrupt HDF5 file: the object header of '/X105_DE_time' (byte 1912): the chunk B-tree reaches its node "
      "at byte 1912 twice",
      io::Format::mat);
  check_refused(fixtures / "mat73_heap_loop.mat",
                "corrupt HDF5 file: the free list of the local heap at byte 1192 returns to an earlier "
                "block",
                io::Format::mat);
  const io::Table t = io::read_table(fixtures / "mat73_chunked.mat", io::ReadOptions{});
  REQUIRE(t.rows() == 400);
  for (phm::Index i = 0; i < 400; ++i) CHECK(t.column("X105_DE_time")(i) == static_cast<double>(i));
}

// A fuzz_hdf5 heap-buffer-overflow (the campaign of 2026-12-17, seed 33, after 677,316 executions;
// the reproducer byte for byte): the seed chunked.h5 with its filter pipeline message mutated away,
// so its gzip chunks (59-75 bytes stored) became the chunks of an unfiltered dataset (64 bytes each).
// libhdf5 read a chunk into a buffer of its stored size and copied 64 bytes out of it (in
// H5D__select_read); main's release tool read the file and printed features of garbage (1e156).
TEST_CASE("hdf5: an unfiltered dataset's chunks must be stored whole", "[io][hdf5]") {
  check_refused(fixtures / "chunk_unfiltered_size.h5",
                "corrupt HDF5 file: the object header of '/x' (byte 1400): chunk 0 of the chunk B-tree node at byte "
                "1400 is stored in 70 bytes; the dataset has no filters and its chunks are 64");
}

// A fuzz_hdf5 SIGFPE (the campaign of 2026-12-17, seed 36, after 1,649,797 executions; the reproducer
// byte for byte): chunk_btree.h5 with its dataset's float datatype declaring 0 bytes. libhdf5 divides
// by the element size when it fills a read (H5D__fill_init under H5Dread); main's tool exited 136.
TEST_CASE("hdf5: a datatype of 0 bytes is refused before libhdf5 divides by it", "[io][hdf5]") {
  check_refused(
      fixtures / "datatype_size_zero.h5",
      "corrupt HDF5 file: the object header of '/x', message of type 0x03 at byte 848: a datatype of 0 bytes");
}

// A fuzz_hdf5 SIGFPE (the campaign of 2026-12-17, seed 37, after 2,360,229 executions; the reproducer
// byte for byte, make_shared_flag_h5.py): a layout message flagged shared hid its chunk dimension of 0
// from the walk, which took the body for a reference elsewhere; libhdf5 shares no layout, reads the
// body as the layout and divides by the 0 (H5D__chunk_set_info under H5Dopen2; main's tool exited
// 136). The same flag on a continuation must not hide the chunk it names either.
TEST_CASE("hdf5: the shared flag hides nothing on a message libhdf5 cannot share", "[io][hdf5]") {
  check_refused(fixtures / "layout_shared_flag.h5",
                "corrupt HDF5 file: the object header of '/x', message of type 0x08 at byte 936: a chunk "
                "dimension of 0");
  check_refused(fixtures / "continuation_shared.h5",
                "corrupt HDF5 file: the object header of '/bearing1/acc' (byte 1848): continuation chunks that "
                "overlap or loop");
}

// A fuzz_hdf5 heap-buffer-overflow (session 9, seed 41, after 77,499 executions; the reproducer byte
// for byte): chunk_unfiltered_size.h5 with the layout's last chunk dimension, the element size, set
// to 0x4f000008 for 8-byte doubles. The product of the dimensions passed the walk's 4 GB bound, so
// the chunks stored short were not compared with a chunk's 64 bytes, and libhdf5, which takes the
// dimension on trust, copied past a chunk's buffer in H5D__select_read.
TEST_CASE("hdf5: a chunked layout's last dimension must be the element size", "[io][hdf5]") {
  check_refused(fixtures / "chunk_element_size.h5",
                "corrupt HDF5 file: the object header of '/x', message of type 0x08 at byte 936: a chunked layout "
                "whose last dimension (1325400072) is not the size of an element (8 bytes)");
}

// A fuzz_hdf5 heap-buffer-overflow (session 9, seed 42, after 706,132 executions; the reproducer byte
// for byte, chunk_fletcher_only.h5): a gzip dataset whose filter became fletcher32 alone and whose
// chunk dimension became 0x0b000008 (a 1.5 GB chunk for 75 stored bytes). The chunk check ran only
// for pipelines with deflate, so libhdf5 copied a chunk out of a 75-byte buffer (H5D__select_read).
// Now every pipeline of deflate, shuffle and fletcher32 is checked; without deflate the sizes alone
// tell (fletcher_short.h5, make_filters_h5.py: a valid file with one chunk key 8 bytes short). The
// reproducer itself is now refused earlier, by the walk's bound on a chunk's size (below).
TEST_CASE("hdf5: chunks of a pipeline without deflate are checked too", "[io][hdf5]") {
  check_refused(fixtures / "chunk_fletcher_only.h5",
                "corrupt HDF5 file: the object header of '/x', message of type 0x08 at byte 936: chunks of "
                "1476395072 bytes for a dataset of 256 bytes in a file of 5961");
  check_refused(fixtures / "fletcher_short.h5",
                "corrupt HDF5 file: chunk 0 of dataset '/x' holds 1016 bytes once its filters are undone, its chunks "
                "are 1024");
}

// A fuzz_hdf5 out-of-memory (session 9, seed 43, after 3,811,774 executions; the reproducer byte for
// byte, chunk_oversized.h5): the gzip dataset of 32 doubles with chunks of 184,549,384 elements and
// a chunk B-tree listing none. libhdf5 allocates a whole chunk (1.5 GB) to fill a read of chunks never
// written. A chunk may be as large as the dataset, as 1032 x the file or 64 MiB, whichever is largest.
TEST_CASE("hdf5: a chunk far larger than the dataset and the file is refused before libhdf5 allocates it",
          "[io][hdf5]") {
  check_refused(fixtures / "chunk_oversized.h5",
                "corrupt HDF5 file: the object header of '/x', message of type 0x08 at byte 936: chunks of "
                "1476395072 bytes for a dataset of 256 bytes in a file of 3792 (libhdf5 allocates a whole chunk "
                "to read any part of it)");
}
