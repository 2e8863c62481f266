#pragma once

// CDR encoding and decoding of one message type through its Fast DDS type support
// (the generated PubSubType), as a DataReader decodes a received sample.

#include <cstdint>
#include <cstring>
#include <optional>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

namespace rendezvous::fuzz {

/// Decodes `bytes` (encapsulation header included) as a T; nullopt when the type
/// support refuses them.
template <typename PubSub, typename T>
std::optional<T> decode(const std::uint8_t* data, std::size_t size) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  T sample;
  bool ok = false;
  try {
    ok = type.deserialize(&payload, &sample);
  } catch (...) {
    ok = false;  // what CountingType (deploy/include/rendezvous_deploy/dds.hpp) counts
  }
  if (!ok) return std::nullopt;
  return sample;
}

/// Encodes a T (encapsulation header included).
template <typename PubSub, typename T>
std::vector<std::uint8_t> encode(const T& sample) {
  PubSub type;
  T copy = sample;
  const std::uint32_t size = type.getSerializedSizeProvider(&copy)();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(size);
  if (!type.serialize(&copy, &payload)) return {};
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

}  // namespace rendezvous::fuzz
