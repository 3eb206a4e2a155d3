// `phm gmm`: fit a Gaussian mixture to the rows of a features CSV and score rows with it
// (paper §5, Eqs. (2)–(3)).
//
//   phm gmm fit --in features.csv --components 4 --covariance full --seed 42 --out model.json
//   phm gmm fit --in features.csv --label-column mode --healthy M0,M1,M2 --select-bic 1..8 --standardize --out m.json
//   phm gmm score --model model.json --in features.csv --out nll.csv      (one column "nll")
#include "command.hpp"
#include "input.hpp"

#include <phm/gmm.hpp>
#include <phm/health.hpp>
#include <phm/io.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace {

using phm::Index;
using phm::Matrix;
using phm::Vector;

struct FitArgs {
  std::string in, out;
  std::vector<std::string> columns;
  std::vector<std::string> exclude{"window_start", "t", "time"};
  std::string label_column;
  std::vector<std::string> healthy;
  long components = 1;
  std::string select_bic;  // "1..8"
  std::vector<std::string> covariance{"full"};
  long restarts = 5;
  double reg_covar = 1e-6;
  double tol = 1e-3;
  long max_iter = 100;
  std::string init = "kmeans";
  std::uint64_t seed = phm::default_seed;
  unsigned threads = 0;
  bool standardize = false;
  bool reseed = false;
  bool force = false;
  bool quiet = false;
  phm::cli::InputOptions input;
};

struct ScoreArgs {
  std::string model, in, out;
  std::vector<std::string> keep;  // passed through; default: text columns and window_start/t/time
  unsigned threads = 0;
  bool quiet = false;
  phm::cli::InputOptions input;
};

/// Feature columns: the given ones, else every numeric column except the excluded and the label.
std::vector<std::string> feature_columns(const phm::io::Table& t, const std::vector<std::string>& columns,
                                         std::vector<std::string> exclude, const std::string& label) {
  if (!columns.empty()) return columns;
  if (!label.empty()) exclude.push_back(label);
  auto names = t.numeric_names(exclude);
  if (names.empty()) throw phm::invalid_argument("phm gmm: the input has no numeric feature column");
  return names;
}

/// A positive integer made of digits only (no sign, no trailing characters).
Index parse_count(const std::string& text, const std::string& whole) {
  Index v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() || v < 1)
    throw phm::invalid_argument("phm gmm fit: --select-bic must be a range such as 1..8 or 1-8, or a list of "
                                "consecutive counts such as 1,2,3; got '" + whole + "'");
  return v;
}

/// --select-bic: "1..8", "1-8" or "1,2,3" (consecutive) -> [k_min, k_max]; anything else is refused.
std::pair<Index, Index> parse_range(const std::string& s) {
  for (const char* sep : {"..", "-"}) {
    const auto at = s.find(sep);
    if (at == std::string::npos) continue;
    const Index lo = parse_count(s.substr(0, at), s), hi = parse_count(s.substr(at + std::strlen(sep)), s);
    if (lo > hi) throw phm::invalid_argument("phm gmm fit: --select-bic range '" + s + "' is empty (first > last)");
    return {lo, hi};
  }
  std::vector<Index> list;
  std::size_t start = 0;
  while (true) {
    const auto comma = s.find(',', start);
    list.push_back(parse_count(s.substr(start, comma == std::string::npos ? std::string::npos : comma - start), s));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  for (std::size_t i = 1; i < list.size(); ++i)
    if (list[i] != list[i - 1] + 1)
      throw phm::invalid_argument("phm gmm fit: --select-bic list '" + s +
                                  "' must be consecutive ascending counts (BIC selection scans a range)");
  return {list.front(), list.back()};
}

/// Labels of a column, each once, in order of appearance.
std::string distinct_labels(const std::vector<std::string>& labels) {
  std::vector<std::string> seen;
  for (const auto& l : labels)
    if (std::find(seen.begin(), seen.end(), l) == seen.end()) seen.push_back(l);
  std::string out;
  for (const auto& l : seen) out += (out.empty() ? "" : ", ") + l;
  return out;
}

/// A mixture with more free parameters than samples cannot be estimated (the likelihood is
/// unbounded): refused unless --force.
void check_parameter_count(phm::gmm::CovarianceType type, Index k, Index d, Index n, bool force) {
  const Index p = phm::gmm::n_parameters(type, k, d);
  if (p > n && !force)
    throw phm::invalid_argument("phm gmm fit: K = " + std::to_string(k) + " " + std::string(phm::gmm::to_string(type)) +
                                " mixture on " + std::to_string(d) + " features has " + std::to_string(p) +
                                " free parameters but only " + std::to_string(n) +
                                " samples; use fewer components, another --covariance, or --force");
}

/// A NaN or infinite feature value, named by file, data row (1 = the first row after any
/// header) and column, before the library's whole-matrix check could only say "X".
void check_finite_features(const std::string& file, const phm::Matrix& X, const std::vector<std::string>& names) {
  for (phm::Index r = 0; r < X.rows(); ++r)
    for (phm::Index c = 0; c < X.cols(); ++c)
      if (!std::isfinite(X(r, c)))
        throw phm::invalid_argument("phm gmm fit: " + file + ": data row " + std::to_string(r + 1) + ", column '" +
                                    names[static_cast<std::size_t>(c)] + "': " + phm::io::format_number(X(r, c)) +
                                    " is not a finite number");
}

/// --healthy: the rows whose label is one of the healthy labels (each label must occur).
phm::Matrix healthy_rows(const FitArgs& a, const phm::io::Table& table, const phm::Matrix& X) {
  using namespace phm;
  if (a.label_column.empty()) throw invalid_argument("phm gmm fit: --healthy needs --label-column");
  const auto labels = table.text(a.label_column);
  for (const auto& h : a.healthy)
    if (std::find(labels.begin(), labels.end(), h) == labels.end())
      throw invalid_argument("phm gmm fit: --healthy label '" + h + "' is not in column '" + a.label_column +
                             "' (labels present: " + distinct_labels(labels) + ")");
  std::vector<Index> rows;
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (std::find(a.healthy.begin(), a.healthy.end(), labels[i]) != a.healthy.end()) rows.push_back(static_cast<Index>(i));
  if (rows.empty()) throw invalid_argument("phm gmm fit: no row of column '" + a.label_column + "' has a --healthy label");
  return X(rows, Eigen::all);
}

/// The BIC curve of --select-bic, kept in the model file.
nlohmann::json selection_json(const phm::gmm::SelectionResult& sel) {
  namespace gmm = phm::gmm;
  nlohmann::json curve = nlohmann::json::array();
  for (const auto& c : sel.candidates)
    curve.push_back({{"n_components", c.n_components}, {"covariance_type", std::string(gmm::to_string(c.covariance_type))},
                     {"ok", c.ok}, {"bic", c.ok ? nlohmann::json(c.bic) : nlohmann::json(nullptr)},
                     {"aic", c.ok ? nlohmann::json(c.aic) : nlohmann::json(nullptr)},
                     {"converged", c.ok && c.status == gmm::FitStatus::converged}, {"error", c.error}});
  return {{"criterion", "bic"}, {"candidates", curve}};
}

/// The EM settings of the command line.
phm::gmm::FitOptions fit_options(const FitArgs& a) {
  using namespace phm;
  if (a.restarts < 1) throw invalid_argument("phm gmm fit: --restarts must be >= 1, got " + std::to_string(a.restarts));
  gmm::FitOptions fo;
  fo.n_components = a.components;
  fo.covariance_type = gmm::parse_covariance_type(a.covariance.front());
  fo.n_init = a.restarts;
  fo.reg_covar = a.reg_covar;
  fo.tol = a.tol;
  fo.max_iter = a.max_iter;
  fo.init = gmm::parse_init_method(a.init);
  if (fo.init == gmm::InitMethod::user) throw invalid_argument("phm gmm fit: --init user is not available here");
  fo.seed = a.seed;
  fo.threads = a.threads;
  fo.on_collapse = a.reseed ? gmm::CollapsePolicy::reseed : gmm::CollapsePolicy::stop;
  return fo;
}

void run_fit(const FitArgs& a) {
  using namespace phm;
  const cli::Stopwatch clock;
  const cli::Progress progress(a.quiet);
  const io::Table table = cli::read_input(a.in, a.input, a.columns).table;
  const auto names = feature_columns(table, a.columns, a.exclude, a.label_column);
  Matrix X = table.matrix(names);
  check_finite_features(a.in, X, names);
  if (!a.healthy.empty()) X = healthy_rows(a, table, X);
  const gmm::FitOptions fo = fit_options(a);

  // The model is a phm::health GMM-NLL indicator: the same file `phm reproduce` writes and
  // phm::health::indicator_from_json reads (docs/file_formats.md).
  health::GmmNllOptions options;
  options.standardize = a.standardize;
  options.select.fit = fo;
  options.select.covariance_types.clear();
  for (const auto& c : a.covariance) options.select.covariance_types.push_back(gmm::parse_covariance_type(c));
  std::size_t total = 1;
  const std::size_t done = 0;  // candidates report no count of their own; the bar shows the stage
  if (!a.select_bic.empty()) {
    options.n_components = 0;
    std::tie(options.select.k_min, options.select.k_max) = parse_range(a.select_bic);
    total = static_cast<std::size_t>(std::max<Index>(0, options.select.k_max - options.select.k_min + 1)) *
            options.select.covariance_types.size();
    // Before any fit: K components need K rows, and the E-step holds N x K responsibilities
    // plus K D x D covariances (doubles), for each candidate in turn.
    if (options.select.k_max > X.rows())
      throw invalid_argument("phm gmm fit: --select-bic " + a.select_bic.substr(0, 40) + " asks for up to " +
                             std::to_string(options.select.k_max) + " components but the data has only " +
                             std::to_string(X.rows()) + " rows");
    const double k = static_cast<double>(options.select.k_max), d = static_cast<double>(X.cols());
    check_memory(8.0 * k * (2.0 * static_cast<double>(X.rows()) + d * d + d),
                 "a " + std::to_string(options.select.k_max) + "-component mixture of " + std::to_string(X.rows()) +
                     " rows",
                 "use a smaller --select-bic range");
    for (const auto type : options.select.covariance_types)
      check_parameter_count(type, options.select.k_max, X.cols(), X.rows(), a.force);
    options.select.fit.progress = [&](std::string_view, std::size_t it, std::size_t) {
      if (it == 1) progress("gmm select", done, total);
    };
  } else {
    options.n_components = a.components;
    check_parameter_count(fo.covariance_type, fo.n_components, X.cols(), X.rows(), a.force);
    options.select.fit.progress = [&](std::string_view, std::size_t it, std::size_t n) { progress("gmm em", it, n); };
  }
  const auto indicator = health::GmmNllIndicator::fit(X, options);
  if (!a.select_bic.empty()) progress("gmm select", total, total);
  const gmm::FitResult& result = *indicator.fit_result();
  nlohmann::json doc = indicator.to_json();
  if (const auto& sel = indicator.selection()) doc["selection"] = selection_json(*sel);
  // BIC/AIC of the mixture on the data it was fitted to (standardised when --standardize).
  const Matrix Z = indicator.standardizer() ? indicator.standardizer()->transform(X) : X;
  doc["columns"] = names;
  doc["converged_"] = result.converged();
  doc["n_iter_"] = result.n_iter;
  doc["lower_bound_"] = result.lower_bound;
  doc["status"] = std::string(gmm::to_string(result.status));
  doc["n_samples"] = X.rows();
  doc["bic"] = result.model.bic(Z);
  doc["aic"] = result.model.aic(Z);
  io::write_json(a.out, doc);
  if (!a.quiet)
    std::fprintf(stderr, "[gmm fit] K = %ld, %s, %s after %ld iterations, mean log-likelihood %.6g, BIC %.6g\n",
                 static_cast<long>(result.model.n_components()),
                 std::string(gmm::to_string(result.model.covariance_type())).c_str(),
                 std::string(gmm::to_string(result.status)).c_str(), static_cast<long>(result.n_iter),
                 result.lower_bound, doc["bic"].get<double>());
  progress.stage_done("gmm fit", clock.seconds());
}

/// Columns scored and columns passed through, fixed by the first chunk of the input.
struct ScoreLayout {
  std::vector<std::string> names;  ///< the model's feature columns
  std::vector<std::string> keep;   ///< passed through, in order
};

/// The model's "columns": strings only (a number is not a column name), each bad element named.
std::vector<std::string> column_names(const nlohmann::json& columns) {
  using phm::io::JsonReader;
  if (!columns.is_array()) throw phm::invalid_argument("columns: must be an array of strings, got " + JsonReader::shown(columns));
  std::vector<std::string> names;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (!columns[i].is_string())
      throw phm::invalid_argument("columns[" + std::to_string(i) + "]: must be a string, got " + JsonReader::shown(columns[i]));
    names.push_back(columns[i].get<std::string>());
  }
  return names;
}

ScoreLayout score_layout(const ScoreArgs& a, const nlohmann::json& doc, const phm::health::GmmNllIndicator& indicator,
                         const phm::io::Table& table) {
  using namespace phm;
  ScoreLayout l;
  std::vector<std::string>& names = l.names;
  if (doc.contains("columns")) {
    names = io::in_json_file(a.model, [&] { return column_names(doc["columns"]); });
  } else {
    names = table.numeric_names({"window_start", "t", "time"});
    if (static_cast<Index>(names.size()) != indicator.n_features())
      throw invalid_argument("phm gmm score: the model has no \"columns\" and the input has " +
                             std::to_string(names.size()) + " numeric columns for " +
                             std::to_string(indicator.n_features()) + " features");
  }
  l.keep = a.keep;
  if (l.keep.empty())
    for (std::size_t j = 0; j < table.cols(); ++j) {
      const std::string& n = table.names()[j];
      if (!table.is_numeric(j) || n == "window_start" || n == "t" || n == "time") l.keep.push_back(n);
    }
  l.keep.erase(std::remove(l.keep.begin(), l.keep.end(), "nll"), l.keep.end());
  for (const auto& k : l.keep) (void)table.index(k);  // a missing --keep column lists the columns
  return l;
}

/// The output rows of one chunk: the kept columns, then nll.
phm::io::Table score_chunk(const ScoreArgs& a, const ScoreLayout& l, const phm::health::GmmNllIndicator& indicator,
                           const phm::io::Table& chunk) {
  using namespace phm;
  if (a.keep.empty())  // the default pass-through is fixed by the first chunk; say so if a later one disagrees
    for (std::size_t j = 0; j < chunk.cols(); ++j) {
      const std::string& n = chunk.names()[j];
      if (!chunk.is_numeric(j) && std::find(l.keep.begin(), l.keep.end(), n) == l.keep.end() &&
          std::find(l.names.begin(), l.names.end(), n) == l.names.end())
        throw invalid_argument("phm gmm score: column '" + n + "' is numeric in the first rows of " + a.in +
                               " and text further on; name the columns to pass through with --keep");
    }
  const Vector nll = indicator.evaluate(chunk.matrix(l.names), a.threads);
  io::Table out;
  for (const auto& k : l.keep) {
    if (chunk.is_numeric(chunk.index(k))) out.add_column(k, chunk.column(k));
    else out.add_column(k, chunk.text(k));
  }
  out.add_column("nll", nll);
  return out;
}

/// Rows of several chunks as one table (a column is numeric if it is in every chunk).
phm::io::Table concatenate(const std::vector<phm::io::Table>& parts) {
  using namespace phm;
  io::Table out;
  if (parts.empty()) return out;
  for (std::size_t j = 0; j < parts.front().cols(); ++j) {
    const std::string& n = parts.front().names()[j];
    bool numeric = true;
    for (const auto& p : parts) numeric = numeric && p.is_numeric(j);
    if (numeric) {
      std::vector<double> v;
      for (const auto& p : parts) {
        const Vector c = p.column(n);
        v.insert(v.end(), c.data(), c.data() + c.size());
      }
      out.add_numeric_column(n, std::move(v));
    } else {
      std::vector<std::string> cells;
      for (const auto& p : parts)
        for (auto& c : p.text(n)) cells.push_back(std::move(c));
      out.add_column(n, std::move(cells));
    }
  }
  return out;
}

/// Scores the input chunk by chunk (io::ChunkReader), writing each chunk's rows as they come, so
/// memory stays bounded. A .npy output with a text column is gathered and written at the end.
void run_score(const ScoreArgs& a) {
  using namespace phm;
  cli::reuse_freed_chunk_buffers();
  const cli::Stopwatch clock;
  const cli::Progress progress(a.quiet);
  const nlohmann::json doc = io::read_json(a.model);
  const auto indicator = io::in_json_file(a.model, [&] { return health::GmmNllIndicator::from_json(doc); });  // also older phm.gmm files
  if (const io::Format f = io::format_of(a.out); f != io::Format::csv && f != io::Format::npy)
    throw invalid_argument(a.out + ": phm writes tables as .csv or .npy, not " + std::string(io::to_string(f)));
  io::ChunkReader reader(a.in, cli::input_read_options(a.in, a.input, {}));
  io::Table chunk;
  if (!reader.next(chunk)) {  // no rows: the whole-file rules give the (empty) output or the error
    const ScoreLayout l = score_layout(a, doc, indicator, cli::read_input(a.in, a.input, {}).table);
    io::Table out = score_chunk(a, l, indicator, cli::read_input(a.in, a.input, {}).table);
    io::write_table(a.out, out);
    return;
  }
  const ScoreLayout l = score_layout(a, doc, indicator, chunk);
  io::Table first = score_chunk(a, l, indicator, chunk);
  bool text = false;
  for (std::size_t j = 0; j < first.cols(); ++j) text = text || !first.is_numeric(j);
  if (text && io::format_of(a.out) == io::Format::npy) {
    // A text column's .npy width is known only at the end: gather the rows, write them once.
    std::vector<io::Table> parts;
    parts.push_back(std::move(first));
    while (reader.next(chunk)) parts.push_back(score_chunk(a, l, indicator, chunk));
    io::write_table(a.out, concatenate(parts));
  } else {
    io::write_file_streamed(a.out, [&](io::OutputStream& stream) {
      io::ChunkWriter writer(stream, io::format_of(a.out));
      writer.write(first);
      while (reader.next(chunk)) writer.write(score_chunk(a, l, indicator, chunk));
      writer.finish();
    });
  }
  progress.stage_done("gmm score", clock.seconds());
}

void setup_gmm(CLI::App& app) {
  auto* cmd = app.add_subcommand("gmm", "Gaussian mixture models fitted by EM (paper §5): fit, score.");
  cmd->require_subcommand(1);

  auto f = std::make_shared<FitArgs>();
  auto* fit = cmd->add_subcommand("fit", "Fit a mixture to the rows of a features CSV and write it as JSON "
                                         "(scikit-learn attribute names: weights_, means_, covariances_).");
  fit->add_option("--in", f->in, "features table (.csv, .npy, ...: one window per row)")->required();
  phm::cli::add_input_options(fit, f->input);
  fit->add_option("--out", f->out, "model JSON (written atomically)")->required();
  fit->add_option("--columns", f->columns, "feature columns (default: every numeric column but the excluded)")
      ->delimiter(',');
  fit->add_option("--exclude", f->exclude, "numeric columns that are not features")->delimiter(',')->capture_default_str();
  fit->add_option("--label-column", f->label_column, "label column (e.g. mode); never a feature");
  fit->add_option("--healthy", f->healthy, "fit only on rows with these labels, e.g. M0,M1,M2")->delimiter(',');
  fit->add_option("--components", f->components, "number of components K")->capture_default_str();
  fit->add_option("--select-bic", f->select_bic, "choose K by BIC over a range: 1..8, 1-8 or 1,2,3");
  fit->add_flag("--force", f->force, "fit even when the mixture has more free parameters than samples");
  fit->add_option("--covariance", f->covariance, "full, tied, diag or spherical (a list with --select-bic)")
      ->delimiter(',')
      ->capture_default_str();
  fit->add_option("--restarts", f->restarts, "EM restarts; the best lower bound wins")->capture_default_str();
  fit->add_option("--reg-covar", f->reg_covar, "added to every covariance diagonal")->capture_default_str();
  fit->add_option("--tol", f->tol, "convergence on the change of the mean log-likelihood")->capture_default_str();
  fit->add_option("--max-iter", f->max_iter, "EM iterations per restart")->capture_default_str();
  fit->add_option("--init", f->init, "kmeans, k-means++, random or random_from_data")->capture_default_str();
  fit->add_option("--seed", f->seed, "random seed")->capture_default_str();
  fit->add_option("--threads", f->threads, "E-step threads (0: all cores); results do not depend on it")
      ->capture_default_str();
  fit->add_flag("--standardize", f->standardize, "z-score the features first (scaler stored in the model)");
  fit->add_flag("--reseed-collapsed", f->reseed, "re-seed a collapsing component instead of stopping");
  fit->add_flag("--quiet", f->quiet, "no progress on stderr");
  fit->callback([f] { run_fit(*f); });

  auto s = std::make_shared<ScoreArgs>();
  auto* score = cmd->add_subcommand("score", "Negative log-likelihood −log p(x) of every row (Eq. (3)): one "
                                             "column \"nll\", one row per input row.");
  score->add_option("--model", s->model, "model JSON from `phm gmm fit` (or a scikit-learn dump)")->required();
  score->add_option("--in", s->in, "features table with the model's columns (.csv, .npy, ...)")->required();
  score->add_option("--out", s->out, "output .csv or .npy (written atomically): the kept columns, then nll")->required();
  score->add_option("--keep", s->keep, "columns passed through (default: text columns, window_start, t, time)")
      ->delimiter(',');
  phm::cli::add_input_options(score, s->input);
  score->add_option("--threads", s->threads, "threads (0: all cores)")->capture_default_str();
  score->add_flag("--quiet", s->quiet, "no progress on stderr");
  score->callback([s] { run_score(*s); });
}

}  // namespace

PHM_CLI_COMMAND(gmm, 40, setup_gmm)
