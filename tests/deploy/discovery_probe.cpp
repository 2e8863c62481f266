// One participant of the discovery test (fleet_test.py, case discovery_*): publishes
// its index on /probe/<index> and reads /probe/<j> for every other j. Prints
// "heard <j>" on the first sample of each peer and "complete" once it heard all of
// them and its own writer matched all their readers; it keeps publishing until
// SIGTERM or --timeout, so the others can complete too. Exit 0 when complete.
#include <unistd.h>

#include <cstdio>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "rendezvous_deploy/dds.hpp"
#include "rendezvous_deploy/runtime.hpp"
#include "rendezvous_msgsPubSubTypes.h"

namespace rd = rendezvous::deploy;
namespace fdds = eprosima::fastdds::dds;

int main(int argc, char** argv) {
  CLI::App app{"discovery probe: one participant of the all-pairs discovery test"};
  int index = 0, count = 0, domain = 0;
  double timeout = 30.0;
  std::string kind = "udp_loopback";
  std::vector<std::string> peers;
  app.add_option("--index", index, "this probe's index")->required();
  app.add_option("--count", count, "number of probes")->required();
  app.add_option("--domain", domain, "DDS domain id")->required();
  app.add_option("--transport", kind, "udp_loopback or udp");
  app.add_option("--peer", peers, "udp: initial peer address (repeatable)");
  app.add_option("--timeout", timeout, "give up after this many seconds");
  CLI11_PARSE(app, argc, argv);
  rd::install_stop_handlers();

  rd::TransportConfig transport;
  if (kind == "udp") {
    transport.kind = rd::TransportKind::kUdp;
    transport.interfaces = {"127.0.0.1"};
    transport.initial_peers = peers;
    transport.participants_per_host = count + 2;
  } else {
    transport.kind = rd::TransportKind::kUdpLoopback;
  }
  rd::Participant participant("rendezvous_probe_" + std::to_string(index), transport, domain);
  fdds::TypeSupport ts(new rendezvous_msgs::msg::RendezvousStatusPubSubType());
  auto* writer = participant.writer("/probe/p" + std::to_string(index), ts, rd::QosProfile::kDefault);
  std::mutex mutex;
  std::set<int> heard;
  std::vector<std::unique_ptr<rd::CallbackListener<rendezvous_msgs::msg::RendezvousStatus>>> listeners;
  for (int j = 0; j < count; ++j) {
    if (j == index) continue;
    listeners.push_back(std::make_unique<rd::CallbackListener<rendezvous_msgs::msg::RendezvousStatus>>(
        [&, j](const rendezvous_msgs::msg::RendezvousStatus& m) {
          std::lock_guard lock(mutex);
          if (static_cast<int>(m.active_edges()) == j && heard.insert(j).second) {
            std::printf("heard %d\n", j);
            std::fflush(stdout);
          }
        }));
    participant.reader("/probe/p" + std::to_string(j), ts, rd::QosProfile::kDefault,
                       listeners.back().get());
  }
  rendezvous_msgs::msg::RendezvousStatus msg;
  msg.active_edges(static_cast<uint32_t>(index));
  const double end = rd::steady_seconds() + timeout;
  bool complete = false;
  while (!rd::stop_requested() && rd::steady_seconds() < end) {
    writer->write(&msg);
    fdds::PublicationMatchedStatus st;
    writer->get_publication_matched_status(st);
    {
      std::lock_guard lock(mutex);
      if (!complete && static_cast<int>(heard.size()) == count - 1 && st.current_count == count - 1) {
        complete = true;
        std::printf("complete\n");
        std::fflush(stdout);
      }
    }
    rd::sleep_unless_stopped(0.1);
  }
  if (!complete) {
    std::lock_guard lock(mutex);
    std::printf("incomplete heard=%zu of %d\n", heard.size(), count - 1);
  }
  return complete ? 0 : 1;
}
