// SPDX-License-Identifier: GPL-3.0-or-later
#include "record/AllanJsonReader.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "common/JsonDescribe.h"
#include "record/AllanJson.h"

namespace rimu::record {

using nlohmann::json;

bool ChannelResult::isBoard() const {
  if (source.size() < 2 || source[0] != 'b') return false;
  for (size_t i = 1; i < source.size(); ++i)
    if (source[i] < '0' || source[i] > '9') return false;
  return true;
}

namespace {

struct Ctx {
  const std::string& source;
  std::string err;
  bool fail(const std::string& path, const std::string& what) {
    if (err.empty()) err = oneLine(source + ": " + path + ": " + what);
    return false;
  }
};

bool number(Ctx& c, const json& o, const char* key, const std::string& path, double* out,
            bool required = true) {
  auto it = o.find(key);
  if (it == o.end() || it->is_null()) {
    if (required) return c.fail(path, std::string("missing number \"") + key + "\"");
    return true;
  }
  if (!it->is_number()) return c.fail(path + "." + key, "expected a number");
  const double v = it->get<double>();
  if (!std::isfinite(v)) return c.fail(path + "." + key, "expected a finite number");
  *out = v;
  return true;
}

// The factor display -> SI for a value given in `unit`.
bool siFactor(Ctx& c, allan::SensorKind kind, allan::Term t, const std::string& unit,
              const std::string& path, double* f) {
  const allan::TermUnit& u = allan::termUnit(kind, t);
  if (unit == u.si) {
    *f = 1;
  } else if (unit == u.display) {
    *f = 1.0 / u.display_per_si;
  } else {
    return c.fail(path + ".unit", "unit '" + unit + "': expected '" + u.display + "' or '" + u.si +
                                      "' for " + allan::termName(t));
  }
  return true;
}

bool parseChannel(Ctx& c, const json& ch, const std::string& path, ChannelResult* out) {
  if (!ch.is_object()) return c.fail(path, "expected an object");
  auto name = ch.find("name");
  if (name == ch.end() || !name->is_string()) return c.fail(path, "missing string \"name\"");
  out->name = name->get<std::string>();
  const auto d1 = out->name.find('.');
  const auto d2 = d1 == std::string::npos ? d1 : out->name.find('.', d1 + 1);
  if (d1 == std::string::npos || d2 == std::string::npos || d1 == 0 || d2 == d1 + 1 ||
      d2 + 1 >= out->name.size())
    return c.fail(path + ".name",
                  "'" + out->name + "': expected SOURCE.SENSOR.AXIS, e.g. b1.gyr.x");
  out->source = out->name.substr(0, d1);
  out->sensor = out->name.substr(d1 + 1, d2 - d1 - 1);
  out->axis = out->name.substr(d2 + 1);
  out->has_params = sensorKindOf(out->sensor, &out->kind);
  if (auto u = ch.find("unit"); u != ch.end() && u->is_string()) out->unit = u->get<std::string>();
  if (!number(c, ch, "rate_hz", path, &out->rate_hz, false)) return false;
  double samples = 0;
  if (!number(c, ch, "samples", path, &samples, false)) return false;
  if (samples < 0 || samples > 1e18) return c.fail(path + ".samples", "expected 0 .. 1e18");
  out->samples = uint64_t(samples);

  if (auto pts = ch.find("points"); pts != ch.end() && !pts->is_null()) {
    if (!pts->is_array()) return c.fail(path + ".points", "expected an array");
    out->points.reserve(pts->size());
    for (size_t i = 0; i < pts->size(); ++i) {
      const json& p = (*pts)[i];
      const std::string pp = path + ".points[" + std::to_string(i) + "]";
      if (!p.is_object()) return c.fail(pp, "expected an object");
      CurvePoint cp;
      if (!number(c, p, "tau", pp, &cp.tau_s) || !number(c, p, "dev", pp, &cp.dev)) return false;
      cp.lo = cp.hi = cp.dev;
      if (!number(c, p, "lo", pp, &cp.lo, false) || !number(c, p, "hi", pp, &cp.hi, false))
        return false;
      if (!(cp.tau_s > 0)) return c.fail(pp + ".tau", "expected tau > 0 s");
      out->points.push_back(cp);
    }
  }
  if (!out->has_params) return true;

  const json* params = nullptr;
  if (auto it = ch.find("params"); it != ch.end() && !it->is_null()) {
    if (!it->is_object()) return c.fail(path + ".params", "expected an object");
    params = &*it;
  }
  const json* readout = nullptr;
  if (auto it = ch.find("readout"); it != ch.end() && !it->is_null()) {
    if (!it->is_object()) return c.fail(path + ".readout", "expected an object");
    readout = &*it;
  }
  const json* why = nullptr;
  if (auto it = ch.find("not_determined"); it != ch.end() && it->is_object()) why = &*it;

  if (auto f = ch.find("fit"); f != ch.end() && f->is_object())
    if (auto w = f->find("warning"); w != f->end() && w->is_string())
      out->fit_warning = w->get<std::string>();
  for (allan::Term t : allan::kAllTerms) {
    const int k = int(t);
    const char* tn = allan::termName(t);
    TermValue& tv = out->params[size_t(k)];
    if (params) {
      auto it = params->find(tn);
      if (it != params->end() && !it->is_null()) {
        const std::string pp = path + ".params." + tn;
        if (!it->is_object()) return c.fail(pp, "expected an object or null");
        double f = 1;
        double v = 0;
        if (auto si = it->find("value_si"); si != it->end() && !si->is_null()) {
          if (!number(c, *it, "value_si", pp, &v)) return false;
          double disp = 0;
          if (!number(c, *it, "value", pp, &disp, false)) return false;
          auto u = it->find("unit");
          if (u != it->end() && u->is_string()) {
            if (!siFactor(c, out->kind, t, u->get<std::string>(), pp, &f)) return false;
          } else {
            f = 1.0 / allan::termUnit(out->kind, t).display_per_si;
          }
        } else {
          if (!number(c, *it, "value", pp, &v)) return false;
          auto u = it->find("unit");
          if (u == it->end() || !u->is_string()) return c.fail(pp, "missing string \"unit\"");
          if (!siFactor(c, out->kind, t, u->get<std::string>(), pp, &f)) return false;
          v *= f;
        }
        double lo = v / f, hi = v / f;
        if (!number(c, *it, "lo", pp, &lo, false) || !number(c, *it, "hi", pp, &hi, false))
          return false;
        // A finite number in display units can still overflow in SI (fuzzer).
        if (!std::isfinite(v) || !std::isfinite(lo * f) || !std::isfinite(hi * f))
          return c.fail(pp, "value or interval out of range once converted to SI");
        tv.determined = true;
        tv.value_si = v;
        tv.lo_si = lo * f;
        tv.hi_si = hi * f;
        // Issue 18 (optional; older files have neither): where the value comes from.
        if (auto src = it->find("source"); src != it->end() && src->is_string())
          tv.from_readout = src->get<std::string>() == "readout";
        if (auto inc = it->find("inconsistent"); inc != it->end() && inc->is_boolean())
          tv.inconsistent = inc->get<bool>();
        if (auto note = it->find("note"); note != it->end() && note->is_string())
          tv.note = note->get<std::string>();
      }
    }
    if (!tv.determined && why) {
      auto it = why->find(tn);
      if (it != why->end() && it->is_string()) tv.reason = it->get<std::string>();
    }
    if (readout) {
      auto it = readout->find(tn);
      if (it != readout->end() && !it->is_null()) {
        const std::string pp = path + ".readout." + tn;
        if (!it->is_object()) return c.fail(pp, "expected an object or null");
        double v = 0, tau = 0, f = 1;
        if (!number(c, *it, "value", pp, &v) || !number(c, *it, "tau", pp, &tau)) return false;
        auto u = it->find("unit");
        if (u != it->end() && u->is_string()) {
          if (!siFactor(c, out->kind, t, u->get<std::string>(), pp, &f)) return false;
        } else {
          f = 1.0 / allan::termUnit(out->kind, t).display_per_si;
        }
        TermReadout& r = out->readout[size_t(k)];
        if (!std::isfinite(v * f)) return c.fail(pp, "value out of range once converted to SI");
        r.determined = true;
        r.value_si = v * f;
        r.tau_s = tau;
      }
    }
  }
  return true;
}

}  // namespace

Result<AllanResult> parseAllanResult(const std::string& text, const std::string& source) {
  json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded())
    return Error{source + ": not valid JSON (expected the output of `rimu allan --json`)"};
  if (!j.is_object()) return Error{source + ": expected a JSON object with \"channels\""};
  Ctx c{source, {}};
  AllanResult r;
  if (auto it = j.find("input"); it != j.end() && it->is_string()) r.input = it->get<std::string>();
  if (auto it = j.find("format"); it != j.end() && it->is_string())
    r.format = it->get<std::string>();
  if (auto it = j.find("dev"); it != j.end() && it->is_string()) r.dev = it->get<std::string>();
  if (!number(c, j, "confidence", "$", &r.confidence, false) ||
      !number(c, j, "skip_s", "$", &r.skip_s, false))
    return Error{c.err};
  auto ch = j.find("channels");
  if (ch == j.end() || !ch->is_array())
    return Error{source +
                 ": $: missing array \"channels\" (is this an Allan JSON of `rimu allan "
                 "--json`?)"};
  r.channels.resize(ch->size());
  for (size_t i = 0; i < ch->size(); ++i)
    if (!parseChannel(c, (*ch)[i], "$.channels[" + std::to_string(i) + "]", &r.channels[i]))
      return Error{c.err};
  if (r.channels.empty()) return Error{source + ": $.channels: empty"};
  return r;
}

}  // namespace rimu::record
