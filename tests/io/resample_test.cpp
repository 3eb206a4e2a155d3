// io::resample (libsamplerate) against the closed form of a resampled sine, lengths, refusals.
#include <catch2/catch.hpp>

#include <phm/io.hpp>

#include <cmath>
#include <numbers>

namespace {

using phm::Index;

/// sin(2π f t) sampled at fs for n samples.
phm::Vector sine(double f, double fs, Index n, double phase = 0.0) {
  phm::Vector x(n);
  for (Index i = 0; i < n; ++i) x[i] = std::sin(2.0 * std::numbers::pi * f * static_cast<double>(i) / fs + phase);
  return x;
}

/// Largest |y_k − sin(2π f k / fs_out + phase)| over the rows away from the ends by `edge` rows.
double interior_error(const phm::Vector& y, double f, double fs_out, Index edge, double phase = 0.0) {
  const phm::Vector want = sine(f, fs_out, y.size(), phase);
  return (y - want).segment(edge, y.size() - 2 * edge).cwiseAbs().maxCoeff();
}

}  // namespace

TEST_CASE("resample: a 1 kHz sine from 44.1 kHz to 48 kHz matches the closed form", "[io][resample]") {
  if (!phm::io::resampling_available()) {
    CHECK_THROWS_WITH(phm::io::resample(phm::Matrix::Ones(10, 1), 44100, 48000),
                      Catch::Contains("libsamplerate0-dev"));
    return;
  }
  const Index n = 44100 / 4;  // 0.25 s
  phm::Matrix x(n, 2);
  x.col(0) = sine(1000.0, 44100.0, n);
  x.col(1) = 0.5 * sine(7000.0, 44100.0, n, 0.3);
  const phm::Matrix y = phm::io::resample(x, 44100.0, 48000.0);
  REQUIRE(y.rows() == 12000);  // round(11025 · 48000 / 44100)
  REQUIRE(y.cols() == 2);
  // sinc_best: 145 dB SNR in float; the float input and output rounding (2^-24 ≈ 6e-8 relative)
  // dominate, so 1e-5 of the amplitude is a bound with a wide margin that a delay of a single
  // output sample (an error of ~0.13 at 1 kHz) or a wrong ratio could not pass. The ends are
  // left out: there the filter (a few thousand taps for sinc_best) sees the zeros beyond the signal.
  const Index edge = 3000;
  CHECK(interior_error(y.col(0), 1000.0, 48000.0, edge) <= 1e-5);
  CHECK(interior_error(2.0 * y.col(1), 7000.0, 48000.0, edge, 0.3) <= 1e-5);
  // Down again, 48 kHz -> 44.1 kHz, and a coarser converter with its looser bound (97 dB ~ 1.4e-5;
  // 1e-4 allows for its 80 % passband edge, which 1 kHz at 48 kHz is far below).
  const phm::Matrix back = phm::io::resample(y.col(0), 48000.0, 44100.0);
  REQUIRE(back.rows() == n);
  CHECK(interior_error(back.col(0), 1000.0, 44100.0, edge) <= 1e-5);
  const phm::Matrix fast = phm::io::resample(x.col(0), 44100.0, 48000.0, phm::io::ResampleQuality::sinc_fastest);
  CHECK(interior_error(fast.col(0), 1000.0, 48000.0, 200) <= 1e-4);
}

TEST_CASE("resample: lengths, an unchanged rate, and refusals", "[io][resample]") {
  if (!phm::io::resampling_available()) return;
  CHECK(phm::io::resample(phm::Matrix::Zero(0, 1), 1000, 3000).rows() == 0);
  CHECK(phm::io::resample(phm::Matrix::Ones(1000, 1), 1000, 250).rows() == 250);
  CHECK(phm::io::resample(phm::Matrix::Ones(1001, 3), 1000, 1500).rows() == 1502);  // round(1501.5) away from zero
  const phm::Vector s = sine(50.0, 1000.0, 4000);
  const phm::Matrix same = phm::io::resample(s, 1000.0, 1000.0);
  CHECK((same.col(0) - s).segment(500, 3000).cwiseAbs().maxCoeff() <= 1e-6);  // float rounding only
  CHECK_THROWS_WITH(phm::io::resample(s, 0.0, 1000.0), Catch::Contains("positive and finite"));
  CHECK_THROWS_WITH(phm::io::resample(s, 1000.0, -1.0), Catch::Contains("positive and finite"));
  CHECK_THROWS_WITH(phm::io::resample(s, 1000.0, 1e6), Catch::Contains("outside libsamplerate's 1/256 .. 256"));
  phm::Matrix bad = phm::Matrix::Ones(10, 2);
  bad(4, 1) = std::nan("");
  CHECK_THROWS_WITH(phm::io::resample(bad, 1000.0, 2000.0), Catch::Contains("column 2, row 5"));
}

TEST_CASE("resample_table: the time axis is rebuilt, labels are refused", "[io][resample]") {
  if (!phm::io::resampling_available()) return;
  phm::io::Table t;
  phm::Vector time(400);
  for (Index i = 0; i < 400; ++i) time[i] = 2.0 + static_cast<double>(i) / 100.0;
  t.add_column("t", time);
  t.add_column("x", sine(5.0, 100.0, 400));
  const phm::io::Table r = phm::io::resample_table(t, 100.0, 250.0, "t", "test");
  REQUIRE(r.rows() == 1000);
  REQUIRE(r.names() == std::vector<std::string>{"t", "x"});
  CHECK(r.column("t")[0] == 2.0);
  CHECK(std::abs(r.column("t")[999] - (2.0 + 999.0 / 250.0)) <= 1e-12);
  CHECK(interior_error(r.column("x"), 5.0, 250.0, 300) <= 1e-5);
  t.add_column("mode", std::vector<std::string>(400, "healthy"));
  CHECK_THROWS_WITH(phm::io::resample_table(t, 100.0, 250.0, "t", "phm features"),
                    Catch::Contains("phm features: column 'mode' holds text"));
}
