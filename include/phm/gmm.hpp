// phm::gmm — Gaussian mixture models fitted by EM (paper §5, Eq. (2)); docs/gmm.md.
#ifndef PHM_GMM_HPP
#define PHM_GMM_HPP

#include <phm/gmm/gaussian_mixture.hpp>
#include <phm/gmm/em.hpp>

#endif  // PHM_GMM_HPP
