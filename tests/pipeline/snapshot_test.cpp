// A pinned numeric snapshot of the reduced pipeline (tests/data/pipeline/small.json, LSTM on):
// every table of the report (signals, features, mode_table, bic, predictions, training history),
// every CWT frame matrix and every model file, reduced to one FNV-1a 64-bit hash each over the
// exact bits of every number. The hashes are compared with the committed snapshot
// (tests/data/pipeline/small_snapshot.json) exactly, and the three runs with 1, 2 and 4 threads
// must give the same hashes (docs/conventions.md: same seed, same bytes, any thread count).
//
// The snapshot pins this platform's numbers (x86-64, glibc libm, no FMA contraction): a change of
// one bit anywhere in the pipeline fails here. When a change is intended, regenerate it with
//   PHM_UPDATE_SNAPSHOT=1 build/dev/tests/phm_pipeline_tests "[snapshot]"
// and say in the commit why the numbers moved. The headline numbers are stored beside the hashes
// (17 significant digits) so that a failure shows which stage moved.
#include <phm/io.hpp>
#include <phm/pipeline.hpp>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace {

// FNV-1a 64 (Fowler, Noll & Vo): a byte-order-independent hash of the values fed to it.
class Fnv1a {
 public:
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) hash_ = (hash_ ^ p[i]) * 0x100000001B3ULL;
  }
  void text(const std::string& s) {
    const std::uint64_t n = s.size();
    number(n);
    bytes(s.data(), s.size());
  }
  void number(std::uint64_t x) {
    for (int b = 0; b < 8; ++b) {
      const auto byte = static_cast<unsigned char>(x >> (8 * b));
      bytes(&byte, 1);
    }
  }
  void value(double x) { number(std::bit_cast<std::uint64_t>(x)); }
  [[nodiscard]] std::string hex() const {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(hash_));
    return buf;
  }

 private:
  std::uint64_t hash_ = 0xCBF29CE484222325ULL;
};

std::string hash_table(const phm::io::Table& t) {
  Fnv1a h;
  h.number(t.rows());
  for (const auto& name : t.names()) {
    h.text(name);
    if (t.is_numeric(t.index(name))) {
      const phm::Vector v = t.column(name);
      for (phm::Index i = 0; i < v.size(); ++i) h.value(v[i]);
    } else {
      for (const auto& cell : t.text(name)) h.text(cell);
    }
  }
  return h.hex();
}

std::string hash_matrix(const phm::Matrix& m) {
  Fnv1a h;
  h.number(static_cast<std::uint64_t>(m.rows()));
  h.number(static_cast<std::uint64_t>(m.cols()));
  for (phm::Index i = 0; i < m.rows(); ++i)
    for (phm::Index j = 0; j < m.cols(); ++j) h.value(m(i, j));
  return h.hex();
}

std::string hash_json(const nlohmann::json& j) {
  Fnv1a h;
  h.text(j.dump());  // nlohmann prints doubles with round-trip precision: the dump pins every bit
  return h.hex();
}

std::string g17(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

nlohmann::json snapshot(const phm::pipeline::Results& r) {
  namespace pl = phm::pipeline;
  nlohmann::json s;
  s["tables"] = {{"signals", hash_table(pl::signals_table(r))},       {"features", hash_table(pl::features_table(r))},
                 {"mode_table", hash_table(pl::mode_table(r))},       {"bic", hash_table(pl::bic_table(r))},
                 {"predictions", hash_table(pl::predictions_table(r))}, {"history", hash_table(pl::history_table(r))}};
  for (const auto& m : r.modes) s["frames"][m.name] = hash_matrix(m.frames);
  for (const auto& f : pl::model_files(r)) s["models"][f.name] = hash_json(f.document);
  s["headline"] = {{"lstm_trained", r.lstm_trained},
                   {"chosen_components", r.gmm.n_components()},
                   {"epochs", r.history.size()},
                   {"test_rmse", g17(r.test_rmse)},
                   {"test_mae", g17(r.test_mae)},
                   {"hi_f", g17(r.indicator("gmm").reference.hi_f)}};
  for (const auto& m : r.modes) s["headline"]["median_hi_" + m.name] = g17(m.indicators[pl::Results::primary].median_hi);
  return s;
}

phm::pipeline::Results run_with_threads(unsigned threads) {
  auto config = phm::pipeline::config_from_json(phm::io::read_json(std::string(PHM_TEST_DATA_DIR) + "/pipeline/small.json"));
  config.threads = threads;
  REQUIRE(config.run_lstm);
  return phm::pipeline::run(config);
}

}  // namespace

TEST_CASE("run: the reduced scenario's tables, frames and models equal the pinned snapshot for 1, 2 and 4 threads",
          "[pipeline][integration][snapshot]") {
  const std::string path = std::string(PHM_TEST_DATA_DIR) + "/pipeline/small_snapshot.json";
  const auto one = snapshot(run_with_threads(1));
  REQUIRE(one["headline"]["lstm_trained"].get<bool>());
  if (std::getenv("PHM_UPDATE_SNAPSHOT") != nullptr) {
    std::ofstream(path) << one.dump(1) << '\n';
    WARN("wrote " << path);
  }
  const auto pinned = phm::io::read_json(path);
  INFO("this run:\n" << one.dump(1));
  CHECK(one == pinned);
  for (const unsigned threads : {2U, 4U}) {
    INFO("threads = " << threads);
    CHECK(snapshot(run_with_threads(threads)) == one);
  }
}
