// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A small, strict option parser shared by every `rimu` subcommand: declared
// options only, values checked where they are read, one clear line per error.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/Result.h"

namespace rimu::cli {

struct OptionSpec {
  std::string name;   // "--csv"
  std::string value;  // "OUT" (empty: a flag without value)
  std::string help;   // one line, with units
  bool repeatable = false;
};

class Args {
 public:
  // Parses argv[first..]; positional arguments are collected in order.
  static Result<Args> parse(const std::string& command, const std::vector<OptionSpec>& specs,
                            int argc, char** argv, int first);

  bool has(const std::string& name) const { return values_.count(name) != 0; }
  std::optional<std::string> get(const std::string& name) const;
  std::vector<std::string> all(const std::string& name) const;
  const std::vector<std::string>& positional() const { return positional_; }

  // Typed getters: an Error names the option, the value and what was expected.
  Result<double> number(const std::string& name, double fallback, double min, double max) const;
  Result<long long> integer(const std::string& name, long long fallback, long long min,
                            long long max) const;
  Result<std::string> choice(const std::string& name, const std::string& fallback,
                             const std::vector<std::string>& allowed) const;

 private:
  std::string command_;
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positional_;
};

std::string formatHelp(const std::string& usage, const std::string& summary,
                       const std::vector<OptionSpec>& specs, const std::string& example);

// A `rimu` subcommand, declared once: what `rimu --help` lists, what
// `rimu NAME --help` prints, the options the dispatcher parses (main.cpp),
// and the body, which gets the parsed arguments and returns the exit code.
struct CommandSpec {
  const char* name;         // "decode"
  const char* summary;      // one line for `rimu --help`
  std::string usage;        // "rimu decode FILE|SESSION_DIR [OPTIONS]"
  std::string description;  // the help's paragraph
  const std::vector<OptionSpec>& options;
  std::string example;
  int (*run)(const Args& args);
};

// Prints "rimu: <message>" on stderr and returns the exit code for errors (2
// for usage, 1 for failures).
int fail(const std::string& message, int code = 1);

}  // namespace rimu::cli
