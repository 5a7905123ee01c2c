// Checks shared by the command-line tools (tools/vertebra-*.cpp).
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace vertebra::cli {

// The first option given with an empty value ("--distance ''"), or "".
// CLI11 turns an empty value into the type's default (0, "") without a word,
// so an empty value must be an error, not "use the default".
inline std::string FirstEmptyValue(const CLI::App& app) {
  for (const CLI::Option* o : app.get_options()) {
    if (o->get_expected_min() == 0 || o->count() == 0) continue;  // flags, options not given
    for (const std::string& r : o->results())
      if (r.empty()) return o->get_name();
  }
  return "";
}

// Parses the command line. nullopt: go on; otherwise the process exit code after
// CLI11 printed help (0) or a parse error (2, the tools' bad-input code).
inline std::optional<int> ParseOrExitCode(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  return std::nullopt;
}

}  // namespace vertebra::cli
