// libFuzzer target for the EULUMDAT reader: any input either parses into a valid model or
// throws InputError.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "luxgrid/error.hpp"
#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    luxgrid::fuzz::check_model(luxgrid::parse_ldt(bytes, "fuzz.ldt"));
  } catch (const luxgrid::InputError&) {
  }
  return 0;
}
