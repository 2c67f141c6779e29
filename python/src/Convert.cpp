// SPDX-License-Identifier: GPL-3.0-or-later
#include "Convert.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <new>
#include <sstream>

#if defined(__linux__)
#include <sys/mman.h>
#endif
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace rimu::python {

namespace {
// Created once by registerError; the module keeps its own reference too.
PyObject* g_error = nullptr;
}  // namespace

void registerError(py::module_& m) {
  static py::exception<std::exception> error(m, "Error", PyExc_ValueError);
  error.doc() =
      "Bad input or arguments. str(e) is the one-line message the rimu command line prints "
      "for the same mistake.";
  g_error = error.ptr();
}

void raise(const std::string& message) {
  PyErr_SetString(g_error, message.c_str());
  throw py::error_already_set();
}

namespace {
// Freed column blocks kept for the next column of the same slot (Convert.h).
constexpr unsigned kSlots = 128;  // two Collectors' (Collector::kSlots each)
constexpr size_t kCacheMin = size_t{1} << 20;
struct BlockCache {
  std::mutex mutex;
  std::array<std::pair<void*, size_t>, kSlots> blocks{};
  size_t bytes = 0;
};
BlockCache& blockCache() {
  static BlockCache* c = new BlockCache;  // never destroyed: capsules may free after exit starts
  return *c;
}
thread_local unsigned t_nextSlot = kNoSlot;
}  // namespace

SlotScope::SlotScope(unsigned first) { t_nextSlot = first; }

unsigned nextColumnSlot() {
  if (t_nextSlot >= kSlots) return kNoSlot;
  return t_nextSlot++;
}

void* growBlock(void* p, size_t old_bytes, size_t new_bytes, size_t* got_bytes, unsigned slot) {
#if defined(__linux__)
  if (!p && slot < kSlots) {
    BlockCache& c = blockCache();
    std::lock_guard<std::mutex> lock(c.mutex);
    auto& b = c.blocks[slot];
    if (b.first) {
      p = b.first;
      old_bytes = b.second;
      c.bytes -= b.second;
      b = {nullptr, 0};
      if (old_bytes >= new_bytes) {
        *got_bytes = old_bytes;
        return p;
      }
    }
  }
  void* q = p ? mremap(p, old_bytes, new_bytes, MREMAP_MAYMOVE)
              : mmap(nullptr, new_bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (q == MAP_FAILED) {
    if (p) munmap(p, old_bytes);  // only a block taken from the cache is ours here
    throw std::bad_alloc();
  }
#if defined(MADV_HUGEPAGE)
  // Large blocks in 2 MiB pages where the kernel offers them ("madvise"
  // mode): 512 times fewer pages to map, which on a virtual machine cost more
  // than writing them. A hint: a refusal changes nothing.
  if (new_bytes >= (size_t{4} << 20)) madvise(q, new_bytes, MADV_HUGEPAGE);
#endif
#if defined(MADV_POPULATE_WRITE)
  // Fill in the new part's page tables in one call rather than one fault per
  // 4 KiB as it is written (half of rimu.read's time on a virtual machine);
  // an older kernel refuses, and the pages fault in as before.
  const size_t from = (old_bytes + 4095) & ~size_t{4095};
  if (new_bytes > from)
    madvise(static_cast<char*>(q) + from, new_bytes - from, MADV_POPULATE_WRITE);
#endif
  *got_bytes = new_bytes;
  return q;
#else
  (void)old_bytes;
  (void)slot;
  void* q = std::realloc(p, new_bytes);
  if (!q) throw std::bad_alloc();
  *got_bytes = new_bytes;
  return q;
#endif
}

size_t shrinkBlock(void* p, size_t old_bytes, size_t new_bytes) {
#if defined(__linux__)
  const size_t keep = std::max<size_t>((new_bytes + 4095) & ~size_t{4095}, 4096);
  if (!p || keep >= old_bytes) return old_bytes;
  if (mremap(p, old_bytes, keep, 0) == MAP_FAILED) return old_bytes;
  return keep;
#else
  (void)p;
  (void)new_bytes;
  return old_bytes;
#endif
}

void streamCopy(void* dst, const void* src, size_t bytes) {
#if defined(__SSE2__)
  if ((reinterpret_cast<uintptr_t>(dst) & 15) == 0 && (reinterpret_cast<uintptr_t>(src) & 15) == 0 &&
      (bytes & 15) == 0) {
    auto* d = static_cast<__m128i*>(dst);
    const auto* s = static_cast<const __m128i*>(src);
    for (size_t i = 0; i < bytes / 16; ++i) _mm_stream_si128(d + i, _mm_load_si128(s + i));
    _mm_sfence();  // the stores are visible before anything else reads the block
    return;
  }
#endif
  std::memcpy(dst, src, bytes);
}

void freeBlock(void* p, size_t bytes, unsigned slot) {
  if (!p) return;
#if defined(__linux__)
  if (slot < kSlots && bytes >= kCacheMin) {
    BlockCache& c = blockCache();
    std::lock_guard<std::mutex> lock(c.mutex);
    auto& b = c.blocks[slot];
    if (b.first && b.second < bytes) {  // keep the larger of the two
      munmap(b.first, b.second);
      c.bytes -= b.second;
      b = {nullptr, 0};
    }
    if (!b.first && c.bytes + bytes <= kBlockCacheBytes) {
      b = {p, bytes};
      c.bytes += bytes;
      return;
    }
  }
  munmap(p, bytes);
#else
  (void)bytes;
  (void)slot;
  std::free(p);
#endif
}

std::string shortest(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string notOneOf(const std::string& command, const std::string& option,
                     const std::string& value, const std::vector<std::string>& allowed) {
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : "|") + a;
  return "rimu " + command + ": " + option + " '" + value + "' is not one of " + list;
}

std::string outOfRange(const std::string& command, const std::string& option, double value,
                       double min, double max) {
  std::ostringstream s;
  s << "rimu " << command << ": " << option << " " << shortest(value)
    << " is out of range (expected " << min << " to " << max << ")";
  return s.str();
}

std::string fspath(const py::object& p) {
  return py::module_::import("os").attr("fspath")(p).cast<std::string>();
}

py::object toPython(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<uint64_t>());
    case nlohmann::json::value_t::number_float:
      // NaN and infinity are null in the CLI's JSON files: None here too.
      return std::isfinite(j.get<double>()) ? py::object(py::float_(j.get<double>()))
                                            : py::object(py::none());
    case nlohmann::json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& e : j) l.append(toPython(e));
      return l;
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = toPython(it.value());
      return d;
    }
    default:
      return py::none();
  }
}

}  // namespace rimu::python
