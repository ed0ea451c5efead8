#include "maintbot/core/files.hpp"

#include <fstream>
#include <system_error>

#include "maintbot/core/error.hpp"

namespace maintbot {

void write_file_atomically(const std::filesystem::path& file, std::string_view text,
                           const std::string& what) {
  const std::filesystem::path tmp = std::filesystem::path(file).concat(".tmp");
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw InputError({tmp.string(), 0, 0}, "cannot write " + what);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw InputError({file.string(), 0, 0}, "cannot write " + what + ": " + ec.message());
}

}  // namespace maintbot
