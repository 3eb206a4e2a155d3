// Internal to src/io: phm's walk of an HDF5 file's metadata, before libhdf5 reads it (hdf5.cpp, and
// mat.cpp for MATLAB v7.3 files, which libmatio opens through libhdf5). Pure byte parsing, no
// libhdf5: the HDF5 file format specification's sections are cited at each structure.
#pragma once

#include <phm/core/error.hpp>
#include <phm/core/limits.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace phm::io::detail {

// libhdf5 1.10.8 decodes an object header's messages without comparing the sizes they declare with
// the message that holds them (the fuzz_hdf5 use-after-free: an attribute message of 64 bytes whose
// dataspace claims 264, so H5Aexists copied the attribute's value from 192 bytes past the header's
// chunk, out of a buffer libhdf5 had freed). So phm walks every object header before libhdf5 reads
// it, as the HDF5 file format specification lays it out (IV.A.1: version 1 and 2 prefixes, messages,
// continuation chunks), and checks that each chunk lies in the file, each message in its chunk, and
// what libhdf5 decodes of the messages it reads for phm (dataspace, datatype, attribute) in the
// message; a group's symbol table names its local heap, whose declared size is checked too (III.D).
class H5HeaderCheck {
 public:
  H5HeaderCheck(std::string_view bytes, const std::string& where) : b_(bytes), where_(where) {
    for (std::size_t at = 0; at + 16 <= b_.size(); at = at == 0 ? 512 : 2 * at)
      if (b_.substr(at, 8) == std::string_view("\x89HDF\r\n\x1a\n", 8)) {
        superblock(at);
        break;
      }
  }
  /// False without a superblock phm can read (libhdf5 then refuses the file itself).
  [[nodiscard]] bool usable() const { return offsets_ != 0; }
  [[nodiscard]] std::uint64_t root() const { return root_; }
  [[nodiscard]] double file_size() const { return static_cast<double>(b_.size()); }
  [[nodiscard]] const std::string& where() const { return where_; }

  /// Checks the object header at `address` (relative to the superblock) of the object `name`.
  void object(std::uint64_t address, const std::string& name) {
    if (!checked_.insert(address).second) return;  // another link to an object already walked
    name_ = name;
    message_type_ = -1;
    filtered_ = false;
    chunk_index_ = {};
    element_size_ = 0, chunk_element_ = {}, elements_ = -1;
    const std::size_t at = absolute(address, 16, "its object header");
    if (b_.substr(at, 4) == "OHDR") {
      header_v2(at);
    } else {
      if (static_cast<unsigned char>(b_[at]) != 1) fail(at, "unknown object header version");
      // Version 1: version, reserved, message count (2), reference count (4), chunk size (4), padding.
      std::vector<std::pair<std::size_t, std::size_t>> chunks{
          {at + 16, span(at + 16, u(at + 8, 4), "its first chunk")}};
      walk(chunks, 1);
    }
    chunk_element_size();
    chunk_size_bound();
    // The chunk index once the whole header is known: whether a filter pipeline sizes the chunks.
    if (chunk_index_.address != 0)
      btree(chunk_index_.address, 1, chunk_index_.key, -1, Heap{}, filtered_ ? 0 : chunk_index_.bytes);
  }

  /// Checks every object reachable from the root by hard links, one at a time from a work list (no
  /// recursion, each object once): the groups' symbol tables (their B-trees) and link messages name
  /// the children. For a reader that lets libhdf5 list
  /// the file on its own (libmatio on MATLAB v7.3 files), where no callback comes before each step.
  /// Links in dense storage (a fractal heap, newer format) are not followed.
  void everything() {
    follow_ = true;
    pending_.emplace_back(root_, "/");
    while (!pending_.empty()) {
      auto [address, name] = std::move(pending_.back());
      pending_.pop_back();
      object(address, name);
    }
  }

 private:
  std::string_view b_;
  const std::string& where_;
  std::string name_;
  std::size_t start_ = 0, offsets_ = 0, lengths_ = 0;
  // The version 1 B-trees' K values: groups' leaf and internal nodes, chunk indexes (superblocks 0 and 1; 0: unknown)
  std::size_t leaf_k_ = 0, internal_k_ = 0, chunk_k_ = 0;
  std::uint64_t root_ = 0;
  std::set<std::uint64_t> checked_;   // the object headers walked so far
  std::set<std::size_t> tree_nodes_;  // the version 1 B-tree and symbol table nodes walked so far
  // The object being walked: a filter pipeline message seen; its layout's chunk B-tree, walked after
  // the header (address 0: none; bytes 0: chunk size not checked).
  bool filtered_ = false;
  struct ChunkIndex {
    std::uint64_t address = 0;
    std::size_t key = 0, bytes = 0;
  } chunk_index_;
  // The size its datatype message declares (0: none met, or shared) and its chunked layout's last
  // dimension with the layout message's byte (value 0: none), compared once the header is known.
  std::uint64_t element_size_ = 0;
  struct {
    std::size_t at = 0;
    std::uint64_t value = 0;
    double bytes = 0;  // the product of every chunk dimension
  } chunk_element_;
  double elements_ = -1;  // the elements its dataspace message declares (-1: none met, or shared)
  bool follow_ = false;  // everything(): children are queued in pending_ as links are met
  std::vector<std::pair<std::uint64_t, std::string>> pending_;

  // The message being checked (its header's byte and type), for the refusal; -1 between messages.
  std::size_t message_at_ = 0;
  int message_type_ = -1;

  [[noreturn]] void fail(std::size_t at, std::string_view what) const {
    char type[8];
    std::snprintf(type, sizeof type, "0x%02x", message_type_ & 0xff);
    if (message_type_ < 0)
      phm::detail::raise<invalid_argument>(where_, ": corrupt HDF5 file: the object header of '", name_, "' (byte ", at,
                                           "): ", what);
    phm::detail::raise<invalid_argument>(where_, ": corrupt HDF5 file: the object header of '", name_,
                                         "', message of type ", type, " at byte ", message_at_, ": ", what);
  }
  // Little-endian unsigned of n bytes at `at`, which must lie before `end`.
  [[nodiscard]] std::uint64_t u(std::size_t at, std::size_t n, std::size_t end = SIZE_MAX) const {
    if (end > b_.size()) end = b_.size();
    if (at > end || n > end - at) fail(at, "a field runs past its message or chunk");
    std::uint64_t v = 0;
    for (std::size_t k = n; k-- > 0;) v = v << 8 | static_cast<unsigned char>(b_[at + k]);
    return v;
  }
  void superblock(std::size_t at) {
    const unsigned version = static_cast<unsigned char>(b_[at + 8]);
    const std::size_t o =
        version < 2 ? static_cast<unsigned char>(b_[at + 13]) : static_cast<unsigned char>(b_[at + 9]);
    const std::size_t l =
        version < 2 ? static_cast<unsigned char>(b_[at + 14]) : static_cast<unsigned char>(b_[at + 10]);
    if ((o != 2 && o != 4 && o != 8) || (l != 2 && l != 4 && l != 8) || version > 3) return;
    // The root group's object header address: in the root symbol table entry after the four
    // addresses (versions 0 and 1, which has 4 more bytes before them), or the fourth address (2, 3).
    const std::size_t root_field = version == 0   ? at + 24 + 4 * o + o
                                   : version == 1 ? at + 28 + 4 * o + o
                                                  : at + 12 + 3 * o;
    if (root_field + o > b_.size()) return;
    start_ = at, offsets_ = o, lengths_ = l;
    if (version < 2) {
      leaf_k_ = static_cast<std::size_t>(u(at + 16, 2)), internal_k_ = static_cast<std::size_t>(u(at + 18, 2));
      chunk_k_ = version == 1 ? static_cast<std::size_t>(u(at + 24, 2)) : 32;  // 32: libhdf5's default, not stored
    }
    root_ = u(root_field, o);
  }
  // The absolute byte of a relative address, with n bytes after it in the file (libhdf5 takes the
  // superblock's position as the base address).
  [[nodiscard]] std::size_t absolute(std::uint64_t address, std::uint64_t n, std::string_view what) const {
    if (address > b_.size() - start_ || n > b_.size() - start_ - address)
      phm::detail::raise<invalid_argument>(where_, ": corrupt HDF5 file: ", what, " of '", name_, "' at address ",
                                           address, " runs past the end of the file (", b_.size(), " bytes)");
    return start_ + static_cast<std::size_t>(address);
  }
  [[nodiscard]] std::size_t span(std::size_t at, std::uint64_t n, std::string_view what) const {
    if (at > b_.size() || n > b_.size() - at)
      fail(at, std::string(what) + " of " + std::to_string(n) + " bytes runs past the end of the file");
    return at + static_cast<std::size_t>(n);
  }

  void header_v2(std::size_t at) {
    if (u(at + 4, 1) != 2) fail(at, "unknown object header version");
    const auto flags = static_cast<unsigned>(u(at + 5, 1));
    std::size_t p = at + 6 + (flags & 0x20 ? 16 : 0) + (flags & 0x10 ? 4 : 0);
    const std::size_t width = std::size_t{1} << (flags & 3);
    const std::uint64_t size = u(p, width);
    p += width;
    std::vector<std::pair<std::size_t, std::size_t>> chunks{{p, span(p, size, "its first chunk")}};
    (void)span(chunks[0].second, 4, "its first chunk's checksum");
    walk(chunks, flags & 0x04 ? 2 : 0);
  }

  // The messages of every chunk, continuation chunks appended as they are met. `layout` 1 is a
  // version 1 header (8-byte message headers, 8-byte aligned), else version 2 with `layout` extra
  // bytes of creation order per message header.
  void walk(std::vector<std::pair<std::size_t, std::size_t>>& chunks, std::size_t layout) {
    const bool v1 = layout == 1;
    const std::size_t head = v1 ? 8 : 4 + layout;
    std::size_t walked = 0;
    for (std::size_t c = 0; c < chunks.size(); ++c) {
      // The chunks of a header do not overlap, so they add up to at most the file: a continuation
      // back into a chunk already walked (a loop) is refused instead of walked again and again.
      walked += chunks[c].second - chunks[c].first;
      if (c > 4096 || walked > b_.size()) fail(chunks[c].first, "continuation chunks that overlap or loop");
      for (std::size_t p = chunks[c].first, end = chunks[c].second; end - p >= head;) {
        const auto type = static_cast<unsigned>(v1 ? u(p, 2) : u(p, 1));
        const std::size_t size = static_cast<std::size_t>(v1 ? u(p + 2, 2) : u(p + 1, 2));
        const auto flags = static_cast<unsigned>(v1 ? u(p + 4, 1) : u(p + 3, 1));
        const std::size_t body = p + head;
        if (size > end - body)
          fail(p, "a message of " + std::to_string(size) + " bytes runs past its chunk (" + std::to_string(end - body) +
                      " bytes left)");
        message_at_ = p, message_type_ = static_cast<int>(type);
        message(type, flags, body, body + size, v1, chunks);
        message_type_ = -1;
        p = body + size;
      }
    }
  }

  [[nodiscard]] static bool shareable(unsigned type) {
    return type == 0x01 || type == 0x03 || type == 0x04 || type == 0x05 || type == 0x0B || type == 0x0C;
  }
  void message(unsigned type, unsigned flags, std::size_t p, std::size_t end, bool v1,
               std::vector<std::pair<std::size_t, std::size_t>>& chunks) {
    if (type == 0x0B) filtered_ = true;  // shared or not, the chunks are stored filtered
    // Shared: the body refers to the message elsewhere (IV.A.2.a). libhdf5 1.10.8 honours the flag only
    // for the classes it can share (dataspace, datatype, both fill values, filter pipeline,
    // attribute) and decodes any other message's body as the message itself (fuzz_hdf5: a layout
    // flagged shared hid a chunk dimension of 0 from this walk, an FPE in H5D__chunk_set_info).
    if ((flags & 0x02) != 0 && shareable(type)) {
      (void)u(p, 2 + offsets_, end);
      return;
    }
    switch (type) {
      case 0x01:
        elements_ = dataspace(p, end);
        break;
      case 0x03:
        element_size_ = datatype(p, end, 0).size;
        break;
      case 0x04:  // old fill value: size, value
        (void)u(p + 4, static_cast<std::size_t>(u(p, 4, end)), end);
        break;
      case 0x05:
        fill_value(p, end);
        break;
      case 0x08:
        layout(p, end);
        break;
      case 0x0B:
        filter_pipeline(p, end);
        break;
      case 0x0C:
        attribute(p, end);
        break;
      case 0x10: {  // continuation: offset and length of the next chunk
        const std::uint64_t address = u(p, offsets_, end), length = u(p + offsets_, lengths_, end);
        const std::size_t at = absolute(address, length, "a continuation chunk");
        if (v1) {
          chunks.emplace_back(at, at + static_cast<std::size_t>(length));
        } else {
          if (length < 8 || b_.substr(at, 4) != "OCHK") fail(at, "a continuation chunk without its signature");
          chunks.emplace_back(at + 4, at + static_cast<std::size_t>(length) - 4);
        }
        break;
      }
      case 0x06:  // a link of a compact group (newer format)
        link(p, end);
        break;
      case 0x11: {  // symbol table: B-tree, then local heap (IV.A.2.r)
        const Heap heap = local_heap(u(p + offsets_, offsets_, end));
        btree(u(p, offsets_, end), 0, lengths_, -1, heap);
        break;
      }
      default:
        break;
    }
  }

  // III.D: "HEAP", version 0, three reserved bytes, the data segment's size, the free list's offset,
  // the data segment's address. libhdf5 allocates the declared size before reading it.
  struct Heap {
    std::size_t data = 0, size = 0;  // the data segment's first byte and size; size 0: not a heap phm reads
  };
  Heap local_heap(std::uint64_t address) {
    const std::size_t at = absolute(address, 8 + 2 * lengths_ + offsets_, "the local heap");
    // libhdf5 checks the signature and the version, not the reserved bytes (fuzz_hdf5: "HEAP", 0, then
    // 0x00 0x00 0xf3 and a size of 1.1e19); without them it refuses the heap itself.
    if (b_.substr(at, 4) != "HEAP" || b_[at + 4] != '\0') return {};
    const std::uint64_t size = u(at + 8, lengths_);
    if (size > b_.size())
      phm::detail::raise<invalid_argument>(where_, ": corrupt HDF5 file: the local heap at byte ", at, " declares ",
                                           size, " bytes of link names, the file has ", b_.size());
    const std::size_t data = absolute(u(at + 8 + 2 * lengths_, offsets_), size, "the local heap's data segment");
    free_list(at, data, static_cast<std::size_t>(size), u(at + 8 + lengths_, lengths_));
    return {data, static_cast<std::size_t>(size)};
  }

  // III.A.1: a version 1 B-tree node: "TREE", node type (0: a group's links, 1: a dataset's chunks),
  // level, entries used (2), left and right siblings, then keys and children alternately. libhdf5
  // 1.10.8 descends into every child without comparing its level with its parent's, so a level-1 node
  // listing itself as a child recursed until the stack overflowed (SIGSEGV; crafted from h5py files of
  // 600 links and of 200 chunks). A node's children must have its level minus one, which makes every
  // path end; a node reached twice (a cycle or a shared subtree, which libhdf5 would walk again and
  // again) is refused, and so is a node with more entries than 2K (the superblock's K, where known).
  // The children of level 0 are symbol table nodes (groups) or chunks (not walked). `key`: the bytes
  // of a key, a heap offset (one length) for a group; for chunks their size (4), filter mask (4) and
  // one 8-byte offset per layout dimension (the dataset's rank plus one).
  // `chunk_bytes` (chunks of an unfiltered dataset): the size every chunk key must state.
  void btree(std::uint64_t address, unsigned type, std::size_t key, int level_expected, const Heap& heap,
             std::size_t chunk_bytes = 0) {
    const char* tree = type == 0 ? "the group B-tree" : "the chunk B-tree";
    const std::size_t at =
        absolute(address, 8 + 2 * offsets_, type == 0 ? "a group B-tree node" : "a chunk B-tree node");
    if (b_.substr(at, 4) != "TREE" || u(at + 4, 1) != type) return;  // libhdf5 refuses the node itself
    if (!tree_nodes_.insert(at).second)
      fail(at, std::string(tree) + " reaches its node at byte " + std::to_string(at) + " twice");
    const auto level = static_cast<int>(u(at + 5, 1));
    const auto entries = static_cast<std::size_t>(u(at + 6, 2)), k = type == 0 ? internal_k_ : chunk_k_;
    if (level_expected >= 0 && level != level_expected)
      fail(at, std::string(tree) + " node at byte " + std::to_string(at) + " has level " + std::to_string(level) +
                   ", its parent's children have level " + std::to_string(level_expected));
    if (k != 0 && entries > 2 * k)
      fail(at, std::string(tree) + " node at byte " + std::to_string(at) + " lists " + std::to_string(entries) +
                   " children, at most 2K = " + std::to_string(2 * k));
    if (level == 0 && type == 1) return unfiltered_chunk_sizes(at, key, entries, chunk_bytes);
    for (std::size_t i = 0, p = at + 8 + 2 * offsets_ + key; i < entries; ++i, p += offsets_ + key) {
      const std::uint64_t child = u(p, offsets_);
      if (level > 0)
        btree(child, type, key, level - 1, heap, chunk_bytes);
      else
        symbol_node(child, heap);
    }
  }

  // III.C: "SNOD", version 1, reserved, the number of symbols (2), then the entries: the link name's
  // offset in the group's local heap, the object header's address, cache type (4), reserved (4) and a
  // 16-byte scratch pad. At most 2K entries (leaf K), all in the file; each name must start inside the
  // heap's data segment and end there (libhdf5 copies it up to its terminating zero).
  void symbol_node(std::uint64_t address, const Heap& heap) {
    const std::size_t at = absolute(address, 8, "a symbol table node");
    if (b_.substr(at, 4) != "SNOD") return;  // libhdf5 refuses the node itself
    if (!tree_nodes_.insert(at).second)
      fail(at, "the group B-tree reaches the symbol table node at byte " + std::to_string(at) + " twice");
    const auto symbols = static_cast<std::size_t>(u(at + 6, 2)), entry = 2 * offsets_ + 24;
    if (leaf_k_ != 0 && symbols > 2 * leaf_k_)
      fail(at, "the symbol table node at byte " + std::to_string(at) + " holds " + std::to_string(symbols) +
                   " links, at most 2K = " + std::to_string(2 * leaf_k_));
    (void)span(at + 8, symbols * entry, "the symbol table node's entries");
    if (heap.size == 0) return;
    for (std::size_t i = 0; i < symbols; ++i) {
      const std::uint64_t name = u(at + 8 + i * entry, offsets_);
      if (name >= heap.size || b_.substr(heap.data + name, heap.size - name).find('\0') == std::string_view::npos)
        fail(at, "link " + std::to_string(i) + " of the symbol table node at byte " + std::to_string(at) +
                     " has its name at offset " + std::to_string(name) + ", which does not end within the " +
                     std::to_string(heap.size) + "-byte local heap");
      if (follow_)
        pending_.emplace_back(u(at + 8 + i * entry + offsets_, offsets_), child(b_.data() + heap.data + name));
    }
  }
  [[nodiscard]] std::string child(std::string_view link) const {
    return (name_ == "/" ? std::string() : name_) + "/" + std::string(link.substr(0, 200));
  }

  // IV.A.2.g, version 1: flags, the link type if flag 0x08 (0 = hard), the creation order if 0x04, the
  // name's character set if 0x10, the name's length in 1 << (flags & 3) bytes, the name, then for a
  // hard link the object's address.
  void link(std::size_t p, std::size_t end) {
    if (u(p, 1, end) != 1) fail(p, "a link message of unknown version");
    const auto flags = static_cast<unsigned>(u(p + 1, 1, end));
    std::size_t q = p + 2;
    const auto type = (flags & 0x08) != 0 ? u(q++, 1, end) : 0;
    q += (flags & 0x04) != 0 ? 8 : 0;
    q += (flags & 0x10) != 0 ? 1 : 0;
    const std::size_t width = std::size_t{1} << (flags & 3);
    const std::uint64_t length = u(q, width, end);
    q += width;
    if (length == 0 || length > end - std::min(q, end)) fail(p, "a link name that runs past its message");
    const std::string_view name = b_.substr(q, static_cast<std::size_t>(length));
    q += static_cast<std::size_t>(length);
    if (type == 0) {
      const std::uint64_t address = u(q, offsets_, end);
      if (follow_) pending_.emplace_back(address, child(name));
    }
  }

  // III.D: the heap's free blocks, each starting with the offset of the next (1 ends the list, as
  // libhdf5 writes it) and its own size. libhdf5 (H5HL__fl_deserialize) reads both lengths of a block
  // before checking that the block fits the segment, and follows the offsets without looking back, so
  // a list that returns to an earlier block made it allocate 32 bytes per step until memory ran out
  // (fuzz_hdf5, 2026-12-17: 1 GB in 33.5 million steps from a 3.8 kB file, main's tool never ended).
  // Blocks of a valid list are disjoint and at least 2 lengths long, so there are at most
  // size / (2 lengths) of them; a longer walk is a cycle.
  void free_list(std::size_t heap_at, std::size_t data, std::size_t size, std::uint64_t block) {
    const std::size_t entry = 2 * lengths_;
    for (std::size_t steps = 0; block != 1; ++steps) {
      if (block >= size || size - block < entry)
        phm::detail::raise<invalid_argument>(where_, ": corrupt HDF5 file: the local heap at byte ", heap_at,
                                             " has a free block at offset ", block, " of its ", size,
                                             "-byte data segment");
      if (steps == size / entry)
        phm::detail::raise<invalid_argument>(where_, ": corrupt HDF5 file: the free list of the local heap at byte ",
                                             heap_at, " returns to an earlier block");
      block = u(data + static_cast<std::size_t>(block), lengths_);
    }
  }

  // IV.A.2.f: versions 1 and 2 (allocation and write times, "defined", then the size and the value,
  // always in version 1), version 3 (flags; size and value if flag 0x20 says defined).
  void fill_value(std::size_t p, std::size_t end) {
    const auto version = u(p, 1, end);
    std::size_t size_at = 0;
    if (version == 1 || (version == 2 && u(p + 3, 1, end) != 0)) size_at = p + 4;
    if (version == 3 && (u(p + 1, 1, end) & 0x20) != 0) size_at = p + 2;
    if (size_at != 0) (void)u(size_at + 4, static_cast<std::size_t>(u(size_at, 4, end)), end);
  }

  // IV.A.2.i: the storage of a dataset's values. Versions 1 and 2: rank, class, 5 reserved bytes, an
  // address unless compact, rank 4-byte dimensions, (compact) the size and the values. Version 3:
  // class, then compact (size, values), contiguous (address, size) or chunked (rank, address, rank
  // 4-byte dimensions). Version 4 adds chunk indexes to chunked storage.
  void layout(std::size_t p, std::size_t end) {
    const auto version = u(p, 1, end);
    if (version < 3) {
      const auto rank = u(p + 1, 1, end), cls = u(p + 2, 1, end);
      const std::size_t dims = p + 8 + (cls == 0 ? 0 : offsets_), q = dims + 4 * static_cast<std::size_t>(rank);
      if (cls == 0)
        (void)u(q + 4, static_cast<std::size_t>(u(q, 4, end)), end);
      else if (cls == 2)
        chunk_dims(dims, rank, 4, end), chunk_tree(u(p + 8, offsets_, end), rank, 0);
      else
        (void)u(p, q - p, end);
      return;
    }
    const auto cls = u(p + 1, 1, end);
    const std::size_t q = p + 2;
    if (cls == 0) (void)u(q + 2, static_cast<std::size_t>(u(q, 2, end)), end);
    if (cls == 1) (void)u(q, offsets_ + lengths_, end);
    if (cls == 2 && version == 3) {
      chunk_dims(q + 1 + offsets_, u(q, 1, end), 4, end);
      // A chunk's size: the product chunk_dims() just took (the last dimension being the element
      // size); not checked if it passes 4 GB.
      const double bytes = chunk_element_.bytes;
      chunk_tree(u(q + 1, offsets_, end), u(q, 1, end), bytes < 4294967296.0 ? static_cast<std::size_t>(bytes) : 0);
    }
    if (cls == 2 && version > 3) chunk_index(q, end);
  }
  // A chunk's dimensions (the last is the element size): libhdf5 divides the dataset's extent by
  // them (fuzz_hdf5: a zero one, an FPE in H5D__chunk_set_info under H5Dopen2).
  void chunk_dims(std::size_t at, std::uint64_t rank, std::size_t width, std::size_t end) {
    if (rank < 1 || rank > 33) fail(at, "a chunked layout of rank " + std::to_string(rank));
    for (std::size_t k = 0; k < rank; ++k)
      if (u(at + k * width, width, end) == 0) fail(at, "a chunk dimension of 0");
    double bytes = 1;
    for (std::size_t k = 0; k < rank; ++k) bytes *= static_cast<double>(u(at + k * width, width, end));
    chunk_element_ = {message_at_, u(at + (rank - 1) * width, width, end), bytes};
  }
  // libhdf5 allocates a whole chunk to read any part of it, a chunk never written included (it is
  // filled with the fill value): fuzz_hdf5, a 1.5 GB chunk for a 32-double dataset without stored
  // chunks in a 3.8 kB file. A chunk may be as large as the dataset's extent, as what the file could
  // inflate to (1032 x its size, deflate's bound) or 64 MiB (HDF5 suggests about 1 MiB; h5py's own
  // choice stays below 1 MiB), whichever is largest.
  void chunk_size_bound() {
    if (chunk_element_.bytes == 0 || element_size_ == 0 || elements_ < 0) return;
    const double extent = elements_ * static_cast<double>(element_size_);
    const double bound = std::max({67108864.0, extent, 1032.0 * file_size() + 1024.0});
    if (chunk_element_.bytes <= bound) return;
    const auto count = [](double v) { return v < 1e19 ? std::to_string(static_cast<std::uint64_t>(v)) : std::to_string(v); };
    message_at_ = chunk_element_.at, message_type_ = 0x08;
    fail(chunk_element_.at, "chunks of " + count(chunk_element_.bytes) + " bytes for a dataset of " + count(extent) +
                                " bytes in a file of " + std::to_string(b_.size()) +
                                " (libhdf5 allocates a whole chunk to read any part of it)");
  }
  // A chunked layout's last dimension is the size of one element (IV.A.2.i), which every writer
  // stores; libhdf5 1.10.8 does not compare the two and takes offsets in a chunk from the dimension
  // (fuzz_hdf5: 0x4f000008 for 8-byte doubles, which also hid the stored chunks' sizes from the
  // check below, a heap-buffer-overflow in H5D__select_read).
  void chunk_element_size() {
    if (chunk_element_.value == 0 || element_size_ == 0 || chunk_element_.value == element_size_) return;
    message_at_ = chunk_element_.at, message_type_ = 0x08;
    fail(chunk_element_.at, "a chunked layout whose last dimension (" + std::to_string(chunk_element_.value) +
                                ") is not the size of an element (" + std::to_string(element_size_) + " bytes)");
  }
  // Layouts 1-3 index a dataset's chunks by a version 1 B-tree (unless no chunk is written yet),
  // walked once the header is done. `bytes`: a chunk's size (layout 3: the product of its dimensions,
  // the last being the element size), or 0 where not checked (layouts 1 and 2).
  void chunk_tree(std::uint64_t address, std::uint64_t dimensions, std::size_t bytes) {
    if (address == undefined_address()) return;
    chunk_index_ = {address, 8 + 8 * static_cast<std::size_t>(dimensions), bytes};
  }
  // An unfiltered chunk is stored whole: libhdf5 1.10.8 reads the size its key states into a buffer of
  // that size and copies a whole chunk out of it (fuzz_hdf5: a gzip dataset whose filter pipeline
  // message was mutated away, keys of 59-75 bytes for 64-byte chunks, a heap-buffer-overflow in
  // H5D__select_read). The last key (the upper bound) names no chunk.
  void unfiltered_chunk_sizes(std::size_t at, std::size_t key, std::size_t entries, std::size_t chunk_bytes) {
    for (std::size_t i = 0, p = at + 8 + 2 * offsets_; chunk_bytes != 0 && i < entries; ++i, p += key + offsets_)
      if (const auto stored = u(p, 4); stored != chunk_bytes)
        fail(at, "chunk " + std::to_string(i) + " of the chunk B-tree node at byte " + std::to_string(at) +
                     " is stored in " + std::to_string(stored) +
                     " bytes; the dataset has no filters and its chunks are " + std::to_string(chunk_bytes));
  }
  [[nodiscard]] std::uint64_t undefined_address() const {
    return offsets_ == 8 ? ~std::uint64_t{0} : (std::uint64_t{1} << (8 * offsets_)) - 1;
  }
  // Version 4 chunked layout: flags, rank, the bytes of each dimension, the dimensions, the index type
  // and its parameters (single chunk: filtered size and mask if flagged; fixed array: 1 byte;
  // extensible array: 5; version 2 B-tree: 6), then the index's address.
  void chunk_index(std::size_t q, std::size_t end) {
    const auto flags = u(q, 1, end), rank = u(q + 1, 1, end), width = u(q + 2, 1, end);
    if (width < 1 || width > 8) fail(q, "chunk dimensions of " + std::to_string(width) + " bytes");
    chunk_dims(q + 3, rank, static_cast<std::size_t>(width), end);
    const std::size_t r = q + 3 + static_cast<std::size_t>(rank * width);
    const auto index = u(r, 1, end);
    const std::size_t parameters = index == 1   ? ((flags & 2) != 0 ? lengths_ + 4 : 0)
                                   : index == 3 ? 1
                                   : index == 4 ? 5
                                   : index == 5 ? 6
                                                : 0;
    (void)u(r + 1, parameters + offsets_, end);
  }

  // IV.A.2.l: version 1 (8-byte header; each filter: id, name length, flags, value count, the name
  // padded to 8 bytes, the values, 4 bytes of padding after an odd count) or version 2 (no padding, no
  // name length or name below id 256). libhdf5 takes the name's length from its null byte.
  void filter_pipeline(std::size_t p, std::size_t end) {
    const auto version = u(p, 1, end), filters = u(p + 1, 1, end);
    if (filters > 32) fail(p, "a filter pipeline of more than 32 filters");
    std::size_t q = p + (version == 1 ? 8 : 2);
    for (std::uint64_t k = 0; k < filters; ++k) {
      const auto id = u(q, 2, end);
      const bool named = version == 1 || id >= 256;
      const std::size_t name = named ? static_cast<std::size_t>(u(q + 2, 2, end)) : 0;
      q += named ? 4 : 2;
      const auto values = u(q + 2, 2, end);
      q += 4;
      if (name > 0 && (q > end || name > end - q || b_.substr(q, name).find('\0') == std::string_view::npos))
        fail(q, "a filter name without its terminating null byte in the message");
      q += name + 4 * static_cast<std::size_t>(values) + (version == 1 && values % 2 == 1 ? 4 : 0);
      (void)u(q, 0, end);
    }
  }

  // IV.A.2.b: version 1 (dims after 5 reserved bytes) or 2 (a type byte), then rank dimensions and, if
  // flagged, as many maxima, each in "size of lengths" bytes. The element count (0 for a null space).
  double dataspace(std::size_t p, std::size_t end) {
    const auto version = u(p, 1, end), rank = u(p + 1, 1, end), flags = u(p + 2, 1, end);
    if (version < 1 || version > 2 || rank > 32) fail(p, "a dataspace message of unknown version or rank");
    const bool null_space = version == 2 && u(p + 3, 1, end) == 2;
    if (null_space && rank > 0) fail(p, "a null dataspace with dimensions");
    const std::size_t dims = p + (version == 1 ? 8 : 4);
    (void)u(dims, rank * lengths_ * (flags & 1 ? 2 : 1), end);
    double count = null_space ? 0.0 : 1.0;
    for (std::size_t k = 0; k < rank; ++k) count *= static_cast<double>(u(dims + k * lengths_, lengths_, end));
    return count;
  }

  // The end of a null-terminated name starting at p, padded to 8 bytes if `padded`.
  std::size_t name_end(std::size_t p, std::size_t end, bool padded) const {
    const std::size_t nul = b_.substr(0, end).find('\0', p);
    if (nul == std::string_view::npos) fail(p, "a name without its terminating null byte");
    return padded ? p + (nul - p + 8) / 8 * 8 : nul + 1;
  }

  struct Parsed {
    std::uint64_t size;  // the size the datatype declares, which libhdf5 uses for the values
    std::size_t end;     // the byte after it
  };

  // IV.A.2.d: 8 bytes of class and version, class bits and size, then the class's properties, with
  // nested datatypes for compound, enumerated, variable-length and array types.
  Parsed datatype(std::size_t p, std::size_t end, int depth) {
    if (depth > 16) fail(p, "datatypes nested more than 16 deep");
    const auto head = u(p, 1, end);
    const auto cls = static_cast<unsigned>(head & 0x0f), version = static_cast<unsigned>(head >> 4);
    const std::uint64_t bits = u(p + 1, 3, end), size = u(p + 4, 4, end);
    // HDF5 has no empty datatypes, and libhdf5 1.10.8 divides by the size when it fills a read
    // (fuzz_hdf5: a float of 0 bytes, SIGFPE in H5D__fill_init under H5Dread).
    if (size == 0) fail(p, "a datatype of 0 bytes");
    std::size_t q = p + 8;
    const auto skip = [&](std::uint64_t n) {
      (void)u(q, static_cast<std::size_t>(n), end), q += static_cast<std::size_t>(n);
    };
    switch (cls) {
      case 0:
      case 4:  // integer, bitfield: bit offset, precision
        skip(4);
        break;
      case 1:  // float: offset, precision, exponent and mantissa fields
        skip(12);
        break;
      case 2:  // time: precision
        skip(2);
        break;
      case 3:
      case 7:  // string, reference: no properties
        break;
      case 5:  // opaque: its ASCII tag
        skip(bits & 0xff);
        break;
      case 6:
        q = compound(q, end, version, bits & 0xffff, size, depth);
        break;
      case 8: {  // enumeration: base type, member names, then their values
        const Parsed base = datatype(q, end, depth + 1);
        q = base.end;
        for (std::uint64_t k = 0; k < (bits & 0xffff); ++k) q = name_end(q, end, version < 3);
        if (base.size != 0 && (bits & 0xffff) > (end - q) / base.size)
          fail(q, "enumeration values run past the message");
        q += static_cast<std::size_t>((bits & 0xffff) * base.size);
        break;
      }
      case 9:
        q = datatype(q, end, depth + 1).end;
        break;    // variable-length: base type
      case 10: {  // array: rank, dimensions (+ permutation in v2), base
        const auto rank = u(q, 1, end);
        if (rank > 32) fail(q, "an array datatype of more than 32 dimensions");
        skip(version < 3 ? 4 + 8 * rank : 1 + 4 * rank);
        q = datatype(q, end, depth + 1).end;
        break;
      }
      default:
        fail(p, "a datatype of unknown class " + std::to_string(cls));
    }
    return {size, q};
  }

  // Compound members: a null-terminated name (padded to 8 bytes before version 3), the byte offset
  // (4 bytes; version 3: as few bytes as the size needs), 28 bytes of array dimensions in version 1,
  // then the member's datatype.
  std::size_t compound(std::size_t q, std::size_t end, unsigned version, std::uint64_t members, std::uint64_t size,
                       int depth) {
    std::size_t offset_bytes = 1;
    while (offset_bytes < 8 && (size >> (8 * offset_bytes)) != 0) ++offset_bytes;
    for (std::uint64_t k = 0; k < members; ++k) {
      q = name_end(q, end, version < 3);
      const std::size_t fields = version < 3 ? 4 + (version == 1 ? 28 : 0) : offset_bytes;
      (void)u(q, fields, end);
      q = datatype(q + fields, end, depth + 1).end;
    }
    return q;
  }

  // IV.A.2.m: version, flags (shared parts), the sizes of name, datatype and dataspace, (version 3:
  // the name's encoding), then the three parts (each padded to 8 bytes in version 1) and the value:
  // as many elements of the datatype as the dataspace holds, which libhdf5 copies without looking.
  void attribute(std::size_t p, std::size_t end) {
    const auto version = u(p, 1, end), flags = u(p + 1, 1, end);
    if (version < 1 || version > 3) fail(p, "an attribute message of unknown version");
    if (version > 1 && (flags & 3) != 0)
      fail(p, "an attribute with a shared datatype or dataspace, which phm does not read");
    const std::size_t name = static_cast<std::size_t>(u(p + 2, 2, end)),
                      type = static_cast<std::size_t>(u(p + 4, 2, end)),
                      space = static_cast<std::size_t>(u(p + 6, 2, end));
    const auto padded = [&](std::size_t n) { return version == 1 ? (n + 7) / 8 * 8 : n; };
    std::size_t q = p + 8 + (version == 3 ? 1 : 0);
    const auto part = [&](std::size_t n, std::string_view what) {
      if (q > end || padded(n) > end - q) fail(p, "an attribute's " + std::string(what) + " runs past the message");
      const std::size_t at = q;
      q += padded(n);
      return at;
    };
    const std::size_t name_at = part(name, "name");
    if (name == 0 || b_.substr(name_at, name).find('\0') == std::string_view::npos)
      fail(p, "an attribute name without its terminating null byte");
    const std::size_t type_at = part(type, "datatype");
    const std::uint64_t element = datatype(type_at, type_at + type, 0).size;
    const std::size_t space_at = part(space, "dataspace");
    const double value = dataspace(space_at, space_at + space) * static_cast<double>(element);
    if (value > static_cast<double>(end - std::min(q, end)))
      fail(p, "an attribute's value of " + format_bytes(value) + " runs past the message (" +
                  std::to_string(end - std::min(q, end)) + " bytes left)");
  }
};

}  // namespace phm::io::detail
