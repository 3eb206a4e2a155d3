// MpiExecutor (include/phm/sweep/mpi.hpp): a dispatcher on rank 0's main thread, points computed
// on rank 0's worker threads and on every other rank. Compiled into phm_mpi only, which the
// module libphm_sweep_mpi.so links (phm/sweep/mpi_module.hpp).
#include <phm/io.hpp>
#include <phm/sweep/detail/local_pool.hpp>
#include <phm/sweep/mpi.hpp>
#include <phm/sweep/mpi_module.hpp>

#include <mpi.h>

#include <cstdint>
#include <cstdlib>
#include <string>
#include <thread>

namespace phm::sweep {

namespace {

// Messages: a serving rank sends ready (once, empty) and then one record per point (JSON text);
// rank 0 answers each with work (the point index, one uint64) or stop (empty).
constexpr int tag_ready = 1, tag_record = 2, tag_work = 3, tag_stop = 4;

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) phm::detail::raise<runtime_error>("phm::sweep::MpiExecutor: ", what, " failed (MPI error ", rc, ")");
}

std::string receive_text(const MPI_Status& probed) {
  int count = 0;
  check(MPI_Get_count(&probed, MPI_CHAR, &count), "MPI_Get_count");
  std::string text(static_cast<std::size_t>(count), '\0');
  check(MPI_Recv(text.data(), count, MPI_CHAR, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
        "MPI_Recv");
  return text;
}

}  // namespace

struct MpiExecutor::State {
  int rank = 0, size = 1;
  unsigned rank0_threads = 1;
  int serving = 0;  ///< ranks not yet sent stop (rank 0 only)
  bool used = false;

  /// Answer a serving rank's message with the next index from `take`, or stop.
  template <class Take>
  void answer(int to, Take&& take) {
    if (const std::optional<std::size_t> index = take()) {
      const auto i = static_cast<std::uint64_t>(*index);
      check(MPI_Send(&i, 1, MPI_UINT64_T, to, tag_work, MPI_COMM_WORLD), "MPI_Send");
    } else {
      check(MPI_Send(nullptr, 0, MPI_CHAR, to, tag_stop, MPI_COMM_WORLD), "MPI_Send");
      --serving;
    }
  }

  /// A serving rank: ready, then work → record until stop.
  void serve(const PointTask& task) const {
    check(MPI_Send(nullptr, 0, MPI_CHAR, 0, tag_ready, MPI_COMM_WORLD), "MPI_Send");
    for (;;) {
      MPI_Status status;
      check(MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &status), "MPI_Probe");
      if (status.MPI_TAG == tag_stop) {
        check(MPI_Recv(nullptr, 0, MPI_CHAR, 0, tag_stop, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
        return;
      }
      std::uint64_t index = 0;
      check(MPI_Recv(&index, 1, MPI_UINT64_T, 0, tag_work, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
      PointRecord record = task(static_cast<std::size_t>(index));
      record.rank = rank;
      std::string text = record_to_json(record).dump();
      check(MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, tag_record, MPI_COMM_WORLD), "MPI_Send");
    }
  }

  /// Rank 0 after a failure (or without a run): every serving rank gets stop for its next message.
  void drain() noexcept {
    while (serving > 0) {
      MPI_Status status;
      if (MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &status) != MPI_SUCCESS) return;
      try {
        (void)receive_text(status);
        answer(status.MPI_SOURCE, [] { return std::optional<std::size_t>(); });
      } catch (...) {
        return;
      }
    }
  }
};

MpiExecutor::MpiExecutor(int* argc, char*** argv, unsigned rank0_threads) : state_(std::make_unique<State>()) {
  int provided = 0;
  check(MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    phm::detail::raise<runtime_error>("phm::sweep::MpiExecutor: the MPI library does not support MPI_THREAD_FUNNELED");
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &state_->rank);
  MPI_Comm_size(MPI_COMM_WORLD, &state_->size);
  // With one rank, rank 0 is the only one that can compute.
  state_->rank0_threads = state_->size == 1 ? std::max(1u, rank0_threads) : rank0_threads;
  state_->serving = state_->rank == 0 ? state_->size - 1 : 0;
}

MpiExecutor::~MpiExecutor() {
  if (state_->rank == 0) state_->drain();
  MPI_Finalize();
}

int MpiExecutor::rank() const noexcept { return state_->rank; }
int MpiExecutor::size() const noexcept { return state_->size; }

void MpiExecutor::run(const std::vector<std::size_t>& todo, const PointTask& task, const PointSink& sink) {
  PHM_CHECK(!state_->used, "phm::sweep::MpiExecutor::run", "one run per executor (the serving ranks have stopped)");
  state_->used = true;
  if (state_->rank != 0) {
    state_->serve(task);
    return;
  }
  std::size_t next = 0;
  auto take = [&]() -> std::optional<std::size_t> {
    if (next == todo.size()) return std::nullopt;
    return todo[next++];
  };
  detail::LocalPool pool(state_->rank0_threads, take, task);
  for (;;) {
    bool busy = false;
    int flag = 0;
    MPI_Status status;
    check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status), "MPI_Iprobe");
    if (flag) {
      busy = true;
      const std::string text = receive_text(status);
      // Hand out the next point before the sink writes the checkpoint: the serving rank works meanwhile.
      state_->answer(status.MPI_SOURCE, [&] { return pool.with_lock(take); });
      if (status.MPI_TAG == tag_record) {
        const std::string where = "record from rank " + std::to_string(status.MPI_SOURCE);
        sink(record_from_json(io::parse_json(text, where), where));
      }
    }
    if (auto record = pool.pop(std::chrono::milliseconds(0))) {
      busy = true;
      sink(std::move(*record));
    }
    if (state_->serving == 0 && pool.finished()) return;
    // Nothing arrived: wait a millisecond for a local record (no busy polling of MPI).
    if (busy) continue;
    if (auto record = pool.pop(std::chrono::milliseconds(1))) sink(std::move(*record));
    else if (pool.finished()) std::this_thread::sleep_for(std::chrono::milliseconds(1));  // rank 0 computes nothing more
  }
}

bool MpiExecutor::launched_by_mpi() noexcept { return sweep::launched_by_mpi(); }

std::string MpiExecutor::library_version() {
  char text[MPI_MAX_LIBRARY_VERSION_STRING];
  int length = 0;
  MPI_Get_library_version(text, &length);
  std::string line(text, static_cast<std::size_t>(length));
  if (const auto end = line.find_first_of(",\n"); end != std::string::npos) line.resize(end);
  return line;
}

}  // namespace phm::sweep
