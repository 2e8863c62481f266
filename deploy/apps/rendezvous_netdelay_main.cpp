// rendezvous-netdelay: holds every packet of one netfilter queue for a fixed delay,
// then lets it through. Together with iptables' `statistic` match for loss it stands
// in for `tc netem loss P delay D` on kernels without sch_netem (docs/deployment.md):
//
//   iptables -A OUTPUT -o veth0 -m statistic --mode random --probability 0.2 -j DROP
//   iptables -A OUTPUT -o veth0 -j NFQUEUE --queue-num 5
//   rendezvous-netdelay --queue 5 --delay 0.05
//
// Run it in the network namespace of the rules. Packets keep their order (one fixed
// delay, first in first out). SIGINT/SIGTERM end it; the kernel then drops what is
// still queued.

#include <arpa/inet.h>
#include <linux/netfilter.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>

extern "C" {
#include <libnetfilter_queue/libnetfilter_queue.h>
}

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <deque>

#include <CLI/CLI.hpp>

namespace {

volatile sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) { g_stop = 1; }

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Held {
  double due;
  std::uint32_t id;
};

struct Context {
  double delay = 0.05;
  std::deque<Held> held;
  std::uint64_t packets = 0;
};

int on_packet(nfq_q_handle*, nfgenmsg*, nfq_data* nfa, void* data) {
  auto* ctx = static_cast<Context*>(data);
  const nfqnl_msg_packet_hdr* ph = nfq_get_msg_packet_hdr(nfa);
  if (ph == nullptr) return 0;
  ctx->held.push_back({now_s() + ctx->delay, ntohl(ph->packet_id)});
  ++ctx->packets;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int queue = 0;
  double delay = 0.05;
  CLI::App app{
      "Delays every packet of one netfilter queue (iptables -j NFQUEUE) by a fixed time, "
      "then accepts it: the delay half of tc netem, for kernels without sch_netem.",
      "rendezvous-netdelay"};
  app.add_option("--queue", queue, "netfilter queue number (iptables --queue-num)")
      ->required()
      ->check(CLI::Range(0, 65535));
  app.add_option("--delay", delay, "added delay [s]")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  Context ctx;
  ctx.delay = delay;
  nfq_handle* h = nfq_open();
  if (h == nullptr) {
    std::fprintf(stderr, "rendezvous-netdelay: nfq_open failed: %s\n", std::strerror(errno));
    return 1;
  }
  nfq_q_handle* qh = nfq_create_queue(h, static_cast<std::uint16_t>(queue), &on_packet, &ctx);
  if (qh == nullptr) {
    std::fprintf(stderr, "rendezvous-netdelay: cannot bind queue %d: %s\n", queue, std::strerror(errno));
    nfq_close(h);
    return 1;
  }
  nfq_set_mode(qh, NFQNL_COPY_META, 0);
  nfq_set_queue_maxlen(qh, 20000);
  const int fd = nfq_fd(h);
  std::fprintf(stderr, "rendezvous-netdelay: queue %d, delay %.3f s\n", queue, delay);
  alignas(8) char buf[65536];
  while (!g_stop) {
    const double now = now_s();
    while (!ctx.held.empty() && ctx.held.front().due <= now) {
      nfq_set_verdict(qh, ctx.held.front().id, NF_ACCEPT, 0, nullptr);
      ctx.held.pop_front();
    }
    int timeout_ms = 100;
    if (!ctx.held.empty()) timeout_ms = static_cast<int>((ctx.held.front().due - now) * 1e3) + 1;
    pollfd p{fd, POLLIN, 0};
    const int r = ::poll(&p, 1, timeout_ms);
    if (r > 0 && (p.revents & POLLIN)) {
      const ssize_t n = ::recv(fd, buf, sizeof buf, MSG_DONTWAIT);
      if (n > 0) nfq_handle_packet(h, buf, static_cast<int>(n));
      else if (n < 0 && errno == ENOBUFS)
        std::fprintf(stderr, "rendezvous-netdelay: queue overflow (packets lost)\n");
    }
  }
  std::fprintf(stderr, "rendezvous-netdelay: %llu packets delayed, %zu still held at exit\n",
               static_cast<unsigned long long>(ctx.packets), ctx.held.size());
  nfq_destroy_queue(qh);
  nfq_close(h);
  return 0;
}
