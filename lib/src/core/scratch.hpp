// Buffers that outlive a call, per thread (internal).
//
// A solve's temporaries of a few hundred KiB, allocated and freed on every call, are what a program
// on glibc's default allocator settings pays for: blocks above the mmap threshold (128 KiB until a
// larger block is freed) are mapped and unmapped, and more than the trim threshold (twice that)
// free at the heap's top is returned to the system, so the next call faults every page in again.
// A page fault costs microseconds, more than the arithmetic done on the page. A PooledVector is a
// std::vector<double> whose storage is taken from its thread's pool when it is made and given back
// when it is destroyed, so that a call repeated with the same sizes allocates nothing after the
// first. The pool keeps at most kPoolBuffers buffers of at most kPoolBufferBytes each.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace hyperarm::detail {

inline constexpr std::size_t kPoolBuffers = 16;
inline constexpr std::size_t kPoolBufferBytes = std::size_t{16} << 20;

class PooledVector : public std::vector<double> {
 public:
  PooledVector() { take(); }
  explicit PooledVector(std::size_t n, double v = 0.0) {
    take();
    assign(n, v);
  }
  PooledVector(const PooledVector& o) : std::vector<double>() {
    take();
    assign(o.begin(), o.end());
  }
  PooledVector(PooledVector&& o) noexcept : std::vector<double>(std::move(static_cast<std::vector<double>&>(o))) {}
  PooledVector& operator=(const PooledVector& o) {
    if (this != &o) assign(o.begin(), o.end());
    return *this;
  }
  PooledVector& operator=(PooledVector&& o) noexcept {
    swap(o);  // o gives this one's old storage back to the pool
    return *this;
  }
  ~PooledVector() { give(); }

 private:
  struct Pool {
    std::vector<std::vector<double>> free;
    ~Pool() { closed() = true; }
  };
  static Pool& pool() {
    thread_local Pool p;
    return p;
  }
  static bool& closed() {
    thread_local bool c = false;  // the thread's pool is gone (thread exit): plain vectors from then on
    return c;
  }
  void take() {
    if (closed()) return;
    auto& f = pool().free;
    if (f.empty()) return;
    swap(f.back());
    f.pop_back();
    clear();
  }
  void give() {
    if (closed() || capacity() == 0 || capacity() * sizeof(double) > kPoolBufferBytes) return;
    auto& f = pool().free;
    if (f.size() < kPoolBuffers) f.push_back(std::move(static_cast<std::vector<double>&>(*this)));
  }
};

}  // namespace hyperarm::detail
