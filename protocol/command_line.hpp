// What the programs share on their command line (CLI11): parsing with the exit-code scheme of
// protocol/exit_codes.hpp, and validators for numbers that refuse NaN and infinities (CLI11's
// PositiveNumber and NonNegativeNumber let NaN through: NaN <= 0 is false).
// Header-only; a program that includes it links CLI11::CLI11.
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "protocol/exit_codes.hpp"

namespace aerie {

// A number that is finite and > 0 (seconds, rates, periods).
inline const CLI::Validator kFinitePositive(
    [](const std::string& text) -> std::string {
      double v = 0;
      if (!CLI::detail::lexical_cast(text, v)) return "not a number: " + text;
      if (!std::isfinite(v) || !(v > 0)) return "must be a finite number > 0, got " + text;
      return "";
    },
    "POSITIVE");

// A number that is finite and >= 0.
inline const CLI::Validator kFiniteNonNegative(
    [](const std::string& text) -> std::string {
      double v = 0;
      if (!CLI::detail::lexical_cast(text, v)) return "not a number: " + text;
      if (!std::isfinite(v) || !(v >= 0)) return "must be a finite number >= 0, got " + text;
      return "";
    },
    "NONNEGATIVE");

// Parses the command line. Returns the code to exit with now: kExitOk after --help (printed),
// kExitBadInput after a parse error (printed on stderr as "PROGRAM: WHAT (see --help)");
// std::nullopt when the program goes on.
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, and flags that print and exit
    app.exit(e);
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    std::string name = app.get_name();
    if (name.empty()) name = argc > 0 ? std::string(argv[0]) : std::string("aerie");
    std::fprintf(stderr, "%s: %s (see --help)\n", name.c_str(), e.what());
    return kExitBadInput;
  }
  return std::nullopt;
}

}  // namespace aerie
