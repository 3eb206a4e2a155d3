// phm._core.cwt: the FFTW continuous wavelet transform (Torrence & Compo 1998 §3a), its
// scalograms and the pooled log(1 + |W|) frames the CWT-LSTM consumes (paper §6); float64 and
// float32 (classes Cwt and Cwt32).
#include "common.hpp"

#include <phm/cwt.hpp>

namespace phm::python {
namespace {

using namespace phm::cwt;

Normalization parse_normalization(const std::string& name) {
  if (name == "l1") return Normalization::l1;
  if (name == "l2") return Normalization::l2;
  throw phm::invalid_argument("phm.cwt: normalization must be \"l1\" or \"l2\", got \"" + name + "\"");
}

Padding parse_padding(const std::string& name) {
  if (name == "zero") return Padding::zero;
  if (name == "reflect") return Padding::reflect;
  if (name == "symmetric") return Padding::symmetric;
  if (name == "periodic") return Padding::periodic;
  throw phm::invalid_argument("phm.cwt: padding must be \"zero\", \"reflect\", \"symmetric\" or \"periodic\", got \"" +
                              name + "\"");
}

CwtOptions make_options(double sampling_rate, const std::string& wavelet, const std::string& normalization,
                        const std::string& padding, double pad_efolding_times, bool remove_mean,
                        double multirate_oversampling, Index threads) {
  CwtOptions o;
  o.sampling_rate = sampling_rate;
  o.wavelet = Wavelet::parse(wavelet);
  o.normalization = parse_normalization(normalization);
  o.padding = parse_padding(padding);
  o.pad_efolding_times = pad_efolding_times;
  o.remove_mean = remove_mean;
  o.multirate_oversampling = multirate_oversampling;
  o.threads = threads;
  return o;
}

template <class Scalar>
void bind_transform(py::module_& m, const char* name, const char* scalogram_name, const char* frames_name) {
  using Transform = Cwt<Scalar>;
  py::class_<Scalogram<Scalar>>(m, scalogram_name, "W(s_j, t_n): N samples x S scales, with scales, frequencies, COI")
      .def_readonly("coefficients", &Scalogram<Scalar>::coefficients)
      .def_readonly("scales", &Scalogram<Scalar>::scales)
      .def_readonly("frequencies", &Scalogram<Scalar>::frequencies)
      .def_readonly("coi", &Scalogram<Scalar>::coi)
      .def("magnitude", &Scalogram<Scalar>::magnitude)
      .def("power", &Scalogram<Scalar>::power);
  py::class_<Frames<Scalar>>(m, frames_name, "(1/L) sum log(1 + |W|) per window (rows) and scale (columns)")
      .def_readonly("values", &Frames<Scalar>::values)
      .def_readonly("scales", &Frames<Scalar>::scales)
      .def_readonly("frequencies", &Frames<Scalar>::frequencies)
      .def_readonly("window_start", &Frames<Scalar>::window_start);
  py::class_<Transform>(m, name, "continuous wavelet transform planned once for a length and a scale set")
      .def(py::init([](Index n, const Eigen::Ref<const Vector>& scales, double fs, const std::string& wavelet,
                       const std::string& normalization, const std::string& padding, double pad, bool remove_mean,
                       double oversampling, Index threads) {
             return Transform(n, scales, make_options(fs, wavelet, normalization, padding, pad, remove_mean, oversampling,
                                                      threads));
           }),
           py::arg("signal_length"), py::arg("scales"), py::arg("sampling_rate") = 1000.0,
           py::arg("wavelet") = "morlet:6", py::arg("normalization") = "l1", py::arg("padding") = "reflect",
           py::arg("pad_efolding_times") = 4.0, py::arg("remove_mean") = false,
           py::arg("multirate_oversampling") = 3.0, py::arg("threads") = 1)
      .def_static(
          "from_frequency_range",
          [](Index n, double fmin, double fmax, double voices, double fs, const std::string& wavelet,
             const std::string& normalization, const std::string& padding, double pad, bool remove_mean,
             double oversampling, Index threads) {
            return Transform::from_frequency_range(
                n, fmin, fmax, voices,
                make_options(fs, wavelet, normalization, padding, pad, remove_mean, oversampling, threads));
          },
          py::arg("signal_length"), py::arg("fmin"), py::arg("fmax"), py::arg("voices"),
          py::arg("sampling_rate") = 1000.0, py::arg("wavelet") = "morlet:6", py::arg("normalization") = "l1",
          py::arg("padding") = "reflect", py::arg("pad_efolding_times") = 4.0, py::arg("remove_mean") = false,
          py::arg("multirate_oversampling") = 3.0, py::arg("threads") = 1)
      .def_property_readonly("signal_length", &Transform::signal_length)
      .def_property_readonly("scale_count", &Transform::scale_count)
      .def_property_readonly("fft_length", &Transform::fft_length)
      .def_property_readonly("pad_left", &Transform::pad_left)
      .def_property_readonly("scales", &Transform::scales)
      .def_property_readonly("frequencies", &Transform::frequencies)
      .def_property_readonly("coi", &Transform::coi)
      .def("fourier_periods", &Transform::fourier_periods)
      .def("transform", &Transform::transform, py::arg("signal"), py::call_guard<py::gil_scoped_release>())
      .def("magnitude", &Transform::magnitude, py::arg("signal"), py::call_guard<py::gil_scoped_release>())
      .def(
          "frames",
          [](const Transform& t, const Eigen::Ref<const VectorX<Scalar>>& signal, Index window_length, Index hop,
             bool multirate) {
            return t.frames(signal, {.window_length = window_length, .hop = hop, .multirate = multirate});
          },
          py::arg("signal"), py::arg("window_length") = 100, py::arg("hop") = 100, py::arg("multirate") = true,
          py::call_guard<py::gil_scoped_release>());
}

}  // namespace

void bind_cwt(py::module_& m) {
  bind_transform<double>(m, "Cwt", "Scalogram", "Frames");
  bind_transform<float>(m, "Cwt32", "Scalogram32", "Frames32");
  m.def("octave_frequencies", &octave_frequencies, py::arg("fmin"), py::arg("fmax"), py::arg("voices"));
  m.def(
      "scales_from_frequency_range",
      [](const std::string& wavelet, double fmin, double fmax, double voices, double fs) {
        return scales_from_frequency_range(Wavelet::parse(wavelet), fmin, fmax, voices, fs);
      },
      py::arg("wavelet"), py::arg("fmin"), py::arg("fmax"), py::arg("voices"), py::arg("sampling_rate"));
  m.def("power_scales", &power_scales, py::arg("s0"), py::arg("dj"), py::arg("count"));
  m.def(
      "frequencies_of",
      [](const std::string& wavelet, const Eigen::Ref<const Vector>& scales) {
        return frequencies_of(Wavelet::parse(wavelet), scales);
      },
      py::arg("wavelet"), py::arg("scales"));
  m.def("efficient_fft_length", &efficient_fft_length, py::arg("n"));
}

}  // namespace phm::python
