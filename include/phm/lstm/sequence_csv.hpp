// The sequence CSV format of `phm lstm train/predict` (docs/file_formats.md, "Sequence CSV").
//
// One row per frame, the frames of a sequence on consecutive rows:
//   sequence  id of the sequence (number or text); a new id starts a new sequence
//   target    the sequence's target, repeated on each of its rows (required for training)
//   group     optional integer (e.g. the mode): the validation split is taken per group
//   split     optional text train|validation|test: if present it decides the split
//   step      optional frame index, ignored
//   every other numeric column is a feature, in file order.
#ifndef PHM_LSTM_SEQUENCE_CSV_HPP
#define PHM_LSTM_SEQUENCE_CSV_HPP

#include <phm/io.hpp>
#include <phm/lstm/sequence_set.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace phm::lstm {

/// A sequence CSV file, parsed.
struct SequenceTable {
  SequenceSet set;
  std::vector<std::string> ids;       ///< per sequence
  std::vector<std::string> splits;    ///< per sequence ("" without a split column)
  std::vector<std::string> features;  ///< feature column names, in file order
  bool has_target = false;
  bool has_group = false;
};

/**
 * @brief Cut `table` into sequences (the columns above).
 * @param where names the source in error messages (e.g. the file path).
 * @throws phm::invalid_argument on a missing "sequence" column, a missing "target" when
 *         `need_target`, no numeric feature column, a target or split that changes within a
 *         sequence (naming the row, counted from 2 as in a spreadsheet) or a non-integer group.
 */
[[nodiscard]] SequenceTable sequences_from_table(const io::Table& table, bool need_target, const std::string& where);

/// sequences_from_table of the table file at `path` (CSV, or another format io::read_table knows by its extension).
[[nodiscard]] SequenceTable read_sequence_csv(const std::filesystem::path& path, bool need_target);

}  // namespace phm::lstm

#endif  // PHM_LSTM_SEQUENCE_CSV_HPP
