#pragma once

// The block-style YAML writer behind yaml_text() (private to src/io): a resolved tree,
// or parts of one written straight from a setup (resolved_text.hpp), as the text
// yaml-cpp's Emitter writes for the same tree. What it cannot write as the Emitter would
// (ok() false) is left to the caller, which then emits the whole tree.

#include <string>
#include <string_view>

#include <yaml-cpp/yaml.h>

namespace rendezvous::io_detail {

class TextWriter {
 public:
  /// False once something was met that is left to the Emitter as a whole.
  bool ok() const { return ok_; }
  std::string& text() { return out_; }

  /// Map entries at column `indent`; the first on the current line when `inline_first`
  /// (a list entry's "- ").
  void block_map(const YAML::Node& m, std::size_t indent, bool inline_first);
  /// One map entry "key:" and its value, at column `indent` (the indent itself written
  /// unless `inline_first`).
  void entry(std::string_view key, const YAML::Node& v, std::size_t indent, bool inline_first = false);
  /// "key:" at column `indent`, for a value the caller writes.
  void key(std::string_view k, std::size_t indent, bool inline_first = false);

  /// A scalar as resolve() writes it: a plain word or number (str() false), or a string
  /// tagged to be double-quoted (str() true).
  void plain(std::string_view s);
  void quoted(std::string_view s);
  /// Text the caller has written with this writer's rules (a cached block).
  void raw(std::string_view s) { out_ += s; }

 private:
  void scalar(const YAML::Node& n);
  void flow_list(const YAML::Node& n);
  /// What follows "key:" of a map entry at column `indent`, or "-" of a list entry
  /// (`in_list`) at that column.
  void value(const YAML::Node& v, std::size_t indent, bool in_list);
  /// List entries "- ..." at column `indent`.
  void block_list(const YAML::Node& l, std::size_t indent);

  std::string out_;
  bool ok_ = true;
};

}  // namespace rendezvous::io_detail
