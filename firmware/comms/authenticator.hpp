// comms/authenticator.hpp — the frame MAC: SipHash-2-4 under a pre-shared 128-bit key, plugged
// into comms::Link through its FrameAuthenticator hook (docs/security.md).
// Owns: one key, set at init from configuration. Never: holds a key written in source, tags
// frames while it has no key, or keeps a key after clear().
#pragma once
#include <cstddef>
#include <cstdint>

#include "firmware/comms/link.hpp"
#include "firmware/comms/siphash.hpp"
#include "firmware/core/status.hpp"

namespace rdv::comms {

class SipHashAuthenticator final : public FrameAuthenticator {
 public:
  SipHashAuthenticator() = default;  // no key yet: a Link refuses it (NotReady)

  // InvalidArgument for the all-zero key: that is what an unset configuration field holds.
  [[nodiscard]] Status set_key(const SipHashKey& key);
  // The key as 32 hex digits (the scenario's / configuration's form); see siphash_key_from_hex.
  [[nodiscard]] Status set_key_hex(const char* hex, std::size_t length);
  // Overwrites the key; keyed() is false afterwards.
  void clear();

  bool keyed() const override { return keyed_; }
  // SipHash-2-4 of the bytes; 0 without a key (the Link never uses it then). Defined here, so
  // the class has no key function: tests built with RTTI (UBSan's vptr check) get its vtable.
  std::uint64_t tag(const std::uint8_t* bytes, std::size_t length) override {
    return keyed_ ? siphash24(key_, bytes, length) : 0;
  }

 private:
  SipHashKey key_{};
  bool keyed_ = false;
};

}  // namespace rdv::comms
