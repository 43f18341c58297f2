// The attacker of the security tests: a process on a running fleet's LCM bus that listens to
// everything and publishes hand-made packets: forged messages of any type (unsigned, or signed
// with a key it holds as some node), replays of captured bytes onto any channel, raw bytes.
//
// Two kinds of attacker are modelled, as the threat model has them:
//   - an outsider on the network: holds no key, so whatever it sends is unsigned;
//   - a compromised node: holds that node's key (NodeKey) and signs with it, whatever sender,
//     role or channel the message claims.
// Every message the attacker forges carries a header.seq of kForgedSeq or more, so its own
// packets (the bus loops them back) are told from the fleet's genuine ones, whose seq counts
// from 1.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "protocol/codec.hpp"
#include "protocol/lcm_bus.hpp"
#include "protocol/node_key.hpp"
#include "protocol/realtime_executor.hpp"
#include "protocol/roster.hpp"
#include "protocol/signing.hpp"
#include "protocol/sim_clock_executor.hpp"

namespace aerie::test::security {

inline constexpr std::int64_t kForgedSeq = 7'000'000'000;

// Whether a header.seq is one of the attacker's.
inline bool forged(std::int64_t seq) { return seq >= kForgedSeq; }

// A key the attacker holds as the node `node` (an agent id, or header_t::GROUND_STATION,
// OPERATOR, SIMULATOR).
struct NodeKey {
  std::int32_t node = 0;
  PrivateKey key;
};

// The key `node` signs with in an `aerie demo` run writing to `demo_out` (what a compromised
// process of that node holds: its private key file in OUT/keys/); nullopt while the run has
// written none for it.
std::optional<NodeKey> demo_node_key(const std::filesystem::path& demo_out, std::int32_t node);

// Keys for a fleet of stand-alone daemons started by a test: one private key file per node of
// `nodes` in `dir` (node_key_file()), and the fleet file `fleet` copied with the nodes' public
// keys and roles added. Returns every node's key (the test holds them all and plays the nodes
// that do not run).
struct FleetKeys {
  std::filesystem::path dir;
  std::filesystem::path fleet;  // pass to --fleet (aerie-gs, aerie-agent), --fleet-file (aerie)
  std::map<std::int32_t, NodeKey> nodes;
  // The private key file of `node` (mode 0600): pass to --key.
  std::filesystem::path key_file(std::int32_t node) const;
  // The ground station's: pass to aerie-gs --key.
  std::filesystem::path gs_key() const;
};
FleetKeys make_fleet_keys(const std::filesystem::path& dir, const std::vector<std::int32_t>& nodes,
                          const std::filesystem::path& fleet);

// Signs `msg` with `key` as it stands (header final); a type without a signature goes as it is.
// The one place the tests sign: adapt it when the signing scheme changes.
template <LcmMessage T>
void sign_as(T& msg, const NodeKey& key) {
  if constexpr (SignedMessage<T>) Signer(key.node, key.key).sign(msg);
}

class Attacker {
 public:
  // Joins the bus at `url`. With `sim_clock`, its clock follows the simulator's signed
  // sim_clock_t (as the nodes of a multi-process simulation do) once follow_sim_clock() named the
  // fleet file to verify it with, so what it signs looks fresh to them; else the wall clock.
  Attacker(const std::string& url, bool sim_clock);
  // The fleet file (with the simulator's public key) of the run whose clock to follow; read as
  // soon as it exists (a demo writes it when it starts).
  void follow_sim_clock(std::filesystem::path fleet_file);
  Attacker(const Attacker&) = delete;
  Attacker& operator=(const Attacker&) = delete;

  Bus& bus() { return bus_; }
  // The clock forged stamps come from; Time{} until a simulated clock was heard.
  Time now() const;
  bool clock_synced() const;

  // Processes bus traffic for `wall` (handlers of subscriptions on bus() run inside).
  void run_for(std::chrono::milliseconds wall);
  // Processes bus traffic until `done()` or `wall` passed; returns done().
  bool run_until(const std::function<bool()>& done, std::chrono::milliseconds wall);

  // Fills msg.header (utime = now() + `stamp_offset`, sender, seq = the next forged seq), signs
  // it with `key` if given, and publishes it on `channel`. Returns the bytes sent.
  template <LcmMessage T>
  std::vector<std::uint8_t> forge(std::string_view channel, T msg, std::int32_t sender,
                                  const std::optional<NodeKey>& key = std::nullopt,
                                  Duration stamp_offset = Duration::zero()) {
    msg.header.utime = to_utime(now() + stamp_offset);
    msg.header.sender = sender;
    msg.header.seq = next_seq();
    if (key) sign_as(msg, *key);
    std::vector<std::uint8_t> bytes = encode(msg);
    send_raw(channel, bytes);
    return bytes;
  }
  // Publishes `msg` exactly as it is (no stamp, no signature touched).
  template <LcmMessage T>
  void send(std::string_view channel, const T& msg) {
    send_raw(channel, encode(msg));
  }
  // Publishes bytes as they are (a replay, or garbage).
  void send_raw(std::string_view channel, std::span<const std::uint8_t> bytes);

  std::int64_t next_seq() { return kForgedSeq + ++forged_; }

 private:
  // Starts following the simulated clock once the fleet file can be read.
  void try_follow();

  RealtimeExecutor driver_;
  LcmBus bus_;
  bool want_sim_ = false;
  std::filesystem::path fleet_file_;
  std::optional<Roster> roster_;
  std::optional<SimClockExecutor> sim_;
  std::int64_t forged_ = 0;
};

// Resident set size of process `pid` [KiB] (VmRSS), nullopt once it is gone.
std::optional<long> rss_kib(pid_t pid);
// The processes whose parent is `parent` and whose name (comm) is `name`.
std::vector<pid_t> children_named(pid_t parent, const std::string& name);

}  // namespace aerie::test::security
