// FFTW3 glue for phm::cwt (private to src/cwt: FFTW never appears in public headers).
// Plans are created and destroyed under one process-wide mutex, as the FFTW planner is not
// thread-safe; fftw_execute_dft* on new arrays is, and is all the transform calls later.
#ifndef PHM_SRC_CWT_FFTW_HPP
#define PHM_SRC_CWT_FFTW_HPP

#include <fftw3.h>

#include <complex>
#include <cstddef>
#include <mutex>
#include <new>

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

/// SIMD-aligned array from fftw_malloc (all plan and execute arrays come from here, so the
/// alignment requirement of the new-array execute functions always holds).
template <class T, class Scalar>
class AlignedArray {
 public:
  explicit AlignedArray(std::size_t n) : n_(n), data_(static_cast<T*>(Fftw<Scalar>::allocate(sizeof(T) * (n ? n : 1)))) {
    if (data_ == nullptr) throw std::bad_alloc();
  }
  ~AlignedArray() { Fftw<Scalar>::release(data_); }
  AlignedArray(const AlignedArray&) = delete;
  AlignedArray& operator=(const AlignedArray&) = delete;
  [[nodiscard]] T* data() noexcept { return data_; }
  [[nodiscard]] const T* data() const noexcept { return data_; }
  [[nodiscard]] std::size_t size() const noexcept { return n_; }
  T& operator[](std::size_t i) noexcept { return data_[i]; }
  const T& operator[](std::size_t i) const noexcept { return data_[i]; }

 private:
  std::size_t n_;
  T* data_;
};

/// std::complex<Scalar> is layout-compatible with fftw_complex (FFTW manual §4.1.1).
template <class Scalar>
typename Fftw<Scalar>::Complex* as_fftw(std::complex<Scalar>* p) {
  return reinterpret_cast<typename Fftw<Scalar>::Complex*>(p);
}

}  // namespace phm::cwt::detail

#endif  // PHM_SRC_CWT_FFTW_HPP
