#include "console/controls.hpp"

#include <fmt/format.h>
#include <imgui.h>

#include "aerie_msgs/command_t.hpp"
#include "console/palette.hpp"

namespace aerie::console {

namespace {

std::string target_name(int target) {
  return target == aerie_msgs::command_t::FLEET ? std::string("the fleet")
                                                : fmt::format("MAV {}", target);
}

ImVec4 colour(const Rgba& c) { return {c[0] / 255.f, c[1] / 255.f, c[2] / 255.f, 1.f}; }

}  // namespace

const std::vector<std::string>& command_words() {
  static const std::vector<std::string> kWords{"start", "pause", "resume",
                                               "abort", "land",  "return"};
  return kWords;
}

MissionControls::MissionControls(Bus& bus, Executor& executor, const Roster& roster,
                                 std::optional<Signer> signer, EventLog& log)
    : executor_(executor), log_(log), signer_(std::move(signer)), verifier_(roster) {
  if (signer_) client_ = std::make_unique<OperatorClient>(bus, executor, *signer_, verifier_);
}

bool MissionControls::heard_ground_station() const {
  return client_ != nullptr && client_->heard_ground_station();
}

void MissionControls::send(int target, const std::string& word) {
  operator_command_kind(word);  // throws for an unknown word
  request(target, word);
}

void MissionControls::arm_fleet(const std::string& word) {
  operator_command_kind(word);
  armed_ = word;
}

void MissionControls::confirm_fleet() {
  if (!armed_) return;
  const std::string word = *armed_;
  armed_.reset();
  request(aerie_msgs::command_t::FLEET, word);
}

void MissionControls::request(int target, const std::string& word) {
  CommandReply& r = replies_[target];
  r = CommandReply{};
  r.word = word;
  if (client_ == nullptr) {
    r.state = CommandReply::State::kRefused;
    r.reason = "no operator key (aerie-console --key): this console only watches";
    return;
  }
  log_.add(executor_.now(), EventLevel::kInfo, target > 0 ? target : 0,
           fmt::format("operator: {} for {} sent", word, target_name(target)));
  r.request_id = client_->request(
      target, operator_command_kind(word),
      [this, target, word](const aerie_msgs::operator_reply_t& answer) {
        auto it = replies_.find(target);
        if (it == replies_.end() || it->second.request_id != answer.request_id) return;
        CommandReply& rr = it->second;
        rr.state = answer.accepted ? CommandReply::State::kAccepted : CommandReply::State::kRefused;
        rr.reason = answer.reason;
        rr.command_id = answer.command_id;
        log_.add(executor_.now(), answer.accepted ? EventLevel::kInfo : EventLevel::kWarning,
                 target > 0 ? target : 0,
                 fmt::format("operator: {} for {} {}: {}", word, target_name(target),
                             answer.accepted ? "accepted" : "refused", answer.reason));
      });
}

const CommandReply* MissionControls::reply(int target) const {
  auto it = replies_.find(target);
  return it == replies_.end() ? nullptr : &it->second;
}

int MissionControls::sends(int target) const {
  const CommandReply* r = reply(target);
  return r == nullptr || client_ == nullptr ? 0 : client_->sends(r->request_id);
}

namespace {

void reply_text(const MissionControls& c, int target) {
  const CommandReply* r = c.reply(target);
  if (r == nullptr) return;
  ImGui::SameLine();
  switch (r->state) {
    case CommandReply::State::kWaiting:
      ImGui::TextColored(colour(kStaleColour), "%s: waiting (%d sends)", r->word.c_str(),
                         c.sends(target));
      break;
    case CommandReply::State::kAccepted:
      ImGui::TextColored(colour(kOkColour), "%s: accepted, command %lld: %s", r->word.c_str(),
                         static_cast<long long>(r->command_id), r->reason.c_str());
      break;
    case CommandReply::State::kRefused:
      ImGui::TextColored(colour(kFaultColour), "%s: refused: %s", r->word.c_str(),
                         r->reason.c_str());
      break;
  }
}

}  // namespace

void draw_controls(MissionControls& c, const FleetSnapshot& snapshot) {
  if (!c.can_command()) {
    ImGui::TextColored(colour(kStaleColour), "watching only: no operator key (--key)");
  } else if (!c.heard_ground_station()) {
    ImGui::TextColored(colour(kStaleColour),
                       "no signed ground-station heartbeat yet: requests wait for it");
  }
  ImGui::BeginDisabled(!c.can_command());
  ImGui::TextUnformatted("fleet");
  for (const auto& w : command_words()) {
    ImGui::SameLine();
    if (ImGui::Button(fmt::format("{}##fleet", w).c_str())) c.arm_fleet(w);
  }
  reply_text(c, aerie_msgs::command_t::FLEET);
  if (c.armed()) {
    ImGui::TextColored(colour(kFaultColour), "%s the whole fleet?", c.armed()->c_str());
    ImGui::SameLine();
    if (ImGui::Button("confirm")) c.confirm_fleet();
    ImGui::SameLine();
    if (ImGui::Button("cancel")) c.cancel_fleet();
  }
  ImGui::Separator();
  for (const MavView& m : snapshot.mavs) {
    ImGui::TextColored(colour(mav_colour(m.id)), "MAV %d", m.id);
    for (const auto& w : command_words()) {
      ImGui::SameLine();
      if (ImGui::SmallButton(fmt::format("{}##{}", w, m.id).c_str())) c.send(m.id, w);
    }
    reply_text(c, m.id);
  }
  ImGui::EndDisabled();
}

}  // namespace aerie::console
