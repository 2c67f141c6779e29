// SPDX-License-Identifier: GPL-3.0-or-later
#include "Args.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace rimu::cli {

Result<Args> Args::parse(const std::string& command, const std::vector<OptionSpec>& specs, int argc,
                         char** argv, int first) {
  Args a;
  a.command_ = command;
  for (int i = first; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg.size() < 2 || arg.rfind("--", 0) != 0) {
      if (arg.size() > 1 && arg[0] == '-') {
        return Error{"rimu " + command + ": unknown option '" + arg + "' (see 'rimu " + command +
                     " --help')"};
      }
      a.positional_.push_back(arg);
      continue;
    }
    std::string name = arg, value;
    bool inlineValue = false;
    if (auto eq = arg.find('='); eq != std::string::npos) {
      name = arg.substr(0, eq);
      value = arg.substr(eq + 1);
      inlineValue = true;
    }
    const OptionSpec* spec = nullptr;
    for (const auto& s : specs)
      if (s.name == name) spec = &s;
    if (!spec) {
      return Error{"rimu " + command + ": unknown option '" + name + "' (see 'rimu " + command +
                   " --help')"};
    }
    if (spec->value.empty()) {
      if (inlineValue) return Error{"rimu " + command + ": option " + name + " takes no value"};
    } else if (!inlineValue) {
      if (i + 1 >= argc) {
        return Error{"rimu " + command + ": option " + name + " needs a value (" + spec->value +
                     ")"};
      }
      value = argv[++i];
    }
    auto& slot = a.values_[name];
    if (!slot.empty() && !spec->repeatable) {
      return Error{"rimu " + command + ": option " + name + " given more than once"};
    }
    slot.push_back(value);
  }
  return a;
}

std::optional<std::string> Args::get(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end() || it->second.empty()) return std::nullopt;
  return it->second.back();
}

std::vector<std::string> Args::all(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

Result<double> Args::number(const std::string& name, double fallback, double min,
                            double max) const {
  auto v = get(name);
  if (!v) return fallback;
  double x = 0;
  auto [p, ec] = std::from_chars(v->data(), v->data() + v->size(), x);
  if (ec != std::errc() || p != v->data() + v->size() || !std::isfinite(x)) {
    return Error{"rimu " + command_ + ": " + name + " '" + *v + "' is not a number"};
  }
  if (x < min || x > max) {
    std::ostringstream s;
    s << "rimu " << command_ << ": " << name << " " << *v << " is out of range (expected " << min
      << " to " << max << ")";
    return Error{s.str()};
  }
  return x;
}

Result<long long> Args::integer(const std::string& name, long long fallback, long long min,
                                long long max) const {
  auto v = get(name);
  if (!v) return fallback;
  long long x = 0;
  auto [p, ec] = std::from_chars(v->data(), v->data() + v->size(), x);
  if (ec != std::errc() || p != v->data() + v->size()) {
    return Error{"rimu " + command_ + ": " + name + " '" + *v + "' is not a whole number"};
  }
  if (x < min || x > max) {
    return Error{"rimu " + command_ + ": " + name + " " + *v + " is out of range (expected " +
                 std::to_string(min) + " to " + std::to_string(max) + ")"};
  }
  return x;
}

Result<std::string> Args::choice(const std::string& name, const std::string& fallback,
                                 const std::vector<std::string>& allowed) const {
  auto v = get(name);
  if (!v) return fallback;
  for (const auto& a : allowed)
    if (a == *v) return *v;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : "|") + a;
  return Error{"rimu " + command_ + ": " + name + " '" + *v + "' is not one of " + list};
}

std::string formatHelp(const std::string& usage, const std::string& summary,
                       const std::vector<OptionSpec>& specs, const std::string& example) {
  std::ostringstream s;
  s << "usage: " << usage << "\n\n" << summary << "\n\noptions:\n";
  for (const auto& o : specs) {
    std::string left = "  " + o.name + (o.value.empty() ? "" : " " + o.value);
    if (left.size() < 28)
      left.resize(28, ' ');
    else
      left += "\n" + std::string(28, ' ');
    s << left << o.help << (o.repeatable ? " (repeatable)" : "") << "\n";
  }
  s << "  --help                    show this help\n";
  if (!example.empty()) s << "\nexample:\n  " << example << "\n";
  return s.str();
}

int fail(const std::string& message, int code) {
  std::fprintf(stderr, "%s\n", message.c_str());
  return code;
}

}  // namespace rimu::cli
