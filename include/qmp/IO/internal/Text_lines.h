// The text of a mesh file as lines of tokens, read in blocks and split in place, and the numbers
// in those tokens: what the OFF and OBJ readers and the PLY header read, with the line number of
// each line for the messages.
#ifndef QMP_IO_INTERNAL_TEXT_LINES_H
#define QMP_IO_INTERNAL_TEXT_LINES_H

#include <cerrno>
#include <charconv>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <system_error>
#include <vector>

namespace qmp {
namespace IO {
namespace internal {

// The tokenizer splits each line in place: a token is a view into the line (no string, no stream
// per line), numbers are converted with std::from_chars and, when it does not take the whole token
// (a leading '+', hexadecimal, out of range...), with strtod / strtoll. strtod accepts "nan" and
// "inf": such coordinates are read, and rejected by the validation with the vertex's index, which
// says more than a parse error would.
struct Token {
  const char* begin;
  const char* end;
  std::size_t size() const { return static_cast<std::size_t>(end - begin); }
  std::string str() const { return std::string(begin, end); }
  bool operator==(const char* s) const {
    const std::size_t n = std::strlen(s);
    return size() == n && std::memcmp(begin, s, n) == 0;
  }
  bool operator!=(const char* s) const { return !(*this == s); }
};

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r'; }

// The tokens of [p, end): whitespace-separated, up to a token starting with '#'.
inline void split_tokens(const char* p, const char* const end, std::vector<Token>& result) {
  result.clear();
  for (;;) {
    while (p != end && is_space(*p)) ++p;
    if (p == end || *p == '#') return;
    const char* b = p;
    while (p != end && !is_space(*p)) ++p;
    result.push_back(Token{b, p});
  }
}

// The lines of a file as std::getline gives them (split at '\n', the last one possibly without),
// read in blocks of a few megabytes: `next()` makes [begin(), end()) the next line, whose tokens
// are `tokens`. A '\0' follows the buffered text, so that strtod stops there at the latest.
class Text_lines {
 public:
  // The buffer starts small and doubles while a block of a megabyte does not fit (refill): a small
  // file costs no megabytes of zeroed memory (the fuzzer reads thousands of them a second).
  explicit Text_lines(std::FILE* file) : file_(file), buffer_(std::size_t(1) << 16) {}
  /// The next line with at least one token, false at the end of the file.
  bool next_with_tokens() {
    while (next()) {
      split_tokens(begin_, end_, tokens);
      if (!tokens.empty()) return true;
    }
    return false;
  }
  /// The next line, false at the end of the file.
  bool next() {
    for (;;) {
      const char* const p = buffer_.data() + position_;
      const char* const newline = static_cast<const char*>(std::memchr(p, '\n', filled_ - position_));
      if (newline != nullptr) {
        begin_ = p;
        end_ = newline;
        position_ = static_cast<std::size_t>(newline - buffer_.data()) + 1;
        ++line_number;
        return true;
      }
      if (at_end_) {
        if (position_ == filled_) return false;
        begin_ = p;
        end_ = buffer_.data() + filled_;
        position_ = filled_;
        ++line_number;
        return true;
      }
      refill();
    }
  }
  const char* begin() const { return begin_; }
  const char* end() const { return end_; }
  /// The bytes of the file up to the end of the last line read, its '\n' included.
  long consumed() const { return static_cast<long>(read_ - (filled_ - position_)); }
  std::string line() const { return std::string(begin_, end_); }

  std::size_t line_number = 0;
  std::vector<Token> tokens;

 private:
  void refill() {  // keeps the partial line, makes room, reads a block
    const std::size_t rest = filled_ - position_;
    if (position_ > 0) std::memmove(buffer_.data(), buffer_.data() + position_, rest);
    position_ = 0;
    filled_ = rest;
    if (buffer_.size() - filled_ < (std::size_t(1) << 20) + 1) buffer_.resize(2 * buffer_.size());
    const std::size_t room = buffer_.size() - filled_ - 1;
    const std::size_t got = std::fread(buffer_.data() + filled_, 1, room, file_);
    filled_ += got;
    read_ += got;
    buffer_[filled_] = '\0';
    if (got < room) at_end_ = true;  // end of file or a read error: what std::getline would stop at too
  }

  std::FILE* file_;
  std::vector<char> buffer_;
  std::size_t position_ = 0, filled_ = 0, read_ = 0;
  bool at_end_ = false;
  const char* begin_ = nullptr;
  const char* end_ = nullptr;
};

// `parse_double` on a token of a line: the token is followed by whitespace or the line's end.
inline bool parse_double(const Token& t, double& value) {
  const std::from_chars_result r = std::from_chars(t.begin, t.end, value);
  if (r.ec == std::errc() && r.ptr == t.end) return true;
  char* end = nullptr;
  errno = 0;
  value = std::strtod(t.begin, &end);
  return end != t.begin && end == t.end;
}

inline bool parse_index(const Token& t, long long& value) {
  const std::from_chars_result r = std::from_chars(t.begin, t.end, value);
  if (r.ec == std::errc() && (r.ptr == t.end || *r.ptr == '/')) return true;
  char* end = nullptr;
  errno = 0;
  value = std::strtoll(t.begin, &end, 10);
  return end != t.begin && (end == t.end || *end == '/') && errno == 0;
}

}  // namespace internal
}  // namespace IO
}  // namespace qmp

#endif  // QMP_IO_INTERNAL_TEXT_LINES_H
