// Shared set-up of the semaphore tests: keys, signers, a temporary directory for the database.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "aerie_msgs/header_t.hpp"
#include "protocol/signing.hpp"
#include "protocol/simulation_keys.hpp"

namespace aerie::testing {

// A fresh directory under the system's temp dir, removed with everything in it at the end.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = "aerie_semaphore_";
    if (info != nullptr) {
      name.append(info->test_suite_name()).append("_").append(info->name());
    }
    name.append("_").append(std::to_string(::getpid()));
    for (char& c : name) {
      if (c == '/') c = '_';
    }
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// Every node has a key of its own (the agent's id, or GROUND_STATION); every verifier knows the
// roster of the ground station and agents 1..agents.
inline PrivateKey key_for(std::int32_t id) { return simulation_key(id); }

inline Roster fleet_roster(int agents) {
  std::vector<std::int32_t> ids;
  for (int i = 1; i <= agents; ++i) ids.push_back(i);
  return simulation_roster(ids);
}

}  // namespace aerie::testing

#include "aerie_msgs/dropbox_deny_t.hpp"
#include "aerie_msgs/dropbox_grant_t.hpp"
#include "aerie_msgs/dropbox_release_t.hpp"
#include "aerie_msgs/dropbox_request_t.hpp"
#include "protocol/channels.hpp"
#include "protocol/message_io.hpp"

namespace aerie::testing {

// A hand-driven agent for the server tests: sends exactly what a test says, records what the
// server answers it (signed and verified like the real client).
class ScriptedAgent {
 public:
  ScriptedAgent(Bus& bus, Executor& ex, std::int32_t id, int fleet = 6)
      : id_(id),
        signer_(id, key_for(id)),
        verifier_(fleet_roster(fleet)),
        request_pub_(bus, ex, std::string(channels::kDropboxRequest), id, &signer_),
        release_pub_(bus, ex, std::string(channels::kDropboxRelease), id, &signer_) {
    grant_sub_ = subscribe_signed<aerie_msgs::dropbox_grant_t>(
        bus, std::string(channels::kDropboxGrant), verifier_, ex,
        [this](const aerie_msgs::dropbox_grant_t& g, std::string_view) {
          if (g.agent_id == id_) grants.push_back(g);
        });
    deny_sub_ = subscribe_signed<aerie_msgs::dropbox_deny_t>(
        bus, std::string(channels::kDropboxDeny), verifier_, ex,
        [this](const aerie_msgs::dropbox_deny_t& d, std::string_view) {
          if (d.agent_id == id_) denies.push_back(d);
        });
  }

  void request(std::int64_t request_id) {
    aerie_msgs::dropbox_request_t r{};
    r.agent_id = id_;
    r.request_id = request_id;
    request_pub_.publish(r);
  }
  void release(std::int64_t token) {
    aerie_msgs::dropbox_release_t r{};
    r.agent_id = id_;
    r.fencing_token = token;
    release_pub_.publish(r);
  }

  std::vector<aerie_msgs::dropbox_grant_t> grants;
  std::vector<aerie_msgs::dropbox_deny_t> denies;

 private:
  std::int32_t id_;
  Signer signer_;
  Verifier verifier_;
  Publisher<aerie_msgs::dropbox_request_t> request_pub_;
  Publisher<aerie_msgs::dropbox_release_t> release_pub_;
  Subscription grant_sub_;
  Subscription deny_sub_;
};

}  // namespace aerie::testing
