#include "viewer/compute_worker.hpp"

#include <luxgrid/error.hpp>

#include <chrono>
#include <exception>

namespace luxgrid::viewer {

std::vector<LuminaireState> luminaire_states(const Scene& scene) {
  std::vector<LuminaireState> s;
  for (const LuminaireSpec& l : scene.luminaires) s.push_back({l.position, l.rotation_deg, l.flux_lm, l.multiplier});
  return s;
}

ComputeWorker::ComputeWorker(Engine engine, std::function<void()> wake)
    : engine_(std::move(engine)), applied_(luminaire_states(engine_.scene())), wake_(std::move(wake)) {
  thread_ = std::thread([this] { run(); });
}

ComputeWorker::~ComputeWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

std::uint64_t ComputeWorker::request(std::vector<LuminaireState> state) {
  std::uint64_t g = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_ = std::move(state);
    g = pending_generation_ = ++next_generation_;
  }
  cv_.notify_all();
  return g;
}

std::optional<ComputeOutcome> ComputeWorker::take_finished() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::optional<ComputeOutcome> out = std::move(finished_);
  finished_.reset();
  return out;
}

ComputeOutcome ComputeWorker::wait_for(std::uint64_t generation) {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [&] { return finished_ && finished_->generation >= generation; });
  ComputeOutcome out = std::move(*finished_);
  finished_.reset();
  return out;
}

bool ComputeWorker::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pending_.has_value() || computing_;
}

ComputeOutcome ComputeWorker::compute(const std::vector<LuminaireState>& target, std::uint64_t generation) {
  ComputeOutcome out;
  out.generation = generation;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    for (std::size_t i = 0; i < target.size() && i < applied_.size(); ++i) {
      if (!target[i].same_pose(applied_[i])) {
        engine_.set_luminaire_pose(i, target[i].position, target[i].rotation_deg);
        applied_[i].position = target[i].position;
        applied_[i].rotation_deg = target[i].rotation_deg;
      }
      if (!target[i].same_flux(applied_[i])) {
        engine_.set_luminaire_flux(i, target[i].flux_lm, target[i].multiplier);
        applied_[i].flux_lm = target[i].flux_lm;
        applied_[i].multiplier = target[i].multiplier;
      }
    }
    out.results = engine_.compute();
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  out.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

void ComputeWorker::run() {
  for (;;) {
    std::vector<LuminaireState> target;
    std::uint64_t generation = 0;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [this] { return stop_ || pending_.has_value(); });
      if (stop_) return;
      target = std::move(*pending_);
      pending_.reset();
      generation = pending_generation_;
      computing_ = true;
    }
    ComputeOutcome outcome = compute(target, generation);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      finished_ = std::move(outcome);  // an outcome the UI has not taken yet is superseded
      computing_ = false;
    }
    cv_.notify_all();
    if (wake_) wake_();
  }
}

}  // namespace luxgrid::viewer
