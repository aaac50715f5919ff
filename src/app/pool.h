// A fixed pool of worker threads over `tasks` independent tasks, shared by compare and sweep.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <system_error>
#include <thread>
#include <vector>

namespace wmr {

inline constexpr int kMaxJobs = 256;

// Runs task(k) for k in [0, tasks) on min(jobs, tasks) threads (jobs 0: one per core). If the
// system refuses threads, runs on those it gave (on this thread when it gave none).
template <class F>
void RunPool(int jobs, std::size_t tasks, F&& task) {
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  std::size_t n = jobs > 0 ? static_cast<std::size_t>(jobs) : cores;
  n = std::max<std::size_t>(1, std::min(n, tasks));
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t k; (k = next.fetch_add(1)) < tasks;) task(k);
  };
  std::vector<std::thread> pool;
  try {
    for (std::size_t j = 0; j < n; ++j) pool.emplace_back(worker);
  } catch (const std::system_error&) {
    if (pool.empty()) worker();
  }
  for (auto& t : pool) t.join();
}

}  // namespace wmr
