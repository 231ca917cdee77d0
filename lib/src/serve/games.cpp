// ReceiveTeamPacket and ServeGames: lockstep and the built-in referee for RunServe.
#include "serve/games.hpp"

#include "soty/core/log.hpp"

namespace soty::serve {

using Clock = std::chrono::steady_clock;

std::optional<net::Datagram> ReceiveTeamPacket(net::UdpSocket& in, std::span<std::uint8_t> buffer,
                                               LockstepGate& gate, const std::atomic<bool>* stop,
                                               Clock::time_point end,
                                               const std::function<void()>& repeat) {
  constexpr std::chrono::microseconds kSlice(10000);
  for (;;) {
    Clock::time_point now = Clock::now();
    if (gate.RepeatDue(now)) {
      repeat();
      gate.Repeated(now);
      if (gate.repeats() == 20)  // a second at the default period
        LogInfo(
            "serve: lockstep: still waiting for a client's first command; the first frame "
            "goes out again until every client of `clients` answered it");
    }
    std::chrono::microseconds wait = gate.Remaining(now, kSlice);
    if (now >= end)
      wait = std::chrono::microseconds(0);
    else if (end - now < wait)
      wait = std::chrono::ceil<std::chrono::microseconds>(end - now);
    if (std::optional<net::Datagram> d = in.Receive(buffer, wait)) return d;
    now = Clock::now();
    if (!gate.waiting(now) || (stop && stop->load()) || now >= end) return std::nullopt;
    if (gate.TimedOut(now)) {
      if (gate.timeouts() <= 3 || gate.timeouts() % 1000 == 0)
        LogWarn("serve: lockstep timeout: a client sent no command for the last frame (" +
                std::to_string(gate.timeouts()) + " so far); the frame advances without it");
      return std::nullopt;
    }
  }
}

namespace {

std::string SeriesNotes(const ServeOptions& o, int game, std::uint64_t seed) {
  return "soty-play serve: game " + std::to_string(game + 1) + " of " +
         std::to_string(o.referee.games) + ", seed " + std::to_string(seed) +
         "; blue and yellow were outside clients over FIRASim's protocol (their actions are "
         "not known), refereed by serve's built-in referee";
}

}  // namespace

ServeGames::ServeGames(const ServeOptions& o, const sim::WorldDef& world_def,
                       const std::vector<sim::RobotSpec>& robots)
    : o_(o),
      frame_period_(world_def.frame_period),
      buffer_(net::kMaxDatagram + 1),
      wheels_(robots.size(), std::array<double, 2>{0.0, 0.0}) {
  if (!o.referee.enabled) return;
  recorder_ =
      std::make_unique<ServeRecorder>(o.referee, world_def.field, world_def.frame_period, robots);
  recorder_->CheckPaths();
  placements_ = net::ListenFor("`placement`", o.referee.placement);
  referee_ = std::make_unique<ServeReferee>(o.referee, world_def);
  recorder_->Open(0, referee_->game_seed(), SeriesNotes(o, 0, referee_->game_seed()));
  LogInfo("serve: referee commands to " + o.referee.commands_to[0].ToString() +
          (o.referee.commands_to.size() > 1
               ? " and " + std::to_string(o.referee.commands_to.size() - 1) + " more"
               : "") +
          ", placements on " + o.referee.placement.ToString() + "; " +
          std::to_string(o.referee.games) + " game(s)");
}

ServeGames::~ServeGames() = default;

void ServeGames::Referee(sim::World& world) {
  if (!referee_) return;
  while (const std::optional<net::Datagram> d =
             placements_->Receive(buffer_, std::chrono::microseconds(0))) {
    if (d->oversized()) {
      referee_->OnPlacement({});  // counted as malformed
      continue;
    }
    referee_->OnPlacement(std::span(buffer_.data(), d->size));
  }
  commands_.clear();
  referee_->Update(world, &commands_);
  for (const net::RefereeCommand& c : commands_) {
    const std::vector<std::uint8_t> bytes = net::EncodeRefereeCommand(c);
    for (const net::Endpoint& e : o_.referee.commands_to)
      if (!out_.SendTo(e, bytes)) ++send_failures_;
  }
}

void ServeGames::Commanded(int k, const net::WheelCommand& c) {
  wheels_[static_cast<std::size_t>(k)] = {c.wheel_left, c.wheel_right};
}

bool ServeGames::Record(const sim::Snapshot& snapshot) {
  if (!referee_) return true;
  recorder_->Append(static_cast<double>(referee_->game_frame() - 1) * frame_period_, snapshot,
                    wheels_);
  if (!referee_->game_over()) return true;
  ServedGame g;
  g.blue = referee_->score()[0];
  g.yellow = referee_->score()[1];
  g.seed = referee_->game_seed();
  g.frames = referee_->game_frame();
  g.log = recorder_->Close(referee_->events());
  games_.push_back(g);
  LogInfo("serve: game " + std::to_string(referee_->game() + 1) + " of " +
          std::to_string(o_.referee.games) + ": blue " + std::to_string(g.blue) + " : yellow " +
          std::to_string(g.yellow) + " (seed " + std::to_string(g.seed) + ")");
  if (referee_->game() + 1 >= o_.referee.games) return false;
  referee_->NextGame();
  recorder_->Open(referee_->game(), referee_->game_seed(),
                  SeriesNotes(o_, referee_->game(), referee_->game_seed()));
  return true;
}

void ServeGames::Finish(ServeResult* r) {
  if (!referee_) return;
  if (!referee_->game_over()) {
    const std::string log = recorder_->Close(referee_->events());
    if (!log.empty())
      LogWarn("serve: game " + std::to_string(referee_->game() + 1) +
              " was stopped before its end; its log " + log + " holds what was played");
  }
  r->games = games_;
  r->referee = referee_->counters();
  if (send_failures_ > 0)
    LogWarn("serve: " + std::to_string(send_failures_) +
            " referee datagrams refused by the kernel");
}

}  // namespace soty::serve
