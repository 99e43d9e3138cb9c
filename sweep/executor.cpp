// execute() and the local thread pool (run_scene is thread safe; one scene per thread).
#include "sweep/executor.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

#include "engine/run.hpp"
#include "sweep/fields.hpp"

namespace hca::sweep {

std::string host_name() {
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  return host;
}

namespace {
nlohmann::json profiles_json(const std::vector<ProbeProfile>& ps) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : ps)
    a.push_back({{"label", p.label}, {"strain", p.strain}, {"stress", p.stress},
                 {"coordinate", p.coordinate}, {"strain_name", p.strain_name},
                 {"stress_name", p.stress_name}, {"x", p.x}, {"pressure", p.pressure},
                 {"mean", p.mean}});
  return a;
}
std::vector<ProbeProfile> profiles_from_json(const nlohmann::json& a) {
  std::vector<ProbeProfile> ps;
  for (const auto& j : a) {
    ProbeProfile p;
    p.label = j.at("label").get<std::string>();
    p.strain = j.at("strain").get<double>();
    p.stress = j.at("stress").get<double>();
    p.coordinate = j.at("coordinate").get<std::string>();
    p.strain_name = j.at("strain_name").get<std::string>();
    p.stress_name = j.at("stress_name").get<std::string>();
    p.x = j.at("x").get<std::vector<double>>();
    p.pressure = j.at("pressure").get<std::vector<double>>();
    p.mean = j.at("mean").get<std::vector<double>>();
    ps.push_back(std::move(p));
  }
  return ps;
}
}  // namespace

nlohmann::json to_json(const TaskResult& r) {
  return {{"point", r.task.point},     {"run_id", r.task.run_id},   {"attempt", r.task.attempt},
          {"status", r.status},        {"message", r.message},      {"outcomes", r.outcomes},
          {"columns", r.series.columns}, {"rows", r.series.rows},  {"wall_s", r.wall_s},
          {"fields_file", r.fields_file}, {"worker", r.worker},    {"provenance", r.provenance},
          {"profiles", profiles_json(r.profiles)}, {"derived", r.derived}};
}

TaskResult result_from_json(const nlohmann::json& j) {
  TaskResult r;
  r.task.point = j.at("point").get<std::size_t>();
  r.task.run_id = j.at("run_id").get<std::string>();
  r.task.attempt = j.at("attempt").get<int>();
  r.status = j.at("status").get<std::string>();
  r.message = j.at("message").get<std::string>();
  r.outcomes = j.at("outcomes");
  r.series.columns = j.at("columns").get<std::vector<std::string>>();
  for (const auto& row : j.at("rows")) {
    std::vector<double> v;
    for (const auto& x : row) v.push_back(x.is_number() ? x.get<double>() : NAN);
    r.series.rows.push_back(std::move(v));
  }
  r.wall_s = j.at("wall_s").get<double>();
  r.fields_file = j.at("fields_file").get<std::string>();
  r.worker = j.at("worker").get<std::string>();
  r.provenance = j.at("provenance");
  if (j.contains("profiles")) r.profiles = profiles_from_json(j.at("profiles"));
  if (j.contains("derived")) r.derived = j.at("derived");
  return r;
}

TaskResult execute(const Study& st, const Point& point, const Task& task,
                   const std::filesystem::path& results_dir, const std::string& worker) {
  const auto t0 = std::chrono::steady_clock::now();
  TaskResult r;
  r.task = task;
  r.worker = worker;
  r.provenance = provenance();
  r.provenance["threads"] = 1;
  r.provenance["worker"] = worker;
  std::vector<Snapshot> snaps;
  try {
    RunOptions opt;
    if (st.fields) {
      opt.snapshot_strains = st.snapshot_strains;
      opt.on_snapshot = [&snaps](FieldSnapshot snap) {
        snaps.push_back(std::move(snap));
      };
    }
    RunResult res = run_scene(point.scene, opt);
    r.status = res.status;
    r.message = res.message;
    r.outcomes = res.outcomes;
    r.derived = res.summary.at("derived");
    r.series = std::move(res.series);
    r.profiles = res.profiles;
    if (st.fields && is_finished(r.status)) {
      const std::string rel = "fields/" + task.run_id + ".h5";
      write_fields(results_dir / rel, snaps,
                   {{"run_id", task.run_id},
                    {"study", st.name},
                    {"model_version", kModelVersion},
                    {"code_version", r.provenance.value("code_version", "")},
                    {"scene", point.scene.resolved.dump()}},
                   res.profiles);
      r.fields_file = rel;
    }
  } catch (const std::exception& e) {
    r.status = "error";
    r.message = e.what();
  } catch (...) {
    r.status = "error";
    r.message = "unknown exception";
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

namespace {

class ThreadPool final : public Executor {
 public:
  ThreadPool(const Study& st, const Design& d, std::filesystem::path dir, int jobs)
      : st_(st), d_(d), dir_(std::move(dir)) {
    const std::string base = fmt::format("{}:{}", host_name(), getpid());
    for (int k = 0; k < jobs; ++k)
      threads_.emplace_back([this, k, base] { loop(fmt::format("{}/thread {}", base, k)); });
  }
  ~ThreadPool() override {
    {
      std::lock_guard<std::mutex> l(m_);
      stop_ = true;
    }
    cv_.notify_all();
    for (auto& t : threads_) t.join();
  }
  std::size_t capacity() const override { return threads_.size(); }
  void submit(const Task& t) override {
    {
      std::lock_guard<std::mutex> l(m_);
      todo_.push_back(t);
    }
    cv_.notify_one();
  }
  TaskResult wait() override {
    std::unique_lock<std::mutex> l(m_);
    done_cv_.wait(l, [&] { return !done_.empty(); });
    TaskResult r = std::move(done_.front());
    done_.pop_front();
    return r;
  }
  std::string describe() const override { return fmt::format("{} thread(s)", threads_.size()); }

 private:
  void loop(const std::string& name) {
    while (true) {
      Task t;
      {
        std::unique_lock<std::mutex> l(m_);
        cv_.wait(l, [&] { return stop_ || !todo_.empty(); });
        if (stop_) return;
        t = todo_.front();
        todo_.pop_front();
      }
      TaskResult r = execute(st_, d_.points[t.point], t, dir_, name);
      {
        std::lock_guard<std::mutex> l(m_);
        done_.push_back(std::move(r));
      }
      done_cv_.notify_one();
    }
  }
  const Study& st_;
  const Design& d_;
  std::filesystem::path dir_;
  std::vector<std::thread> threads_;
  std::mutex m_;
  std::condition_variable cv_, done_cv_;
  std::deque<Task> todo_;
  std::deque<TaskResult> done_;
  bool stop_ = false;
};

}  // namespace

std::unique_ptr<Executor> make_thread_pool(const Study& st, const Design& d,
                                           const std::filesystem::path& results_dir, int jobs) {
  return std::make_unique<ThreadPool>(st, d, results_dir, std::max(1, jobs));
}

}  // namespace hca::sweep
