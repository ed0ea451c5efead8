// libFuzzer harness for the assembly loader: any bytes go to load_assembly_from_string. A bad input
// must end in maintbot::InputError; a crash, a sanitizer report, any other exception (which
// escapes and aborts) or a hang is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "maintbot/core/error.hpp"
#include "maintbot/model/loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view yaml(reinterpret_cast<const char*>(data), size);
  try {
    (void)maintbot::model::load_assembly_from_string(yaml, "fuzz.yaml");
  } catch (const maintbot::InputError&) {
  }
  return 0;
}
