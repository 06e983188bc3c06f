// Shared pieces of graspq's own mesh readers (read_off.cpp, read_stl.cpp, read_obj.cpp,
// read_ply.cpp): number parsing, a line cursor, overflow-safe counting and the warning collector
// that collapses a repeated warning into one line with a count. Private to src/mesh.
#pragma once

#include <charconv>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "graspq/input_file.h"
#include "graspq/types.h"

namespace graspq::mesh_io {

/// Parses a whole token as a double ("+1", "1e-3"; not "1.0x"). Non-finite values parse ("inf",
/// "nan"): the caller checks finiteness so that its message can say so.
inline bool parseDouble(std::string_view token, double& value) {
  if (!token.empty() && token.front() == '+') {
    token.remove_prefix(1);
    if (!token.empty() && (token.front() == '+' || token.front() == '-')) return false;
  }
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  return error == std::errc() && end == token.data() + token.size();
}

/// Parses a whole token as a signed 64-bit integer ("+3" accepted); false on overflow.
inline bool parseInt(std::string_view token, long long& value) {
  if (!token.empty() && token.front() == '+') {
    token.remove_prefix(1);
    if (!token.empty() && (token.front() == '+' || token.front() == '-')) return false;
  }
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  return error == std::errc() && end == token.data() + token.size();
}

/// quoteForMessage() (graspq/input_file.h), under the readers' short name.
inline std::string quote(std::string_view text) { return quoteForMessage(text); }

inline bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

/// Splits one line into whitespace-separated tokens; `comment` (0 for none) starts a comment.
inline void splitLine(std::string_view line, char comment, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && isSpace(line[i])) ++i;
    if (i == line.size() || (comment != 0 && line[i] == comment)) break;
    const std::size_t start = i;
    while (i < line.size() && !isSpace(line[i]) && !(comment != 0 && line[i] == comment)) ++i;
    tokens.push_back(line.substr(start, i - start));
  }
}

/// Walks a text line by line ("\n", "\r\n"), counting lines from 1.
class LineCursor {
 public:
  explicit LineCursor(std::string_view text) : text_(text) {}
  /// The next line (without its end), or false at the end of the text.
  bool next(std::string_view& line) {
    if (position_ >= text_.size()) return false;
    const std::size_t end = text_.find('\n', position_);
    const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
    line = text_.substr(position_, stop - position_);
    position_ = end == std::string_view::npos ? text_.size() : end + 1;
    ++line_number_;
    return true;
  }
  std::size_t lineNumber() const { return line_number_; }  ///< of the line last returned
  std::size_t position() const { return position_; }        ///< byte offset of the next line
  std::size_t remaining() const { return text_.size() - position_; }

 private:
  std::string_view text_;
  std::size_t position_ = 0;
  std::size_t line_number_ = 0;
};

/// Collects warnings; the same kind of warning repeated collapses into one line with the count
/// and the first place it occurred ("f.stl: 4000 facets have a zero stored normal; ... (first:
/// facet 1 at line 2)").
class Warnings {
 public:
  explicit Warnings(std::string file) : file_(std::move(file)) {}
  /// Records one occurrence of `kind` (plural, "facets have a zero stored normal") at `where`
  /// ("facet 3 at line 14"); `line` is the whole warning when it occurs once ("f.stl:14: facet 3:
  /// ...").
  void add(const std::string& kind, const std::string& where, const std::string& line) {
    auto [it, inserted] = by_kind_.try_emplace(kind);
    if (inserted) order_.push_back(kind);
    if (it->second.count++ == 0) {
      it->second.first = where;
      it->second.line = line;
    }
  }
  std::vector<std::string> lines() const {
    std::vector<std::string> out;
    for (const std::string& kind : order_) {
      const Entry& e = by_kind_.at(kind);
      out.push_back(e.count == 1 ? e.line
                                 : file_ + ": " + std::to_string(e.count) + " " + kind + " (first: " + e.first + ")");
    }
    return out;
  }

 private:
  struct Entry {
    std::size_t count = 0;
    std::string first;
    std::string line;
  };
  std::string file_;
  std::vector<std::string> order_;
  std::map<std::string, Entry> by_kind_;
};

/// a * b, or false when it overflows std::uint64_t.
inline bool multiply(std::uint64_t a, std::uint64_t b, std::uint64_t& product) {
  return !__builtin_mul_overflow(a, b, &product);
}

/// The largest vertex or triangle count graspq's meshes index (int indices).
inline constexpr std::uint64_t kMaxElements = static_cast<std::uint64_t>(std::numeric_limits<int>::max());

}  // namespace graspq::mesh_io
