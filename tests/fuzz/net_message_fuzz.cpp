// Fuzz target for the lockstep's wire decoder (net/wire.h). Arbitrary bytes
// must be refused with a "net message: " error or decode to a message whose
// encoding is canonical: it decodes again to the very same encoding, and when
// the input spoke this build's wire version it is the input itself. Any
// mismatch aborts.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <vector>

#include "net/wire.h"

namespace {

[[noreturn]] void mismatch(const char* what) {
  std::fprintf(stderr, "net_message_fuzz: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  auto m = rhp::net::decode(bytes);
  if (!m.ok()) {
    if (m.error().message.rfind("net message: ", 0) != 0) mismatch("error message does not name the data");
    return 0;
  }
  (void)rhp::net::message_name(*m);

  std::vector<std::uint8_t> again;
  rhp::net::encode(*m, again);  // asserts if the decoder let a field over its capacity through
  // A Refuse of another version decodes too; its re-encoding speaks this version.
  if (size > 0 && data[0] == rhp::net::kWireVersion &&
      (again.size() != size || !std::equal(again.begin(), again.end(), bytes.begin())))
    mismatch("re-encoding gave different bytes");

  auto back = rhp::net::decode(again);
  if (!back.ok()) mismatch("the re-encoding does not decode");
  if (back->index() != m->index()) mismatch("the re-encoding decodes to another message type");
  std::vector<std::uint8_t> third;
  rhp::net::encode(*back, third);
  if (third != again) mismatch("the re-encoding decodes to a different encoding");
  return 0;
}
