// libFuzzer harness for the URDF reader (robot/urdf_reader.hpp): any bytes go to
// read_urdf_string. A bad input must end in maintbot::InputError; a crash, a sanitizer report,
// any other exception (which escapes and aborts) or a hang is a finding. Mesh paths are only
// looked up (existence), never read. urdfdom and TinyXML are Debian's, uninstrumented.
#include <cstddef>
#include <cstdint>
#include <string>

#include "maintbot/core/error.hpp"
#include "maintbot/robot/urdf_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)maintbot::robot::read_urdf_string(text, "/nonexistent/fuzz.urdf");
  } catch (const maintbot::InputError&) {
  }
  return 0;
}
