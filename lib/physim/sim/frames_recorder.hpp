#pragma once
/// A Recorder decorator that turns the samples of a run into frames: every
/// sample goes to the wrapped recorder unchanged and to a FrameSequencer,
/// which emits the frames between it and the previous sample. The integration
/// loop does not know frames exist.
#include "physim/render/frame_clock.hpp"
#include "physim/sim/simulator.hpp"

namespace physim::sim {

class FramesRecorder : public Recorder {
 public:
  /// `inner` may be null (frames only).
  FramesRecorder(Recorder* inner, render::FrameSequencer& frames) : inner_(inner), frames_(frames) {}

  void sample(const Model& model, std::int64_t step, double t, const VectorXd& y,
              const output::Observables& observables) override {
    if (inner_ != nullptr) inner_->sample(model, step, t, y, observables);
    const ConstParticleView p(model.layout, y);
    frames_.add_sample(t, p.x, p.v);
  }
  void solver_row(const output::SolverRow& row) override {
    if (inner_ != nullptr) inner_->solver_row(row);
  }
  void tick() override {
    if (inner_ != nullptr) inner_->tick();
  }

 private:
  Recorder* inner_;
  render::FrameSequencer& frames_;
};

}  // namespace physim::sim
