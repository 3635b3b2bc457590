// Typed data-flow ports, after RTT's InputPort/OutputPort: write() never blocks, read() returns a
// FlowStatus, and neither allocates once connected. Channels are created at connection time.
#pragma once
#include <memory>
#include <mutex>
#include <string>
#include <typeindex>
#include <vector>

#include "runtime/channel.hpp"
#include "runtime/conn_policy.hpp"
#include "runtime/event_trigger.hpp"
#include "runtime/host_value.hpp"
#include "runtime/record.hpp"
#include "runtime/type_name.hpp"

namespace safedoor {

class Component;

// What the host reads from an output port: the latest sample (empty before the first) and whether it is new.
struct HostSample {
  HostMatrix matrix;
  FlowStatus status = FlowStatus::NoData;
};

class PortBase {
 public:
  enum class Direction { Input, Output };

  PortBase(std::string name, std::string description, Direction dir)
      : name_(std::move(name)), description_(std::move(description)), direction_(dir) {}
  virtual ~PortBase() = default;
  PortBase(const PortBase&) = delete;
  PortBase& operator=(const PortBase&) = delete;

  const std::string& name() const { return name_; }
  const std::string& description() const { return description_; }
  Direction direction() const { return direction_; }
  bool is_input() const { return direction_ == Direction::Input; }
  virtual std::string type_name() const = 0;
  virtual std::type_index type() const = 0;

  const Component* owner() const { return owner_; }
  void set_owner(const Component* c) { owner_ = c; }
  // "Instance.port", for messages.
  std::string full_name() const;

  // Host (Python) access; may allocate. Output ports are read through a monitoring tap, input ports that
  // no component writes can be written. Both say why when they refuse.
  virtual bool host_supported() const = 0;
  // A record type's fields (name, shape, offset in the flat sample, kind, labels); empty for other types.
  virtual std::vector<HostField> host_fields() const = 0;
  virtual Expected<HostSample> host_read() = 0;
  virtual Result host_write(const HostMatrix& in) = 0;

  virtual bool connected() const = 0;

  // Output ports: connect to `reader` with `policy`; refuses a type mismatch or a reader that has a writer.
  virtual Result connect_to(PortBase& reader, ConnPolicy policy) {
    (void)reader;
    (void)policy;
    return Result::failure(full_name() + " is an input port; connections go from an output port");
  }
  // Input ports declared as event ports wake an event-driven activity through this trigger.
  virtual void set_trigger(EventTrigger*) {}
  bool is_event_port() const { return event_port_; }
  void mark_event_port() { event_port_ = true; }

 private:
  bool event_port_ = false;
  std::string name_;
  std::string description_;
  Direction direction_;
  const Component* owner_ = nullptr;
};

template <typename T>
class OutputPort;

// What a port of type T says of itself, input or output: its type, and for the host its record fields.
template <typename T>
class TypedPort : public PortBase {
 public:
  using PortBase::PortBase;
  std::string type_name() const override { return TypeName<T>::get(); }
  std::type_index type() const override { return typeid(T); }
  bool host_supported() const override { return HostCodec<T>::supported; }
  std::vector<HostField> host_fields() const override {
    if constexpr (is_record_v<T>) return record_fields<T>();
    else return {};
  }

 protected:
  Result no_host_conversion() const {
    return Result::failure("port " + full_name() + " has type " + type_name() + ", which has no host conversion");
  }
};

template <typename T>
class InputPort : public TypedPort<T> {
 public:
  explicit InputPort(std::string name, std::string description = "")
      : TypedPort<T>(std::move(name), std::move(description), PortBase::Direction::Input),
        channel_(std::make_shared<Channel<T>>(ConnPolicy::data())) {}
  using PortBase::full_name;
  using TypedPort<T>::type_name;

  // NewData: `out` holds a sample not read before; OldData: the last sample again; NoData: none ever.
  FlowStatus read(T& out) noexcept {
    if (channel_->pop(last_)) {
      has_last_ = true;
      out = last_;
      return FlowStatus::NewData;
    }
    if (!has_last_) return FlowStatus::NoData;
    out = last_;
    return FlowStatus::OldData;
  }

  bool connected() const override { return writer_ != nullptr; }
  const PortBase* writer() const { return writer_; }
  const ConnPolicy& policy() const { return channel_->policy(); }
  const Channel<T>& channel() const { return *channel_; }

  // Set by an event-driven activity that wants to wake when this port receives data.
  void set_trigger(EventTrigger* t) override { trigger_ = t; }
  EventTrigger* trigger() const { return trigger_; }

  Expected<HostSample> host_read() override {
    return Result::failure("input port " + full_name() + " is read by its component; read the output port that feeds it");
  }
  Result host_write(const HostMatrix& in) override {
    if constexpr (HostCodec<T>::supported) {
      if (writer_)
        return Result::failure("input port " + full_name() + " is written by " + writer_->full_name() +
                               "; one writer per connection");
      T v{};
      if (Result r = HostCodec<T>::from_host(in, v); !r)
        return Result::failure("port " + full_name() + " (" + type_name() + "): " + r.message);
      std::lock_guard<std::mutex> lock(host_mutex_);
      channel_->push(v);
      if (trigger_) trigger_->signal();
      return Result::success();
    } else {
      (void)in;
      return this->no_host_conversion();
    }
  }

  // Unread samples and refusals on the current channel (for tests and diagnostics).
  std::size_t pending() const { return channel_->pending(); }

 private:
  friend class OutputPort<T>;
  std::shared_ptr<Channel<T>> channel_;
  const PortBase* writer_ = nullptr;
  EventTrigger* trigger_ = nullptr;
  T last_{};
  bool has_last_ = false;
  std::mutex host_mutex_;
};

template <typename T>
class OutputPort : public TypedPort<T> {
 public:
  explicit OutputPort(std::string name, std::string description = "")
      : TypedPort<T>(std::move(name), std::move(description), PortBase::Direction::Output),
        tap_(std::make_shared<Channel<T>>(ConnPolicy::data())) {}
  using PortBase::full_name;
  using TypedPort<T>::type_name;

  // Never blocks or allocates. Returns false when a Buffer connection refused the sample (full).
  bool write(const T& sample) noexcept {
    bool all = true;
    for (auto& c : connections_) {
      all = c.channel->push(sample) && all;
      if (c.reader->trigger_) c.reader->trigger_->signal();
    }
    tap_->push(sample);
    ++written_;
    return all;
  }

  // Connects to `reader` with `policy`; refuses a type mismatch or a reader that already has a writer.
  Result connect_to(PortBase& reader, ConnPolicy policy) override {
    auto* in = dynamic_cast<InputPort<T>*>(&reader);
    if (!reader.is_input())
      return Result::failure("cannot connect " + full_name() + " to " + reader.full_name() + ": both are output ports");
    if (!in)
      return Result::failure("type mismatch: " + full_name() + " is " + type_name() + " but " + reader.full_name() +
                             " is " + reader.type_name());
    if (in->writer_)
      return Result::failure("input port " + in->full_name() + " already has a writer (" + in->writer_->full_name() +
                             "); one writer per connection");
    in->channel_ = std::make_shared<Channel<T>>(policy);
    in->writer_ = this;
    connections_.push_back({in->channel_, in});
    return Result::success();
  }

  std::size_t connection_count() const { return connections_.size(); }
  uint64_t written() const { return written_; }

  bool connected() const override { return !connections_.empty(); }
  Expected<HostSample> host_read() override {
    if constexpr (HostCodec<T>::supported) {
      std::lock_guard<std::mutex> lock(host_mutex_);
      HostSample out;
      if (tap_->pop(host_last_)) {
        host_has_ = true;
        out.status = FlowStatus::NewData;
      } else {
        out.status = host_has_ ? FlowStatus::OldData : FlowStatus::NoData;
      }
      if (host_has_) out.matrix = HostCodec<T>::to_host(host_last_);
      return out;
    } else {
      return this->no_host_conversion();
    }
  }
  Result host_write(const HostMatrix&) override {
    return Result::failure("output port " + full_name() + " is written by its component only");
  }

 private:
  struct Connection {
    std::shared_ptr<Channel<T>> channel;
    InputPort<T>* reader;
  };
  std::vector<Connection> connections_;
  std::shared_ptr<Channel<T>> tap_;
  uint64_t written_ = 0;
  std::mutex host_mutex_;
  T host_last_{};
  bool host_has_ = false;
};

}  // namespace safedoor
