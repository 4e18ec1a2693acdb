#include "eval/run_status.hpp"

#include "core/common/error.hpp"
#include "core/config/config.hpp"

namespace vti::eval {

nlohmann::json StatusRecord::to_json() const {
  nlohmann::json j = {{"status", to_string(status)},
                      {"initialised", initialised},
                      {"init_time_s", init_time_s ? nlohmann::json(*init_time_s) : nlohmann::json()},
                      {"tracking_lost", tracking_lost},
                      {"lost_time_s", lost_time_s ? nlohmann::json(*lost_time_s) : nlohmann::json()},
                      {"frames_processed", frames_processed},
                      {"sequence", sequence},
                      {"config", config},
                      {"message", message}};
  if (!method.empty()) j["method"] = method;
  if (!group.empty()) j["group"] = group;
  return j;
}

namespace {
template <class T, class Check>
void get(const nlohmann::json& j, const char* key, T& out, const std::string& file, const char* expected, Check check,
         bool required) {
  auto it = j.find(key);
  if (it == j.end()) {
    if (required) throw Error(std::string("missing field (expected ") + expected + ")", {file, 0, key});
    return;
  }
  if (!check(*it))
    throw Error(std::string("expected ") + expected + ", got " + config::json_type_name(*it) + " " + it->dump(),
                {file, 0, key});
  out = it->get<T>();
}

void get_optional_number(const nlohmann::json& j, const char* key, std::optional<double>& out, const std::string& file) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return;
  if (!it->is_number()) throw Error("expected a number or null, got " + it->dump(), {file, 0, key});
  out = it->get<double>();
}
}  // namespace

StatusRecord parse_status_record(const nlohmann::json& j, const std::string& file) {
  if (!j.is_object()) throw Error("status.json must hold an object", {file});
  StatusRecord s;
  auto is_str = [](const nlohmann::json& v) { return v.is_string(); };
  auto is_bool = [](const nlohmann::json& v) { return v.is_boolean(); };
  auto is_int = [](const nlohmann::json& v) { return v.is_number_integer(); };
  std::string word;
  get(j, "status", word, file, "a string", is_str, true);
  s.status = parse_run_status_word(word, file);
  get(j, "initialised", s.initialised, file, "a boolean", is_bool, false);
  get(j, "tracking_lost", s.tracking_lost, file, "a boolean", is_bool, false);
  get(j, "frames_processed", s.frames_processed, file, "an integer", is_int, false);
  get(j, "sequence", s.sequence, file, "a string", is_str, false);
  get(j, "config", s.config, file, "a string", is_str, false);
  get(j, "message", s.message, file, "a string", is_str, false);
  get(j, "method", s.method, file, "a string", is_str, false);
  get(j, "group", s.group, file, "a string", is_str, false);
  get_optional_number(j, "init_time_s", s.init_time_s, file);
  get_optional_number(j, "lost_time_s", s.lost_time_s, file);
  return s;
}

StatusRecord read_status_record(const std::string& path) { return parse_status_record(config::read_json_file(path), path); }

}  // namespace vti::eval
