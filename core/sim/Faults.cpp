// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/Faults.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <numbers>

namespace rimu::sim {

namespace {

bool parseNumber(const std::string& s, double& out) {
  if (s.empty() || s.size() > 40) return false;
  for (char c : s)
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == 'e' ||
          c == 'E' || c == '+'))
      return false;
  char* end = nullptr;
  const std::string copy = s;
  out = std::strtod(copy.c_str(), &end);
  return end == copy.c_str() + copy.size() && std::isfinite(out);
}

Error bad(const std::string& spec, const std::string& why) {
  return Error{"fault \"" + spec + "\": " + why +
               " (expected BOARD[.SENSOR[.AXIS]]:KIND@T_S[+DURATION_S][:VALUE])"};
}

}  // namespace

const char* faultKindName(FaultKind k) {
  switch (k) {
    case FaultKind::Stuck:
      return "stuck";
    case FaultKind::BiasStep:
      return "bias-step";
    case FaultKind::Spike:
      return "spike";
    case FaultKind::Noise:
      return "noise";
    case FaultKind::Dropout:
      return "dropout";
  }
  return "?";
}

Result<FaultSpec> parseFault(const std::string& spec) {
  std::string shown = spec.size() > 80 ? spec.substr(0, 80) + "..." : spec;
  for (char& c : shown)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7E) c = '?';
  FaultSpec f;
  f.text = shown;
  const size_t colon = spec.find(':');
  if (colon == std::string::npos) return bad(shown, "missing ':' after the target");
  const std::string target = spec.substr(0, colon);
  std::string rest = spec.substr(colon + 1);

  // target: BOARD[.SENSOR[.AXIS]]
  std::vector<std::string> parts;
  size_t start = 0;
  for (;;) {
    const size_t dot = target.find('.', start);
    parts.push_back(target.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (parts.size() > 3) return bad(shown, "target \"" + target + "\" has too many parts");
  if (parts[0].empty()) return bad(shown, "missing board id");
  for (unsigned char c : parts[0])
    if (!(std::isalnum(c) || c == '_'))
      return bad(shown, "board id \"" + parts[0] + "\" may contain only letters, digits, '_'");
  f.board = parts[0];
  if (parts.size() >= 2) {
    const std::string& s = parts[1];
    if (s == "gyr")
      f.sensor = 0;
    else if (s == "acc")
      f.sensor = 1;
    else if (s == "mag")
      f.sensor = 2;
    else
      return bad(shown, "unknown sensor \"" + s + "\" (expected gyr, acc or mag)");
  }
  if (parts.size() == 3) {
    const std::string& a = parts[2];
    if (a == "x")
      f.axis = 0;
    else if (a == "y")
      f.axis = 1;
    else if (a == "z")
      f.axis = 2;
    else
      return bad(shown, "unknown axis \"" + a + "\" (expected x, y or z)");
  }

  // KIND@T_S[+DURATION_S][:VALUE]
  const size_t at = rest.find('@');
  if (at == std::string::npos) return bad(shown, "missing '@' and the start time");
  const std::string kind = rest.substr(0, at);
  if (kind == "stuck")
    f.kind = FaultKind::Stuck;
  else if (kind == "bias-step")
    f.kind = FaultKind::BiasStep;
  else if (kind == "spike")
    f.kind = FaultKind::Spike;
  else if (kind == "noise")
    f.kind = FaultKind::Noise;
  else if (kind == "dropout")
    f.kind = FaultKind::Dropout;
  else
    return bad(shown, "unknown kind \"" + kind +
                          "\" (expected stuck, bias-step, spike, noise or dropout)");
  rest = rest.substr(at + 1);
  std::string value_text;
  bool has_value = false;
  const size_t vcolon = rest.find(':');
  if (vcolon != std::string::npos) {
    value_text = rest.substr(vcolon + 1);
    has_value = true;
    rest = rest.substr(0, vcolon);
  }
  // A '+' that is not at position 0 and not after an exponent starts the duration.
  size_t plus = std::string::npos;
  for (size_t i = 1; i < rest.size(); ++i)
    if (rest[i] == '+' && rest[i - 1] != 'e' && rest[i - 1] != 'E') {
      plus = i;
      break;
    }
  const std::string t_text = rest.substr(0, plus);
  if (!parseNumber(t_text, f.t_s) || f.t_s < 0)
    return bad(shown, "start time \"" + t_text + "\" is not a number of seconds >= 0");
  if (plus != std::string::npos) {
    const std::string d_text = rest.substr(plus + 1);
    if (!parseNumber(d_text, f.duration_s) || !(f.duration_s > 0))
      return bad(shown, "duration \"" + d_text + "\" is not a number of seconds > 0");
    f.has_duration = true;
  }
  const bool needs_value =
      f.kind == FaultKind::BiasStep || f.kind == FaultKind::Spike || f.kind == FaultKind::Noise;
  if (needs_value && !has_value)
    return bad(shown, std::string(faultKindName(f.kind)) + " needs a value (':VALUE')");
  if (!needs_value && has_value)
    return bad(shown, std::string(faultKindName(f.kind)) + " takes no value");
  if (has_value) {
    if (!parseNumber(value_text, f.value))
      return bad(shown, "value \"" + value_text + "\" is not a number");
    if (f.kind == FaultKind::Noise && f.value < 0)
      return bad(shown, "noise factor \"" + value_text + "\" must be >= 0");
  }
  if (f.kind == FaultKind::Dropout && f.sensor >= 0)
    return bad(shown, "dropout applies to a whole board: give BOARD only");
  if ((f.kind == FaultKind::BiasStep || f.kind == FaultKind::Spike) && f.sensor < 0)
    return bad(shown, std::string(faultKindName(f.kind)) +
                          " needs a sensor (gyr, acc or mag): its value has the sensor's unit");
  return f;
}

Result<std::vector<FaultSpec>> parseFaults(const std::vector<std::string>& specs,
                                           const std::vector<std::string>& board_ids) {
  std::vector<FaultSpec> out;
  for (const auto& s : specs) {
    auto f = parseFault(s);
    if (!f) return f.error();
    bool found = false;
    std::string list;
    for (const auto& id : board_ids) {
      found = found || id == f->board;
      list += (list.empty() ? "" : ", ") + id;
    }
    if (!found)
      return Error{"fault \"" + f->text + "\": unknown board \"" + f->board +
                   "\" (the configuration has " + list + ")"};
    out.push_back(*f);
  }
  return out;
}

double faultValueSI(const FaultSpec& f) {
  switch (f.kind) {
    case FaultKind::Noise:
      return f.value;
    case FaultKind::BiasStep:
    case FaultKind::Spike:
      if (f.sensor == 0) return f.value * std::numbers::pi / 180.0;  // deg/s -> rad/s
      if (f.sensor == 1) return f.value * 1e-3 * 9.80665;  // mg -> m/s^2 (standard gravity)
      return f.value;                                      // uT
    default:
      return 0;
  }
}

}  // namespace rimu::sim
