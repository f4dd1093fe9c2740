// Text output through a buffer with std::to_chars, written to the stream in
// 64 KB pieces: an ostream's own formatting of numbers took most of the time
// of writing a FLAC3D grid or a Medit mesh (0.10 s against 0.035 s for a
// 260k-tetrahedron .mesh). Flushed when destroyed.
#pragma once

#include <charconv>
#include <cstdint>
#include <limits>
#include <ostream>
#include <string>
#include <string_view>

namespace geotet {

class BufferedWriter {
 public:
  explicit BufferedWriter(std::ostream& out) : out_(out) { buffer_.reserve(kFlushAt + 256); }
  ~BufferedWriter() { flush(); }
  BufferedWriter(const BufferedWriter&) = delete;
  BufferedWriter& operator=(const BufferedWriter&) = delete;

  BufferedWriter& operator<<(std::string_view text) {
    buffer_.append(text);
    maybe_flush();
    return *this;
  }
  // A character; a new line lets the buffer go out when full.
  BufferedWriter& operator<<(char c) {
    buffer_.push_back(c);
    if (c == '\n') maybe_flush();
    return *this;
  }
  BufferedWriter& number(std::uint64_t value) { return digits(value); }
  BufferedWriter& integer(std::int64_t value) { return digits(value); }
  // Shortest text that reads back as the same double.
  BufferedWriter& real(double value) { return digits(value); }
  // As printf's %.17g (and an ostream with precision 17) writes it.
  BufferedWriter& real_17g(double value) {
    char text[64];
    const auto r = std::to_chars(text, text + sizeof text, value, std::chars_format::general,
                                 std::numeric_limits<double>::max_digits10);
    buffer_.append(text, r.ptr);
    return *this;
  }
  void maybe_flush() {
    if (buffer_.size() >= kFlushAt) flush();
  }
  void flush() {
    out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    buffer_.clear();
  }

 private:
  template <class T>
  BufferedWriter& digits(T value) {
    char text[32];
    const auto r = std::to_chars(text, text + sizeof text, value);
    buffer_.append(text, r.ptr);
    return *this;
  }

  static constexpr std::size_t kFlushAt = 1 << 16;
  std::ostream& out_;
  std::string buffer_;
};

}  // namespace geotet
