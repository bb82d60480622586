#include "mtrf/rt_controller/inbound.hpp"

#include <utility>

namespace mtrf::rt {

const char* to_string(Refusal r) {
  switch (r) {
    case Refusal::Malformed: return "malformed";
    case Refusal::BadAuth: return "bad auth tag";
    case Refusal::WrongSession: return "wrong session";
    case Refusal::Replayed: return "replayed or reordered seq";
    case Refusal::NoSession: return "no running session";
  }
  return "unknown";
}

namespace {

bool count(RefusalCounts& c, Refusal why, const std::string& detail) {
  ++c.by_reason[static_cast<std::size_t>(why)];
  ++c.total;
  c.last_reason = std::string(to_string(why)) + ": " + detail;
  return false;
}

}  // namespace

ActionGate::ActionGate(msg::Layout layout, msg::AuthKey key)
    : layout_(std::move(layout)), key_(std::move(key)) {}

bool ActionGate::refuse(Refusal why, const std::string& detail) {
  return count(refusals_, why, detail);
}

bool ActionGate::accept(const void* data, std::size_t size, int64_t running_session,
                        action_t& out) {
  if (msg::Verdict v = msg::decode_and_validate(data, size, layout_, out); !v) {
    return refuse(Refusal::Malformed, v.reason());
  }
  if (!msg::verify(out, key_))
    return refuse(Refusal::BadAuth, "action_t seq " + std::to_string(out.seq));
  if (running_session == 0)
    return refuse(Refusal::NoSession, "action_t for session " + std::to_string(out.session_id));
  if (out.session_id != running_session) {
    return refuse(Refusal::WrongSession, "action_t session " + std::to_string(out.session_id) +
                                             ", running " + std::to_string(running_session));
  }
  if (session_ != running_session) {  // a new session starts a new sequence
    session_ = running_session;
    last_seq_ = -1;
  }
  if (out.seq <= last_seq_) {
    return refuse(Refusal::Replayed, "action_t seq " + std::to_string(out.seq) + " <= last " +
                                         std::to_string(last_seq_));
  }
  last_seq_ = out.seq;
  return true;
}

CommandGate::CommandGate(msg::Layout layout, msg::AuthKey key)
    : layout_(std::move(layout)), key_(std::move(key)) {}

bool CommandGate::refuse(Refusal why, const std::string& detail) {
  return count(refusals_, why, detail);
}

bool CommandGate::accept(const void* data, std::size_t size, command_t& out) {
  if (msg::Verdict v = msg::decode_and_validate(data, size, layout_, out); !v) {
    return refuse(Refusal::Malformed, v.reason());
  }
  if (!msg::verify(out, key_))
    return refuse(Refusal::BadAuth, "command_t seq " + std::to_string(out.seq));
  if (out.session_id == 0) {
    if (out.seq <= operator_last_seq_) {
      return refuse(Refusal::Replayed, "command_t seq " + std::to_string(out.seq) + " <= last " +
                                           std::to_string(operator_last_seq_) + " (session 0)");
    }
    operator_last_seq_ = out.seq;
    return true;
  }
  if (out.session_id < session_) {
    return refuse(Refusal::WrongSession, "command_t for old session " +
                                             std::to_string(out.session_id) + " (newest " +
                                             std::to_string(session_) + ")");
  }
  if (out.session_id > session_) {
    session_ = out.session_id;
    session_last_seq_ = -1;
  }
  if (out.seq <= session_last_seq_) {
    return refuse(Refusal::Replayed, "command_t seq " + std::to_string(out.seq) + " <= last " +
                                         std::to_string(session_last_seq_));
  }
  session_last_seq_ = out.seq;
  return true;
}

}  // namespace mtrf::rt
