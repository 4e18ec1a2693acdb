#pragma once
// "{binary} {config} {input}" -> argv. The template is split on spaces first and each word is
// then substituted, so a path with spaces stays one argument. An unknown placeholder is an error
// naming it (a typo in configs/baselines.json must not silently drop an argument).
#include <map>
#include <string>
#include <vector>

namespace vti::baselines {

std::string substitute(const std::string& text, const std::map<std::string, std::string>& vars,
                       const std::string& where);
std::vector<std::string> expand_command(const std::string& templ, const std::map<std::string, std::string>& vars,
                                        const std::string& where);

}  // namespace vti::baselines
