#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <random>
#include <thread>

#include "rendezvous_deploy/config.hpp"

namespace rendezvous::deploy {

/// SIGINT/SIGTERM handling for the fleet's processes: the handler only records
/// the signal; loops poll stop_requested().
void install_stop_handlers();
bool stop_requested();
int stop_signal();  ///< the signal received, 0 if none
/// Sleeps up to `seconds`, returning early when a stop was requested.
void sleep_unless_stopped(double seconds);

/// Applies config.realtime to the calling process (before it creates its DDS
/// participant, whose threads then inherit the policy). Reports what it did, or
/// why it could not, in one line on stderr prefixed with `who`; returns whether
/// the requested scheduling is in effect (true when none was requested).
bool apply_realtime(const RealtimeConfig& config, const std::string& who);

/// User-space link impairment for one receiver: each sample is dropped with
/// probability `loss`, otherwise delivered `delay` seconds later on a worker
/// thread, in order. With no impairment, samples are delivered inline.
class ImpairedLink {
 public:
  ImpairedLink(const ImpairmentConfig& config, std::uint64_t seed);
  ~ImpairedLink();
  ImpairedLink(const ImpairedLink&) = delete;
  ImpairedLink& operator=(const ImpairedLink&) = delete;

  void deliver(std::function<void()> sample);
  std::uint64_t dropped() const { return dropped_.load(); }

 private:
  void run();
  ImpairmentConfig config_;
  std::mt19937_64 rng_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::pair<double, std::function<void()>>> queue_;
  bool quit_ = false;
  std::atomic<std::uint64_t> dropped_{0};
  std::thread worker_;
};

}  // namespace rendezvous::deploy
