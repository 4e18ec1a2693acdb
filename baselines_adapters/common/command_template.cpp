#include "baselines_adapters/common/command_template.hpp"

#include "core/common/error.hpp"

namespace vti::baselines {

std::string substitute(const std::string& text, const std::map<std::string, std::string>& vars,
                       const std::string& where) {
  std::string out;
  size_t p = 0;
  while (p < text.size()) {
    const size_t open = text.find('{', p);
    if (open == std::string::npos) {
      out += text.substr(p);
      break;
    }
    const size_t close = text.find('}', open);
    require(close != std::string::npos, "unbalanced '{' in template '" + text + "'", {"", 0, where});
    out += text.substr(p, open - p);
    const std::string key = text.substr(open + 1, close - open - 1);
    auto it = vars.find(key);
    if (it == vars.end()) {
      std::string known;
      for (const auto& kv : vars) known += (known.empty() ? "" : ", ") + ("{" + kv.first + "}");
      throw Error("unknown placeholder {" + key + "} in '" + text + "' (known: " + known + ")", {"", 0, where});
    }
    out += it->second;
    p = close + 1;
  }
  return out;
}

std::vector<std::string> expand_command(const std::string& templ, const std::map<std::string, std::string>& vars,
                                        const std::string& where) {
  std::vector<std::string> argv;
  size_t p = 0;
  while (p < templ.size()) {
    const size_t a = templ.find_first_not_of(" \t", p);
    if (a == std::string::npos) break;
    size_t b = templ.find_first_of(" \t", a);
    if (b == std::string::npos) b = templ.size();
    argv.push_back(substitute(templ.substr(a, b - a), vars, where));
    p = b;
  }
  require(!argv.empty() && !argv[0].empty(), "empty command template", {"", 0, where});
  return argv;
}

}  // namespace vti::baselines
