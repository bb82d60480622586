// host_learner operator (tools.hpp): a person's command to a controller, and what it did.
#include <chrono>
#include <cstdio>
#include <exception>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include "mtrf/host/tools.hpp"
#include "mtrf/msg/auth.hpp"
#include "mtrf/msg/channels.hpp"
#include "mtrf/msg/command.hpp"
#include "mtrf/msg/controller_status.hpp"
#include "mtrf/msg/receive.hpp"
#include "mtrf/msg/safety_event.hpp"
#include "mtrf/msg/utime.hpp"
#include "mtrf/robot_bindings/bindings.hpp"
#include "mtrf/robot_description/loader.hpp"

namespace mtrf::host {
namespace {

using Clock = std::chrono::steady_clock;
using S = controller_status_t;

struct OperatorOptions {
  std::string verb, robot_file, robot_id, key_path, lcm_url;
  bool no_auth = false;
  double timeout_s = 3.0;
};

const std::map<std::string, int8_t>& verbs() {
  static const std::map<std::string, int8_t> kVerbs = {{"hold", command_t::VERB_HOLD},
                                                       {"resume", command_t::VERB_RESUME},
                                                       {"estop", command_t::VERB_ESTOP},
                                                       {"reset_fault", command_t::VERB_RESET_FAULT},
                                                       {"shutdown", command_t::VERB_SHUTDOWN}};
  return kVerbs;
}

std::string describe(const S& s) {
  std::string codes;
  for (int16_t k = 0; k < 64; ++k)
    if ((static_cast<uint64_t>(s.fault_bits) >> k) & 1U)
      codes += (codes.empty() ? "" : ", ") + std::string(msg::safety_code_name(k));
  return std::string("mode ") + msg::mode_name(s.mode) + (codes.empty() ? "" : " (" + codes + ")") +
         (s.held_by_command != 0 ? ", held by an operator" : "") +
         (s.attention.empty() ? "" : "; attention: " + s.attention);
}

// Whether the newest status shows what `verb` asks for. shutdown: the statuses stopped.
bool done(int8_t verb, const S& s) {
  switch (verb) {
    case command_t::VERB_HOLD: return s.mode == S::MODE_HOLD && s.held_by_command != 0;
    case command_t::VERB_RESUME: return s.held_by_command == 0;
    case command_t::VERB_ESTOP:
      return s.mode == S::MODE_FAULT && ((s.fault_bits >> safety_event_t::CODE_ESTOP) & 1) != 0;
    case command_t::VERB_RESET_FAULT: return s.mode != S::MODE_FAULT;
    default: return false;
  }
}

// Sends the command (signed, session 0: an operator's; seq from the wall clock, so it rises
// across invocations of this tool), again every 250 ms until the controller's status shows it
// done or the timeout passes. 0: done; 1: not done (with the controller's state and its newest
// refusal).
int run_operator(const OperatorOptions& o) {
  robot::Description d = robot::load_description(o.robot_file);
  if (!o.robot_id.empty()) d = robot::with_id(d, o.robot_id);
  if (o.no_auth == !o.key_path.empty())
    throw std::invalid_argument("choose --auth-key FILE or, for sim, --no-auth");
  const msg::AuthKey key = o.no_auth ? msg::AuthKey::disabled() : msg::AuthKey::load(o.key_path);
  const msg::Layout layout = robot::to_message_layout(d);
  lcm::LCM lcm(o.lcm_url);
  if (!lcm.good()) throw std::runtime_error("cannot open LCM on '" + o.lcm_url + "'");
  std::optional<S> status;
  Clock::time_point status_at{};
  struct Handler {
    const msg::Layout* layout;
    std::optional<S>* status;
    Clock::time_point* at;
    void on(const lcm::ReceiveBuffer* rbuf, const std::string&) {
      S s;
      if (msg::decode_and_validate(rbuf->data, static_cast<std::size_t>(rbuf->data_size), *layout,
                                   s)) {
        *status = std::move(s);
        *at = Clock::now();
      }
    }
  } handler{&layout, &status, &status_at};
  lcm.subscribe(msg::channel(d.id, msg::kChannelControllerStatus), &Handler::on, &handler);

  const int8_t verb = verbs().at(o.verb);
  const auto timeout = std::chrono::milliseconds(static_cast<int64_t>(o.timeout_s * 1000));
  const auto until = Clock::now() + timeout;
  while (!status && Clock::now() < until) lcm.handleTimeout(50);
  if (!status) {
    std::fprintf(stderr, "host_learner operator: no CTRL_STATUS from robot '%s' within %.1f s\n",
                 d.id.c_str(), o.timeout_s);
    return 1;
  }
  const int64_t rejected_before = status->rejected_command;
  auto send = [&] {
    command_t c = msg::make_command(verb, 0);
    c.utime = msg::utime_now();
    c.seq = c.utime;
    msg::sign(c, key);
    lcm.publish(msg::channel(d.id, msg::kChannelCommand), &c);
  };
  send();
  auto resend_at = Clock::now() + std::chrono::milliseconds(250);
  const auto sent_at = Clock::now();
  for (;;) {
    lcm.handleTimeout(20);
    const auto now = Clock::now();
    const bool finished = verb == command_t::VERB_SHUTDOWN
                              ? now - status_at > std::chrono::milliseconds(500)
                              : status_at > sent_at && done(verb, *status);
    if (finished) {
      std::printf(
          "operator: %s done: %s\n", o.verb.c_str(),
          verb == command_t::VERB_SHUTDOWN ? "the controller stopped" : describe(*status).c_str());
      return 0;
    }
    if (now > until) break;
    if (now > resend_at && verb != command_t::VERB_SHUTDOWN) {
      send();
      resend_at = now + std::chrono::milliseconds(250);
    }
  }
  std::fprintf(stderr, "host_learner operator: %s not done within %.1f s: %s%s\n", o.verb.c_str(),
               o.timeout_s, describe(*status).c_str(),
               status->rejected_command > rejected_before
                   ? ("; refused: " + status->last_reject_reason).c_str()
                   : "");
  return 1;
}

}  // namespace

void add_operator_command(CLI::App& app) {
  auto o = std::make_shared<OperatorOptions>();
  CLI::App* cmd =
      app.add_subcommand("operator",
                         "a person's command to a controller (hold, resume, estop, reset_fault, "
                         "shutdown), sent until its status shows it done");
  std::string names;
  for (const auto& [name, v] : verbs()) names += (names.empty() ? "" : " | ") + name;
  cmd->add_option("verb", o->verb, names)->required()->check(CLI::IsMember([] {
    std::vector<std::string> v;
    for (const auto& [name, code] : verbs()) v.push_back(name);
    return v;
  }()));
  cmd->add_option("--robot", o->robot_file, "robot description YAML (config/robots/)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--robot-id", o->robot_id, "robot id (default: the description's)");
  cmd->add_option("--auth-key", o->key_path, "HMAC key file (mode 0600)");
  cmd->add_flag("--no-auth", o->no_auth, "send unauthenticated (sim only)");
  cmd->add_option("--lcm-url", o->lcm_url, "LCM URL (default: $LCM_DEFAULT_URL)");
  cmd->add_option("--timeout-s", o->timeout_s, "how long to wait for it to be done")
      ->capture_default_str();
  cmd->callback([o] {
    int rc = 1;
    try {
      rc = run_operator(*o);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "host_learner operator: %s\n", e.what());
    }
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace mtrf::host
