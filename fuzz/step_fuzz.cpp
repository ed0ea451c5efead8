// libFuzzer harness for the STEP reader's maintbot side (docs/fuzzing.md): the bytes are written
// to a .step file (OCCT's reader reads files) and imported as `maintbot import` does: the XCAF
// tree walk with names, placements and units, the closed-solid check, every solid's volume,
// planes and cylinders (with the fits for B-spline faces), the touches between solids, fasteners,
// contacts, the model built and checked. A bad input must end in maintbot::InputError; a crash, a
// sanitizer report, any other exception (which escapes and aborts) or a hang is a finding. OCCT
// is Debian's (libocct-*-dev), uninstrumented.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "maintbot/cad/import.hpp"
#include "maintbot/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("maintbot_step_fuzz_" + std::to_string(::getpid()) + ".step");
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    (void)maintbot::cad::import_cad(file);
  } catch (const maintbot::InputError&) {
  }
  return 0;
}
