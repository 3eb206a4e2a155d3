// libFuzzer target: the RUL model reader of `phm rul predict --model` (a "phm.rul.cli" file whose
// "estimator" is the "phm.rul" document; a bare "phm.rul" document is read too), then one
// prediction on a short synthetic history so that a document that loads is also usable.
#include "fuzz_common.hpp"

#include <phm/prognostics.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return phm::fuzz::run_json(data, size, [](const nlohmann::json& doc) {
    const bool cli = doc.is_object() && doc.contains("estimator");
    if (cli) (void)phm::io::check_format(doc, "phm.rul.cli", 1, "fuzz.json");
    const auto estimator = phm::prognostics::RulEstimator::from_json(cli ? doc.at("estimator") : doc);
    const auto features = static_cast<phm::Index>(estimator.feature_names().size());
    if (features == 0 || features > 64) return;
    phm::prognostics::UnitHistory history;
    history.name = "fuzz";
    history.time = phm::Vector::LinSpaced(8, 0.0, 70.0);
    history.features = phm::Matrix::Constant(8, features, 1.0);
    (void)estimator.predict(history, 0.9);
  });
}
