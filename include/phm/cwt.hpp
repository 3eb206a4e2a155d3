// phm::cwt — continuous wavelet transform (paper §6, input side of the CWT–LSTM).
//   phm/cwt/wavelet.hpp    Morlet, Morse, Paul, DOG in closed form; scale <-> frequency
//   phm/cwt/scales.hpp     voices per octave, TC98 power scales
//   phm/cwt/transform.hpp  Cwt<Scalar>: FFTW plans made once; coefficients, |W|, frames
// See docs/cwt.md.
#ifndef PHM_CWT_HPP
#define PHM_CWT_HPP

#include <phm/cwt/scales.hpp>
#include <phm/cwt/transform.hpp>
#include <phm/cwt/wavelet.hpp>

#endif  // PHM_CWT_HPP
