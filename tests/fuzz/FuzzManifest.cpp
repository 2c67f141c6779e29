// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzzes the session manifest parser (record/Manifest.h): any input gives a
// manifest or one Error line, never a crash; an accepted manifest written
// again reads back to the same JSON; its corrected notes are a subset of the
// notes typed.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "record/Manifest.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto m = rimu::record::parseManifest(text, "manifest.json");
  if (m) {
    const std::string j = rimu::record::toJson(*m);
    auto back = rimu::record::parseManifest(j, "manifest.json");
    if (!back || rimu::record::toJson(*back) != j) std::abort();
    // The notes as they stand (annotation-edit / -delete applied): never more
    // than the notes typed, each pointing at an "annotation" event.
    size_t typed = 0;
    for (const auto& e : m->events) typed += e.kind == rimu::record::kAnnotation;
    const auto notes = rimu::record::currentNotes(*m);
    if (notes.size() > typed) std::abort();
    for (const auto& n : notes)
      if (n.event >= m->events.size() || m->events[n.event].kind != rimu::record::kAnnotation)
        std::abort();
  } else if (m.error().message.empty() || m.error().message.find('\n') != std::string::npos) {
    std::abort();
  }
  return 0;
}
