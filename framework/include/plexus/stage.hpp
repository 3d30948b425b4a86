// plexus/stage.hpp — the interface a stage type implements.
//
//   class VoxelGrid final : public plexus::Stage {
//    public:
//     static plexus::StageContract contract();          // see contract.hpp
//     void configure(const plexus::Params& p) override { leaf_ = p.real("leaf"); }
//     void process(plexus::StageContext& ctx) override {
//       auto cloud = ctx.input<plexus::Cloud>("cloud");  // never null: a required port
//       auto labels = ctx.input<plexus::Labels>("labels"); // null when not connected/empty
//       ctx.output("cloud", downsample(*cloud));
//     }
//    private:
//     double leaf_ = 0.01;
//   };
//
// configure() runs once, before the first frame; process() once per frame (a "tick"), never
// concurrently with itself; finish() once at the end of the run, also after Ctrl-C, to flush
// files and close devices. A source ends its stream by calling ctx.end_of_stream() instead of
// producing outputs. State across frames lives in the stage object.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "plexus/contract.hpp"
#include "plexus/params.hpp"
#include "plexus/port_type.hpp"
#include "plexus/results.hpp"
#include "plexus/stamp.hpp"

namespace plexus {

// What one stage sees during one tick: its inputs, its outputs, the frame number, its results.
class StageContext {
 public:
  virtual ~StageContext() = default;

  // The value on an input port; nullptr when an optional port is unconnected or empty on this
  // tick. Asking for a port the contract does not declare, or with another type, throws
  // std::logic_error.
  template <class T>
  std::shared_ptr<const T> input(const std::string& port) const {
    return std::static_pointer_cast<const T>(raw_input(port, PortTypeName<T>::value));
  }
  template <class T>
  void output(const std::string& port, std::shared_ptr<const T> value) {
    raw_output(port, PortTypeName<T>::value, std::move(value));
  }
  template <class T>
  void output(const std::string& port, T&& value) {
    using V = std::remove_cv_t<std::remove_reference_t<T>>;
    output<V>(port, std::make_shared<const V>(std::forward<T>(value)));
  }

  virtual std::int64_t frame() const = 0;  // 0-based tick number
  virtual const std::string& stage_id() const = 0;
  virtual Results& results() = 0;
  virtual void end_of_stream() = 0;        // sources only

  // The tick's stamp: the stamp the pipeline's `clock:` source set with set_stamp()
  // this tick. Every other stage sees it (a source that samples its stream at the camera's
  // frame reads it); nullopt when the pipeline has no clock, and for the clock itself.
  virtual std::optional<Stamp> tick_stamp() const = 0;
  // Sources only: the stamp of the frame this tick produced. A source that can be a pipeline's
  // clock calls it on every frame it produces.
  virtual void set_stamp(Stamp stamp) = 0;
  // True once the run was asked to stop (Ctrl-C, RunOptions::stop_requested). A source that
  // waits for data (a socket, a DDS topic) waits in slices, and when this turns true it ends
  // its stream at once instead of waiting out its time-out.
  virtual bool stop_requested() const = 0;

  virtual std::shared_ptr<const void> raw_input(const std::string& port,
                                                const char* type) const = 0;
  virtual void raw_output(const std::string& port, const char* type,
                          std::shared_ptr<const void> value) = 0;
};

class Stage {
 public:
  virtual ~Stage() = default;
  virtual void configure(const Params& params) { (void)params; }
  virtual void process(StageContext& ctx) = 0;
  virtual void finish(Results& results) { (void)results; }
};

}  // namespace plexus
