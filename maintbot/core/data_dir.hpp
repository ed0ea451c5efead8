// Where maintbot's data is (the scenarios/ and robots/ folders), found at run time, so that no
// source-tree path is compiled into the libraries or the tool: $MAINTBOT_DATA_DIR when set; else
// <prefix>/share/maintbot beside an installed executable (<prefix>/bin/maintbot); else the first
// folder above the running executable that holds both scenarios/ and robots/ (a build tree inside
// the source tree, as `make` makes it).
#pragma once

#include <filesystem>

namespace maintbot {

// Throws InputError saying where it looked when there is no such folder, or when
// $MAINTBOT_DATA_DIR names a folder without robots/.
[[nodiscard]] std::filesystem::path data_dir();

// The arm the cell is built around by default: data_dir()/robots/lwa4p/lwa4p.xml.
[[nodiscard]] std::filesystem::path default_arm_file();

}  // namespace maintbot
