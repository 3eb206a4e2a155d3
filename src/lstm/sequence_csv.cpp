// phm::lstm sequence CSV reader (docs/file_formats.md).
#include <phm/lstm/sequence_csv.hpp>

#include <cmath>

namespace phm::lstm {

SequenceTable sequences_from_table(const io::Table& table, bool need_target, const std::string& where_) {
  const char* where = where_.c_str();
  PHM_CHECK(table.has("sequence"), where, "missing column \"sequence\" (see `phm lstm --help`)");
  SequenceTable out;
  out.has_target = table.has("target");
  out.has_group = table.has("group");
  PHM_CHECK(out.has_target || !need_target, where, "missing column \"target\"");
  out.features = table.numeric_names({"sequence", "target", "group", "split", "step"});
  PHM_CHECK(!out.features.empty(), where, "no numeric feature columns");
  const auto rows = static_cast<Index>(table.rows());
  const auto ids = table.text("sequence");
  const Matrix frames = table.matrix(out.features);
  const Vector target = out.has_target ? table.column("target") : Vector::Zero(rows);
  const Vector group = out.has_group ? table.column("group") : Vector::Zero(rows);
  const auto split = table.has("split") ? table.text("split") : std::vector<std::string>(table.rows());
  out.set = SequenceSet(static_cast<Index>(out.features.size()));
  for (const auto& run : label_runs(ids)) {
    const auto first = static_cast<std::size_t>(run.begin);
    for (auto r = first; r < static_cast<std::size_t>(run.end); ++r) {
      PHM_CHECK(target[static_cast<Index>(r)] == target[run.begin], where, "sequence \"", run.label,
                "\" has different targets on its rows (row ", r + 2, ")");
      PHM_CHECK(split[r] == split[first], where, "sequence \"", run.label, "\" has different splits (row ", r + 2, ")");
    }
    const double g = group[run.begin];
    PHM_CHECK(g == std::floor(g) && std::abs(g) < 1e9, where, "group must be an integer, got ", g);
    out.set.add(frames.middleRows(run.begin, run.size()), target[run.begin], static_cast<int>(g));
    out.ids.push_back(run.label);
    out.splits.push_back(split[first]);
  }
  return out;
}

SequenceTable read_sequence_csv(const std::filesystem::path& path, bool need_target) {
  return sequences_from_table(io::read_table(path), need_target, "phm lstm: " + path.string());  // any table format by extension (docs/io.md)
}

}  // namespace phm::lstm
