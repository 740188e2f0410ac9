#pragma once
// A minimal JSON writer and reader (in core/ so that analysis/ and io/ both use it without
// including each other; io/json.hpp includes it): objects keep the order in which fields were added, numbers are
// printed with 17 significant digits (round-trip exact), non-finite numbers become null. The reader
// (json::parse) takes back what the writer writes, so that a program can read its own summaries
// (dempack study reads each run's summary.json).
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <stdexcept>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace dempack::json {

class Value;
using Object = std::vector<std::pair<std::string, Value>>;
using Array = std::vector<Value>;

class Value {
 public:
  Value() : v_(nullptr) {}
  Value(std::nullptr_t) : v_(nullptr) {}
  Value(bool b) : v_(b) {}
  Value(double d) : v_(d) {}
  Value(int i) : v_(static_cast<std::int64_t>(i)) {}
  Value(long i) : v_(static_cast<std::int64_t>(i)) {}
  Value(long long i) : v_(static_cast<std::int64_t>(i)) {}
  Value(unsigned i) : v_(static_cast<std::int64_t>(i)) {}
  Value(unsigned long i) : v_(static_cast<std::int64_t>(i)) {}
  Value(unsigned long long i) : v_(static_cast<std::int64_t>(i)) {}
  Value(const char* s) : v_(std::string(s)) {}
  Value(std::string s) : v_(std::move(s)) {}
  Value(std::string_view s) : v_(std::string(s)) {}
  Value(Object o) : v_(std::move(o)) {}
  Value(Array a) : v_(std::move(a)) {}

  /// Adds (or replaces) a field of an object value.
  Value& set(const std::string& key, Value v) {
    auto& o = std::get<Object>(v_);
    for (auto& [k, x] : o)
      if (k == key) return x = std::move(v);
    o.emplace_back(key, std::move(v));
    return o.back().second;
  }

  bool is_null() const { return std::holds_alternative<std::nullptr_t>(v_); }
  bool is_number() const { return std::holds_alternative<double>(v_) || std::holds_alternative<std::int64_t>(v_); }
  bool is_string() const { return std::holds_alternative<std::string>(v_); }
  bool is_object() const { return std::holds_alternative<Object>(v_); }
  bool is_array() const { return std::holds_alternative<Array>(v_); }

  /// The field `key` of an object, or nullptr when this is not an object or has no such field.
  const Value* find(std::string_view key) const {
    if (const auto* o = std::get_if<Object>(&v_))
      for (const auto& [k, x] : *o)
        if (k == key) return &x;
    return nullptr;
  }
  /// The value at a path of object keys ("analysis", "porosity", ...), or nullptr.
  template <class Keys = std::initializer_list<std::string_view>>
  const Value* find_path(const Keys& keys) const {
    const Value* v = this;
    for (std::string_view k : keys)
      if (!(v = v->find(k))) return nullptr;
    return v;
  }
  /// The number (NaN for null, which is how the writer stores a non-finite number).
  double number() const {
    if (const auto* d = std::get_if<double>(&v_)) return *d;
    if (const auto* i = std::get_if<std::int64_t>(&v_)) return static_cast<double>(*i);
    if (is_null()) return std::nan("");
    throw std::runtime_error("JSON value is not a number");
  }
  const std::string& string() const {
    if (const auto* s = std::get_if<std::string>(&v_)) return *s;
    throw std::runtime_error("JSON value is not a string");
  }
  const Array& array() const {
    if (const auto* a = std::get_if<Array>(&v_)) return *a;
    throw std::runtime_error("JSON value is not an array");
  }

  void write(std::ostream& os, int indent = 2, int depth = 0) const {
    const std::string pad(static_cast<std::size_t>(indent * (depth + 1)), ' ');
    const std::string end_pad(static_cast<std::size_t>(indent * depth), ' ');
    const char* nl = indent > 0 ? "\n" : "";
    if (std::holds_alternative<std::nullptr_t>(v_)) os << "null";
    else if (auto* b = std::get_if<bool>(&v_)) os << (*b ? "true" : "false");
    else if (auto* i = std::get_if<std::int64_t>(&v_)) os << *i;
    else if (auto* d = std::get_if<double>(&v_)) write_number(os, *d);
    else if (auto* s = std::get_if<std::string>(&v_)) write_string(os, *s);
    else if (auto* a = std::get_if<Array>(&v_)) {
      if (a->empty()) { os << "[]"; return; }
      os << "[" << nl;
      for (std::size_t k = 0; k < a->size(); ++k) {
        os << pad;
        (*a)[k].write(os, indent, depth + 1);
        os << (k + 1 < a->size() ? "," : "") << nl;
      }
      os << end_pad << "]";
    } else {
      const auto& o = std::get<Object>(v_);
      if (o.empty()) { os << "{}"; return; }
      os << "{" << nl;
      for (std::size_t k = 0; k < o.size(); ++k) {
        os << pad;
        write_string(os, o[k].first);
        os << (indent > 0 ? ": " : ":");
        o[k].second.write(os, indent, depth + 1);
        os << (k + 1 < o.size() ? "," : "") << nl;
      }
      os << end_pad << "}";
    }
  }

  std::string dump(int indent = 2) const {
    std::ostringstream os;
    write(os, indent);
    return os.str();
  }

 private:
  static void write_number(std::ostream& os, double d) {
    if (!std::isfinite(d)) { os << "null"; return; }
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", d);
    os << buf;
  }
  static void write_string(std::ostream& os, const std::string& s) {
    os << '"';
    for (char c : s) {
      switch (c) {
        case '"': os << "\\\""; break;
        case '\\': os << "\\\\"; break;
        case '\n': os << "\\n"; break;
        case '\t': os << "\\t"; break;
        case '\r': os << "\\r"; break;
        default:
          if (static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            os << buf;
          } else {
            os << c;
          }
      }
    }
    os << '"';
  }
  std::variant<std::nullptr_t, bool, std::int64_t, double, std::string, Array, Object> v_;
};

namespace detail {

/// Recursive-descent reader of RFC 8259 JSON text. Errors name the byte offset.
class Reader {
 public:
  explicit Reader(std::string_view text) : t_(text) {}

  Value document() {
    Value v = value();
    space();
    if (p_ != t_.size()) fail("text after the JSON value");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error("malformed JSON at byte " + std::to_string(p_) + ": " + why);
  }
  void space() {
    while (p_ < t_.size() && (t_[p_] == ' ' || t_[p_] == '\t' || t_[p_] == '\n' || t_[p_] == '\r')) ++p_;
  }
  char peek() {
    space();
    if (p_ >= t_.size()) fail("unexpected end");
    return t_[p_];
  }
  void expect(char c) {
    if (peek() != c) fail(std::string("expected '") + c + "'");
    ++p_;
  }
  bool literal(std::string_view word) {
    if (t_.substr(p_, word.size()) != word) return false;
    p_ += word.size();
    return true;
  }

  Value value() {
    const char c = peek();
    if (c == '{') return object();
    if (c == '[') return array();
    if (c == '"') return Value(string());
    if (literal("true")) return Value(true);
    if (literal("false")) return Value(false);
    if (literal("null")) return Value(nullptr);
    return number();
  }

  Value object() {
    expect('{');
    Object o;
    if (peek() == '}') return ++p_, Value(std::move(o));
    while (true) {
      if (peek() != '"') fail("expected a field name");
      std::string key = string();
      expect(':');
      o.emplace_back(std::move(key), value());
      if (peek() == ',') { ++p_; continue; }
      expect('}');
      return Value(std::move(o));
    }
  }

  Value array() {
    expect('[');
    Array a;
    if (peek() == ']') return ++p_, Value(std::move(a));
    while (true) {
      a.push_back(value());
      if (peek() == ',') { ++p_; continue; }
      expect(']');
      return Value(std::move(a));
    }
  }

  std::string string() {
    expect('"');
    std::string s;
    while (true) {
      if (p_ >= t_.size()) fail("unterminated string");
      const char c = t_[p_++];
      if (c == '"') return s;
      if (c != '\\') { s += c; continue; }
      if (p_ >= t_.size()) fail("unterminated escape");
      switch (const char e = t_[p_++]) {
        case '"': case '\\': case '/': s += e; break;
        case 'b': s += '\b'; break;
        case 'f': s += '\f'; break;
        case 'n': s += '\n'; break;
        case 'r': s += '\r'; break;
        case 't': s += '\t'; break;
        case 'u': utf8(s, hex4()); break;
        default: fail("unknown escape");
      }
    }
  }

  unsigned hex4() {
    if (p_ + 4 > t_.size()) fail("short \\u escape");
    unsigned v = 0;
    for (int k = 0; k < 4; ++k) {
      const char h = t_[p_++];
      v <<= 4;
      if (h >= '0' && h <= '9') v |= static_cast<unsigned>(h - '0');
      else if (h >= 'a' && h <= 'f') v |= static_cast<unsigned>(h - 'a' + 10);
      else if (h >= 'A' && h <= 'F') v |= static_cast<unsigned>(h - 'A' + 10);
      else fail("bad \\u escape");
    }
    return v;
  }

  static void utf8(std::string& s, unsigned cp) {   // BMP only: the writer escapes control bytes alone
    if (cp < 0x80) s += static_cast<char>(cp);
    else if (cp < 0x800) {
      s += static_cast<char>(0xC0 | (cp >> 6));
      s += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      s += static_cast<char>(0xE0 | (cp >> 12));
      s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      s += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  Value number() {
    const std::size_t start = p_;
    bool integral = true;
    if (p_ < t_.size() && t_[p_] == '-') ++p_;
    while (p_ < t_.size()) {
      const char c = t_[p_];
      if (c >= '0' && c <= '9') ++p_;
      else if (c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-') { integral = false; ++p_; }
      else break;
    }
    const std::string text(t_.substr(start, p_ - start));
    if (text.empty() || text == "-") fail("expected a value");
    char* end = nullptr;
    if (integral) {
      errno = 0;
      const long long v = std::strtoll(text.c_str(), &end, 10);
      if (*end == '\0' && errno == 0) return Value(v);
    }
    const double d = std::strtod(text.c_str(), &end);
    if (*end != '\0') fail("bad number '" + text + "'");
    return Value(d);
  }

  std::string_view t_;
  std::size_t p_ = 0;
};

}  // namespace detail

/// Parses JSON text (std::runtime_error naming the byte offset when malformed).
inline Value parse(std::string_view text) { return detail::Reader(text).document(); }

}  // namespace dempack::json
