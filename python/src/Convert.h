// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What every binding of the module shares: rimu.Error (raised with the
// one-line message the CLI prints for the same bad input), NumPy arrays that
// take over a std::vector's memory (no copy), the CLI's option-error
// sentences, and JSON documents handed to Python as dicts.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdlib>
#include <cstring>
#include <new>
#include <nlohmann/json.hpp>
#include <type_traits>
#include <string>
#include <utility>
#include <vector>

#include "common/Result.h"

namespace rimu::python {

namespace py = pybind11;

// rimu.Error (a ValueError). Registered by the module's init.
void registerError(py::module_& m);
[[noreturn]] void raise(const std::string& message);
template <class T>
T take(Result<T>&& r) {
  if (!r) raise(r.error().message);
  return std::move(*r);
}
template <class T>
T take(Result<T>&& r, const std::string& prefix) {
  if (!r) raise(prefix + r.error().message);
  return std::move(*r);
}

// A NumPy array owning `v`'s memory (moved; freed when the array dies), of
// `shape` (its product must be v.size()). Needs the GIL.
template <class T>
py::array_t<T> toArray(std::vector<T>&& v, std::vector<py::ssize_t> shape) {
  auto* owned = new std::vector<T>(std::move(v));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(std::move(shape), owned->data(), owner);
}
template <class T>
py::array_t<T> toArray(std::vector<T>&& v) {
  const auto n = static_cast<py::ssize_t>(v.size());
  return toArray(std::move(v), {n});
}

// Memory for a Column: on Linux anonymous mappings grown by mremap, which
// moves pages instead of copying them (realloc copies blocks below glibc's
// mmap threshold, which rises to 32 MiB once large blocks are freed); the
// pages are filled in as they are written. Elsewhere malloc/realloc.
//
// Freed blocks of 1 MiB or more are kept for the next column of the same
// `slot` (its place in a Collector), one per slot and kBlockCacheBytes in
// all (their pages stay mapped: MADV_FREE, which would let the kernel take
// them back, made writing them again twice as slow here). Fresh memory costs
// a page fault, a zeroed page and, with two threads running, the other
// CPU's TLB flushed at every move of a growing block; a script reading
// recording after recording asks for the same blocks again.
inline constexpr size_t kBlockCacheBytes = size_t{1} << 30;
inline constexpr unsigned kNoSlot = ~0u;
// p may be null; throws bad_alloc. Returns the block and, in *got_bytes,
// its usable size (>= new_bytes: a cached block may be larger).
void* growBlock(void* p, size_t old_bytes, size_t new_bytes, size_t* got_bytes,
                unsigned slot = kNoSlot);
void freeBlock(void* p, size_t bytes, unsigned slot = kNoSlot);
// Gives back the pages after `new_bytes` (shrinks in place); returns the size kept.
size_t shrinkBlock(void* p, size_t old_bytes, size_t new_bytes);
// Slots: every Column constructed on this thread after a SlotScope takes the
// next number (member order in a Collector, the same on every call).
unsigned nextColumnSlot();
struct SlotScope {
  explicit SlotScope(unsigned first = 0);
};

// memcpy for the columns' bursts: with non-temporal stores where the
// destination and the size allow it (x86-64), so that the fresh memory is
// written without being read into the cache first (half of the traffic).
void streamCopy(void* dst, const void* src, size_t bytes);

// A growing column of trivially copyable values, written once and handed to
// NumPy without a copy by toArray. Values are staged in a 4 KiB buffer inside
// the column and go to the big block 4 KiB at a time (streamCopy): a frame
// touches some thirty columns, and thirty interleaved streams of single
// stores into fresh memory, each store waiting for its cache line to be read
// first, were most of rimu.read's time.
template <class T>
class Column {
  static_assert(std::is_trivially_copyable_v<T>);
  static constexpr size_t kStage = 4096 / sizeof(T);

 public:
  Column() = default;
  Column(const Column&) = delete;
  Column& operator=(const Column&) = delete;
  ~Column() { freeBlock(p_, cap_ * sizeof(T), slot_); }
  size_t size() const { return n_ + staged_; }
  bool empty() const { return size() == 0; }
  const T& front() const { return n_ ? p_[0] : stage_[0]; }
  T* data() {
    flush();
    return p_;
  }
  void push_back(T v) {
    stage_[staged_++] = v;
    if (staged_ == kStage) flush();
  }
  // Room for n < kStage values, written by the caller through the pointer
  // before the column is used again (one check for n values instead of n).
  T* claim(size_t n) {
    if (staged_ + n >= kStage) flush();
    T* p = stage_ + staged_;
    staged_ += n;
    return p;
  }
  // o's values after this column's (o is left empty): o's memory is taken
  // over when this column is empty, else copied once into room of the exact size.
  void append(Column& o) {
    o.flush();
    flush();
    if (o.n_ == 0) return;
    if (n_ == 0) {
      std::swap(p_, o.p_);
      std::swap(cap_, o.cap_);
      std::swap(n_, o.n_);
      return;
    }
    if (n_ + o.n_ > cap_) {
      size_t got = 0;
      p_ = static_cast<T*>(growBlock(p_, cap_ * sizeof(T), (n_ + o.n_) * sizeof(T), &got, slot_));
      cap_ = got / sizeof(T);
    }
    std::memcpy(p_ + n_, o.p_, o.n_ * sizeof(T));
    n_ += o.n_;
    o.n_ = 0;
  }
  template <class It>
  void append(It first, It last) {
    for (; first != last; ++first) push_back(static_cast<T>(*first));
  }
  void resize(size_t n, T fill) {
    flush();
    if (n > cap_) grow(n);
    for (size_t i = n_; i < n; ++i) p_[i] = fill;
    n_ = n;
  }
  unsigned slot() const { return slot_; }
  // The memory and its size in bytes, given away (to freeBlock); the
  // capacity beyond size() goes back to the system first.
  std::pair<T*, size_t> release() {
    flush();
    std::pair<T*, size_t> r{p_, shrinkBlock(p_, cap_ * sizeof(T), n_ * sizeof(T))};
    p_ = nullptr;
    n_ = cap_ = 0;
    return r;
  }

 private:
  void flush() {
    if (staged_ == 0) return;
    if (n_ + staged_ > cap_) grow(n_ + staged_);
    streamCopy(p_ + n_, stage_, staged_ * sizeof(T));
    n_ += staged_;
    staged_ = 0;
  }
  void grow(size_t need) {
    size_t cap = cap_ ? cap_ : (size_t{64} << 10) / sizeof(T);
    while (cap < need) cap *= 2;
    size_t got = 0;
    p_ = static_cast<T*>(growBlock(p_, cap_ * sizeof(T), cap * sizeof(T), &got, slot_));
    cap_ = got / sizeof(T);
  }
  unsigned slot_ = nextColumnSlot();
  T* p_ = nullptr;
  size_t n_ = 0, cap_ = 0, staged_ = 0;
  alignas(64) T stage_[kStage];
};

template <class T>
py::array_t<T> toArray(Column<T>&& c, std::vector<py::ssize_t> shape) {
  if (c.empty()) return py::array_t<T>(std::move(shape));
  const unsigned slot = c.slot();
  const auto [p, bytes] = c.release();
  struct Block {
    void* p;
    size_t bytes;
    unsigned slot;
  };
  py::capsule owner(new Block{p, bytes, slot}, [](void* b) {
    auto* block = static_cast<Block*>(b);
    freeBlock(block->p, block->bytes, block->slot);
    delete block;
  });
  return py::array_t<T>(std::move(shape), p, owner);
}
template <class T>
py::array_t<T> toArray(Column<T>&& c) {
  const auto n = static_cast<py::ssize_t>(c.size());
  return toArray(std::move(c), {n});
}

// A number as the user would have typed it on the command line: the shortest
// text that reads back to the same double ("1", "0.5", "1e+20").
std::string shortest(double v);

// The CLI's option errors (app/cli/Args.cpp), word for word, so a Python
// caller sees the sentence `rimu COMMAND --OPTION VALUE` prints.
std::string notOneOf(const std::string& command, const std::string& option,
                     const std::string& value, const std::vector<std::string>& allowed);
std::string outOfRange(const std::string& command, const std::string& option, double value,
                       double min, double max);

// A path argument (str or os.PathLike) as text: os.fspath(p).
std::string fspath(const py::object& p);

// A JSON document as Python objects (dict, list, float, int, str, None).
py::object toPython(const nlohmann::json& j);

}  // namespace rimu::python
