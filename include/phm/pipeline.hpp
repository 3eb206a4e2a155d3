// phm::pipeline — the paper end to end: §3 simulation → §4 features, PCA, Mahalanobis →
// §5 GMM-NLL health indicator and Normalized-RUL → §6 CWT–LSTM (docs/reproduce.md).
//
// run.hpp: the configuration, run() and its typed Results; claims.hpp: the paper's claims
// checked on Results; artifacts.hpp: the tables and model files of a report, built from Results.
#ifndef PHM_PIPELINE_HPP
#define PHM_PIPELINE_HPP

#include <phm/pipeline/artifacts.hpp>
#include <phm/pipeline/claims.hpp>
#include <phm/pipeline/run.hpp>

#endif  // PHM_PIPELINE_HPP
