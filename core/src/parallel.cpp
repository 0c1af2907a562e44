#include "cine/parallel.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace cine {
namespace {

int default_threads() {
  if (const char* env = std::getenv("CINE_THREADS")) {
    const int n = std::atoi(env);
    if (n >= 1) return n;
  }
  return std::max(1u, std::thread::hardware_concurrency());
}

// A small persistent pool: one job at a time, chunks handed out through an atomic counter.
class Pool {
 public:
  explicit Pool(int threads) {
    for (int i = 0; i + 1 < threads; ++i) workers_.emplace_back([this] { work_loop(); });
  }
  ~Pool() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& t : workers_) t.join();
  }
  int size() const { return int(workers_.size()) + 1; }

  void run(size_t n, size_t grain, const std::function<void(size_t, size_t)>& body) {
    std::lock_guard job_lock(job_mutex_);  // one job at a time; nested calls run inline (below)
    {
      std::lock_guard lock(mutex_);
      body_ = &body;
      n_ = n;
      grain_ = grain;
      next_.store(0);
      active_ = int(workers_.size());
      ++generation_;
    }
    wake_.notify_all();
    in_worker_ = true;  // a parallel_for inside the body runs inline on this thread
    take_chunks();
    in_worker_ = false;
    std::unique_lock lock(mutex_);
    done_.wait(lock, [this] { return active_ == 0; });
    body_ = nullptr;
  }

 private:
  void take_chunks() {
    const size_t chunks = chunk_count(n_, grain_);
    for (size_t c; (c = next_.fetch_add(1)) < chunks;) (*body_)(c * grain_, std::min(n_, (c + 1) * grain_));
  }
  void work_loop() {
    size_t seen = 0;
    for (;;) {
      {
        std::unique_lock lock(mutex_);
        wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
        if (stop_) return;
        seen = generation_;
      }
      in_worker_ = true;
      take_chunks();
      in_worker_ = false;
      std::lock_guard lock(mutex_);
      if (--active_ == 0) done_.notify_one();
    }
  }

 public:
  static thread_local bool in_worker_;

 private:
  std::vector<std::thread> workers_;
  std::mutex job_mutex_, mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(size_t, size_t)>* body_ = nullptr;
  size_t n_ = 0, grain_ = 1, generation_ = 0;
  std::atomic<size_t> next_{0};
  int active_ = 0;
  bool stop_ = false;
};
thread_local bool Pool::in_worker_ = false;

std::mutex g_pool_mutex;
std::unique_ptr<Pool> g_pool;
int g_threads = 0;

}  // namespace

int thread_count() {
  std::lock_guard lock(g_pool_mutex);
  if (g_threads == 0) g_threads = default_threads();
  return g_threads;
}

void set_thread_count(int n) {
  std::lock_guard lock(g_pool_mutex);
  g_threads = std::max(1, n);
  g_pool.reset();
}

void parallel_for(size_t n, size_t grain, const std::function<void(size_t, size_t)>& body) {
  if (n == 0) return;
  grain = std::max<size_t>(1, grain);
  const int threads = thread_count();
  // Serial when there is one thread, one chunk, or we are already inside a parallel region.
  if (threads == 1 || n <= grain || Pool::in_worker_) {
    for (size_t b = 0; b < n; b += grain) body(b, std::min(n, b + grain));
    return;
  }
  Pool* pool;
  {
    std::lock_guard lock(g_pool_mutex);
    if (!g_pool || g_pool->size() != threads) g_pool = std::make_unique<Pool>(threads);
    pool = g_pool.get();
  }
  pool->run(n, grain, body);
}

}  // namespace cine
