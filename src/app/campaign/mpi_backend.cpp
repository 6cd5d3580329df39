#include "hydroarc/campaign/mpi_backend.hpp"

#include <mpi.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "hydroarc/eval/parallel.hpp"

namespace hydroarc {

namespace {

constexpr int kTagRequest = 1;   // worker -> 0: rows finished (text), wants more work
constexpr int kTagWork = 2;      // 0 -> worker: item indices (uint64), none = no more
constexpr int kTagFinal = 3;     // worker -> 0: its stop signal (0: none), then the last rows
constexpr int kTagStop = 4;      // 0 -> worker: the campaign stopped (int: the signal), pushed
constexpr int kTagFinalAck = 5;  // 0 -> worker: its final message is in; nothing more comes
// In a kTagWork reply instead of items: {kStopItem, signal}, the campaign was
// stopped (a signal on another rank): drop the queue, stop the runs in flight.
constexpr std::uint64_t kStopItem = ~std::uint64_t{0};

/// Rows as text: "index<TAB>row\n" each (a row holds no tab or newline).
std::string packRows(const std::vector<std::pair<std::size_t, std::string>>& rows) {
  std::string s;
  for (const auto& [i, line] : rows) {
    s += std::to_string(i);
    s += '\t';
    s += line;
    s += '\n';
  }
  return s;
}

std::vector<std::pair<std::size_t, std::string>> unpackRows(const std::string& s) {
  std::vector<std::pair<std::size_t, std::string>> out;
  std::size_t p = 0;
  while (p < s.size()) {
    const std::size_t tab = s.find('\t', p);
    const std::size_t nl = s.find('\n', tab);
    out.emplace_back(std::stoull(s.substr(p, tab - p)), s.substr(tab + 1, nl - tab - 1));
    p = nl + 1;
  }
  return out;
}

void sendText(const std::string& s, int dest, int tag) {
  MPI_Send(s.data(), static_cast<int>(s.size()), MPI_CHAR, dest, tag, MPI_COMM_WORLD);
}

std::string recvText(const MPI_Status& st) {
  int n = 0;
  MPI_Get_count(&st, MPI_CHAR, &n);
  std::string s(static_cast<std::size_t>(n), '\0');
  MPI_Recv(s.data(), n, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return s;
}

/// Rank 0: the coordinator, with its own worker threads beside it.
int coordinate(const CampaignPlan& plan, const CampaignOptions& opt, CampaignRun& run, int size) {
  const auto t0 = std::chrono::steady_clock::now();
  std::fputs(run.startNotice().c_str(), stderr);
  std::exception_ptr local_error;
  unsigned ran = 0;
  std::thread local([&] {
    try {
      // run.stopToken(): a stop noted from a worker stops the runs in flight here too.
      ran = runStudy(plan, run, run.stopToken(), opt.threads, run.pendingCount());
    } catch (...) {
      local_error = std::current_exception();
    }
  });
  int active = size - 1;
  std::vector<char> ended(static_cast<std::size_t>(size), 0);  // the workers that sent their final
  bool pushed = false;
  while (active > 0) {
    // Stopped (here, or a worker's signal): every worker still running is told
    // now, so that its runs in flight stop within kStopCheckSamples samples
    // instead of at their end (a worker busy with one long run asks nothing).
    if (const int signo = run.stopSignal(); signo != 0 && !pushed) {
      for (int r = 1; r < size; ++r) {
        if (ended[static_cast<std::size_t>(r)] == 0)
          MPI_Send(&signo, 1, MPI_INT, r, kTagStop, MPI_COMM_WORLD);
      }
      pushed = true;
    }
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (flag == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    const std::string text = recvText(st);
    // A request: "<wanted>\n" then the rows; the final message: "<signal>\n"
    // then the rows. A worker stopped by a signal stops the campaign: no more
    // items are handed out, and rank 0 keeps the journal for --resume.
    const std::size_t nl = text.find('\n');
    const std::size_t head = std::stoul(text.substr(0, nl));
    const std::string rows = text.substr(nl + 1);
    const std::size_t wanted = st.MPI_TAG == kTagRequest ? head : 0;
    if (st.MPI_TAG == kTagFinal && head != 0) run.noteStop(static_cast<int>(head));
    for (const auto& [i, line] : unpackRows(rows)) run.record(i, line);
    if (st.MPI_TAG == kTagRequest) {
      std::vector<std::uint64_t> chunk;
      if (const int signo = run.stopSignal(); signo != 0) {
        chunk = {kStopItem, static_cast<std::uint64_t>(signo)};
      } else {
        for (std::size_t i : run.nextChunk(wanted)) chunk.push_back(i);
      }
      MPI_Send(chunk.data(), static_cast<int>(chunk.size()), MPI_UINT64_T, st.MPI_SOURCE, kTagWork,
               MPI_COMM_WORLD);
    } else if (st.MPI_TAG == kTagFinal) {
      ended[static_cast<std::size_t>(st.MPI_SOURCE)] = 1;
      MPI_Send(nullptr, 0, MPI_INT, st.MPI_SOURCE, kTagFinalAck, MPI_COMM_WORLD);
      --active;
    }
  }
  local.join();
  if (local_error) std::rethrow_exception(local_error);
  return finishCampaign(
      run, plan, opt, t0,
      std::to_string(size) + " ranks x " + describeThreads(opt.threads, plan.itemCount(), ran));
}

/// A worker rank's sink: items from a local queue (refilled from rank 0 by
/// the main thread), rows kept until they travel with the next request.
class WorkerQueue final : public StudySink {
 public:
  WorkerQueue(const CampaignPlan& plan, const StopToken& stop) : plan_(plan), stop_(stop) {}
  std::optional<std::size_t> next() override {
    std::unique_lock<std::mutex> lock(mu);
    cv.notify_all();  // the main thread may want to refill
    cv.wait(lock, [&] { return !queue.empty() || no_more || stop_.requested(); });
    if (queue.empty() || stop_.requested()) return std::nullopt;
    const std::size_t i = queue.front();
    queue.pop_front();
    return i;
  }
  void done(std::size_t i, StudyResult&& result) override {
    std::string row = renderRow(plan_, campaignRow(plan_, i, std::move(result)));
    std::lock_guard<std::mutex> lock(mu);
    rows.emplace_back(i, std::move(row));
    cv.notify_all();
  }
  // Shared with the main thread, under mu.
  std::mutex mu;
  std::condition_variable cv;
  std::deque<std::size_t> queue;
  std::vector<std::pair<std::size_t, std::string>> rows;
  bool no_more = false;

 private:
  const CampaignPlan& plan_;
  const StopToken& stop_;
};

/// Any other rank: worker threads on a local queue, refilled from rank 0.
int work(const CampaignPlan& plan, const CampaignOptions& opt) {
  const unsigned threads = resolveThreads(opt.threads, plan.itemCount());
  // This rank's signal, or the stop rank 0 sends when another rank was stopped.
  std::atomic<int> told_stop{0};
  const StopToken stop = opt.stop.orWhen(&told_stop);
  WorkerQueue q(plan, stop);
  unsigned running = threads;
  std::exception_ptr error;
  std::thread pool([&] {
    try {
      runStudy(plan, q, stop, threads, plan.itemCount());
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(q.mu);
    running = 0;
    q.cv.notify_all();
  });
  const std::size_t chunk = 2 * threads;
  // A stop pushed by rank 0 (the campaign stopped elsewhere): the runs in
  // flight here stop, the queue is left for --resume.
  const auto takeStop = [&] {
    int signo = 0;
    MPI_Recv(&signo, 1, MPI_INT, 0, kTagStop, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    std::lock_guard<std::mutex> lock(q.mu);
    told_stop = signo;
    q.queue.clear();
    q.cv.notify_all();
  };
  while (true) {
    {
      int pushed = 0;
      MPI_Status st;
      MPI_Iprobe(0, kTagStop, MPI_COMM_WORLD, &pushed, &st);
      if (pushed != 0) takeStop();
    }
    std::unique_lock<std::mutex> lock(q.mu);
    // Refill when fewer items are queued than threads; otherwise wait (rows
    // travel with the next request, or with the final message).
    q.cv.wait_for(lock, std::chrono::milliseconds(50), [&] {
      return running == 0 || (!q.no_more && q.queue.size() < threads) || stop.requested();
    });
    if (stop.requested() && !q.no_more) {
      q.no_more = true;  // stop asking; the queued items are left for --resume
      q.cv.notify_all();
    }
    if (running == 0) {
      const std::string rows = std::to_string(stop.signal()) + "\n" + packRows(q.rows);
      q.rows.clear();
      lock.unlock();
      sendText(rows, 0, kTagFinal);
      // Until rank 0 acknowledges it, a stop it pushed may still arrive: taken,
      // so that no message is left unreceived.
      while (true) {
        MPI_Status st;
        MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
        if (st.MPI_TAG == kTagStop) {
          takeStop();
          continue;
        }
        MPI_Recv(nullptr, 0, MPI_INT, 0, kTagFinalAck, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        break;
      }
      break;
    }
    if (!q.no_more && q.queue.size() < threads) {
      const std::string msg = std::to_string(chunk) + "\n" + packRows(q.rows);
      q.rows.clear();
      lock.unlock();
      sendText(msg, 0, kTagRequest);
      MPI_Status st;
      MPI_Probe(0, kTagWork, MPI_COMM_WORLD, &st);
      int n = 0;
      MPI_Get_count(&st, MPI_UINT64_T, &n);
      std::vector<std::uint64_t> items(static_cast<std::size_t>(n));
      MPI_Recv(items.data(), n, MPI_UINT64_T, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      lock.lock();
      if (items.size() == 2 && items[0] == kStopItem) {
        told_stop = static_cast<int>(items[1]);
        q.queue.clear();  // left for --resume
        items.clear();
      }
      for (std::uint64_t i : items) q.queue.push_back(static_cast<std::size_t>(i));
      if (items.empty()) q.no_more = true;
      q.cv.notify_all();
    }
  }
  pool.join();
  if (error) std::rethrow_exception(error);
  return stop.requested() ? 128 + stop.signal() : 0;
}

}  // namespace

bool launchedUnderMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK"}) {
    if (std::getenv(v) != nullptr) return true;
  }
  return false;
}

int runCampaignMpi(const std::function<CampaignPlan()>& make_plan, const CampaignOptions& opt,
                   const std::function<void(const CampaignPlan&)>& on_plan) {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  int rank = 0;
  int size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  struct Finalize {
    ~Finalize() { MPI_Finalize(); }
  } finalize;

  // Every rank plans; an error anywhere ends every rank with the worst code.
  int code = 0;
  std::string message;
  CampaignPlan plan;
  try {
    plan = make_plan();
    if (rank == 0 && on_plan) on_plan(plan);
  } catch (const std::invalid_argument& e) {  // ConfigError and bad input
    code = 2;
    message = std::string("hydroarc: error: ") + e.what();
  } catch (const std::exception& e) {
    code = 1;
    message = std::string("hydroarc: failure: ") + e.what();
  }
  // Rank 0 opens the directory and the journal (the lock, --resume checks).
  std::unique_ptr<CampaignRun> run;
  if (rank == 0 && code == 0) {
    try {
      run = std::make_unique<CampaignRun>(plan, opt);
    } catch (const std::invalid_argument& e) {
      code = 2;
      message = std::string("hydroarc: error: ") + e.what();
    } catch (const std::exception& e) {
      code = 1;
      message = std::string("hydroarc: failure: ") + e.what();
    }
  }
  int worst = 0;
  MPI_Allreduce(&code, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  int code0 = code;  // rank 0's: the others print only what rank 0 did not see
  MPI_Bcast(&code0, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (worst != 0) {
    if (code != 0 && (rank == 0 || code0 == 0)) {
      if (rank != 0) std::fprintf(stderr, "rank %d: ", rank);
      std::fprintf(stderr, "%s\n", message.c_str());
    }
    return worst;
  }
  // The same plan everywhere (the files each rank read agree).
  char hash[17] = {0};
  if (rank == 0) std::snprintf(hash, sizeof hash, "%s", plan.hash.c_str());
  MPI_Bcast(hash, 17, MPI_CHAR, 0, MPI_COMM_WORLD);
  if (plan.hash != hash) {
    std::fprintf(stderr,
                 "hydroarc: error: rank %d planned another campaign (hash %s, rank 0: %s): every "
                 "rank must read the same spec and scenario files\n",
                 rank, plan.hash.c_str(), hash);
    MPI_Abort(MPI_COMM_WORLD, 2);
  }
  // Already published (--resume with nothing to do): every rank ends.
  int done = rank == 0 && run->alreadyPublished() ? 1 : 0;
  MPI_Bcast(&done, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (done != 0) {
    return rank == 0 ? finishCampaign(*run, plan, opt, std::chrono::steady_clock::now(), "") : 0;
  }
  try {
    return rank == 0 ? coordinate(plan, opt, *run, size) : work(plan, opt);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hydroarc: failure (rank %d): %s\n", rank, e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  return 1;
}

}  // namespace hydroarc
