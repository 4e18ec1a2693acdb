#pragma once
// JSON configuration into plain structs with in-code defaults.
//
// Each options struct lists its fields once, in a `visit` template, with a doc string and (for
// numbers) a valid range:
//
//   struct TrackerOptions {
//     int levels = 5;        // defaults live in the struct
//     double huber = 9.0;
//     template <class V> void visit(V& v) {
//       v.field("levels", levels, "pyramid levels used for coarse tracking", 1, 8);
//       v.field("huber", huber, "Huber threshold on the 0..255 intensity scale", 0.0, 1000.0);
//     }
//   };
//
// The same list drives reading (unknown keys, wrong types and out-of-range values are errors
// that name the file and the full key path), writing the effective config, and documentation.
// A file may say {"extends": "base.json", ...}: the base is applied first, then this file, so an
// ablation overrides single fields of the default.
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "core/common/error.hpp"

namespace vti::config {

using json = nlohmann::json;

/// Reads a JSON file; a parse error names the file and the byte offset.
json read_json_file(const std::string& path);

/// Name of a JSON value's type for error messages.
std::string json_type_name(const json& j);

namespace detail {
template <class T>
struct is_vector : std::false_type {};
template <class T>
struct is_vector<std::vector<T>> : std::true_type {};

template <class T>
T lowest() { return std::numeric_limits<T>::lowest(); }
template <class T>
T highest() { return std::numeric_limits<T>::max(); }

template <class T>
void convert(const json& j, T& out, const std::string& file, const std::string& path) {
  auto fail = [&](const std::string& expected) {
    throw Error("expected " + expected + ", got " + json_type_name(j) + " " + j.dump(), {file, 0, path});
  };
  if constexpr (std::is_same_v<T, bool>) {
    if (!j.is_boolean()) fail("a boolean");
    out = j.get<bool>();
  } else if constexpr (std::is_integral_v<T>) {
    if (!j.is_number_integer()) fail("an integer");
    if (j.is_number_unsigned()) {
      const auto u = j.get<uint64_t>();
      if (u > static_cast<uint64_t>(std::numeric_limits<T>::max())) fail("an integer in the type's range");
      out = static_cast<T>(u);
    } else {
      const auto s = j.get<int64_t>();
      if (s < static_cast<int64_t>(std::numeric_limits<T>::lowest()) ||
          (s > 0 && static_cast<uint64_t>(s) > static_cast<uint64_t>(std::numeric_limits<T>::max())))
        fail("an integer in the type's range");
      out = static_cast<T>(s);
    }
  } else if constexpr (std::is_floating_point_v<T>) {
    if (!j.is_number()) fail("a number");
    out = j.get<T>();
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!j.is_string()) fail("a string");
    out = j.get<std::string>();
  } else if constexpr (is_vector<T>::value) {
    if (!j.is_array()) fail("an array");
    T tmp;
    for (size_t i = 0; i < j.size(); ++i) {
      typename T::value_type v{};
      convert(j[i], v, file, path + "[" + std::to_string(i) + "]");
      tmp.push_back(v);
    }
    out = std::move(tmp);
  } else {
    static_assert(sizeof(T) == 0, "unsupported config field type");
  }
}
}  // namespace detail

/// Applies the keys present in one JSON object onto a struct; keys absent keep their values.
class Reader {
 public:
  Reader(const json& object, std::string file, std::string prefix)
      : j_(object), file_(std::move(file)), prefix_(std::move(prefix)) {
    if (!j_.is_object())
      throw Error("expected an object, got " + json_type_name(j_), {file_, 0, prefix_.empty() ? "<root>" : prefix_});
  }

  template <class T>
  void field(const char* key, T& value, const char* /*doc*/) {
    if (const json* v = take(key)) detail::convert(*v, value, file_, path(key));
  }

  template <class T, class B>
  void field(const char* key, T& value, const char* /*doc*/, B lo, B hi) {
    static_assert(std::is_arithmetic_v<T>, "ranges apply to numbers");
    if (const json* v = take(key)) {
      T tmp{};
      detail::convert(*v, tmp, file_, path(key));
      if (!(tmp >= static_cast<T>(lo) && tmp <= static_cast<T>(hi)))
        throw Error("value " + v->dump() + " is out of range [" + json(lo).dump() + ", " + json(hi).dump() + "]",
                    {file_, 0, path(key)});
      value = tmp;
    }
  }

  /// A string restricted to a fixed set of names (an enum in config form).
  void choice(const char* key, std::string& value, const char* /*doc*/, const std::vector<std::string>& allowed);

  template <class S>
  void section(const char* key, S& sub, const char* /*doc*/) {
    if (const json* v = take(key)) {
      Reader r(*v, file_, path(key));
      sub.visit(r);
      r.finish();
    }
  }

  /// Keys a caller handles itself (e.g. "extends"), accepted without a field.
  void ignore(const char* key) { seen_.insert(key); }

  /// Errors on any key that no field consumed.
  void finish() const;

 private:
  const json* take(const char* key) {
    seen_.insert(key);
    auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }
  std::string path(const char* key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

  const json& j_;
  std::string file_;
  std::string prefix_;
  std::set<std::string> seen_;
};

/// Writes every field (the effective config).
class Writer {
 public:
  explicit Writer(json& out) : out_(out) { out_ = json::object(); }
  template <class T>
  void field(const char* key, T& value, const char*) { out_[key] = value; }
  template <class T, class B>
  void field(const char* key, T& value, const char*, B, B) { out_[key] = value; }
  void choice(const char* key, std::string& value, const char*, const std::vector<std::string>&) { out_[key] = value; }
  template <class S>
  void section(const char* key, S& sub, const char*) {
    json child;
    Writer w(child);
    sub.visit(w);
    out_[key] = child;
  }
  void ignore(const char*) {}

 private:
  json& out_;
};

/// Lists fields as Markdown rows: key path, default, range, doc.
class DocWriter {
 public:
  explicit DocWriter(std::string& out, std::string prefix = "") : out_(out), prefix_(std::move(prefix)) {}
  template <class T>
  void field(const char* key, T& value, const char* doc) { row(key, json(value).dump(), "", doc); }
  template <class T, class B>
  void field(const char* key, T& value, const char* doc, B lo, B hi) {
    row(key, json(value).dump(), "[" + json(lo).dump() + ", " + json(hi).dump() + "]", doc);
  }
  void choice(const char* key, std::string& value, const char* doc, const std::vector<std::string>& allowed);
  template <class S>
  void section(const char* key, S& sub, const char*) {
    DocWriter w(out_, path(key));
    sub.visit(w);
  }
  void ignore(const char*) {}

 private:
  void row(const char* key, const std::string& def, const std::string& range, const char* doc);
  std::string path(const char* key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  std::string& out_;
  std::string prefix_;
};

/// Applies one JSON object (no "extends" handling) to `cfg`, rejecting unknown keys.
template <class T>
void apply_json(T& cfg, const json& j, const std::string& file) {
  Reader r(j, file, "");
  r.ignore("extends");
  r.ignore("$comment");
  cfg.visit(r);
  r.finish();
}

/// Resolves the chain of "extends" from `path` (base first). Detects cycles.
std::vector<std::string> extends_chain(const std::string& path);

/// Loads a config file onto defaults, base files first, so each file's errors name that file.
template <class T>
T load_file(const std::string& path) {
  T cfg{};
  for (const auto& file : extends_chain(path)) apply_json(cfg, read_json_file(file), file);
  return cfg;
}

/// Loads onto an existing struct (e.g. a struct whose defaults were set in code).
template <class T>
void load_file_into(T& cfg, const std::string& path) {
  for (const auto& file : extends_chain(path)) apply_json(cfg, read_json_file(file), file);
}

template <class T>
json to_json(const T& cfg) {
  json out;
  T copy = cfg;  // visit takes non-const refs so one template serves reading and writing
  Writer w(out);
  copy.visit(w);
  return out;
}

template <class T>
std::string markdown_doc(const T& cfg) {
  std::string out = "| key | default | range | meaning |\n|---|---|---|---|\n";
  T copy = cfg;
  DocWriter w(out);
  copy.visit(w);
  return out;
}

/// A config given by name ("stereo-rgb") or path: a path that exists wins, else
/// `<dir>/<name>.json`. Errors list what was tried.
std::string resolve_config(const std::string& name_or_path, const std::string& dir);

/// Writes JSON pretty-printed; errors name the file.
void write_json_file(const std::string& path, const json& j);

}  // namespace vti::config
