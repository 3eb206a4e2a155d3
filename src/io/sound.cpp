// WAV and FLAC read with libsndfile (docs/io.md says why), from a file or from bytes in memory.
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
#include <string_view>

#ifdef PHM_HAVE_SNDFILE
#include <sndfile.h>
#endif

namespace phm::io::detail {

#ifdef PHM_HAVE_SNDFILE
namespace {

// libsndfile asks libFLAC for every metadata block (FLAC__stream_decoder_set_metadata_respond_all),
// and libFLAC allocates each block at the length its header declares before reading it: 24 bits, so
// up to 16 MB for four bytes of a corrupt file (most of fuzz_sound's time, docs/fuzzing.md). So the
// metadata of a FLAC stream ("fLaC" at byte 0 or after an ID3v2 tag, where libsndfile looks for it)
// is walked first: every block header (FLAC format, METADATA_BLOCK_HEADER: a last-block bit, a 7-bit
// type, a 24-bit big-endian length) must declare a block that ends within the bytes.
std::size_t byte_at(std::string_view bytes, std::size_t at) {
  return static_cast<std::size_t>(static_cast<unsigned char>(bytes[at]));
}

// Where a FLAC stream's "fLaC" is: byte 0, or after an ID3v2 tag (10 bytes, then a 28-bit
// "syncsafe" size, 10 more with a footer); npos when the bytes are not FLAC.
std::size_t flac_signature(std::string_view bytes) {
  std::size_t at = 0;
  if (bytes.size() >= 10 && bytes.starts_with("ID3"))
    at = 10 + (byte_at(bytes, 6) << 21 | byte_at(bytes, 7) << 14 | byte_at(bytes, 8) << 7 | byte_at(bytes, 9)) +
         ((byte_at(bytes, 5) & 0x10) != 0 ? 10 : 0);
  return at <= bytes.size() && bytes.size() - at >= 4 && bytes.substr(at, 4) == "fLaC" ? at : std::string_view::npos;
}

// libsndfile reads many containers and takes anything that starts like an MPEG frame or an ID3 tag
// as MPEG audio, whose decoder (libmpg123) writes warnings to stderr: a library must not print, and
// the tool's one-line error became two. phm reads WAV and FLAC (docs/io.md), so the container is
// identified by its signature before libsndfile sees the bytes: RIFF, RIFX or RF64 with WAVE at
// byte 8, or FLAC's.
void check_wav_or_flac(std::string_view bytes, const std::string& where) {
  const bool riff = bytes.size() >= 12 &&
                    (bytes.starts_with("RIFF") || bytes.starts_with("RIFX") || bytes.starts_with("RF64")) &&
                    bytes.substr(8, 4) == "WAVE";
  if (!riff && flac_signature(bytes) == std::string_view::npos)
    detail::raise<invalid_argument>(where, ": not a WAV file (RIFF, RIFX or RF64 with WAVE) nor a FLAC file (fLaC)");
}

void check_flac_metadata(std::string_view bytes, const std::string& where) {
  const auto byte = [&](std::size_t at) { return byte_at(bytes, at); };
  std::size_t at = flac_signature(bytes);
  if (at == std::string_view::npos) return;  // not FLAC
  at += 4;
  for (std::size_t block = 1; bytes.size() - at >= 4; ++block) {
    const bool last = (byte(at) & 0x80) != 0;
    const std::size_t length = byte(at + 1) << 16 | byte(at + 2) << 8 | byte(at + 3);
    if (length > bytes.size() - at - 4)
      detail::raise<invalid_argument>(where, ": corrupt FLAC file: metadata block ", block, " at byte ", at, " declares ",
                                      length, " bytes but ", bytes.size() - at - 4, " follow");
    at += 4 + length;
    if (last) return;
  }
}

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

}  // namespace

Recording read_sound(const std::filesystem::path& path) {
  const std::string bytes = read_file(path);  // read_file: the OS reason for a missing file or a folder
  check_wav_or_flac(bytes, path.string());
  check_flac_metadata(bytes, path.string());
  SF_INFO info{};
  SNDFILE* f = sf_open(path.c_str(), SFM_READ, &info);
  if (f == nullptr)
    detail::raise<invalid_argument>(path.string(), ": not a readable sound file: ", sf_strerror(nullptr));
  return read_sound_open(f, info, path.string());
}

Recording read_sound_bytes(std::span<const std::byte> bytes, const std::string& where) {
  const std::string_view view(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  check_wav_or_flac(view, where);
  check_flac_metadata(view, where);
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

}  // namespace phm::io::detail
