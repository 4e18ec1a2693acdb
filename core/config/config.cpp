#include "core/config/config.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace vti::config {

namespace fs = std::filesystem;

json read_json_file(const std::string& path) {
  std::ifstream in(path);
  require(in.good(), "cannot open file", {path});
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return json::parse(ss.str());
  } catch (const json::parse_error& e) {
    // Convert the byte offset into a line number so the message points at the text.
    const std::string text = ss.str();
    const size_t upto = std::min<size_t>(e.byte, text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(upto), '\n'));
    throw Error(std::string("invalid JSON: ") + e.what(), {path, line});
  } catch (const json::exception& e) {
    // Not only syntax: a number too large for any JSON number type is out_of_range (406).
    throw Error(std::string("invalid JSON: ") + e.what(), {path});
  }
}

std::string json_type_name(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::object: return "object";
    case json::value_t::array: return "array";
    case json::value_t::string: return "string";
    case json::value_t::boolean: return "boolean";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned: return "integer";
    case json::value_t::number_float: return "number";
    default: return "value";
  }
}

void Reader::choice(const char* key, std::string& value, const char*, const std::vector<std::string>& allowed) {
  if (const json* v = take(key)) {
    std::string tmp;
    detail::convert(*v, tmp, file_, path(key));
    if (std::find(allowed.begin(), allowed.end(), tmp) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw Error("unknown value '" + tmp + "' (allowed: " + list + ")", {file_, 0, path(key)});
    }
    value = tmp;
  }
}

void Reader::finish() const {
  for (auto it = j_.begin(); it != j_.end(); ++it) {
    if (!seen_.count(it.key())) throw Error("unknown key", {file_, 0, path(it.key().c_str())});
  }
}

void DocWriter::choice(const char* key, std::string& value, const char* doc, const std::vector<std::string>& allowed) {
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : "|") + a;
  row(key, json(value).dump(), list, doc);
}

void DocWriter::row(const char* key, const std::string& def, const std::string& range, const char* doc) {
  out_ += "| `" + path(key) + "` | `" + def + "` | " + range + " | " + doc + " |\n";
}

std::vector<std::string> extends_chain(const std::string& path) {
  std::vector<std::string> chain;
  std::string current = path;
  while (true) {
    if (std::find(chain.begin(), chain.end(), current) != chain.end())
      throw Error("cyclic 'extends' chain", {current, 0, "extends"});
    chain.push_back(current);
    const json j = read_json_file(current);
    require(j.is_object(), "a config file must hold a JSON object", {current});
    auto it = j.find("extends");
    if (it == j.end()) break;
    require(it->is_string(), "expected a file name", {current, 0, "extends"});
    fs::path base = fs::path(current).parent_path() / it->get<std::string>();
    require(fs::exists(base), "base file '" + base.string() + "' does not exist", {current, 0, "extends"});
    current = base.lexically_normal().string();
  }
  std::reverse(chain.begin(), chain.end());
  return chain;
}

std::string resolve_config(const std::string& name_or_path, const std::string& dir) {
  if (fs::exists(name_or_path) && fs::is_regular_file(name_or_path)) return name_or_path;
  const fs::path candidate = fs::path(dir) / (name_or_path + ".json");
  if (fs::exists(candidate)) return candidate.string();
  throw Error("no config named '" + name_or_path + "': neither a file nor " + candidate.string());
}

void write_json_file(const std::string& path, const json& j) {
  std::ofstream out(path, std::ios::trunc);
  require(out.good(), "cannot open file for writing", {path});
  out << j.dump(2) << '\n';
  require(out.good(), "write failed", {path});
}

}  // namespace vti::config
