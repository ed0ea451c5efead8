// Files written so that a kill leaves the old content or the new, never half of it: the text goes
// to FILE.tmp, which is then renamed over FILE (the trial records and replays a resumed campaign
// reads back).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace maintbot {

// Throws InputError naming the file and `what` it holds when it cannot be written.
void write_file_atomically(const std::filesystem::path& file, std::string_view text,
                           const std::string& what);

}  // namespace maintbot
