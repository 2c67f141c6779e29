// SPDX-License-Identifier: GPL-3.0-or-later
#include "common/Time.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>

namespace rimu {

double hostNow_s() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

std::string isoTime(double unix_s, bool milliseconds) {
  // Years 0001..9999 only (ISO 8601 without extension); anything else,
  // e.g. a corrupt manifest's start_s, has no ISO form (and would overflow
  // time_t's conversion).
  if (!(unix_s >= -62135596800.0 && unix_s < 253402300800.0)) return "";
  const std::time_t t = std::time_t(std::floor(unix_s));
  std::tm tm{};
  if (!gmtime_r(&t, &tm)) return "";
  char buf[96];  // room for any int fields (gcc -Wformat-truncation)
  const int ms = std::min(999, int((unix_s - std::floor(unix_s)) * 1000));
  if (milliseconds)
    std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                  tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
  else
    std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02dZ", tm.tm_year + 1900,
                  tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec);
  return buf;
}

std::string nowIso8601() { return isoTime(hostNow_s(), false); }

}  // namespace rimu
