// The pipeline configuration file (format phm.pipeline) with a non-default value in every key it
// has, written, parsed back and checked field by field on the typed Config: a field that both the
// writer and the reader forget fails here (a document compared with itself would not).
#include <phm/io.hpp>
#include <phm/pipeline.hpp>

#include <catch2/catch.hpp>

namespace pl = phm::pipeline;

namespace {

pl::Config unusual_config() {
  pl::Config c;
  c.input = pl::SignalInput{.csv = "rec.csv", .column = "acc", .label_column = "state",
                            .healthy_labels = {"ok", "fine"}, .sample_rate = 2048, .skip_seconds = 0.25};
  c.features.windows.length = 128;
  c.features.windows.hop = 64;
  c.features.windows.offset = 3;
  c.features.extended = true;
  c.features.mahalanobis_level = 0.99;
  c.features.holdout_fraction = 0.2;
  c.health.gmm.k_min = 2;
  c.health.gmm.k_max = 5;
  c.health.gmm.covariance_types = {phm::gmm::CovarianceType::diag, phm::gmm::CovarianceType::tied};
  c.health.gmm.fit.n_init = 3;
  c.health.gmm.fit.reg_covar = 2e-5;
  c.health.gmm.fit.tol = 5e-4;
  c.health.gmm.fit.max_iter = 77;
  c.health.gmm.fit.init = phm::gmm::InitMethod::random_from_data;
  c.health.gmm.fit.seed = 9001;
  c.health.k_sigma = 5.5;
  c.prognostics.fmin = 3;
  c.prognostics.fmax = 250;
  c.prognostics.voices = 6;
  c.prognostics.cwt.wavelet = phm::cwt::Wavelet::morse(3.0, 20.0);
  c.prognostics.cwt.normalization = phm::cwt::Normalization::l2;
  c.prognostics.cwt.padding = phm::cwt::Padding::symmetric;
  c.prognostics.multirate = false;
  c.prognostics.sequences.length = 7;
  c.prognostics.sequences.stride = 2;
  c.prognostics.sequences.target = phm::lstm::SequenceTarget::last;
  c.prognostics.split.train_fraction = 0.6;
  c.prognostics.split.validation_fraction = 0.25;
  c.prognostics.model.hidden_size = 12;
  c.prognostics.model.num_layers = 2;
  c.prognostics.train.adam.learning_rate = 3e-3;
  c.prognostics.train.batch_size = 16;
  c.prognostics.train.max_epochs = 9;
  c.prognostics.train.patience = 4;
  c.prognostics.train.clip_norm = 0.5;
  c.prognostics.train.shuffle = false;
  c.prognostics.train.seed = 77;
  c.prognostics.model_seed = 1234;
  c.prognostics.single_precision = false;
  c.run_lstm = false;
  return c;
}

}  // namespace

TEST_CASE("config JSON: every key with a non-default value survives write and read", "[pipeline][unit][roundtrip]") {
  const pl::Config c = unusual_config();
  const pl::Config b = pl::config_from_json(nlohmann::json::parse(pl::config_to_json(c).dump()));
  REQUIRE(b.input.has_value());
  CHECK(b.input->csv == c.input->csv);
  CHECK(b.input->column == c.input->column);
  CHECK(b.input->label_column == c.input->label_column);
  CHECK(b.input->healthy_labels == c.input->healthy_labels);
  CHECK(b.input->sample_rate == c.input->sample_rate);
  CHECK(b.input->skip_seconds == c.input->skip_seconds);
  CHECK(b.features.windows.length == 128);
  CHECK(b.features.windows.hop == 64);
  CHECK(b.features.windows.offset == 3);
  CHECK(b.features.extended);
  CHECK(b.features.mahalanobis_level == 0.99);
  CHECK(b.features.holdout_fraction == 0.2);
  CHECK(b.health.gmm.k_min == 2);
  CHECK(b.health.gmm.k_max == 5);
  CHECK(b.health.gmm.covariance_types == c.health.gmm.covariance_types);
  CHECK(b.health.gmm.fit.n_init == 3);
  CHECK(b.health.gmm.fit.reg_covar == 2e-5);
  CHECK(b.health.gmm.fit.tol == 5e-4);
  CHECK(b.health.gmm.fit.max_iter == 77);
  CHECK(b.health.gmm.fit.init == phm::gmm::InitMethod::random_from_data);
  CHECK(b.health.gmm.fit.seed == 9001);
  CHECK(b.health.k_sigma == 5.5);
  CHECK(b.prognostics.fmin == 3);
  CHECK(b.prognostics.fmax == 250);
  CHECK(b.prognostics.voices == 6);
  CHECK(b.prognostics.cwt.wavelet.name() == c.prognostics.cwt.wavelet.name());
  CHECK(b.prognostics.cwt.normalization == phm::cwt::Normalization::l2);
  CHECK(b.prognostics.cwt.padding == phm::cwt::Padding::symmetric);
  CHECK_FALSE(b.prognostics.multirate);
  CHECK(b.prognostics.sequences.length == 7);
  CHECK(b.prognostics.sequences.stride == 2);
  CHECK(b.prognostics.sequences.target == phm::lstm::SequenceTarget::last);
  CHECK(b.prognostics.split.train_fraction == 0.6);
  CHECK(b.prognostics.split.validation_fraction == 0.25);
  CHECK(b.prognostics.model.hidden_size == 12);
  CHECK(b.prognostics.model.num_layers == 2);
  CHECK(b.prognostics.train.adam.learning_rate == 3e-3);
  CHECK(b.prognostics.train.batch_size == 16);
  CHECK(b.prognostics.train.max_epochs == 9);
  CHECK(b.prognostics.train.patience == 4);
  CHECK(b.prognostics.train.clip_norm == 0.5);
  CHECK_FALSE(b.prognostics.train.shuffle);
  CHECK(b.prognostics.train.seed == 77);
  CHECK(b.prognostics.model_seed == 1234);
  CHECK_FALSE(b.prognostics.single_precision);
  CHECK_FALSE(b.run_lstm);
}
