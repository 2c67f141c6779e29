// SPDX-License-Identifier: GPL-3.0-or-later
// rimu.allan and rimu.noise_params: the Allan engine (core/allan) on a NumPy
// channel, with the options and the error messages of `rimu allan`; the
// noise parameters are the channel's part of the `rimu allan --json`
// document (core/record/AllanJson.h), motion check included.
#include <cmath>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "Bindings.h"
#include "Convert.h"
#include "allan/Deviation.h"
#include "record/AllanJson.h"
#include "record/MotionCheck.h"

namespace rimu::python {

namespace {

using namespace rimu::allan;

const char* noiseName(int alpha) {
  switch (alpha) {
    case 2:
      return "white PM";
    case 1:
      return "flicker PM";
    case 0:
      return "white FM";
    case -1:
      return "flicker FM";
    case -2:
      return "random-walk FM";
    case -3:
      return "flicker-walk FM";
    case -4:
      return "random-run FM";
    default:
      return "";
  }
}

struct Request {
  std::span<const double> x;
  double tau0_s = 0;
  InputKind kind = InputKind::Rate;
  DeviationOptions opt;
};

using Samples = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The arguments as `rimu allan` checks its options, in the same order, with
// its messages.
// threads=None: two where the machine has two cores or more (the noise
// identification beside the sums, docs/performance.md), else one.
int defaultThreads() {
  return std::thread::hardware_concurrency() >= 2 ? 2 : 1;
}

Request parse(const Samples& x, double rate_hz, const std::string& kind, const py::object& taus,
              const std::string& input_kind, double confidence, bool stable32_limit,
              int threads) {
  Request r;
  if (x.ndim() != 1) raise("rimu allan: x must be a one-dimensional array of samples");
  if (!std::isfinite(rate_hz) || rate_hz < 0 || rate_hz > 1e7)
    raise(outOfRange("allan", "--rate", rate_hz, 0, 1e7));
  if (!(rate_hz > 0)) raise("rimu allan: rate must be the sample rate in Hz (greater than 0)");
  if (input_kind == "rate" || input_kind == "auto")  // auto: rate, as the CLI for such a channel
    r.kind = InputKind::Rate;
  else if (input_kind == "integrated")
    r.kind = InputKind::Integrated;
  else if (input_kind == "increments")
    r.kind = InputKind::Increments;
  else
    raise(notOneOf("allan", "--input-kind", input_kind, {"auto", "rate", "integrated", "increments"}));
  // taus: the CLI's text, or a sequence of tau values in seconds (the CLI's list t1,t2,...).
  std::string tauText;
  if (py::isinstance<py::str>(taus)) {
    tauText = taus.cast<std::string>();
  } else {
    for (const auto& t : taus) tauText += (tauText.empty() ? "" : ",") + shortest(t.cast<double>());
  }
  r.opt.taus = take(parseTauSpec(tauText), "rimu allan: --taus ");
  r.opt.taus.stable32_limit = stable32_limit;
  const std::vector<std::string> devs{"oadev", "adev", "mdev", "hdev"};
  if (kind == "oadev")
    r.opt.type = DevType::OADEV;
  else if (kind == "adev")
    r.opt.type = DevType::ADEV;
  else if (kind == "mdev")
    r.opt.type = DevType::MDEV;
  else if (kind == "hdev")
    r.opt.type = DevType::OHDEV;
  else
    raise(notOneOf("allan", "--dev", kind, devs));
  if (!std::isfinite(confidence) || confidence < 0 || confidence > 1)
    raise(outOfRange("allan", "--confidence", confidence, 0, 1));
  if (!(confidence > 0 && confidence < 1))
    raise("rimu allan: --confidence " + shortest(confidence) +
          " is out of range (expected a probability strictly between 0 and 1, e.g. 0.683 or "
          "0.95)");
  r.opt.confidence = confidence;
  if (threads < 0 || threads > 1024)
    raise("rimu allan: threads " + std::to_string(threads) +
          " is out of range (expected 0 = every core, or 1 to 1024)");
  r.opt.threads = static_cast<unsigned>(threads);
  r.tau0_s = 1.0 / rate_hz;
  r.x = std::span<const double>(x.data(), static_cast<size_t>(x.size()));
  return r;
}

// The deviation of one request, the GIL released; errors as the CLI words them.
// Each thread keeps its phase buffer for the next call (toPhase reuses its
// memory): a fresh buffer per call would pay the page faults of N + 1 doubles
// again, a third of the time on a 1.8 M-sample channel. The buffer holds the
// largest channel a thread has seen (with threads >= 2, deviation() keeps a
// second one for the identifying thread's own phase).
DevResult compute(const Request& r) {
  static thread_local Phase phase;
  std::optional<Error> error;
  DevResult out;
  {
    py::gil_scoped_release release;
    if (auto f = averagingFactors(r.opt.taus, r.x.size(), r.tau0_s, r.opt.type); !f) {
      error = Error{"rimu allan: --taus: " + f.error().message};
    } else if (auto d = deviation(r.x, r.kind, r.tau0_s, r.opt, phase); !d) {
      error = Error{"rimu allan: " + d.error().message};
    } else if (d->points.empty()) {
      error = Error{"rimu allan: no tau could be computed (" + std::to_string(r.x.size()) +
                    " samples)"};
    } else {
      out = std::move(*d);
    }
  }
  if (error) raise(error->message);
  return out;
}

py::dict allanDict(DevResult&& d, const Request& r) {
  const size_t n = d.points.size();
  std::vector<double> tau(n), dev(n), lo(n), hi(n), edf(n);
  std::vector<uint64_t> terms(n);
  std::vector<int64_t> m(n);
  std::vector<int32_t> alpha(n);
  std::vector<uint8_t> identified(n);
  py::list noise;
  for (size_t i = 0; i < n; ++i) {
    const DevPoint& p = d.points[i];
    tau[i] = p.tau_s;
    dev[i] = p.dev;
    lo[i] = p.lo;
    hi[i] = p.hi;
    edf[i] = p.edf;
    terms[i] = p.n;
    m[i] = p.m;
    alpha[i] = p.alpha;
    identified[i] = p.alpha_identified ? 1 : 0;
    noise.append(noiseName(p.alpha));
  }
  py::dict out;
  out["tau_s"] = toArray(std::move(tau));
  out["dev"] = toArray(std::move(dev));
  out["lo"] = toArray(std::move(lo));
  out["hi"] = toArray(std::move(hi));
  out["edf"] = toArray(std::move(edf));
  out["n"] = toArray(std::move(terms));
  out["m"] = toArray(std::move(m));
  out["alpha"] = toArray(std::move(alpha));
  out["alpha_identified"] = toArray(std::move(identified)).attr("astype")("bool");
  out["noise"] = noise;
  out["kind"] = record::devTypeName(d.type);
  out["input_kind"] = record::inputKindName(r.kind);
  out["tau0_s"] = d.tau0_s;
  out["samples"] = d.samples;
  out["gaps"] = d.gaps;
  out["confidence"] = d.confidence;
  return out;
}

}  // namespace

void bindAllan(py::module_& m) {
  m.def(
      "allan",
      [](const Samples& x, double rate, const std::string& kind, const py::object& taus,
         const std::string& input_kind, double confidence, bool stable32_limit,
         const py::object& threads) {
        int n = defaultThreads();
        if (!threads.is_none()) {
          if (!py::isinstance<py::int_>(threads) || py::isinstance<py::bool_>(threads))
            raise("rimu allan: threads must be None (the default: 2 where the machine has two "
                  "cores or more) or a whole number, 0 = every core");
          const auto v = threads.cast<py::int_>();
          if (v < py::int_(0) || v > py::int_(1024))
            raise("rimu allan: threads " + py::repr(v).cast<std::string>() +
                  " is out of range (expected 0 = every core, or 1 to 1024)");
          n = v.cast<int>();
        }
        const Request r =
            parse(x, rate, kind, taus, input_kind, confidence, stable32_limit, n);
        return allanDict(compute(r), r);
      },
      py::arg("x"), py::arg("rate"), py::arg("kind") = "oadev", py::arg("taus") = "octave",
      py::arg("input_kind") = "rate", py::arg("confidence") = 0.683,
      py::arg("stable32_limit") = true, py::arg("threads") = py::none(),
      R"doc(Allan-family deviation of one channel, with confidence intervals (rimu allan).

x           samples (float64 NumPy array; no copy when already contiguous float64); NaN = a
            missing sample (gap-resistant estimators, nothing joined)
rate        sample rate in Hz (tau0 = 1 / rate)
kind        "oadev" (overlapping Allan, default), "adev", "mdev" or "hdev" (overlapping Hadamard)
taus        "octave" (default), "decade", "all", "log:N" (N per decade), a list "1,10,100" or a
            sequence of tau values in seconds
input_kind  "rate" (rad/s, m/s^2; default), "integrated" (angle, velocity) or "increments"
            (dtheta, dv per sample)
confidence  level of the chi-squared intervals, 0 < confidence < 1 (default 0.683)
stable32_limit  largest averaging factor = samples / Stable32's stop ratio (default True)
threads     threads over the taus of this channel: None (default) = 2 where the machine
            has two cores or more, else 1; 0 = every core. The same results bit for bit
            whatever the number. With 2 or more (and rate or increment input) the thread
            that identifies the noise builds its own copy of the phase: 8 bytes per sample
            more, kept for the next call

Returns a dict: tau_s, dev, lo, hi (the bounds), edf, n (terms summed), m (averaging factor),
alpha (noise exponent per tau: 2 white PM, 1 flicker PM, 0 white FM = angle/velocity random
walk, -1 flicker FM = bias instability, -2 random-walk FM = rate random walk),
alpha_identified, noise (alpha's name) as NumPy arrays / a list, and kind, input_kind, tau0_s,
samples, gaps, confidence. Deviations are in the rate's unit, tau in s. The computation runs
without the GIL. Raises rimu.Error with the message `rimu allan` prints for the same option.)doc");

  m.def(
      "noise_params",
      [](const Samples& x, double rate, const std::string& sensor, const std::string& kind,
         const py::object& taus, const std::string& input_kind, double confidence, double t0_s) {
        if (sensor != "gyro" && sensor != "accel")
          raise(notOneOf("allan", "sensor", sensor, {"gyro", "accel"}));
        const Request r =
            parse(x, rate, kind, taus, input_kind, confidence, true, defaultThreads());
        record::AllanChannel c;
        // The channel's name says which sensor it is (record::channelSensor).
        c.name = sensor == "gyro" ? "x.gyr.x" : "x.acc.x";
        c.kind = r.kind;
        c.rate_hz = rate;
        c.t0_s = t0_s;
        c.samples = r.x.size();
        c.dev = compute(r);
        {
          py::gil_scoped_release release;
          record::estimateParams(c);
          // Is the record static? As `rimu allan` does for rate input.
          if (c.kind == InputKind::Rate)
            record::applyMotion(
                c, record::checkMotion(std::vector<double>(r.x.begin(), r.x.end()), rate, t0_s));
        }
        return toPython(record::paramsJson(c));
      },
      py::arg("x"), py::arg("rate"), py::arg("sensor") = "gyro", py::arg("kind") = "oadev",
      py::arg("taus") = "octave", py::arg("input_kind") = "rate", py::arg("confidence") = 0.683,
      py::arg("t0_s") = 0.0,
      R"doc(IEEE 952 noise parameters of one channel (rimu allan --params / --json).

x, rate, kind, taus, input_kind, confidence as rimu.allan; sensor "gyro" (rad/s) or "accel"
(m/s^2); t0_s the time of x[0] (for the motion check's times).

Returns the channel's parameters exactly as the "channels" entries of `rimu allan --json`
(docs/allan-json.md): {"params": {Q, N, B, K, R: {value, lo, hi, unit, value_si, unit_si,
source[, inconsistent, note]} or None}, "readout": {...: {value, unit, tau} or None},
"not_determined": {term: reason}, "fit": {...}, "motion": {...}} (motion for rate input).)doc");
}

}  // namespace rimu::python
