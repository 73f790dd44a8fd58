#pragma once
// One worker thread owns the Engine (an Engine is not thread-safe) and computes the latest
// requested luminaire state. The UI thread never waits for it: a request replaces any request
// still pending, so at most one update is in flight and intermediate drag positions are dropped;
// the UI takes finished Results when they are there and uploads them.
#include <luxgrid/engine.hpp>

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace luxgrid::viewer {

/// What the viewer lets the user change about one luminaire.
struct LuminaireState {
  Vec3 position{0, 0, 0};
  Vec3 rotation_deg{0, 0, 0};
  std::optional<double> flux_lm;
  double multiplier = 1.0;

  bool same_pose(const LuminaireState& o) const { return position == o.position && rotation_deg == o.rotation_deg; }
  bool same_flux(const LuminaireState& o) const { return flux_lm == o.flux_lm && multiplier == o.multiplier; }
};

std::vector<LuminaireState> luminaire_states(const Scene& scene);

struct ComputeOutcome {
  std::uint64_t generation = 0;  ///< of the request it answers
  std::optional<Results> results;
  std::string error;      ///< why there are no results (a pose the engine refused, a device error)
  double wall_ms = 0.0;   ///< applying the changes plus engine.compute(), measured on the worker
};

class ComputeWorker {
 public:
  /// `wake` is called on the worker thread after each finished update (to wake the UI loop).
  ComputeWorker(Engine engine, std::function<void()> wake);
  ~ComputeWorker();
  ComputeWorker(const ComputeWorker&) = delete;
  ComputeWorker& operator=(const ComputeWorker&) = delete;

  /// Asks for an update to `state`, replacing any request not yet started. Returns its generation.
  std::uint64_t request(std::vector<LuminaireState> state);
  /// The newest finished outcome not yet taken, if any.
  std::optional<ComputeOutcome> take_finished();
  /// Blocks until an outcome of generation >= `generation` is finished and returns it.
  ComputeOutcome wait_for(std::uint64_t generation);
  /// True while a request is pending or being computed.
  bool busy() const;

 private:
  void run();
  ComputeOutcome compute(const std::vector<LuminaireState>& target, std::uint64_t generation);

  Engine engine_;
  std::vector<LuminaireState> applied_;  // what the engine holds (worker thread only)
  std::function<void()> wake_;

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<std::vector<LuminaireState>> pending_;
  std::uint64_t next_generation_ = 0;
  std::uint64_t pending_generation_ = 0;
  bool computing_ = false;
  bool stop_ = false;
  std::optional<ComputeOutcome> finished_;
  std::thread thread_;
};

}  // namespace luxgrid::viewer
