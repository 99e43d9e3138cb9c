// The MPI task farm (see mpi_farm.hpp). Without HCA_HAVE_MPI, MpiSession is inactive and the farm
// is unavailable.
#include "sweep/mpi_farm.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <deque>
#include <stdexcept>
#include <vector>

#ifdef HCA_HAVE_MPI
#include <mpi.h>
#endif

namespace hca::sweep {

namespace {
bool launched_by_mpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
}
}  // namespace

#ifdef HCA_HAVE_MPI

bool mpi_available() { return true; }

namespace {
enum Tag : int { kReady = 1, kResult = 2, kTask = 3, kStop = 4 };

void send_text(const std::string& s, int to, int tag) {
  MPI_Send(s.data(), int(s.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

// Receives one message (any tag) from `from` (or any source); returns its text, source and tag.
std::string recv_text(int from, int& source, int& tag) {
  MPI_Status st;
  MPI_Probe(from, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
  int n = 0;
  MPI_Get_count(&st, MPI_CHAR, &n);
  std::string s(std::size_t(n), '\0');
  MPI_Recv(s.data(), n, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  source = st.MPI_SOURCE;
  tag = st.MPI_TAG;
  return s;
}

class MpiFarm final : public Executor {
 public:
  explicit MpiFarm(const MpiContext& ctx) : ctx_(ctx), state_(std::size_t(ctx.size), State::unknown) {}
  ~MpiFarm() override {
    // Collect what each worker still owes (its first "ready", or a result), then stop it.
    for (int r = 1; r < ctx_.size; ++r) {
      if (state_[std::size_t(r)] != State::idle) {
        int src = 0, tag = 0;
        recv_text(r, src, tag);
      }
      send_text("", r, kStop);
    }
  }
  std::size_t capacity() const override { return std::size_t(ctx_.size - 1); }
  void submit(const Task& t) override {
    while (idle_.empty()) receive();
    const int r = idle_.front();
    idle_.pop_front();
    state_[std::size_t(r)] = State::busy;
    nlohmann::json j = {{"point", t.point}, {"run_id", t.run_id}, {"attempt", t.attempt}};
    if (!t.values.is_null()) j["values"] = t.values;
    send_text(j.dump(), r, kTask);
  }
  TaskResult wait() override {
    while (results_.empty()) receive();
    TaskResult r = std::move(results_.front());
    results_.pop_front();
    return r;
  }
  std::string describe() const override { return fmt::format("MPI task farm, {} worker rank(s)", ctx_.size - 1); }

 private:
  enum class State { unknown, idle, busy };
  void receive() {
    int src = 0, tag = 0;
    std::string s = recv_text(MPI_ANY_SOURCE, src, tag);
    if (tag == kResult) results_.push_back(result_from_json(nlohmann::json::parse(s)));
    state_[std::size_t(src)] = State::idle;
    idle_.push_back(src);
  }
  MpiContext ctx_;
  std::vector<State> state_;
  std::deque<int> idle_;
  std::deque<TaskResult> results_;
};

}  // namespace

MpiSession::MpiSession() {
  if (!launched_by_mpirun()) return;
  int init = 0;
  MPI_Initialized(&init);
  if (!init) {
    MPI_Init(nullptr, nullptr);
    initialised_ = true;
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &ctx_.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ctx_.size);
  ctx_.active = ctx_.size > 1;
}

MpiSession::~MpiSession() {
  if (initialised_) MPI_Finalize();
}

std::unique_ptr<Executor> make_mpi_farm(const MpiContext& ctx) { return std::make_unique<MpiFarm>(ctx); }

namespace {

// Serves tasks until told to stop; `st` null or `point_of` giving nullopt answers with an error.
void serve(const MpiContext& ctx, const Study* st, const PointOf& point_of, const std::filesystem::path& results_dir) {
  const std::string name = fmt::format("{}:{}/rank {}", host_name(), getpid(), ctx.rank);
  send_text("", 0, kReady);
  while (true) {
    int src = 0, tag = 0;
    const std::string s = recv_text(0, src, tag);
    if (tag == kStop) return;
    const auto j = nlohmann::json::parse(s);
    Task t{j.at("point").get<std::size_t>(), j.at("run_id").get<std::string>(), j.at("attempt").get<int>(),
           j.value("values", nlohmann::json())};
    const std::optional<Point> point = st ? point_of(t) : std::nullopt;
    TaskResult r;
    if (point && point->run_id == t.run_id) {
      r = execute(*st, *point, t, results_dir, name);
    } else {
      r.task = t;
      r.status = "error";
      r.message = point ? fmt::format("worker rank {} made run {} for the task's run {} (a design mismatch)",
                                      ctx.rank, point->run_id, t.run_id)
                        : "worker rank " + std::to_string(ctx.rank) + " could not expand the study";
      r.worker = name;
    }
    send_text(to_json(r).dump(), 0, kResult);
  }
}

}  // namespace

void mpi_worker(const MpiContext& ctx, const Study* st, const Design* d,
                const std::filesystem::path& results_dir) {
  serve(ctx, st, [d](const Task& t) -> std::optional<Point> {
    if (!d || t.point >= d->points.size()) return std::nullopt;
    return d->points[t.point];
  }, results_dir);
}

void mpi_worker(const MpiContext& ctx, const Study& st, const PointOf& point_of,
                const std::filesystem::path& results_dir) {
  serve(ctx, &st, point_of, results_dir);
}

#else  // no MPI

bool mpi_available() { return false; }
MpiSession::MpiSession() {
  if (launched_by_mpirun())
    throw std::runtime_error("hca was launched by mpirun but built without MPI (HCA_HAVE_MPI)");
}
MpiSession::~MpiSession() = default;
std::unique_ptr<Executor> make_mpi_farm(const MpiContext&) {
  throw std::runtime_error("hca was built without MPI");
}
void mpi_worker(const MpiContext&, const Study*, const Design*, const std::filesystem::path&) {
  throw std::runtime_error("hca was built without MPI");
}
void mpi_worker(const MpiContext&, const Study&, const PointOf&, const std::filesystem::path&) {
  throw std::runtime_error("hca was built without MPI");
}

#endif

}  // namespace hca::sweep
