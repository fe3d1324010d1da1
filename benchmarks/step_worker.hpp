// A worker thread that runs one job per start() in step with the benchmark's thread (spin
// handshake: no allocation, no kernel call inside the timed loop). Shared by the crowd
// benchmarks over the C++ API and the host benchmark over mlod.h (it needs neither).
#pragma once
#include <atomic>
#include <cstdint>
#include <thread>

namespace mlod::bench {

class StepWorker {
public:
    template <class Job>
    explicit StepWorker(Job job) : thread_([this, job] {
          uint64_t seen = 0;
          for (;;) {
              uint64_t g;
              while ((g = go_.load(std::memory_order_acquire)) == seen) std::this_thread::yield();
              if (g == kStop) return;
              seen = g;
              job();
              done_.store(g, std::memory_order_release);
          }
      }) {}
    ~StepWorker() {
        go_.store(kStop, std::memory_order_release);
        thread_.join();
    }
    void start() { go_.store(++generation_, std::memory_order_release); }
    void wait() {
        while (done_.load(std::memory_order_acquire) != generation_) std::this_thread::yield();
    }

private:
    static constexpr uint64_t kStop = ~0ull;
    std::atomic<uint64_t> go_{0}, done_{0};
    uint64_t generation_ = 0;
    std::thread thread_;
};

}  // namespace mlod::bench
