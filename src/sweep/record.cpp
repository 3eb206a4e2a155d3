// A point record as JSON (include/phm/sweep/run.hpp): checkpoint files and MPI messages. In a file
// of its own so that the MPI module (libphm_sweep_mpi.so), which sends records, links this alone
// and not the pipeline that run.cpp evaluates.
#include <phm/io.hpp>
#include <phm/sweep/run.hpp>

#include <string>
#include <vector>

namespace phm::sweep {

using nlohmann::json;

json record_to_json(const PointRecord& r) {
  return {{"index", r.index}, {"status", r.ok ? "ok" : "failed"}, {"error", r.error},
          {"cells", r.cells}, {"seconds", r.seconds},             {"rank", r.rank}};
}

PointRecord record_from_json(const json& doc, std::string_view where) {
  try {
    PointRecord r;
    r.index = doc.at("index").get<std::size_t>();
    const auto status = doc.at("status").get<std::string>();
    PHM_CHECK(status == "ok" || status == "failed", where, "status must be ok or failed, got '", status, "'");
    r.ok = status == "ok";
    r.error = doc.at("error").get<std::string>();
    r.cells = doc.at("cells").get<std::vector<std::string>>();
    r.seconds = doc.at("seconds").get<double>();
    r.rank = doc.at("rank").get<int>();
    return r;
  } catch (const json::exception& e) {
    phm::detail::raise<invalid_argument>(where, ": not a point record (", io::json_error_message(e), ")");
  }
}

}  // namespace phm::sweep
