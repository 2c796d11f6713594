#pragma once
// What the mesh file readers share: failures that name the file and the line, text split into
// lines of tokens, strict number parsing, and polygons fan-triangulated with checked indices.
#include <algorithm>
#include <cctype>
#include <cstddef>
#include <string>
#include <vector>

#include "coremorph/errors.hpp"
#include "coremorph/types.hpp"

namespace coremorph::detail {

/// Throws InputError "PATH: WHAT (line N)".
class Failure {
 public:
  explicit Failure(std::string path) : path_(std::move(path)) {}
  [[noreturn]] void operator()(const std::string& what, std::size_t line = 0) const {
    throw InputError(path_ + ": " + what + (line ? " (line " + std::to_string(line) + ")" : ""));
  }

 private:
  std::string path_;
};

/// Text split into lines of tokens, with comments ('#') and blank lines dropped.
class Lines {
 public:
  explicit Lines(const std::string& text) : text_(text) {}
  bool next(std::vector<std::string>& tokens) {
    while (pos_ < text_.size()) {
      std::size_t end = text_.find('\n', pos_);
      if (end == std::string::npos) end = text_.size();
      const auto line_end = text_.begin() + std::ptrdiff_t(end);
      const std::size_t stop = std::size_t(std::find(text_.begin() + std::ptrdiff_t(pos_), line_end, '#') - text_.begin());
      // Split in place: a string stream per line took most of the time on large scans.
      tokens.clear();
      for (std::size_t i = pos_; i < stop;) {
        while (i < stop && std::isspace((unsigned char)text_[i])) ++i;
        const std::size_t start = i;
        while (i < stop && !std::isspace((unsigned char)text_[i])) ++i;
        if (i > start) tokens.emplace_back(text_, start, i - start);
      }
      pos_ = end + 1;
      ++number_;
      if (!tokens.empty()) return true;
    }
    return false;
  }
  std::size_t number() const { return number_; }
  std::size_t remaining_bytes() const { return pos_ < text_.size() ? text_.size() - pos_ : 0; }

 private:
  const std::string& text_;
  std::size_t pos_ = 0, number_ = 0;
};

/// The whole number s (strtod), nothing before or after it.
bool parse_double(const std::string& s, double& out);
/// The whole integer s (base 10, in range), nothing before or after it.
bool parse_index(const std::string& s, long long& out);

/// The polygon fan-triangulated onto faces, every index checked against vertex_count.
void add_polygon(std::vector<Tri>& faces, std::size_t vertex_count, const std::vector<long long>& poly, const Failure& fail,
                 std::size_t line);
void add_polygon(TriangleMesh& m, const std::vector<long long>& poly, const Failure& fail, std::size_t line);

/// The point in tokens t[first .. first + 3).
Vec3 point(const std::vector<std::string>& t, std::size_t first, const Failure& fail, std::size_t line);

/// The file's extension in lower case, without the dot ("" when it has none).
std::string lower_extension(const std::string& path);
/// The file's bytes.
std::string file_text(const std::string& path, const Failure& fail);

}  // namespace coremorph::detail
