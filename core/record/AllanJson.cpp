// SPDX-License-Identifier: GPL-3.0-or-later
#include "record/AllanJson.h"

#include <cmath>
#include <string>
#include <utility>

namespace rimu::record {

using nlohmann::json;
using namespace rimu::allan;

namespace {
// Sensor part -> kind: rate gyroscope / delta angle; accelerometer / delta
// velocity / inclinometer.
constexpr std::pair<const char*, SensorKind> kSensorParts[] = {
    {"gyr", SensorKind::Gyro},  {"dang", SensorKind::Gyro}, {"acc", SensorKind::Accel},
    {"dvel", SensorKind::Accel}, {"incl", SensorKind::Accel}};
}  // namespace

bool sensorKindOf(const std::string& sensor, SensorKind* kind) {
  for (const auto& [part, k] : kSensorParts)
    if (sensor == part) {
      *kind = k;
      return true;
    }
  return false;
}

ChannelSensor channelSensor(const std::string& name) {
  for (const auto& [part, k] : kSensorParts)
    if (name.find("." + std::string(part) + ".") != std::string::npos)
      return k == SensorKind::Gyro ? ChannelSensor::Gyro : ChannelSensor::Accel;
  return ChannelSensor::Other;
}

const char* inputKindName(InputKind k) {
  return k == InputKind::Rate ? "rate" : k == InputKind::Integrated ? "integrated" : "increments";
}

std::string devTypeName(DevType t) {
  switch (t) {
    case DevType::OADEV:
      return "oadev";
    case DevType::ADEV:
      return "adev";
    case DevType::MDEV:
      return "mdev";
    default:
      return "hdev";
  }
}

void estimateParams(AllanChannel& c) {
  c.haveParams = false;
  const ChannelSensor k = channelSensor(c.name);
  if (k == ChannelSensor::Other) {
    c.paramsError = "noise parameters are defined for gyroscopes and accelerometers only";
    return;
  }
  c.sensor = k == ChannelSensor::Gyro ? SensorKind::Gyro : SensorKind::Accel;
  auto p = estimateNoiseParams(c.dev, c.sensor);
  if (p) {
    c.params = std::move(*p);
    c.haveParams = true;
  } else {
    c.paramsError = p.error().message;
  }
}

void applyMotion(AllanChannel& c, const MotionReport& m) {
  c.motion = m;
  if (m.is_static || !c.haveParams) return;
  c.params.warning = m.text + (c.params.warning.empty() ? "" : "; " + c.params.warning);
  for (auto& p : c.params.fit)
    if (p.determined) {
      p.inconsistent = true;
      p.note = m.text + (p.note.empty() ? "" : "; " + p.note);
    }
}

json paramsJson(const AllanChannel& r) {
  json params = json::object(), readout = json::object(), reasons = json::object();
  for (Term t : kAllTerms) {
    const char* k = termName(t);
    if (!r.haveParams) {
      params[k] = nullptr;
      readout[k] = nullptr;
      reasons[k] = r.paramsError;
      continue;
    }
    const TermUnit& u = termUnit(r.sensor, t);
    const FittedParam& p = r.params[t];
    if (p.determined) {
      params[k] = {{"value", p.value * u.display_per_si},
                   {"lo", p.lo * u.display_per_si},
                   {"hi", p.hi * u.display_per_si},
                   {"unit", u.display},
                   {"value_si", p.value},
                   {"unit_si", u.si},
                   {"source", paramSourceName(p.source)}};
      if (p.inconsistent) {
        params[k]["inconsistent"] = true;
        params[k]["note"] = p.note;
      }
    } else {
      params[k] = nullptr;
      reasons[k] = p.reason;
    }
    const SlopeReadout& l = r.params.line(t);
    if (l.determined)
      readout[k] = {{"value", l.value * u.display_per_si}, {"unit", u.display}, {"tau", l.tau_s}};
    else
      readout[k] = nullptr;
  }
  json doc{{"params", params}, {"readout", readout}, {"not_determined", reasons}};
  if (r.haveParams) doc["fit"] = fitJson(r.params);
  if (r.motion) {
    const MotionReport& m = *r.motion;
    auto n = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
    doc["motion"] = {{"static", m.is_static},        {"windows", m.windows},
                     {"moving", m.moving},           {"floor", m.floor},
                     {"first_t", n(m.first_t_s)},    {"worst_t", n(m.worst_t_s)},
                     {"worst_ratio", m.worst_ratio}, {"text", m.text}};
  }
  return doc;
}

json fitJson(const NoiseParams& p) {
  json misfits = json::array();
  for (const Misfit& m : p.misfits)
    misfits.push_back({{"tau_lo", m.tau_lo_s},
                       {"tau_hi", m.tau_hi_s},
                       {"ratio", m.ratio},
                       {"tau_worst", m.tau_worst_s},
                       {"terms", m.terms}});
  json f{{"tau_min", p.fit_tau_min_s}, {"tau_max", p.fit_tau_max_s},
         {"points", p.fit_points},     {"chi2_per_dof", p.chi2_per_dof},
         {"consistent", p.consistent()}, {"warning", p.warning},
         {"misfits", misfits}};
  if (p.filter_tau_s > 0)
    f["filter"] = {{"tau", p.filter_tau_s},
                   {"time_constant", p.filter_time_constant_s},
                   {"slope", p.filter_slope},
                   {"note", p.filter_note}};
  else
    f["filter"] = nullptr;
  return f;
}

json channelJson(const AllanChannel& r) {
  json pts = json::array();
  for (const DevPoint& p : r.dev.points)
    pts.push_back({{"tau", p.tau_s},
                   {"dev", p.dev},
                   {"lo", p.lo},
                   {"hi", p.hi},
                   {"edf", p.edf},
                   {"n", p.n},
                   {"m", p.m},
                   {"alpha", p.alpha},
                   {"alpha_identified", p.alpha_identified}});
  json c = {{"name", r.name},       {"unit", r.unit}, {"input_kind", inputKindName(r.kind)},
            {"rate_hz", r.rate_hz}, {"t0_s", r.t0_s}, {"samples", r.samples},
            {"gaps", r.dev.gaps},   {"points", pts}};
  c.update(paramsJson(r));
  return c;
}

json allanDocument(const std::string& input, const std::string& format, DevType dev,
                   double confidence, double skip_s, const std::vector<AllanChannel>& channels) {
  json chans = json::array();
  for (const AllanChannel& c : channels) chans.push_back(channelJson(c));
  return json{{"input", input},           {"format", format}, {"dev", devTypeName(dev)},
              {"confidence", confidence}, {"skip_s", skip_s}, {"channels", chans}};
}

}  // namespace rimu::record
