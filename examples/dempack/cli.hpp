#pragma once
// A small command-line parser shared by the dempack subcommands. Every flag is declared before
// it is read, so that an unknown flag or a malformed value is reported (InputError, exit status 2)
// before any work is done.
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <unistd.h>

#include <dempack/core/error.hpp>

namespace dempack::cli {

class Args {
 public:
  /// `args` excludes the program and subcommand names. `flags_with_value` and `switches` are all the
  /// flags this subcommand accepts (with the leading "--"); positional arguments are collected.
  /// `multi_value_flags` maps a flag to the number of values it takes (e.g. --box: 6), read with
  /// numbers().
  Args(const std::vector<std::string>& args, const std::set<std::string>& flags_with_value,
       const std::set<std::string>& switches, const std::map<std::string, std::size_t>& multi_value_flags = {}) {
    for (std::size_t k = 0; k < args.size(); ++k) {
      const std::string& a = args[k];
      if (a.rfind("--", 0) != 0 || a == "--") {
        positional_.push_back(a);
        continue;
      }
      std::string name = a, inline_value;
      bool has_inline = false;
      if (const auto eq = a.find('='); eq != std::string::npos) {
        name = a.substr(0, eq);
        inline_value = a.substr(eq + 1);
        has_inline = true;
      }
      if (switches.count(name)) {
        if (has_inline) throw InputError(name, inline_value, "this flag takes no value");
        values_[name].push_back("1");
        continue;
      }
      if (const auto multi = multi_value_flags.find(name); multi != multi_value_flags.end()) {
        const std::size_t count = multi->second;
        if (has_inline) throw InputError(name, inline_value, "this flag takes " + std::to_string(count) + " separate values");
        if (k + count >= args.size())
          throw InputError(name, "(missing)", "this flag needs " + std::to_string(count) + " values");
        for (std::size_t v = k + 1; v <= k + count; ++v)
          if (args[v].rfind("--", 0) == 0)
            throw InputError(name, args[v], "this flag needs " + std::to_string(count) + " values, and this word is a flag");
        const std::vector<std::string> given(args.begin() + static_cast<long>(k) + 1,
                                             args.begin() + static_cast<long>(k + count) + 1);
        std::vector<std::string>& v = values_[name];
        if (!v.empty() && v != given) throw given_twice(name, join(v), join(given));
        v = given;
        k += count;
        continue;
      }
      if (!flags_with_value.count(name)) throw InputError(name, "(flag)", "unknown flag");
      if (has_inline) {
        values_[name].push_back(inline_value);
        continue;
      }
      if (k + 1 >= args.size()) throw InputError(name, "(missing)", "this flag needs a value");
      // `--out --force` is a forgotten value, not a folder named "--force"; such a value can still
      // be given inline (--out=--force).
      if (args[k + 1].rfind("--", 0) == 0)
        throw InputError(name, args[k + 1], "this flag needs a value, and the next word is a flag (give it as " + name +
                                                "=VALUE if that is the value)");
      values_[name].push_back(args[++k]);
    }
  }

  bool has(const std::string& name) const { return values_.count(name) > 0; }
  const std::vector<std::string>& positional() const { return positional_; }

  /// All values given for a repeatable flag (e.g. --set), in order.
  std::vector<std::string> all(const std::string& name) const {
    const auto it = values_.find(name);
    return it == values_.end() ? std::vector<std::string>{} : it->second;
  }

  /// What was given for a flag, every value, for a message that refuses it ("" when absent).
  std::string shown(const std::string& name) const { return join(all(name)); }

  /// The value of a flag that takes one (read with text(), number(), integer(), folder()). Given
  /// twice with two values it is refused: which one a user meant is not ours to guess (a script
  /// that adds its own --threads after the user's, say). The same value twice is accepted.
  std::string text(const std::string& name, const std::string& fallback) const {
    const std::string* v = single(name);
    return v == nullptr ? fallback : *v;
  }

  double number(const std::string& name, double fallback) const {
    const std::string* v = single(name);
    return v == nullptr ? fallback : parse_number(name, *v);
  }

  long integer(const std::string& name, long fallback) const {
    const std::string* given = single(name);
    if (given == nullptr) return fallback;
    const std::string& s = *given;
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0') throw InputError(name, s, "not an integer");
    if (errno == ERANGE) throw InputError(name, s, "out of range");
    return v;
  }

  /// The `count` values of a multi-value flag as numbers (given twice, it must be with the same
  /// values); empty when the flag is absent.
  std::vector<double> numbers(const std::string& name, std::size_t count) const {
    const auto it = values_.find(name);
    if (it == values_.end()) return {};
    if (it->second.size() != count)
      throw InputError(name, std::to_string(it->second.size()) + " values", "expects " + std::to_string(count));
    std::vector<double> out;
    for (const std::string& s : it->second) out.push_back(parse_number(name, s));
    return out;
  }

  /// A flag that names a folder (--out): its value, which may not be empty, or `fallback` when the
  /// flag is absent.
  std::string folder(const std::string& name, const std::string& fallback) const {
    if (!has(name)) return fallback;
    const std::string v = text(name, fallback);
    if (v.empty()) throw InputError(name, "\"\"", "must name a folder (leave the flag out for its default)");
    return v;
  }

  static double parse_number(const std::string& name, const std::string& s) {
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !std::isfinite(v)) throw InputError(name, s, "not a finite number");
    return v;
  }

 private:
  static InputError given_twice(const std::string& name, const std::string& first, const std::string& second) {
    return InputError(name, first + ", then " + second, "given twice with different values; give it once");
  }

  static std::string join(const std::vector<std::string>& v) {
    std::string out;
    for (const std::string& s : v) out += (out.empty() ? "" : " ") + s;
    return out;
  }

  /// The one value of a single-value flag, nullptr when absent.
  const std::string* single(const std::string& name) const {
    const auto it = values_.find(name);
    if (it == values_.end()) return nullptr;
    for (const std::string& s : it->second)
      if (s != it->second.front()) throw given_twice(name, it->second.front(), s);
    return &it->second.front();
  }

  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positional_;
};

/// Makes an output folder and its parents, or refuses it as bad input that names `field` (the flag
/// or key that chose it) where it cannot be made: a path through a file, no permission.
inline void make_output_folder(const std::filesystem::path& dir, std::string_view field) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError(field, dir.string(), "cannot be made a folder: " + (ec ? ec.message() : "a file is there"));
}

/// Refuses, as bad input naming `field`, an output file that could not be written: a folder, or one
/// in a folder that does not exist or is not writable. Checked before the work that produces it,
/// so that minutes of settling or timing are not thrown away at the end.
inline void require_writable_file(std::string_view field, const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw InputError(field, file.string(), "is a folder, not a file to write");
  const std::filesystem::path parent = file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
  if (!std::filesystem::is_directory(parent, ec))
    throw InputError(field, file.string(), "cannot be written: no folder " + parent.string());
  if (::access(parent.c_str(), W_OK) != 0)
    throw InputError(field, file.string(), "cannot be written: the folder " + parent.string() + " is not writable");
}

}  // namespace dempack::cli
