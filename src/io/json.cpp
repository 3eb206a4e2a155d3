// JSON text to nlohmann::json with the limits of docs/error_handling.md: nesting depth checked
// before the tree is built, numbers outside the range of a double refused with their key, and
// every message naming the source, the line and column and the key.
#include <phm/io.hpp>

#include <cerrno>
#include <cstdlib>
#include <string>
#include <vector>

namespace phm::io {

namespace {

struct Frame {
  bool object = false;
  std::string key;        // object: the current key
  std::size_t index = 0;  // array: the current element
};

std::string shorten(std::string_view s, std::size_t n) {
  return s.size() <= n ? std::string(s) : std::string(s.substr(0, n)) + "...";
}

std::string path_of(const std::vector<Frame>& frames) {
  std::string out;
  for (const auto& f : frames) {
    if (f.object) {
      if (f.key.empty() && &f == &frames.back()) break;
      if (!out.empty()) out.push_back('.');
      out.append(shorten(f.key, 40));
    } else {
      out.push_back('[');
      out.append(std::to_string(f.index));
      out.push_back(']');
    }
    if (out.size() > 200) return out.substr(0, 200) + "...";
  }
  return out;
}

std::string where(std::string_view text, std::size_t byte, const std::vector<Frame>& frames) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  const std::string key = path_of(frames);
  return "line " + std::to_string(line) + ", column " + std::to_string(column) +
         (key.empty() ? std::string() : " (key '" + key + "')");
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// Walks the text once, honouring strings: depth, keys, numbers. Stops at `stop` (a byte offset)
// and leaves the key path there in `frames`. Structural errors are left to the parser.
void scan(std::string_view text, std::string_view source, std::size_t stop, std::vector<Frame>& frames,
          bool check) {
  std::size_t i = 0;
  const std::size_t end = std::min(stop, text.size());
  while (i < end) {
    const char c = text[i];
    if (c == '{' || c == '[') {
      if (check && frames.size() >= json_max_depth)
        detail::raise<invalid_argument>(source, ": JSON nested deeper than ", json_max_depth, " levels at ",
                                        where(text, i, frames));
      frames.push_back({c == '{', {}, 0});
      ++i;
    } else if (c == '}' || c == ']') {
      if (!frames.empty()) frames.pop_back();
      ++i;
    } else if (c == ',') {
      if (!frames.empty()) {
        if (frames.back().object) frames.back().key.clear();
        else ++frames.back().index;
      }
      ++i;
    } else if (c == '"') {
      std::size_t j = i + 1;
      std::string s;
      while (j < text.size() && text[j] != '"') {
        if (text[j] == '\\' && j + 1 < text.size()) ++j;
        if (s.size() < 64) s.push_back(text[j]);
        ++j;
      }
      std::size_t k = j + 1;
      while (k < text.size() && is_space(text[k])) ++k;
      if (!frames.empty() && frames.back().object && k < text.size() && text[k] == ':') frames.back().key = s;
      i = j + 1;
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      std::size_t j = i;
      while (j < text.size() && (text[j] == '-' || text[j] == '+' || text[j] == '.' || text[j] == 'e' ||
                                 text[j] == 'E' || (text[j] >= '0' && text[j] <= '9')))
        ++j;
      if (check) {
        const std::string token(text.substr(i, std::min<std::size_t>(j - i, 400)));
        errno = 0;
        const double x = std::strtod(token.c_str(), nullptr);
        if (errno == ERANGE && (x > 1.0 || x < -1.0))
          detail::raise<invalid_argument>(source, ": number ", shorten(token, 30), " at ", where(text, i, frames),
                                          " is outside the range of a double (|x| <= 1.8e308)");
      }
      i = j;
    } else {
      ++i;
    }
  }
}

// "[json.exception.parse_error.101] parse error at line 1, column 5: syntax error ..." -> "syntax error ..."
std::string parse_reason(const char* what) {
  std::string_view s = what;
  if (const auto col = s.find("column "); col != std::string_view::npos)
    if (const auto colon = s.find(": ", col); colon != std::string_view::npos) s.remove_prefix(colon + 2);
  return shorten(s, 160);
}

}  // namespace

nlohmann::json parse_json(std::string_view text, std::string_view source) {
  std::vector<Frame> frames;
  scan(text, source, text.size(), frames, true);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    const std::size_t byte = e.byte == 0 ? 0 : e.byte - 1;
    frames.clear();
    scan(text, source, byte, frames, false);
    detail::raise<invalid_argument>(source, ": malformed JSON at ", where(text, byte, frames), ": ", parse_reason(e.what()));
  } catch (const nlohmann::json::exception& e) {
    detail::raise<invalid_argument>(source, ": ", json_error_message(e));
  }
}

std::string json_error_message(const nlohmann::json::exception& e) {
  std::string_view s = e.what();
  if (s.rfind("[json.exception.", 0) == 0)
    if (const auto close = s.find("] "); close != std::string_view::npos) s.remove_prefix(close + 2);
  return shorten(s, 200);
}

void raise_in_json_file(const std::filesystem::path& path, std::string_view message) {
  const std::string p = path.string();
  if (message.rfind(p, 0) == 0) detail::raise<invalid_argument>(message);
  detail::raise<invalid_argument>(p, ": ", message);
}

}  // namespace phm::io
