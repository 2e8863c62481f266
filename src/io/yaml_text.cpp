// The YAML text of a resolved tree (yaml_text.hpp).
#include "rendezvous/io/yaml_text.hpp"

#include <algorithm>
#include <string_view>

#include "scenario_reader.hpp"
#include "text_writer.hpp"

namespace rendezvous::io_detail {
namespace {

bool is_alnum(char c) {
  return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}
bool is_digit(char c) { return c >= '0' && c <= '9'; }

/// A word or a number (what resolve() writes plain: "point_mass", "1e-06", "-0.5",
/// "true"), which the Emitter writes as it is, in block and in flow context alike.
bool plain_as_is(std::string_view s) {
  if (s.empty() || s == "null" || s == "Null" || s == "NULL") return false;
  for (char c : s)
    if (!is_alnum(c) && c != '_' && c != '.' && c != '+' && c != '-') return false;
  return is_alnum(s[0]) || (s[0] == '-' && s.size() > 1 && is_digit(s[1]));
}

/// Printable ASCII with nothing to escape: double-quoted, the text is "s".
bool quoted_as_is(std::string_view s) {
  return std::all_of(s.begin(), s.end(),
                     [](char c) { return c >= ' ' && c <= '~' && c != '"' && c != '\\'; });
}

/// A list written in flow style: every entry a scalar (emit_node's rule; an empty list too).
bool flat(const YAML::Node& n) {
  return std::all_of(n.begin(), n.end(), [](const YAML::Node& e) { return e.IsScalar(); });
}

}  // namespace

void TextWriter::block_map(const YAML::Node& m, std::size_t indent, bool inline_first) {
  if (m.size() == 0) ok_ = false;
  bool first = true;
  for (auto it = m.begin(); it != m.end() && ok_; ++it) {
    if (!it->first.IsScalar()) {
      ok_ = false;
      return;
    }
    entry(it->first.Scalar(), it->second, indent, first && inline_first);
    first = false;
  }
}

void TextWriter::key(std::string_view k, std::size_t indent, bool inline_first) {
  if (!inline_first) out_.append(indent, ' ');
  if (!plain_as_is(k)) {
    ok_ = false;
    return;
  }
  out_ += k;
  out_ += ':';
}

void TextWriter::entry(std::string_view k, const YAML::Node& v, std::size_t indent, bool inline_first) {
  key(k, indent, inline_first);
  if (ok_) value(v, indent, false);
}

void TextWriter::plain(std::string_view s) {
  if (plain_as_is(s)) {
    out_ += s;
  } else {
    ok_ = false;
  }
}

void TextWriter::quoted(std::string_view s) {
  if (quoted_as_is(s)) {
    out_ += '"';
    out_ += s;
    out_ += '"';
  } else {  // escapes: the Emitter's (a double-quoted scalar is the same text anywhere)
    YAML::Emitter e;
    e << YAML::DoubleQuoted << std::string(s);
    out_ += e.c_str();
  }
}

void TextWriter::scalar(const YAML::Node& n) {
  if (n.Tag() == kStringTag) {
    quoted(n.Scalar());
  } else {
    plain(n.Scalar());
  }
}

void TextWriter::flow_list(const YAML::Node& n) {
  out_ += '[';
  bool first = true;
  for (const YAML::Node& e : n) {
    if (!first) out_ += ", ";
    first = false;
    scalar(e);
  }
  out_ += ']';
}

void TextWriter::value(const YAML::Node& v, std::size_t indent, bool in_list) {
  switch (v.Type()) {
    case YAML::NodeType::Scalar:
      out_ += ' ';
      scalar(v);
      out_ += '\n';
      break;
    case YAML::NodeType::Sequence:
      if (flat(v)) {
        out_ += ' ';
        flow_list(v);
        out_ += '\n';
      } else if (in_list) {  // a block list in a block list: the Emitter's
        ok_ = false;
      } else {
        out_ += '\n';
        block_list(v, indent + 2);
      }
      break;
    case YAML::NodeType::Map:
      out_ += in_list ? ' ' : '\n';
      block_map(v, indent + 2, in_list);
      break;
    default: out_ += " ~\n"; break;
  }
}

void TextWriter::block_list(const YAML::Node& l, std::size_t indent) {
  for (auto it = l.begin(); it != l.end() && ok_; ++it) {
    out_.append(indent, ' ');
    out_ += '-';
    value(*it, indent, true);
  }
}

namespace {

/// Emits a tree built by resolve(): maps in block style, lists of scalars in
/// flow style, strings double-quoted, everything else plain.
void emit_node(YAML::Emitter& out, const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map:
      out << YAML::BeginMap;
      for (auto it = n.begin(); it != n.end(); ++it) {
        out << YAML::Key << it->first.Scalar() << YAML::Value;
        emit_node(out, it->second);
      }
      out << YAML::EndMap;
      break;
    case YAML::NodeType::Sequence:
      out << (flat(n) ? YAML::Flow : YAML::Block) << YAML::BeginSeq;
      for (const YAML::Node& e : n) emit_node(out, e);
      out << YAML::EndSeq;
      break;
    case YAML::NodeType::Scalar:
      if (n.Tag() == kStringTag) {
        out << YAML::DoubleQuoted << n.Scalar();
      } else {
        out << n.Scalar();
      }
      break;
    default: out << YAML::Null; break;
  }
}

}  // namespace
}  // namespace rendezvous::io_detail

namespace rendezvous {

std::string yaml_text(const YAML::Node& tree) {
  if (tree.IsMap()) {
    io_detail::TextWriter w;
    w.block_map(tree, 0, false);
    if (w.ok()) {
      std::string& text = w.text();
      text.pop_back();  // the Emitter ends without the last line's newline
      return std::move(text);
    }
  }
  return yaml_text_by_emitter(tree);
}

std::string yaml_text_by_emitter(const YAML::Node& tree) {
  YAML::Emitter out;
  out.SetIndent(2);
  io_detail::emit_node(out, tree);
  return out.c_str();
}

}  // namespace rendezvous
