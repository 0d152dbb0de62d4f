#include "firmware/comms/authenticator.hpp"

namespace rdv::comms {

Status SipHashAuthenticator::set_key(const SipHashKey& key) {
  std::uint8_t any = 0;
  for (std::uint8_t b : key.bytes) any = static_cast<std::uint8_t>(any | b);
  if (any == 0) return Status::InvalidArgument;
  key_ = key;
  keyed_ = true;
  return Status::Ok;
}

Status SipHashAuthenticator::set_key_hex(const char* hex, std::size_t length) {
  SipHashKey k;
  const Status s = siphash_key_from_hex(hex, length, k);
  if (s != Status::Ok) return s;
  const Status r = set_key(k);
  volatile std::uint8_t* p = k.bytes;  // the parsed copy on the stack is wiped too
  for (std::size_t i = 0; i < kSipHashKeyBytes; ++i) p[i] = 0;
  return r;
}

void SipHashAuthenticator::clear() {
  // volatile: the stores must happen even though nothing reads the key afterwards.
  volatile std::uint8_t* p = key_.bytes;
  for (std::size_t i = 0; i < kSipHashKeyBytes; ++i) p[i] = 0;
  keyed_ = false;
}

}  // namespace rdv::comms
