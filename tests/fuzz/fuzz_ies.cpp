// libFuzzer target for the IES LM-63 reader: any input either parses into a valid model or
// throws InputError; nothing else (crash, hang, other exception, sanitizer report) is allowed.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "luxgrid/error.hpp"
#include "tests/fuzz/fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    // A base folder that does not exist keeps TILT=<file> from reading real files.
    luxgrid::fuzz::check_model(luxgrid::parse_ies(bytes, "fuzz.ies", "/nonexistent-luxgrid-fuzz"));
  } catch (const luxgrid::InputError&) {
  }
  return 0;
}
