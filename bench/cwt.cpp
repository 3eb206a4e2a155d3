// phm::cwt benchmarks. Cases (names are read by bench/peers/cwt_peer.py):
//   <what>/<N>x<S>  with <what> in
//     transform  complex coefficients (Cwt::transform), double
//     transform_f32  same in float
//     transform_into  transform into a reused Scalogram (no allocation per call)
//     magnitude  |W| without keeping complex coefficients
//     floor      the FFTW floor: one r2c FFT of the padded length M plus one inverse c2c FFT of
//                length M per scale, on preallocated arrays (what no FFT-based CWT can beat)
//     frames_full / frames_multirate  pooled log(1+|W|) per 100-sample window
//   inverse_fft/<in_place|out_of_place>/<M>  one FFTW_ESTIMATE inverse c2c FFT of length M, the
//     choice behind the transform's in-place plans (docs/cwt.md, "Performance")
// Sizes: 4096 x 64 (64 scales, 8 voices/octave from 2 Hz, fs = 1 kHz) and the reference
// scenario's kept signal, 19000 x 62 (2..400 Hz, 8 voices, reference scenario).
#include <benchmark/benchmark.h>
#include <fftw3.h>

#include <phm/cwt.hpp>

#include <cmath>
#include <complex>
#include <numbers>
#include <string>

namespace {

using phm::Index;
using phm::Vector;

Vector test_signal(Index n) {
  phm::Rng rng(42);
  Vector x(n);
  for (Index i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / 1000.0;
    x[i] = phm::standard_normal(rng) + 3.0 * std::sin(2 * std::numbers::pi * 40.6 * t);
  }
  return x;
}

struct Case {
  Index n;
  double fmin;
  double fmax;
};

template <class Scalar>
void bench_transform(benchmark::State& state, Case c) {
  const auto cwt = phm::cwt::Cwt<Scalar>::from_frequency_range(c.n, c.fmin, c.fmax, 8.0);
  const phm::VectorX<Scalar> x = test_signal(c.n).cast<Scalar>();
  for (auto _ : state) {
    auto w = cwt.transform(x);
    benchmark::DoNotOptimize(w.coefficients.data());
  }
  state.counters["M"] = static_cast<double>(cwt.fft_length());
}

template <class Scalar>
void bench_transform_into(benchmark::State& state, Case c) {
  const auto cwt = phm::cwt::Cwt<Scalar>::from_frequency_range(c.n, c.fmin, c.fmax, 8.0);
  const phm::VectorX<Scalar> x = test_signal(c.n).cast<Scalar>();
  phm::cwt::Scalogram<Scalar> w;
  for (auto _ : state) {
    cwt.transform_into(x, w);
    benchmark::DoNotOptimize(w.coefficients.data());
  }
}

void bench_magnitude(benchmark::State& state, Case c) {
  const auto cwt = phm::cwt::Cwt<double>::from_frequency_range(c.n, c.fmin, c.fmax, 8.0);
  const Vector x = test_signal(c.n);
  for (auto _ : state) {
    auto w = cwt.magnitude(x);
    benchmark::DoNotOptimize(w.data());
  }
}

void bench_frames(benchmark::State& state, Case c, bool multirate) {
  const auto cwt = phm::cwt::Cwt<double>::from_frequency_range(c.n, c.fmin, c.fmax, 8.0);
  const Vector x = test_signal(c.n);
  for (auto _ : state) {
    auto f = cwt.frames(x, {100, 100, multirate});
    benchmark::DoNotOptimize(f.values.data());
  }
}

void bench_floor(benchmark::State& state, Case c) {
  const auto cwt = phm::cwt::Cwt<double>::from_frequency_range(c.n, c.fmin, c.fmax, 8.0);
  const int m = static_cast<int>(cwt.fft_length());
  const Index scales = cwt.scale_count();
  auto* real = fftw_alloc_real(static_cast<std::size_t>(m));
  auto* spectrum = fftw_alloc_complex(static_cast<std::size_t>(m));
  auto* out = fftw_alloc_complex(static_cast<std::size_t>(m));
  fftw_plan forward = fftw_plan_dft_r2c_1d(m, real, spectrum, FFTW_ESTIMATE);
  fftw_plan inverse = fftw_plan_dft_1d(m, spectrum, out, FFTW_BACKWARD, FFTW_ESTIMATE);
  const Vector x = test_signal(c.n);
  for (int i = 0; i < m; ++i) real[i] = i < c.n ? x[i] : 0.0;
  for (auto _ : state) {
    fftw_execute_dft_r2c(forward, real, spectrum);
    for (Index j = 0; j < scales; ++j) fftw_execute_dft(inverse, spectrum, out);
    benchmark::DoNotOptimize(out);
  }
  fftw_destroy_plan(forward);
  fftw_destroy_plan(inverse);
  fftw_free(real);
  fftw_free(spectrum);
  fftw_free(out);
}

void bench_inverse_fft(benchmark::State& state, int m, bool in_place) {
  auto* in = fftw_alloc_complex(static_cast<std::size_t>(m));
  auto* out = in_place ? in : fftw_alloc_complex(static_cast<std::size_t>(m));
  fftw_plan plan = fftw_plan_dft_1d(m, in, out, FFTW_BACKWARD, FFTW_ESTIMATE);
  for (int i = 0; i < m; ++i) {
    in[i][0] = std::sin(0.001 * i);
    in[i][1] = 0.0;
  }
  for (auto _ : state) {
    fftw_execute(plan);
    benchmark::DoNotOptimize(out);
  }
  fftw_destroy_plan(plan);
  if (!in_place) fftw_free(out);
  fftw_free(in);
}

int register_all() {
  for (const int m : {65536, 114688, 131072, 262144})
    for (const bool in_place : {true, false})
      benchmark::RegisterBenchmark(
          ("inverse_fft/" + std::string(in_place ? "in_place/" : "out_of_place/") + std::to_string(m)).c_str(),
          [m, in_place](benchmark::State& s) { bench_inverse_fft(s, m, in_place); });
  const Case small{4096, 2.0, 2.0 * std::exp2(63.0 / 8.0)};  // 64 scales
  const Case paper{19000, 2.0, 400.0};                        // 62 scales
  for (const auto& [c, tag] : {std::pair{small, std::string("4096x64")}, std::pair{paper, std::string("19000x62")}}) {
    const Case cc = c;
    benchmark::RegisterBenchmark(("transform/" + tag).c_str(), [cc](benchmark::State& s) { bench_transform<double>(s, cc); });
    benchmark::RegisterBenchmark(("transform_f32/" + tag).c_str(), [cc](benchmark::State& s) { bench_transform<float>(s, cc); });
    benchmark::RegisterBenchmark(("transform_into/" + tag).c_str(), [cc](benchmark::State& s) { bench_transform_into<double>(s, cc); });
    benchmark::RegisterBenchmark(("magnitude/" + tag).c_str(), [cc](benchmark::State& s) { bench_magnitude(s, cc); });
    benchmark::RegisterBenchmark(("floor/" + tag).c_str(), [cc](benchmark::State& s) { bench_floor(s, cc); });
    benchmark::RegisterBenchmark(("frames_full/" + tag).c_str(), [cc](benchmark::State& s) { bench_frames(s, cc, false); });
    benchmark::RegisterBenchmark(("frames_multirate/" + tag).c_str(), [cc](benchmark::State& s) { bench_frames(s, cc, true); });
  }
  return 0;
}

const int registered = register_all();

}  // namespace

BENCHMARK_MAIN();
