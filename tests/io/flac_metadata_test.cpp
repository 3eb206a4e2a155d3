// The FLAC metadata walk before libsndfile opens a stream (src/io/sound.cpp, docs/fuzzing.md): a
// metadata block declaring more bytes than the file holds is refused with the block, its offset and
// both sizes, from bytes in memory and from a file; libFLAC would otherwise allocate the declared
// length (up to 16 MB) before finding the file short. The valid stream, built by libFLAC 1.4.2
// (fuzz/corpus/sound/stereo_i16.flac: STREAMINFO at byte 4, a VORBIS_COMMENT block at byte 42 of 40
// bytes, the last one), still reads. Bytes that are neither WAV nor FLAC never reach libsndfile.
#include <phm/io.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace io = phm::io;

namespace {

std::string valid_flac() {
  return io::read_file(std::filesystem::path(PHM_TEST_DATA_DIR) / ".." / ".." / "fuzz" / "corpus" / "sound" /
                       "stereo_i16.flac");
}

io::Recording read_bytes(const std::string& s) {
  io::ReadOptions o;
  o.format = io::Format::flac;
  return io::read_recording(std::span(reinterpret_cast<const std::byte*>(s.data()), s.size()), o, "mem.flac");
}

std::string message_of(const std::string& s) {
  try {
    (void)read_bytes(s);
  } catch (const phm::invalid_argument& e) {
    return e.what();
  }
  return "(read)";
}

}  // namespace

TEST_CASE("a valid FLAC stream passes the metadata walk", "[io][flac]") {
  const std::string flac = valid_flac();
  REQUIRE(flac.substr(0, 4) == "fLaC");
  REQUIRE(static_cast<unsigned char>(flac[42]) == 0x84);  // the last block, VORBIS_COMMENT
  const io::Recording r = read_bytes(flac);
  CHECK(r.table.names().size() == 2);
  CHECK(r.sample_rate == 16000.0);
}

TEST_CASE("a FLAC metadata block longer than the file is refused before libFLAC allocates it", "[io][flac]") {
  std::string flac = valid_flac();
  flac[43] = flac[44] = flac[45] = '\xff';  // the VORBIS_COMMENT block now declares 2^24 - 1 bytes
  const std::string follow = std::to_string(flac.size() - 46);
  CHECK(message_of(flac) == "mem.flac: corrupt FLAC file: metadata block 2 at byte 42 declares 16777215 bytes but " +
                                follow + " follow");

  SECTION("after an ID3v2 tag, where libsndfile looks for the stream too") {
    const std::string tagged = std::string("ID3\x04\x00\x00\x00\x00\x00\x00", 10) + flac;
    CHECK(message_of(tagged) == "mem.flac: corrupt FLAC file: metadata block 2 at byte 52 declares 16777215 bytes but " +
                                    follow + " follow");
  }
  SECTION("from a file, named by its path") {
    const auto path = std::filesystem::temp_directory_path() / "phm_flac_metadata_test.flac";
    std::ofstream(path, std::ios::binary) << flac;
    std::string what;
    try {
      (void)io::read_recording(path, io::ReadOptions{});
    } catch (const phm::invalid_argument& e) {
      what = e.what();
    }
    std::filesystem::remove(path);
    CHECK(what == path.string() + ": corrupt FLAC file: metadata block 2 at byte 42 declares 16777215 bytes but " + follow +
                      " follow");
  }
}

TEST_CASE("a RIFF WAVE stream is left to libsndfile", "[io][flac]") {
  // "fLaC" not at the start (nor after an ID3v2 tag): no walk; a WAV signature: libsndfile's refusal.
  const std::string text = std::string("RIFF\x10\0\0\0WAVEfmt ", 16) + " not a sound file, fLaC later";
  CHECK(message_of(text).starts_with("mem.flac: not a readable sound file"));
}

TEST_CASE("bytes that are neither WAV nor FLAC are refused before libsndfile", "[io][flac]") {
  // libsndfile would take these as MPEG audio, and libmpg123 printed a warning to stderr.
  const std::string mpeg_like = std::string("\xff\xfb\x90\0garbagegarbagegarbage\xff\xe6\0\xe6", 29);
  const std::string expected = "mem.flac: not a WAV file (RIFF, RIFX or RF64 with WAVE) nor a FLAC file (fLaC)";
  CHECK(message_of(mpeg_like) == expected);
  CHECK(message_of(std::string("ID3\x04\0\0\0\0\0\0", 10) + mpeg_like) == expected);  // an MP3's ID3 tag
  CHECK(message_of("RIFF") == expected);                                                 // too short for WAVE
}
