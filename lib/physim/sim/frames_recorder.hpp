#pragma once
/// A Recorder decorator that turns the samples of a run into frames: every
/// sample goes to the wrapped recorder unchanged and to a FrameSequencer,
/// which emits the frames between it and the previous sample. The integration
/// loop does not know frames exist.
#include "physim/render/frame_clock.hpp"
#include "physim/sim/simulator.hpp"

namespace physim::sim {

/// Body centre velocities P / M (3 x B) of state y, column by column exactly as
/// WriterRecorder writes /particles/rigid_bodies/velocity, so that frames made
/// during the run and from the file interpolate the same numbers.
inline void body_velocities(const Model& model, const VectorXd& y, Matrix3Xd& out) {
  const ConstBodyView b(model.layout, y);
  out = b.P;
  for (Index k = 0; k < model.body_count(); ++k) out.col(k) *= model.bodies.inv_mass[static_cast<std::size_t>(k)];
}

/// The state a frame of y shows: particle positions, body centres and orientations.
inline render::FrameState frame_state(const Model& model, const VectorXd& y) {
  render::FrameState state;
  state.x = ConstParticleView(model.layout, y).x;
  const ConstBodyView b(model.layout, y);
  state.body_x = b.x;
  state.body_q = b.q;
  return state;
}

/// Feeds `frames` the state y at time t as a sample (a resumed run's
/// checkpoint, so that the frames after it interpolate from it).
inline void add_frame_sample(const Model& model, double t, const VectorXd& y, render::FrameSequencer& frames) {
  const ConstParticleView p(model.layout, y);
  if (model.body_count() == 0) {
    frames.add_sample(t, p.x, p.v);
    return;
  }
  Matrix3Xd body_v;
  body_velocities(model, y, body_v);
  frames.add_sample(t, p.x, p.v, ConstBodyView(model.layout, y).x, body_v, ConstBodyView(model.layout, y).q);
}

class FramesRecorder : public Recorder {
 public:
  /// `inner` may be null (frames only).
  FramesRecorder(Recorder* inner, render::FrameSequencer& frames) : inner_(inner), frames_(frames) {}

  void sample(const Model& model, std::int64_t step, double t, const VectorXd& y,
              const output::Observables& observables) override {
    if (inner_ != nullptr) inner_->sample(model, step, t, y, observables);
    const ConstParticleView p(model.layout, y);
    if (model.body_count() == 0) {
      frames_.add_sample(t, p.x, p.v);
      return;
    }
    const ConstBodyView b(model.layout, y);
    body_velocities(model, y, body_v_);
    frames_.add_sample(t, p.x, p.v, b.x, body_v_, b.q);
  }
  void solver_row(const output::SolverRow& row) override {
    if (inner_ != nullptr) inner_->solver_row(row);
  }
  void tick() override {
    if (inner_ != nullptr) inner_->tick();
  }
  void checkpoint(const output::CheckpointRecord& record) override {
    if (inner_ != nullptr) inner_->checkpoint(record);
  }

 private:
  Recorder* inner_;
  render::FrameSequencer& frames_;
  Matrix3Xd body_v_;
};

}  // namespace physim::sim
