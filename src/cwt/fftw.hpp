// FFTW3 glue for phm::cwt (private to src/cwt: FFTW never appears in public headers).
// Plans are created and destroyed under one process-wide mutex, as the FFTW planner is not
// thread-safe; fftw_execute_dft* on new arrays is, and is all the transform calls later.
#ifndef PHM_SRC_CWT_FFTW_HPP
#define PHM_SRC_CWT_FFTW_HPP

#include <fftw3.h>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include <complex>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <new>
#include <utility>
#include <vector>

namespace phm::cwt::detail {

std::mutex& fftw_planner_mutex();

template <class Scalar>
struct Fftw;

template <>
struct Fftw<double> {
  using Complex = fftw_complex;
  using Plan = fftw_plan;
  static void* allocate(std::size_t bytes) { return fftw_malloc(bytes); }
  static void release(void* p) { fftw_free(p); }
  static Plan plan_r2c(int n, double* in, Complex* out, unsigned flags) {
    return fftw_plan_dft_r2c_1d(n, in, out, flags);
  }
  static Plan plan_backward(int n, Complex* in, Complex* out, unsigned flags) {
    return fftw_plan_dft_1d(n, in, out, FFTW_BACKWARD, flags);
  }
  static void execute_r2c(Plan p, double* in, Complex* out) { fftw_execute_dft_r2c(p, in, out); }
  static void execute_c2c(Plan p, Complex* in, Complex* out) { fftw_execute_dft(p, in, out); }
  static void destroy(Plan p) { fftw_destroy_plan(p); }
};

template <>
struct Fftw<float> {
  using Complex = fftwf_complex;
  using Plan = fftwf_plan;
  static void* allocate(std::size_t bytes) { return fftwf_malloc(bytes); }
  static void release(void* p) { fftwf_free(p); }
  static Plan plan_r2c(int n, float* in, Complex* out, unsigned flags) {
    return fftwf_plan_dft_r2c_1d(n, in, out, flags);
  }
  static Plan plan_backward(int n, Complex* in, Complex* out, unsigned flags) {
    return fftwf_plan_dft_1d(n, in, out, FFTW_BACKWARD, flags);
  }
  static void execute_r2c(Plan p, float* in, Complex* out) { fftwf_execute_dft_r2c(p, in, out); }
  static void execute_c2c(Plan p, Complex* in, Complex* out) { fftwf_execute_dft(p, in, out); }
  static void destroy(Plan p) { fftwf_destroy_plan(p); }
};

/// Big arrays (the FFT work arrays and the filter bank of long blocks) are placed on
/// transparent huge pages where the kernel offers them (Linux, THP "madvise" mode): their first
/// touch then costs one fault per 2 MiB instead of one per 4 KiB page, which measured 3.5 ms instead
/// of 140 ms for 32 MiB on the development machine (a virtual machine, where page faults are slow).
/// It is a hint: without THP the memory is ordinary. From 256 KiB on (64 faults of 4 KiB cost
/// more than zeroing one 2 MiB page) the array is rounded up to whole huge pages.
inline constexpr std::size_t huge_page_bytes = std::size_t{2} << 20;
inline constexpr std::size_t big_array_bytes = std::size_t{256} << 10;

inline std::size_t big_array_length(std::size_t bytes) {
  return (bytes + huge_page_bytes - 1) / huge_page_bytes * huge_page_bytes;
}

/// A huge-page aligned block of big_array_length(bytes) bytes, mapped directly (not from the malloc
/// heap, whose settings the caller may have changed: a heap block was measured to miss the huge
/// pages). nullptr when out of memory.
inline void* allocate_big(std::size_t bytes) {
  const std::size_t length = big_array_length(bytes);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  // Map one huge page more than needed and unmap the misaligned head and the tail.
  void* raw = ::mmap(nullptr, length + huge_page_bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) return nullptr;
  const auto start = reinterpret_cast<std::uintptr_t>(raw);
  const std::uintptr_t aligned = (start + huge_page_bytes - 1) / huge_page_bytes * huge_page_bytes;
  if (aligned > start) ::munmap(raw, aligned - start);
  if (const std::uintptr_t tail = start + length + huge_page_bytes - (aligned + length); tail > 0)
    ::munmap(reinterpret_cast<void*>(aligned + length), tail);
  ::madvise(reinterpret_cast<void*>(aligned), length, MADV_HUGEPAGE);
  return reinterpret_cast<void*>(aligned);
#else
  return std::aligned_alloc(huge_page_bytes, length);
#endif
}

inline void release_big(void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (p != nullptr) ::munmap(p, big_array_length(bytes));
#else
  (void)bytes;
  std::free(p);
#endif
}

/// SIMD-aligned array (fftw_malloc, or huge-page aligned when at least 256 KiB): all plan and execute
/// arrays come from here, so the alignment requirement of the new-array execute functions holds.
template <class T, class Scalar>
class AlignedArray {
 public:
  explicit AlignedArray(std::size_t n) : n_(n), big_(sizeof(T) * n >= big_array_bytes) {
    data_ = static_cast<T*>(big_ ? allocate_big(sizeof(T) * n) : Fftw<Scalar>::allocate(sizeof(T) * (n ? n : 1)));
    if (data_ == nullptr) throw std::bad_alloc();
  }
  ~AlignedArray() {
    if (big_) release_big(data_, sizeof(T) * n_);
    else Fftw<Scalar>::release(data_);
  }
  AlignedArray(const AlignedArray&) = delete;
  AlignedArray& operator=(const AlignedArray&) = delete;
  [[nodiscard]] T* data() noexcept { return data_; }
  [[nodiscard]] const T* data() const noexcept { return data_; }
  [[nodiscard]] std::size_t size() const noexcept { return n_; }
  T& operator[](std::size_t i) noexcept { return data_[i]; }
  const T& operator[](std::size_t i) const noexcept { return data_[i]; }

 private:
  std::size_t n_;
  bool big_;
  T* data_ = nullptr;
};

/// Work arrays of one length kept for reuse, so that repeated transforms (the blocks of a stream,
/// the scales of one signal) neither allocate nor page-fault fresh memory. Thread-safe: every
/// caller leases its own array (a const Cwt may run on many threads at once), so the pool holds
/// at most as many arrays as there were concurrent users. Arrays come back in whatever state the
/// lessee left them; one whose invariant it broke (the all-zero product array) is marked keep(false).
template <class T, class Scalar>
class ArrayPool {
 public:
  using Array = AlignedArray<T, Scalar>;

  class Lease {
   public:
    Lease(ArrayPool& pool, std::unique_ptr<Array> array) : pool_(&pool), array_(std::move(array)) {}
    ~Lease() {
      if (array_ && keep_) pool_->give_back(std::move(array_));
    }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    [[nodiscard]] T* data() noexcept { return array_->data(); }
    T& operator[](std::size_t i) noexcept { return (*array_)[i]; }
    /// An array whose invariant (e.g. all zero) does not hold any more is dropped, not returned.
    void keep(bool k) noexcept { keep_ = k; }

   private:
    ArrayPool* pool_;
    std::unique_ptr<Array> array_;
    bool keep_ = true;
  };

  /// `fresh` prepares a newly allocated array (e.g. zero-fills it); reused arrays are as returned.
  template <class Prepare>
  Lease acquire(std::size_t n, Prepare&& fresh) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!free_.empty() && free_.back()->size() == n) {
        auto array = std::move(free_.back());
        free_.pop_back();
        return Lease(*this, std::move(array));
      }
    }
    auto array = std::make_unique<Array>(n);
    fresh(array->data(), n);
    return Lease(*this, std::move(array));
  }

 private:
  void give_back(std::unique_ptr<Array> array) {
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(array));
  }
  std::mutex mutex_;
  std::vector<std::unique_ptr<Array>> free_;
};

/// std::complex<Scalar> is layout-compatible with fftw_complex (FFTW manual §4.1.1).
template <class Scalar>
typename Fftw<Scalar>::Complex* as_fftw(std::complex<Scalar>* p) {
  return reinterpret_cast<typename Fftw<Scalar>::Complex*>(p);
}

}  // namespace phm::cwt::detail

#endif  // PHM_SRC_CWT_FFTW_HPP
